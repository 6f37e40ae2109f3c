"""The pip packaging without compiling: the build backend's pyproject reader and wheel, and the order
in which the binding looks for the shared library. scripts/test_pip.sh does the real install."""

import base64
import hashlib
import os
import sys
import zipfile

import pytest

from topomatch import _capi as C

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE_ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(PACKAGE_ROOT, "build_backend"))
import topomatch_build as backend  # noqa: E402


def test_pyproject_reader_agrees_with_tomllib():
    tomllib = pytest.importorskip("tomllib")
    with open(os.path.join(PACKAGE_ROOT, "pyproject.toml"), encoding="utf-8") as f:
        text = f.read()
    assert backend.read_toml_subset(text) == tomllib.loads(text)
    sample = '# c\n[a.b]\nx = "q\\"#]" # note\ny = ["1", "2",]\nz = []\n[c]\nw = "é"\n'
    assert backend.read_toml_subset(sample) == tomllib.loads(sample)


def test_pyproject_reader_rejects_what_it_does_not_know():
    for line in ("x = 1", "x = {a = 1}", "x = [1]", "x = 'single'", "x = ["):
        with pytest.raises(ValueError):
            backend.read_toml_subset("[project]\n" + line + "\n")


def test_metadata_takes_the_binding_version():
    meta = backend._metadata()
    assert "Name: topomatch\n" in meta
    assert "Version: %d.%d.%d\n" % C.HEADER_VERSION in meta
    assert 'Requires-Dist: numpy; extra == "numpy"\n' in meta


def test_wheel_holds_the_package_the_library_and_a_record_that_checks(tmp_path):
    lib = tmp_path / "libtopomatch.so.0.4.0"
    lib.write_bytes(b"\x7fELF not really")
    wheel = tmp_path / "t.whl"
    backend._write_wheel(str(wheel), str(lib))
    with zipfile.ZipFile(wheel) as z:
        names = z.namelist()
        dist_info = "topomatch-%d.%d.%d.dist-info" % C.HEADER_VERSION
        assert "topomatch/__init__.py" in names and "topomatch/_capi.py" in names
        assert z.read("topomatch/libtopomatch.so") == lib.read_bytes()
        assert z.getinfo("topomatch/libtopomatch.so").external_attr >> 16 & 0o777 == 0o755
        assert not [n for n in names if "__pycache__" in n or n.endswith(".pyc")]
        wheel_file = z.read(dist_info + "/WHEEL").decode()
        assert "Root-Is-Purelib: false\n" in wheel_file and "Tag: py3-none-" in wheel_file
        record = z.read(dist_info + "/RECORD").decode().splitlines()
        assert sorted(line.split(",")[0] for line in record) == sorted(names)
        for line in record:
            name, digest, size = line.split(",")
            if name.endswith("/RECORD"):
                assert digest == "" and size == ""
                continue
            data = z.read(name)
            expected = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
            assert digest == "sha256=" + expected and int(size) == len(data)


def test_bundled_library_comes_before_topomatch_library(monkeypatch, tmp_path):
    package = tmp_path / "site" / "topomatch"
    monkeypatch.setattr(C, "__file__", str(package / "_capi.py"))
    monkeypatch.setenv("TOPOMATCH_LIBRARY", str(tmp_path / "build" / "libtopomatch.so"))
    assert list(C._candidates()) == [str(package / "libtopomatch.so"), str(tmp_path / "build" / "libtopomatch.so")]
    # A folder names the library inside it; once set, nothing after it is tried.
    (tmp_path / "build").mkdir()
    monkeypatch.setenv("TOPOMATCH_LIBRARY", str(tmp_path / "build"))
    assert list(C._candidates())[1:] == [str(tmp_path / "build" / "libtopomatch.so")]


def test_without_topomatch_library_the_cmake_install_and_the_system_follow(monkeypatch, tmp_path):
    package = tmp_path / "lib" / "python3" / "dist-packages" / "topomatch"
    monkeypatch.setattr(C, "__file__", str(package / "_capi.py"))
    monkeypatch.delenv("TOPOMATCH_LIBRARY", raising=False)
    found = list(C._candidates())
    major = C.HEADER_VERSION[0]
    assert found[:3] == [str(package / "libtopomatch.so"), str(package / ("libtopomatch.so.%d" % major)),
                         str(tmp_path / "lib" / ("libtopomatch.so.%d" % major))]
