"""The ctypes declarations of topomatch._capi must match include/topomatch.h exactly: every function
(name, return type, argument count and types), every struct (field names, order and types, and the
C compiler's sizeof/offsetof against ctypes'), every constant and the version."""

import ctypes
import os
import subprocess
import tempfile

import pytest

import cheader
from topomatch import _capi as C

_SCALARS = {
    "int32_t": ctypes.c_int32, "uint32_t": ctypes.c_uint32, "int64_t": ctypes.c_int64, "uint64_t": ctypes.c_uint64,
    "size_t": ctypes.c_size_t, "double": ctypes.c_double, "float": ctypes.c_float,
}


def expected_ctype(h, ctype, array=""):
    """The ctypes type the binding must use for a C type of the header."""
    base, depth, _ = cheader.base_and_depth(ctype)
    if array:  # a parameter declared T name[N] is a T*
        depth += 1
    if base in h.scalars:
        base = h.scalars[base]
    if base == "void":
        if depth == 0:
            return None
        t, depth = ctypes.c_void_p, depth - 1
    elif base == "char":
        if depth == 0:
            raise AssertionError("plain char in the header")
        t, depth = ctypes.c_char_p, depth - 1
    elif base in _SCALARS:
        t = _SCALARS[base]
    elif base in h.handles:
        if depth == 0:
            raise AssertionError("handle %s by value" % base)
        t = getattr(C, h.handles[base])
    elif base in h.structs:
        t = getattr(C, base)
    elif base in h.callbacks:
        t = getattr(C, base)
    else:
        raise AssertionError("type %r is not known to the check" % ctype)
    for _ in range(depth):
        t = ctypes.POINTER(t)
    return t


def _name(t):
    return "None" if t is None else getattr(t, "__name__", repr(t))


def function_problems(h):
    problems = []
    for name in h.functions:
        if name not in C.FUNCTIONS:
            problems.append("%s is in the header but not bound" % name)
    for name in C.FUNCTIONS:
        if name not in h.functions:
            problems.append("%s is bound but not in the header" % name)
    for name, fn in h.functions.items():
        if name not in C.FUNCTIONS:
            continue
        restype, argtypes = C.FUNCTIONS[name]
        want_ret = expected_ctype(h, fn.ret)
        if restype is not want_ret:
            problems.append("%s returns %s in the header, %s in the binding" % (name, fn.ret, _name(restype)))
        if len(argtypes) != len(fn.params):
            problems.append("%s takes %d arguments in the header, %d in the binding" %
                            (name, len(fn.params), len(argtypes)))
            continue
        for i, (p, got) in enumerate(zip(fn.params, argtypes)):
            want = expected_ctype(h, p.type, p.array)
            if got is not want:
                problems.append("%s argument %d (%s %s): binding has %s, header needs %s" %
                                (name, i, p.type, p.name, _name(got), _name(want)))
    for name, cb in h.callbacks.items():
        t = getattr(C, name, None)
        if t is None:
            problems.append("callback type %s not bound" % name)
            continue
        if t._restype_ is not expected_ctype(h, cb.ret) or list(t._argtypes_) != [
                expected_ctype(h, p.type, p.array) for p in cb.params]:
            problems.append("callback type %s differs from the header" % name)
    return problems


def struct_field_problems(h):
    problems = []
    for name, fields in h.structs.items():
        cls = getattr(C, name, None)
        if cls is None:
            problems.append("struct %s is not bound" % name)
            continue
        bound = cls._fields_
        if [f.name for f in fields] != [f[0] for f in bound]:
            problems.append("struct %s fields: header %s, binding %s" % (name, [f.name for f in fields],
                                                                        [f[0] for f in bound]))
            continue
        for f, (fname, ftype) in zip(fields, bound):
            want = expected_ctype(h, f.type)
            if f.array:
                want = want * int(f.array)
            if ftype is not want and not (f.array and ftype._type_ is want._type_ and ftype._length_ == want._length_):
                problems.append("struct %s field %s: header %s%s, binding %s" %
                                (name, f.name, f.type, "[%s]" % f.array if f.array else "", _name(ftype)))
    return problems


def constant_problems(h):
    problems = []
    for k, v in h.constants.items():
        if getattr(C, k, None) != v:
            problems.append("constant %s = %d in the header, %r in the binding" % (k, v, getattr(C, k, None)))
    want = tuple(h.defines["TOPOMATCH_VERSION_" + p] for p in ("MAJOR", "MINOR", "PATCH"))
    if C.HEADER_VERSION != want:
        problems.append("HEADER_VERSION %s, header %s" % (C.HEADER_VERSION, want))
    return problems


def c_layouts(h):
    """sizeof and offsetof of every struct and field, printed by the C compiler."""
    lines = ["#include <stddef.h>", "#include <stdio.h>", '#include "topomatch.h"', "int main(void) {"]
    for name, fields in h.structs.items():
        lines.append('  printf("%s %%zu\\n", sizeof(%s));' % (name, name))
        for f in fields:
            lines.append('  printf("%s.%s %%zu\\n", offsetof(%s, %s));' % (name, f.name, name, f.name))
    lines += ["  return 0;", "}"]
    with tempfile.TemporaryDirectory() as tmp:
        src, exe = os.path.join(tmp, "layout.c"), os.path.join(tmp, "layout")
        with open(src, "w") as f:
            f.write("\n".join(lines) + "\n")
        subprocess.run(["cc", "-std=c99", "-I", os.path.dirname(cheader.HEADER), src, "-o", exe], check=True)
        out = subprocess.run([exe], check=True, capture_output=True, text=True).stdout
    return dict((k, int(v)) for k, v in (line.split() for line in out.splitlines()))


@pytest.fixture(scope="module")
def header():
    return cheader.load()


def test_every_function_is_bound_with_the_header_signature(header):
    assert len(header.functions) >= 37
    assert function_problems(header) == []


def test_every_struct_has_the_header_fields_and_types(header):
    assert struct_field_problems(header) == []


def test_struct_sizes_and_offsets_equal_the_c_compiler(header):
    layouts = c_layouts(header)
    for name, fields in header.structs.items():
        cls = getattr(C, name)
        assert ctypes.sizeof(cls) == layouts[name], name
        for f in fields:
            assert getattr(cls, f.name).offset == layouts["%s.%s" % (name, f.name)], (name, f.name)


def test_constants_and_version_equal_the_header(header):
    assert len(header.constants) >= 38
    assert constant_problems(header) == []


# The check itself must be able to fail: feed it headers that differ from the binding.

def _altered(old, new):
    with open(cheader.HEADER) as f:
        text = f.read()
    assert old in text
    return cheader.parse(text.replace(old, new, 1))


def test_check_catches_a_changed_argument_type():
    h = _altered("tm_mesh_save(tm_context* context, const tm_mesh* mesh, const char* path,",
                 "tm_mesh_save(tm_context* context, const tm_mesh* mesh, const double* path,")
    assert any("tm_mesh_save argument 2" in p for p in function_problems(h))


def test_check_catches_an_added_argument_and_a_new_function():
    h = _altered("TM_API uint32_t tm_version(void) TM_NOEXCEPT;", "TM_API uint32_t tm_version(int32_t x) TM_NOEXCEPT;\n"
                 "TM_API void tm_new_thing(void);")
    problems = function_problems(h)
    assert any("tm_version takes 1 arguments" in p for p in problems)
    assert any("tm_new_thing is in the header but not bound" in p for p in problems)


def test_check_catches_a_moved_field_and_a_changed_constant():
    h = _altered("  double integral_geodesic;     /* G(vertex) */\n  uint32_t evaluations;",
                 "  uint32_t evaluations;\n  double integral_geodesic;")
    assert any("tm_centre_result fields" in p for p in struct_field_problems(h))
    h = _altered("TM_ERROR_INTERNAL = 16", "TM_ERROR_INTERNAL = 17")
    assert any("TM_ERROR_INTERNAL" in p for p in constant_problems(h))
