"""A small parser of include/topomatch.h, enough to check the bindings' declarations against it.

It knows the header's own conventions (one declaration per statement, TM_API before every
function, typedef'd structs and handles) and fails loudly on anything else, so a header change it
cannot read breaks the test instead of passing it silently.
"""

import os
import re
from collections import OrderedDict, namedtuple

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
HEADER = os.path.join(ROOT, "include", "topomatch.h")

Param = namedtuple("Param", ["type", "name", "array"])  # array: "" or the [N] bound (a pointer as a parameter)
Function = namedtuple("Function", ["name", "ret", "params"])
Field = namedtuple("Field", ["type", "name", "array"])


class Header:
    def __init__(self):
        self.defines = {}
        self.constants = OrderedDict()  # enum constants
        self.enums = {}  # typedef enum tm_options_type { ... } tm_options_type: name -> its constants
        self.scalars = {}  # typedef int32_t tm_status; ...
        self.handles = {}  # tm_mesh -> tm_mesh_s
        self.callbacks = {}  # tm_log_fn -> Function
        self.structs = OrderedDict()  # name -> [Field]
        self.functions = OrderedDict()  # name -> Function


def _strip_comments(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    return re.sub(r"//[^\n]*", " ", text)


def _norm_type(t):
    """'const  tm_mesh *' -> 'const tm_mesh*'."""
    t = re.sub(r"\s+", " ", t.strip())
    t = re.sub(r"\s*\*", "*", t)
    return t


def _split_decl(decl):
    """'const uint32_t* sources' -> ('const uint32_t*', 'sources', ''); 'double bbox_min[3]' -> (..., '3')."""
    decl = decl.strip()
    m = re.match(r"^(.*?)([A-Za-z_]\w*)\s*(?:\[\s*(\w*)\s*\])?$", decl, flags=re.S)
    if not m or not m.group(1).strip():
        raise ValueError("cannot read declaration %r" % decl)
    return _norm_type(m.group(1)), m.group(2), m.group(3) or ""


def _params(text):
    text = text.strip()
    if text == "void" or not text:
        return []
    return [Param(*_split_decl(p)) for p in text.split(",")]


def parse(text):
    h = Header()
    for name, value in re.findall(r"^#define\s+(TOPOMATCH_VERSION_\w+)\s+(\d+)\s*$", text, flags=re.M):
        h.defines[name] = int(value)
    body = _strip_comments(text.replace("\\\n", " "))
    body = re.sub(r"^\s*#.*$", " ", body, flags=re.M)
    body = body.replace('extern "C" {', " ")
    body = re.sub(r"\bTM_NOEXCEPT\b", " ", body)  # noexcept for C++ callers; not part of the C signature
    open_struct = None  # (name, fields) while inside typedef struct name { ... } name;
    for stmt in body.split(";"):
        s = " ".join(stmt.split())
        if open_struct:
            m = re.match(r"^\} ?(\w+)$", s)
            if m:
                if m.group(1) != open_struct[0]:
                    raise ValueError("typedef struct %s { ... } %s" % (open_struct[0], m.group(1)))
                h.structs[open_struct[0]] = open_struct[1]
                open_struct = None
            else:
                open_struct[1].append(Field(*_split_decl(s)))
            continue
        s = s.lstrip("} ")  # the close of extern "C" before the header's end
        if not s:
            continue
        m = re.match(r"^enum \{(.*)\}$", s)
        if m:
            _enum_items(h, m.group(1))
            continue
        # A named enum type (0.4.0's tm_options_type). Its constants are checked like the others; the
        # type itself is not a scalar typedef (its size is the compiler's), so a struct field or
        # parameter declared with it fails the checks as unknown instead of being guessed.
        m = re.match(r"^typedef enum (\w+) \{(.*)\} ?(\w+)$", s)
        if m:
            if m.group(1) != m.group(3):
                raise ValueError("typedef enum %s { ... } %s" % (m.group(1), m.group(3)))
            h.enums[m.group(1)] = _enum_items(h, m.group(2))
            continue
        m = re.match(r"^typedef struct (\w+) \{(.*)$", s)
        if m:
            open_struct = (m.group(1), [Field(*_split_decl(m.group(2)))])
            continue
        m = re.match(r"^typedef struct (\w+) (\w+)$", s)
        if m:
            h.handles[m.group(2)] = m.group(1)
            continue
        m = re.match(r"^typedef (.+?) \(\*(\w+)\)\((.*)\)$", s)
        if m:
            h.callbacks[m.group(2)] = Function(m.group(2), _norm_type(m.group(1)), _params(m.group(3)))
            continue
        m = re.match(r"^typedef (\w+) (\w+)$", s)
        if m:
            h.scalars[m.group(2)] = m.group(1)
            continue
        m = re.match(r"^TM_API (.+?)\b(tm_\w+)\((.*)\)$", s)
        if m:
            h.functions[m.group(2)] = Function(m.group(2), _norm_type(m.group(1)), _params(m.group(3)))
            continue
        raise ValueError("cannot read header statement: %r" % s)
    if open_struct:
        raise ValueError("unterminated struct %s" % open_struct[0])
    return h


def _enum_items(h, text):
    names = []
    for item in text.split(","):
        if item.strip():
            k, v = (x.strip() for x in item.split("="))
            h.constants[k] = int(v, 0)
            names.append(k)
    return names


def load(path=HEADER):
    with open(path) as f:
        return parse(f.read())


def base_and_depth(ctype):
    """'const tm_signature* const*' -> ('tm_signature', 2, [True, True]): the base type, the pointer
    depth, and for each level from the innermost whether what that pointer points to is const."""
    tokens = re.findall(r"\*|[A-Za-z_]\w*", ctype)
    const = [False]
    base = None
    for tok in tokens:
        if tok == "*":
            const.append(False)
        elif tok == "const":
            const[-1] = True
        elif base is None:
            base = tok
        else:
            raise ValueError("cannot read type %r" % ctype)
    depth = len(const) - 1
    # const[0] qualifies the base (what the innermost pointer points to); const[i] qualifies pointer i.
    return base, depth, const[:depth] if depth else const[:1]
