"""numpy when it is there, plain sequences otherwise.

`np` is the numpy module or None; TOPOMATCH_NUMPY=0 in the environment makes the binding behave
as if numpy were absent (the tests use it to cover both paths in one interpreter).
"""

import ctypes
import os

np = None
if os.environ.get("TOPOMATCH_NUMPY", "1") != "0":
    try:
        import numpy as np  # noqa: F811
    except ImportError:  # pragma: no cover - exercised on machines without numpy
        np = None

_UINT32_MAX = 0xFFFFFFFF


def uint32_buffer(values, what):
    """A ctypes uint32 array (and its length) from a sequence or integer array; rejects values that
    do not fit instead of letting them wrap."""
    if np is not None and not isinstance(values, np.ndarray):
        try:
            converted = np.asarray(values)
        except (ValueError, TypeError):  # ragged: the plain path says what is wrong
            converted = None
        if converted is not None and converted.dtype.kind in "iu":  # ints: numpy checks them quickly
            values = converted
    if np is not None and isinstance(values, np.ndarray):
        if values.dtype.kind not in "iu":
            raise TypeError("%s must hold integers, not %s" % (what, values.dtype))
        flat = values.reshape(-1)
        if flat.size and (int(flat.min()) < 0 or int(flat.max()) > _UINT32_MAX):
            raise ValueError("%s must lie in [0, 2^32)" % what)
        flat = np.ascontiguousarray(flat, dtype=np.uint32)
        buf = (ctypes.c_uint32 * flat.size).from_buffer_copy(flat.tobytes()) if flat.size else None
        return buf, int(flat.size)
    flat = []
    for v in values:
        if isinstance(v, (list, tuple)) or (np is not None and isinstance(v, np.ndarray)):
            flat.extend(v)
        else:
            flat.append(v)
    out = (ctypes.c_uint32 * len(flat))() if flat else None
    for i, v in enumerate(flat):
        if isinstance(v, bool) or not isinstance(v, int) and not (np is not None and isinstance(v, np.integer)):
            raise TypeError("%s must hold integers, not %r" % (what, v))
        if v < 0 or v > _UINT32_MAX:
            raise ValueError("%s must lie in [0, 2^32), got %d" % (what, v))
        out[i] = int(v)
    return out, len(flat)


def vec3_rows(buf, count):
    """count x 3 doubles from a ctypes buffer: an (n, 3) float64 array, or a list of 3-tuples."""
    if np is not None:
        return np.ctypeslib.as_array(buf, shape=(count * 3,)).reshape(count, 3).copy() if count else np.zeros((0, 3))
    return [(buf[3 * i], buf[3 * i + 1], buf[3 * i + 2]) for i in range(count)]


def triangle_rows(buf, count):
    if np is not None:
        if not count:
            return np.zeros((0, 3), dtype=np.uint32)
        return np.ctypeslib.as_array(buf, shape=(count * 3,)).reshape(count, 3).copy()
    return [(buf[3 * i], buf[3 * i + 1], buf[3 * i + 2]) for i in range(count)]


def doubles(buf, count):
    if np is not None:
        return np.ctypeslib.as_array(buf, shape=(count,)).copy() if count else np.zeros(0)
    return [buf[i] for i in range(count)]


def uint32s(buf, count):
    if np is not None:
        return np.ctypeslib.as_array(buf, shape=(count,)).copy() if count else np.zeros(0, dtype=np.uint32)
    return [buf[i] for i in range(count)]
