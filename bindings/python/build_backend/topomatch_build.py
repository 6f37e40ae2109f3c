"""PEP 517 build backend for the topomatch package, standard library only (see ../pyproject.toml).

build_wheel configures and builds the repository's CMake project (../../CMakeLists.txt) with its
tests, benchmarks and examples off, installs it into a staging folder and writes a wheel holding
topomatch/*.py and the shared library as topomatch/libtopomatch.so. The wheel is tagged
py3-none-<platform>: the library does not depend on Python's ABI, but it is linked against this
machine's system libraries (Eigen is header-only; Assimp when found), so it is not a manylinux wheel.

config_settings (pip install --config-settings KEY=VALUE):
  build-dir   keep the CMake build there (incremental rebuilds) instead of a temporary folder
  cmake-args  extra arguments for the configure step, split on spaces (-DTOPOMATCH_WITH_ASSIMP=OFF)
CMAKE_BUILD_PARALLEL_LEVEL, when set, is CMake's job count; otherwise every core is used.
"""

import base64
import hashlib
import os
import re
import shutil
import subprocess
import sys
import sysconfig
import tempfile
import zipfile

_HERE = os.path.dirname(os.path.abspath(__file__))
_PACKAGE_ROOT = os.path.dirname(_HERE)  # bindings/python
_SOURCE_ROOT = os.path.dirname(os.path.dirname(_PACKAGE_ROOT))  # the repository
_PACKAGE = "topomatch"
_LIBRARY = "libtopomatch.so"


# ------------------------------------------------------------------------------------------------
# Metadata, from pyproject.toml's [project] table


def read_toml_subset(text):
    """Tables of `key = "string"` and `key = ["string", ...]` (one line each), which is all
    pyproject.toml uses; for Pythons without tomllib. Returns nested dicts like tomllib.loads."""
    out = {}
    table = out
    string = r'"((?:[^"\\]|\\.)*)"'
    for number, raw in enumerate(text.splitlines(), 1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        m = re.fullmatch(r"\[([A-Za-z0-9_.-]+)\]", line)
        if m:
            table = out
            for part in m.group(1).split("."):
                table = table.setdefault(part, {})
            continue
        m = re.fullmatch(r"([A-Za-z0-9_-]+)\s*=\s*(%s|\[.*\])\s*(?:#.*)?" % string, line)
        value = m.group(2) if m else ""
        if re.fullmatch(string, value):
            table[m.group(1)] = _unescape(re.fullmatch(string, value).group(1))
        elif re.fullmatch(r"\[\s*(?:%s\s*,\s*)*(?:%s\s*)?\]" % (string, string), value):
            table[m.group(1)] = [_unescape(s) for s in re.findall(string, value)]
        else:
            raise ValueError("pyproject.toml:%d: not a string or a list of strings: %s" % (number, raw))
    return out


def _unescape(s):
    return s.encode("ascii", "backslashreplace").decode("unicode_escape")


def _pyproject():
    with open(os.path.join(_PACKAGE_ROOT, "pyproject.toml"), "rb") as f:
        data = f.read()
    try:
        import tomllib
    except ImportError:  # Python < 3.11
        return read_toml_subset(data.decode("utf-8"))
    return tomllib.loads(data.decode("utf-8"))


def _version():
    # One source: the header version the binding declares (and checks the loaded library against).
    with open(os.path.join(_PACKAGE_ROOT, _PACKAGE, "_capi.py"), encoding="utf-8") as f:
        m = re.search(r"^HEADER_VERSION = \((\d+), (\d+), (\d+)\)", f.read(), re.M)
    if not m:
        raise RuntimeError("topomatch/_capi.py: HEADER_VERSION not found")
    return ".".join(m.groups())


def _metadata():
    project = _pyproject()["project"]
    lines = ["Metadata-Version: 2.1", "Name: " + project["name"], "Version: " + _version()]
    if "description" in project:
        lines.append("Summary: " + project["description"])
    if "requires-python" in project:
        lines.append("Requires-Python: " + project["requires-python"])
    for extra, requirements in sorted(project.get("optional-dependencies", {}).items()):
        lines.append("Provides-Extra: " + extra)
        lines += ['Requires-Dist: %s; extra == "%s"' % (r, extra) for r in requirements]
    return "\n".join(lines) + "\n"


def _tag():
    return "py3-none-" + re.sub(r"[-.]", "_", sysconfig.get_platform())


def _dist_info():
    return "%s-%s.dist-info" % (_PACKAGE, _version())


def _wheel_file():
    return ("Wheel-Version: 1.0\nGenerator: topomatch_build\nRoot-Is-Purelib: false\nTag: %s\n" % _tag())


# ------------------------------------------------------------------------------------------------
# The shared library, built from the repository


def _build_library(build_dir, extra_args):
    if not os.path.isfile(os.path.join(_SOURCE_ROOT, "CMakeLists.txt")) or not os.path.isdir(
            os.path.join(_SOURCE_ROOT, "src")):
        raise RuntimeError("topomatch: the C++ source is not at %s; the package builds only from a checkout of "
                           "the repository (pip install ./bindings/python), not from a copy of this folder"
                           % _SOURCE_ROOT)
    cmake = shutil.which("cmake")
    if cmake is None:
        raise RuntimeError("topomatch: cmake not found; building the package compiles libtopomatch.so "
                           "(scripts/setup.sh installs cmake, a compiler and the libraries)")
    stage = os.path.join(build_dir, "stage")
    configure = [cmake, "-S", _SOURCE_ROOT, "-B", build_dir, "--no-warn-unused-cli", "-DCMAKE_BUILD_TYPE=Release",
                 "-DBUILD_SHARED_LIBS=ON", "-DTOPOMATCH_BUILD_TESTS=OFF", "-DTOPOMATCH_BUILD_BENCH=OFF",
                 "-DTOPOMATCH_BUILD_EXAMPLES=OFF", "-DTOPOMATCH_BUILD_TOOLS=OFF", "-DTOPOMATCH_INSTALL=ON",
                 "-DTOPOMATCH_INSTALL_PYTHON=OFF",
                 "-DCMAKE_INSTALL_LIBDIR=lib",
                 # The OBJ reader compiled in, so the bundled library does not need the system's
                 # libtinyobjloader_double beside it (nor pick up a host's float copy of it).
                 "-DTOPOMATCH_SYSTEM_TINYOBJLOADER=OFF"]
    build = [cmake, "--build", build_dir]
    if not os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL"):
        build += ["--parallel", str(os.cpu_count() or 1)]
    for command in (configure + list(extra_args), build, [cmake, "--install", build_dir, "--prefix", stage]):
        print("topomatch_build: " + " ".join(command), file=sys.stderr, flush=True)
        subprocess.run(command, check=True)
    # The real file behind lib/libtopomatch.so -> .so.MAJOR -> .so.MAJOR.MINOR.PATCH (a wheel has no links).
    library = os.path.realpath(os.path.join(stage, "lib", _LIBRARY))
    if not os.path.isfile(library):
        raise RuntimeError("topomatch: cmake --install put no %s in %s" % (_LIBRARY, os.path.join(stage, "lib")))
    return library


# ------------------------------------------------------------------------------------------------
# The wheel


def _record_line(arcname, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode("ascii")
    return "%s,sha256=%s,%d" % (arcname, digest, len(data))


def _package_files():
    folder = os.path.join(_PACKAGE_ROOT, _PACKAGE)
    return sorted(name for name in os.listdir(folder) if name.endswith(".py"))


def _write_wheel(path, library):
    entries = [("%s/%s" % (_PACKAGE, name), os.path.join(_PACKAGE_ROOT, _PACKAGE, name), 0o644)
               for name in _package_files()]
    entries.append(("%s/%s" % (_PACKAGE, _LIBRARY), library, 0o755))
    dist_info = _dist_info()
    record = []
    # Fixed timestamps (zip's earliest) so the same inputs give the same wheel.
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        def add(arcname, data, mode):
            info = zipfile.ZipInfo(arcname, (1980, 1, 1, 0, 0, 0))
            info.external_attr = (0o100000 | mode) << 16
            info.compress_type = zipfile.ZIP_DEFLATED
            z.writestr(info, data)
            record.append(_record_line(arcname, data))

        for arcname, source, mode in entries:
            with open(source, "rb") as f:
                add(arcname, f.read(), mode)
        add(dist_info + "/METADATA", _metadata().encode("utf-8"), 0o644)
        add(dist_info + "/WHEEL", _wheel_file().encode("utf-8"), 0o644)
        add(dist_info + "/top_level.txt", (_PACKAGE + "\n").encode("utf-8"), 0o644)
        record.append(dist_info + "/RECORD,,")
        info = zipfile.ZipInfo(dist_info + "/RECORD", (1980, 1, 1, 0, 0, 0))
        info.external_attr = (0o100000 | 0o644) << 16
        z.writestr(info, "\n".join(record) + "\n", zipfile.ZIP_DEFLATED)


# ------------------------------------------------------------------------------------------------
# PEP 517 hooks (no build_sdist: see pyproject.toml)


def get_requires_for_build_wheel(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    folder = os.path.join(metadata_directory, _dist_info())
    os.makedirs(folder, exist_ok=True)
    for name, text in (("METADATA", _metadata()), ("WHEEL", _wheel_file())):
        with open(os.path.join(folder, name), "w", encoding="utf-8") as f:
            f.write(text)
    return os.path.basename(folder)


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    settings = config_settings or {}
    extra_args = settings.get("cmake-args", "").split()
    name = "%s-%s-%s.whl" % (_PACKAGE, _version(), _tag())
    build_dir = settings.get("build-dir")
    if build_dir:
        build_dir = os.path.abspath(build_dir)
        os.makedirs(build_dir, exist_ok=True)
        _write_wheel(os.path.join(wheel_directory, name), _build_library(build_dir, extra_args))
    else:
        with tempfile.TemporaryDirectory(prefix="topomatch-build-") as tmp:
            _write_wheel(os.path.join(wheel_directory, name), _build_library(tmp, extra_args))
    return name
