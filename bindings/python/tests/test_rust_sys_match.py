"""The Rust crate's raw declarations (bindings/rust/src/sys.rs) must match include/topomatch.h:
every function with the same argument types in order and the same return type, every #[repr(C)]
struct with the header's fields in order and of the same types (so the same layout), every
constant and scalar typedef. Lives with the Python tests because it shares their header parser."""

import os
import re

import pytest

import cheader

SYS_RS = os.path.join(cheader.ROOT, "bindings", "rust", "src", "sys.rs")

_SCALARS = {"int32_t": "i32", "uint32_t": "u32", "int64_t": "i64", "uint64_t": "u64", "size_t": "usize",
            "double": "f64", "float": "f32", "char": "c_char", "void": "c_void"}


def rust_type(h, ctype, array=""):
    """The Rust spelling sys.rs must use for a C type of the header."""
    base, depth, const = cheader.base_and_depth(ctype)
    if base in h.callbacks:
        if depth:
            raise AssertionError("pointer to callback")
        cb = h.callbacks[base]
        args = ", ".join(rust_type(h, p.type, p.array) for p in cb.params)
        ret = "" if cb.ret == "void" else " -> " + rust_type(h, cb.ret)
        return 'Option<unsafe extern "C" fn(%s)%s>' % (args, ret)
    if base in _SCALARS:
        t = _SCALARS[base]
    elif base in h.scalars or base in h.structs or base in h.handles:
        t = base
    else:
        raise AssertionError("type %r is not known to the check" % ctype)
    if array:  # T name[N] as a parameter is a T*
        depth += 1
    if depth == 0:
        return t
    for pointee_const in const:  # from the innermost pointer out
        t = ("*const " if pointee_const else "*mut ") + t
    return t


def _norm(s):
    s = re.sub(r"\s+", " ", s.strip())
    s = re.sub(r"\s*([(),;:<>\[\]])\s*", r"\1", s)
    return s.replace("->", " -> ").replace(",", ", ").replace(": ", ":").replace(":", ": ")


def parse_sys(text):
    text = re.sub(r"//[^\n]*", "", text)
    fns = {}
    for m in re.finditer(r"pub fn (tm_\w+)\s*\((.*?)\)\s*(->\s*([^;]+?))?\s*;", text, flags=re.S):
        args = [a.strip() for a in m.group(2).split(",") if a.strip()]
        types = [_norm(a.split(":", 1)[1]) for a in args]
        fns[m.group(1)] = (_norm(m.group(4)) if m.group(4) else None, types)
    structs = {}
    for m in re.finditer(r"#\[repr\(C\)\]\s*(?:#\[[^\]]*\]\s*)*pub struct (\w+)\s*\{(.*?)\n\}", text, flags=re.S):
        fields = []
        for line in m.group(2).split("\n"):
            line = line.strip().rstrip(",")
            if line.startswith("pub "):
                name, t = line[4:].split(":", 1)
                fields.append((name.strip().replace("r#", ""), _norm(t)))
        structs[m.group(1)] = fields
    consts = {k: int(v) for k, v in re.findall(r"pub const (\w+): \w+ = (-?\d+);", text)}
    aliases = dict(re.findall(r"pub type (\w+) = (\w+);", text))
    callbacks = {k: _norm(v) for k, v in re.findall(r"pub type (\w+) = (Option<.*?>);", text)}
    return fns, structs, consts, aliases, callbacks


def problems(h, sys_text):
    fns, structs, consts, aliases, callbacks = parse_sys(sys_text)
    out = []
    for name in h.functions:
        if name not in fns:
            out.append("%s is in the header but not in sys.rs" % name)
    for name in fns:
        if name not in h.functions:
            out.append("%s is in sys.rs but not in the header" % name)
    for name, fn in h.functions.items():
        if name not in fns:
            continue
        ret, types = fns[name]
        want_ret = None if fn.ret == "void" else _norm(rust_type(h, fn.ret))
        if ret != want_ret:
            out.append("%s returns %s in the header, %s in sys.rs" % (name, want_ret, ret))
        want = [_norm(rust_type(h, p.type, p.array)) for p in fn.params]
        if types != want:
            out.append("%s arguments: header %s, sys.rs %s" % (name, want, types))
    for name, fields in h.structs.items():
        want = [(f.name, _norm("[%s; %s]" % (rust_type(h, f.type), f.array) if f.array else rust_type(h, f.type)))
                for f in fields]
        if structs.get(name) != want:
            out.append("struct %s: header %s, sys.rs %s" % (name, want, structs.get(name)))
    for name in h.handles:
        if name not in structs:
            out.append("opaque handle %s missing from sys.rs" % name)
    for name, base in h.scalars.items():
        if aliases.get(name) != _SCALARS[base]:
            out.append("type %s = %s in the header, %s in sys.rs" % (name, base, aliases.get(name)))
    for name in h.callbacks:
        if callbacks.get(name) != _norm(rust_type(h, name)):
            out.append("callback %s: header %s, sys.rs %s" % (name, rust_type(h, name), callbacks.get(name)))
    for k, v in h.constants.items():
        if consts.get(k) != v:
            out.append("constant %s = %d in the header, %s in sys.rs" % (k, v, consts.get(k)))
    version = tuple(h.defines["TOPOMATCH_VERSION_" + p] for p in ("MAJOR", "MINOR", "PATCH"))
    for part, value in zip(("MAJOR", "MINOR", "PATCH"), version):
        if consts.get("TOPOMATCH_VERSION_" + part) != value:
            out.append("TOPOMATCH_VERSION_%s differs" % part)
    return out


@pytest.fixture(scope="module")
def sys_text():
    with open(SYS_RS) as f:
        return f.read()


def test_rust_sys_declarations_match_the_header(sys_text):
    h = cheader.load()
    assert len(parse_sys(sys_text)[0]) >= 37
    assert problems(h, sys_text) == []


def test_rust_check_catches_drift(sys_text):
    h = cheader.load()
    bad = sys_text.replace("pub fn tm_mesh_destroy(mesh: *mut tm_mesh);", "pub fn tm_mesh_destroy(mesh: *const tm_mesh);")
    assert bad != sys_text
    assert any("tm_mesh_destroy arguments" in p for p in problems(h, bad))
    bad = re.sub(r"pub struct tm_centre_result \{\n(\s*pub struct_size: u32,\n)(\s*pub vertex: u32,\n)",
                 r"pub struct tm_centre_result {\n\2\1", sys_text)
    assert bad != sys_text
    assert any("struct tm_centre_result" in p for p in problems(h, bad))
    bad = sys_text.replace("pub const TM_ERROR_INTERNAL: i32 = 16;", "pub const TM_ERROR_INTERNAL: i32 = 61;")
    assert bad != sys_text
    assert any("TM_ERROR_INTERNAL" in p for p in problems(h, bad))
