"""The capability query (tm_capabilities, tm_signature_kind_get_info) through the binding."""

import ctypes

import pytest

import topomatch as tm
from topomatch import _capi as C
from topomatch import _core


def test_capabilities_name_every_kind_of_this_build():
    caps = _core.capabilities()
    assert caps.version == tm.version()
    assert set(caps.kinds) == {"bdla", "d2", "mlsd", "strings", "mrg", "fused", "heat", "treesha"}
    heat = caps.kinds["heat"]
    assert heat.kind == C.TM_SIGNATURE_HEAT
    assert heat.is_metric and not heat.has_features and not heat.has_correspondence
    assert heat.format_version == 3 and heat.format_versions_read == (1, 3)
    bdla = caps.kinds["bdla"]
    assert bdla.is_metric and bdla.indexable and bdla.has_features and bdla.has_correspondence
    assert bdla.format_versions_read == (1,)
    assert not caps.kinds["mlsd"].is_metric
    assert caps.kinds["fused"].format_versions_read == (1, 2, 3)
    treesha = caps.kinds["treesha"]  # 0.6.0: a metric kept whole by the index
    assert treesha.kind == C.TM_SIGNATURE_TREESHA and treesha.is_metric and treesha.indexable
    assert C.TM_OPTIONS_TREESHA_DESCRIBE in caps.options_types and C.TM_OPTIONS_TREESHA_DISTANCE in caps.options_types
    assert caps.signature_format_version >= 3
    assert caps.index_format_version >= 1
    assert isinstance(caps.with_flann, bool) and isinstance(caps.with_assimp, bool)


def test_signature_kind_info_by_name_and_number():
    assert _core.signature_kind_info("d2") == _core.signature_kind_info(C.TM_SIGNATURE_D2)
    with pytest.raises(tm.Error) as e:
        _core.signature_kind_info(99)
    assert e.value.status == C.TM_ERROR_INVALID_ARGUMENT
    assert "tm_signature_kind" in e.value.message


def test_capabilities_struct_size_is_checked_and_respected():
    lib = _core.lib()
    c = C.tm_capabilities_info()
    c.struct_size = 4
    assert lib.tm_capabilities(ctypes.byref(c)) == C.TM_ERROR_INVALID_ARGUMENT
    assert b"struct_size" in lib.tm_context_last_error(None)
    # A larger (future) struct: struct_size comes back as the library's sizeof.
    n = ctypes.sizeof(C.tm_capabilities_info) + 16
    buf = (ctypes.c_ubyte * n)(*([0xab] * n))
    big = ctypes.cast(buf, ctypes.POINTER(C.tm_capabilities_info))
    big.contents.struct_size = len(buf)
    assert lib.tm_capabilities(big) == C.TM_OK
    assert big.contents.struct_size == ctypes.sizeof(C.tm_capabilities_info)
    assert list(buf[ctypes.sizeof(C.tm_capabilities_info):]) == [0xab] * 16


def test_capabilities_are_exported_by_the_package():
    assert "capabilities" in tm.__all__ and "signature_kind_info" in tm.__all__
    assert tm.capabilities().version == tm.version()
    assert tm.signature_kind_info("heat").name == "heat"
