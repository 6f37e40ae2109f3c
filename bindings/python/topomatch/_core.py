"""Python objects over the C ABI: statuses become exceptions, handles are freed deterministically
(close() or a with-block) or on garbage collection, in any order.

Lifetimes: the C contract is that a tm_context is destroyed only after every object made with it.
Each Mesh and Signature holds a reference to its context's _ContextHandle, which destroys the
tm_context only when the last of them is gone; Context.close() merely gives up the Context's own
reference. The handle holds nothing that refers back, so it is never part of a reference cycle and
a collected cycle of meshes and signatures finalises them before their context.
"""

import ctypes
import os
import threading
from collections import namedtuple
from ctypes import POINTER, byref, c_double, c_size_t, c_uint32

from . import _arrays
from . import _capi as C

_lib = None
_lib_lock = threading.Lock()


def lib():
    """The loaded shared library (loaded on first use, so importing never fails)."""
    global _lib
    if _lib is None:
        with _lib_lock:
            if _lib is None:
                _lib = C.load_library()
    return _lib


class Error(Exception):
    """A non-OK tm_status: .status is the value, .status_name its name, .message the library's detail."""

    def __init__(self, status, message):
        self.status = int(status)
        self.status_name = status_string(status)
        self.message = message
        super().__init__("%s: %s" % (self.status_name, message) if message else self.status_name)


def status_string(status):
    return lib().tm_status_string(int(status)).decode()


def version():
    """(major, minor, patch) of the library actually loaded."""
    v = lib().tm_version()
    return (v // 10000, v // 100 % 100, v % 100)


def version_string():
    return lib().tm_version_string().decode()


SignatureKindInfo = namedtuple("SignatureKindInfo", [
    "kind", "name", "is_metric", "indexable", "has_features", "has_correspondence", "format_version",
    "format_versions_read"])
Capabilities = namedtuple("Capabilities", [
    "version", "kinds", "signature_format_version", "index_format_version", "with_flann", "with_assimp",
    "options_types"])
Capabilities.__doc__ = """What the loaded library has: version (major, minor, patch), kinds (name -> SignatureKindInfo,
for every signature kind it has, format_versions_read a tuple), the newest saved signature and index
format versions it reads, whether it was built with FLANN and with Assimp, and options_types, the
tm_options_type values of the per-kind option links it reads (a tuple; 0.5.0)."""


def _check_no_context(status):
    if status != C.TM_OK:
        message = lib().tm_context_last_error(None)  # the call takes no context
        raise Error(status, message.decode("utf-8", "replace") if message else "")


def signature_kind_info(kind):
    """SignatureKindInfo of one kind (a name such as "heat", or its number); Error if the library lacks it."""
    k = kind if isinstance(kind, int) else _enum(kind, _KINDS, "signature kind")
    i = C.tm_signature_kind_info()
    i.struct_size = ctypes.sizeof(i)
    _check_no_context(lib().tm_signature_kind_get_info(k, ctypes.byref(i)))
    return SignatureKindInfo(int(i.kind), i.name.decode(), bool(i.is_metric), bool(i.indexable),
                             bool(i.has_features), bool(i.has_correspondence), int(i.format_version),
                             tuple(v for v in range(32) if i.format_versions_read >> v & 1))


def capabilities():
    """Capabilities of the loaded library (tm_capabilities and tm_signature_kind_get_info)."""
    c = C.tm_capabilities_info()
    c.struct_size = ctypes.sizeof(c)
    _check_no_context(lib().tm_capabilities(ctypes.byref(c)))
    kinds = {}
    for k in range(64):
        if c.signature_kinds >> k & 1:
            info = signature_kind_info(k)
            kinds[info.name] = info
    v = c.version
    return Capabilities((v // 10000, v // 100 % 100, v % 100), kinds, int(c.signature_format_version),
                        int(c.index_format_version), bool(c.with_flann), bool(c.with_assimp),
                        tuple(t for t in range(64) if c.options_types >> t & 1))


_LOG_LEVELS = {"error": C.TM_LOG_ERROR, "warning": C.TM_LOG_WARNING, "info": C.TM_LOG_INFO,
               "debug": C.TM_LOG_DEBUG}
_FORMATS = {"auto": C.TM_FORMAT_AUTO, "obj": C.TM_FORMAT_OBJ, "off": C.TM_FORMAT_OFF, "ply": C.TM_FORMAT_PLY,
            "stl": C.TM_FORMAT_STL, "assimp": C.TM_FORMAT_ASSIMP}
_METHODS = {"dijkstra": C.TM_GEODESIC_DIJKSTRA, "heat": C.TM_GEODESIC_HEAT,
            "fast_marching": C.TM_GEODESIC_FAST_MARCHING, "fast-marching": C.TM_GEODESIC_FAST_MARCHING}
_KINDS = {"bdla": C.TM_SIGNATURE_BDLA, "d2": C.TM_SIGNATURE_D2, "mlsd": C.TM_SIGNATURE_MLSD,
          "strings": C.TM_SIGNATURE_STRINGS, "mrg": C.TM_SIGNATURE_MRG,
          "fused": C.TM_SIGNATURE_FUSED, "heat": C.TM_SIGNATURE_HEAT, "treesha": C.TM_SIGNATURE_TREESHA}
CREATURES = ("biped", "quadruped", "hand", "octopus", "snake", "table")


def _enum(value, table, what):
    if isinstance(value, str):
        try:
            return table[value.lower()]
        except KeyError:
            raise ValueError("unknown %s %r; one of %s" % (what, value, ", ".join(sorted(table)))) from None
    if isinstance(value, bool) or not isinstance(value, int):
        raise TypeError("%s must be a name or an int, not %r" % (what, value))
    return value  # out-of-range integers are the library's to reject


def _path(path):
    return os.fsencode(path)


class _ContextHandle:
    """Owns one tm_context*. Referenced by the Context and by every object made with it."""

    def __init__(self, ptr, callback):
        self.ptr = ptr
        self._callback = callback  # the C side keeps a pointer to it until tm_context_destroy
        self._destroy = lib().tm_context_destroy
        self._last_error = lib().tm_context_last_error

    def check(self, status):
        if status != C.TM_OK:
            message = self._last_error(self.ptr)
            raise Error(status, message.decode("utf-8", "replace") if message else "")

    def __del__(self):
        ptr, self.ptr = getattr(self, "ptr", None), None
        if ptr:
            self._destroy(ptr)


class _Owned:
    """A handle freed by close(), a with-block, or garbage collection, whichever comes first."""

    _destroy_name = None

    def __init__(self, context_handle, ptr):
        self._ctx = context_handle
        self._ptr = ptr
        self._destroy = getattr(lib(), self._destroy_name)

    def close(self):
        ptr, self._ptr = self._ptr, None
        if ptr:
            self._destroy(ptr)
        self._ctx = None

    @property
    def closed(self):
        return not self._ptr

    def _live(self):
        if not self._ptr:
            raise ValueError("%s is closed" % type(self).__name__)
        return self._ptr

    def __enter__(self):
        self._live()
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        if getattr(self, "_ptr", None):
            self._destroy(self._ptr)
            self._ptr = None


def _defaults(cls, init_name):
    """An options struct filled by the library's sized init, told this binding's sizeof: the library
    writes the defaults of the fields that fit and never past them, whether it is older or newer
    than the binding (struct_size says how many bytes it filled)."""
    o = cls()
    status = getattr(lib(), init_name)(ctypes.byref(o), ctypes.sizeof(cls))
    if status != C.TM_OK:
        message = lib().tm_context_last_error(None)  # these calls take no context
        raise Error(status, message.decode("utf-8", "replace") if message else "")
    return o


def _mesh_options(**kw):
    o = _defaults(C.tm_mesh_options, "tm_mesh_options_init")
    for k, v in kw.items():
        if k not in dict(C.tm_mesh_options._fields_) or k == "struct_size":
            raise TypeError("unknown mesh option %r" % k)
        setattr(o, k, int(v) if isinstance(v, bool) else v)
    return o


class Context:
    """A topomatch context: the per-thread last error and the log callback. May be shared by threads.

    log: a callable(level: int, message: str), called on the thread that made the failing call.
    log_level: "error", "warning" (default), "info", "debug" or a TM_LOG_* value.
    """

    def __init__(self, log=None, log_level="warning"):
        o = _defaults(C.tm_context_options, "tm_context_options_init")
        o.log_level = _enum(log_level, _LOG_LEVELS, "log level")
        callback = None
        if log is not None:
            if not callable(log):
                raise TypeError("log must be callable")

            def trampoline(_user, level, message):
                try:
                    log(int(level), message.decode("utf-8", "replace"))
                except Exception:  # an exception must not unwind through C frames
                    pass

            callback = C.tm_log_fn(trampoline)
            o.log_callback = callback
        ptr = POINTER(C.tm_context_s)()
        status = lib().tm_context_create(byref(o), byref(ptr))
        if status != C.TM_OK:
            raise Error(status, "tm_context_create failed")
        self._handle = _ContextHandle(ptr, callback)

    def _h(self):
        if self._handle is None:
            raise ValueError("Context is closed")
        return self._handle

    def close(self):
        """Gives up this object's hold on the context; the C context is destroyed once no mesh or
        signature made with it is left."""
        self._handle = None

    @property
    def closed(self):
        return self._handle is None

    def __enter__(self):
        self._h()
        return self

    def __exit__(self, *exc):
        self.close()

    # -- meshes
    def load_mesh(self, path, **options):
        """Load and repair a mesh file (.obj .off .ply .stl, else sniffed). options: tm_mesh_options fields."""
        h = self._h()
        o = _mesh_options(**options)
        out = POINTER(C.tm_mesh_s)()
        h.check(lib().tm_mesh_load(h.ptr, _path(path), byref(o), byref(out)))
        return Mesh(h, out)

    def mesh_from_bytes(self, data, format="auto", **options):
        """Load a mesh from bytes in memory; format: "auto", "obj", "off", "ply", "stl"."""
        h = self._h()
        data = bytes(data)
        o = _mesh_options(**options)
        out = POINTER(C.tm_mesh_s)()
        h.check(lib().tm_mesh_load_memory(h.ptr, data, len(data), _enum(format, _FORMATS, "format"), byref(o),
                                          byref(out)))
        return Mesh(h, out)

    def create_mesh(self, positions, indices, **options):
        """A mesh from vertex positions (n x 3, or wider rows of which the first 3 are used; float32
        or float64 numpy arrays are read in place with their row stride) and triangle indices."""
        h = self._h()
        view = _defaults(C.tm_mesh_view, "tm_mesh_view_init")
        keep = _positions_into(view, positions)
        index_buf, index_count = _arrays.uint32_buffer(indices, "indices")
        view.indices = ctypes.cast(index_buf, POINTER(c_uint32)) if index_buf is not None else None
        view.index_count = index_count
        o = _mesh_options(**options)
        out = POINTER(C.tm_mesh_s)()
        h.check(lib().tm_mesh_create(h.ptr, byref(view), byref(o), byref(out)))
        del keep
        return Mesh(h, out)

    def creature(self, creature="biped", seed=1, limb_length_scale=None, pose_amplitude=None, resolution=None,
                 noise=None, **options):
        """A synthetic articulated creature (see tm_mesh_create_creature)."""
        h = self._h()
        c = _defaults(C.tm_creature_options, "tm_creature_options_init")
        c.creature = _enum(creature, {n: i for i, n in enumerate(CREATURES)}, "creature")
        c.seed = seed
        for name, value in (("limb_length_scale", limb_length_scale), ("pose_amplitude", pose_amplitude),
                            ("resolution", resolution), ("noise", noise)):
            if value is not None:
                setattr(c, name, value)
        o = _mesh_options(**options)
        out = POINTER(C.tm_mesh_s)()
        h.check(lib().tm_mesh_create_creature(h.ptr, byref(c), byref(o), byref(out)))
        return Mesh(h, out)

    # -- signatures
    def load_signature(self, path):
        h = self._h()
        out = POINTER(C.tm_signature_s)()
        h.check(lib().tm_signature_load(h.ptr, _path(path), byref(out)))
        return Signature(h, out)

    def index(self, kind="heat", weights=None, leaf_size=None, num_threads=None, seed=None, progress=None,
              **distance_options):
        """An empty metric index (exact k-nearest and range search) of signatures of one kind whose
        distance is a metric: "heat" (the default), "bdla" or "d2". weights and distance_options
        (heat_spectrum_weight=...): the distance options as for Signature.distance, fixed for the
        index's life; num_threads: threads for add_batch's build; progress: callable(fraction,
        stage) for add_batch, returning True to cancel."""
        h = self._h()
        o = _defaults(C.tm_index_options, "tm_index_options_init")
        o.kind = _enum(kind, _KINDS, "signature kind")
        keep = None
        if weights is not None or distance_options:
            distance, chain = _distance_struct(weights, **distance_options)
            keep = (distance, chain)
            o.distance = ctypes.pointer(distance)  # borrowed by tm_index_create only
        for name, value in (("leaf_size", leaf_size), ("num_threads", num_threads), ("seed", seed)):
            if value is not None:
                setattr(o, name, value)
        prog = _Progress(progress)
        o.progress = prog.c_function
        out = POINTER(C.tm_index_s)()
        h.check(lib().tm_index_create(h.ptr, byref(o), byref(out)))
        del keep
        return Index(h, out, prog)

    def load_index(self, path):
        h = self._h()
        out = POINTER(C.tm_index_s)()
        h.check(lib().tm_index_load(h.ptr, _path(path), byref(out)))
        return Index(h, out, _Progress(None))

    def index_from_bytes(self, data):
        h = self._h()
        data = bytes(data)
        out = POINTER(C.tm_index_s)()
        h.check(lib().tm_index_deserialize(h.ptr, data, len(data), byref(out)))
        return Index(h, out, _Progress(None))

    def signature_from_bytes(self, data):
        h = self._h()
        data = bytes(data)
        out = POINTER(C.tm_signature_s)()
        h.check(lib().tm_signature_deserialize(h.ptr, data, len(data), byref(out)))
        return Signature(h, out)


def _positions_into(view, positions):
    """Fills view.positions / positions_f64 / vertex_count / vertex_stride; returns what must stay alive."""
    np = _arrays.np
    if np is not None and isinstance(positions, np.ndarray):
        a = positions
        if a.ndim == 1 and a.size % 3 == 0:
            a = a.reshape(-1, 3)
        if a.ndim != 2 or a.shape[1] < 3:
            raise ValueError("positions must be n x 3 (or wider rows), got shape %s" % (positions.shape,))
        if a.dtype not in (np.float32, np.float64) or a.strides[1] != a.itemsize or a.strides[0] <= 0:
            a = np.ascontiguousarray(a[:, :3], dtype=np.float64)
        view.vertex_count = a.shape[0]
        view.vertex_stride = a.strides[0] if a.shape[0] else 0
        if a.dtype == np.float32:
            view.positions = a.ctypes.data_as(POINTER(ctypes.c_float))
        else:
            view.positions_f64 = a.ctypes.data_as(POINTER(c_double))
        return a
    flat = []
    for row in positions:
        row = tuple(row)
        if len(row) != 3:
            raise ValueError("each position must have 3 coordinates, got %d" % len(row))
        flat.extend(float(x) for x in row)
    buf = (c_double * len(flat))(*flat)
    view.vertex_count = len(flat) // 3
    view.vertex_stride = 0
    view.positions_f64 = ctypes.cast(buf, POINTER(c_double))
    return buf


MeshInfo = namedtuple("MeshInfo", [name for name, _ in C.tm_mesh_info._fields_ if name != "struct_size"])
CentreResult = namedtuple("CentreResult", ["vertex", "integral_geodesic", "evaluations"])
Feature = namedtuple("Feature", ["kind", "vertex", "region", "position", "weight", "geodesic_sum"])
Flow = namedtuple("Flow", ["source", "target", "mass", "cost"])  # feature of a -> feature of b
Match = namedtuple("Match", ["distance", "flow"])


class Mesh(_Owned):
    """A repaired, immutable triangle mesh. May be read by many threads at once."""

    _destroy_name = "tm_mesh_destroy"

    def __init__(self, context_handle, ptr):
        super().__init__(context_handle, ptr)
        self._info = None

    def _call(self, name, *args):
        ptr = self._live()
        self._ctx.check(getattr(lib(), name)(self._ctx.ptr, ptr, *args))

    @property
    def info(self):
        """MeshInfo: counts, genus, area, bounding box and what repair changed."""
        if self._info is None:
            i = C.tm_mesh_info()
            i.struct_size = ctypes.sizeof(i)
            self._call("tm_mesh_get_info", byref(i))
            values = []
            for name in MeshInfo._fields:
                v = getattr(i, name)
                values.append(tuple(v) if name.startswith("bbox") else v)
            self._info = MeshInfo(*values)
        return self._info

    @property
    def vertex_count(self):
        return self.info.vertex_count

    @property
    def face_count(self):
        return self.info.face_count

    @property
    def positions(self):
        n = self.vertex_count
        buf = (c_double * (3 * n))()
        self._call("tm_mesh_get_positions", buf, 3 * n)
        return _arrays.vec3_rows(buf, n)

    @property
    def indices(self):
        n = self.face_count
        buf = (c_uint32 * (3 * n))()
        self._call("tm_mesh_get_indices", buf, 3 * n)
        return _arrays.triangle_rows(buf, n)

    def save(self, path, format="auto", binary=False):
        self._call("tm_mesh_save", _path(path), _enum(format, _FORMATS, "format"), 1 if binary else 0)

    def geodesic_distance(self, sources, method="fast_marching"):
        """Distance of every vertex from the nearest source vertex (inf on components without one)."""
        if isinstance(sources, int):
            sources = [sources]
        src, count = _arrays.uint32_buffer(sources, "sources")
        n = self.vertex_count
        out = (c_double * n)()
        self._call("tm_mesh_geodesic_distance", src, count, _enum(method, _METHODS, "method"), out, n)
        return _arrays.doubles(out, n)

    def farthest_pair(self):
        """((v0, v1), edge-path distance) of the largest component."""
        vs = (c_uint32 * 2)()
        d = c_double()
        self._call("tm_mesh_farthest_pair", vs, byref(d))
        return (vs[0], vs[1]), d.value

    def integral_geodesic(self, vertices, method="fast_marching"):
        vs, count = _arrays.uint32_buffer(vertices, "vertices")
        out = (c_double * max(count, 1))()
        self._call("tm_mesh_integral_geodesic", vs, count, _enum(method, _METHODS, "method"), out)
        return _arrays.doubles(out, count)

    def surface_centre(self, method="fast_marching", exact=False):
        r = C.tm_centre_result()
        r.struct_size = ctypes.sizeof(r)
        self._call("tm_mesh_surface_centre", _enum(method, _METHODS, "method"), 1 if exact else 0, byref(r))
        return CentreResult(r.vertex, r.integral_geodesic, r.evaluations)

    def describe(self, kind="heat", **options):
        """The mesh's signature (deterministic for the same mesh and options). kind: "heat" (the
        default), "bdla", "d2", "mlsd", "strings", "mrg" or "fused" (bdla + strings + heat); options:
        tm_describe_options fields (seed_count, normal_angle_threshold_deg, d2_sample_pairs,
        d2_bins, d2_seed, max_vertices, max_faces, max_memory_bytes, strings_sdf_rays,
        strings_exact_integral, strings_cone_angle_deg, strings_base_vertices, mrg_resolution,
        mrg_base_vertices), progress, a callable(fraction, stage) returning True to cancel, and
        the heat kind's parameters (also the heat part of "fused"; ignored by the other kinds):

        heat_eigenpairs  smallest Laplacian eigenpairs in the heat kernel's sum, [1, 1000], default 60
        heat_times       diffusion times, log-spaced in [heat_min_time, heat_max_time], [1, 64], default 7
        heat_min_time    the first time, for the unit-area mesh, > 0, default 10^-2.2
        heat_max_time    the last time, >= heat_min_time and finite (equal to it when heat_times=1),
                         default 10^0.2
        heat_quantiles   area-weighted quantiles of the signature per time, [1, 64], default 10
        heat_spectrum    eigenvalues lambda_1.. kept beside the quantiles, below heat_eigenpairs,
                         default 20; 0 keeps none

        Any heat_* option sends them all as a tm_heat_describe_options chained from
        tm_describe_options.next (those not given keep the library's defaults). The other kinds'
        parameters that only their links have (0.5.0), each sending its kind's link with that
        kind's shared options given:

        bdla_min_final_fraction      a segment region is cut only if the body keeps this share of
                                     the area, [0, 1], default 0.3 (also the BDLA part of "fused")
        bdla_distances               the features' distance fields: "dijkstra" (default), "heat"
                                     or "fast_marching"
        mlsd_min_branch_fraction     a branch shorter than this share of the sweep is dropped,
                                     [0, 1), default 0.05
        mlsd_centre_samples          bases of the sampled surface centre, [1, 65536], default 24
        mlsd_noise_filter            the thesis's one-vertex noise rule, default True
        strings_tip_radius_factor    tips are the maxima within this x sqrt(0.005 area), > 0,
                                     default 3 (also the strings part of "fused")
        strings_node_spacing_factor  a node every this x sqrt(0.005 area), > 0, default 0.75

        A value out of range raises Error (TM_ERROR_INVALID_ARGUMENT) with the library's message."""
        o = _defaults(C.tm_describe_options, "tm_describe_options_init")
        progress = _Progress(options.pop("progress", None))
        chain = _describe_fields(o, kind, options)
        o.progress = progress.c_function
        out = POINTER(C.tm_signature_s)()
        progress.call(self._call, "tm_signature_compute", byref(o), byref(out))
        del chain  # the links were borrowed by the call only
        return Signature(self._ctx, out)


# The describe links (tm_X_describe_options chained from tm_describe_options.next): per link, its
# struct, its init, keyword -> field, and the keywords that are also shared fields of
# tm_describe_options (set there too: what the library would read from a caller without the link).
_DESCRIBE_LINKS = (
    (C.tm_heat_describe_options, "tm_heat_describe_options_init",
     {"heat_eigenpairs": "eigenpairs", "heat_times": "times", "heat_min_time": "min_time",
      "heat_max_time": "max_time", "heat_quantiles": "quantiles", "heat_spectrum": "spectrum"},
     ("heat_eigenpairs", "heat_spectrum")),
    (C.tm_bdla_describe_options, "tm_bdla_describe_options_init",
     {"seed_count": "seed_count", "normal_angle_threshold_deg": "normal_angle_threshold_deg",
      "bdla_min_final_fraction": "min_final_fraction", "bdla_distances": "distances"},
     ("seed_count", "normal_angle_threshold_deg")),
    (C.tm_mlsd_describe_options, "tm_mlsd_describe_options_init",
     {"mlsd_min_branch_fraction": "min_branch_fraction", "mlsd_centre_samples": "centre_samples",
      "mlsd_noise_filter": "noise_filter"}, ()),
    (C.tm_strings_describe_options, "tm_strings_describe_options_init",
     {"strings_sdf_rays": "sdf_rays", "strings_exact_integral": "exact_integral",
      "strings_cone_angle_deg": "cone_angle_deg", "strings_base_vertices": "base_vertices",
      "strings_tip_radius_factor": "tip_radius_factor", "strings_node_spacing_factor": "node_spacing_factor"},
     ("strings_sdf_rays", "strings_exact_integral", "strings_cone_angle_deg", "strings_base_vertices")),
    (C.tm_treesha_describe_options, "tm_treesha_describe_options_init",
     {"treesha_eigenpairs": "eigenpairs", "treesha_times": "times", "treesha_min_time_factor": "min_time_factor",
      "treesha_max_time_factor": "max_time_factor", "treesha_persistence": "persistence"}, ()),
)
# Which keywords send a link: heat's every keyword (as since 0.4.0), the others' link-only ones
# (their shared keywords alone keep using the shared fields, which give the same signature).
_LINK_ONLY = {"bdla_min_final_fraction", "bdla_distances", "mlsd_min_branch_fraction", "mlsd_centre_samples",
              "mlsd_noise_filter", "strings_tip_radius_factor", "strings_node_spacing_factor", "treesha_eigenpairs",
              "treesha_times", "treesha_min_time_factor", "treesha_max_time_factor", "treesha_persistence"}
_HEAT_OPTIONS = _DESCRIBE_LINKS[0][2]
_NOT_DESCRIBE_OPTIONS = ("struct_size", "kind", "progress", "progress_user_data", "next")


def _link_value(keyword, value):
    if keyword == "bdla_distances":
        return _enum(value, _METHODS, "bdla_distances")
    if keyword == "mlsd_noise_filter":
        return 1 if value else 0
    return value


def _chain(o, links):
    """Chains the link structs from o.next in order; returns them, for the caller to keep alive."""
    nxt = None
    for link in reversed(links):
        link.next = nxt
        nxt = ctypes.addressof(link)
    o.next = nxt
    return links


def _describe_fields(o, kind, options):
    """Sets kind and the keyword options on o; a link's keyword chains that kind's link from
    o.next. Returns what o points to, which the caller keeps alive until its call returns."""
    o.kind = _enum(kind, _KINDS, "signature kind")
    shared = dict(C.tm_describe_options._fields_)
    known = set().union(*(fields for _, _, fields, _ in _DESCRIBE_LINKS))
    for k, v in options.items():
        if k in known and k not in shared:
            continue
        if k not in shared or k in _NOT_DESCRIBE_OPTIONS:
            raise TypeError("unknown describe option %r" % k)
        setattr(o, k, v)
    links = []
    for cls, init, fields, shared_keywords in _DESCRIBE_LINKS:
        given = [k for k in fields if k in options]
        if not any(k in _HEAT_OPTIONS or k in _LINK_ONLY for k in given):
            continue
        link = _defaults(cls, init)
        for k in shared_keywords:  # the shared fields the link replaces, as o has them
            setattr(link, fields[k], getattr(o, k))
        for k in given:
            setattr(link, fields[k], _link_value(k, options[k]))
        links.append(link)
    return _chain(o, links)


class _Progress:
    """A Python progress callable as a tm_progress_fn. An exception in it cancels the call and is
    raised once the call has returned."""

    def __init__(self, fn):
        self.fn = fn
        self.error = None
        self.c_function = C.tm_progress_fn(self._trampoline) if fn is not None else C.tm_progress_fn()

    def _trampoline(self, _user, fraction, stage):
        try:
            return 1 if self.fn(float(fraction), stage.decode() if stage else "") else 0
        except BaseException as e:  # must not unwind through C frames
            self.error = e
            return 1

    def call(self, method, *args):
        try:
            return method(*args)
        except Error:
            if self.error is not None:
                raise self.error
            raise


def _distance_options(weights, **links):
    """The distance options as ctypes' byref (None for the defaults) and what it points to."""
    if weights is None and not links:
        return None, None
    o, chain = _distance_struct(weights, **links)
    return byref(o), (o, chain)


# The distance links (tm_X_distance_options chained from tm_distance_options.next): per link, its
# struct, its init and keyword -> field; the keywords are also the shared fields' names (but
# TreeSha's, whose link has no shared fields).
_DISTANCE_LINKS = (
    (C.tm_heat_distance_options, "tm_heat_distance_options_init", {"heat_spectrum_weight": "spectrum_weight"}),
    (C.tm_fused_distance_options, "tm_fused_distance_options_init",
     {"fused_strings_weight": "strings_weight", "fused_heat_exponent": "heat_exponent"}),
    (C.tm_mlsd_distance_options, "tm_mlsd_distance_options_init", {"mlsd_w_t": "w_t", "mlsd_w_s": "w_s"}),
    (C.tm_strings_distance_options, "tm_strings_distance_options_init", {"strings_alpha": "alpha"}),
    (C.tm_mrg_distance_options, "tm_mrg_distance_options_init", {"mrg_weight": "weight"}),
    (C.tm_treesha_distance_options, "tm_treesha_distance_options_init",
     {"treesha_sigma_degree": "sigma_degree", "treesha_sigma_area": "sigma_area", "treesha_sigma_edge": "sigma_edge"}),
)
_DISTANCE_KEYWORDS = tuple(k for _, _, fields in _DISTANCE_LINKS for k in fields)


def _distance_struct(weights, **links):
    """tm_distance_options from weights (a tuple of the four BDLA weights, or a dict of shared
    fields) and the per-kind keywords, each sending its kind's link (its other fields those of the
    shared struct, so a link replaces nothing by a default); returns the struct and the links it
    points to."""
    o = _defaults(C.tm_distance_options, "tm_distance_options_init")
    names = ("w_geodesic", "w_curvature", "w_area", "w_distance")
    if isinstance(weights, dict):
        for k, v in weights.items():
            if k not in names + _DISTANCE_KEYWORDS:
                raise TypeError("unknown weight %r; one of %s" % (k, ", ".join(names)))
            if k in links:
                raise TypeError("%r given both in weights and as a keyword" % k)
            setattr(o, k, v)
    elif weights is not None:
        weights = tuple(weights)
        if len(weights) != 4:
            raise ValueError("weights are 4 numbers (geodesic, curvature, area, distance)")
        for k, v in zip(names, weights):
            setattr(o, k, v)
    for k in links:
        if k not in _DISTANCE_KEYWORDS:
            raise TypeError("unknown distance option %r; one of %s" % (k, ", ".join(_DISTANCE_KEYWORDS)))
    chain = []
    for cls, init, fields in _DISTANCE_LINKS:
        if not any(k in links for k in fields):
            continue
        link = _defaults(cls, init)
        for k, field in fields.items():
            if k in links or hasattr(o, k):  # a link-only field keeps the link's default
                setattr(link, field, links[k] if k in links else getattr(o, k))
        chain.append(link)
    return o, _chain(o, chain)


class Signature(_Owned):
    """An immutable BDLA signature. May be read by many threads at once."""

    _destroy_name = "tm_signature_destroy"

    def _call(self, name, *args):
        ptr = self._live()
        self._ctx.check(getattr(lib(), name)(self._ctx.ptr, ptr, *args))

    def _other(self, other):
        if not isinstance(other, Signature):
            raise TypeError("expected a Signature, not %s" % type(other).__name__)
        return other._live()

    @property
    def kind(self):
        """"bdla", "d2", "mlsd", "strings", "mrg", "fused" or "heat" (an int for a kind newer than this binding)."""
        k = C.tm_signature_kind()
        self._call("tm_signature_get_kind", byref(k))
        return {v: n for n, v in _KINDS.items()}.get(k.value, k.value)

    def distance(self, other, weights=None, **options):
        """The kind's distance (BDLA: EMD over the Eq. 5.18 ground distance). weights: the four BDLA
        weights as a tuple, or a dict of tm_distance_options fields (mlsd_w_t, mlsd_w_s,
        strings_alpha, mrg_weight, fused_strings_weight, fused_heat_exponent, heat_spectrum_weight too).
        options: the other kinds' parameters as keywords, each sending its kind's link (0.5.0)
        chained from tm_distance_options.next:

        heat_spectrum_weight  the heat kind's spectrum term weight, >= 0, default 0.008 (also the
                              heat part of "fused")
        fused_strings_weight  the fused kind's strings weight, >= 0, default 0.4
        fused_heat_exponent   the fused kind's heat factor's power, >= 0, default 0.5
        mlsd_w_t, mlsd_w_s    MLSD's Eq. 4.7 and 4.11 weights, [0, 1], default 0.5
        strings_alpha         the strings kind's Eq. 4 slope, >= 0, default 0.2 (also "fused")
        mrg_weight            MRG's area weight in sim, [0, 1], default 0.5

        A value out of range raises Error (TM_ERROR_INVALID_ARGUMENT) naming the link and field."""
        d = c_double()
        opts, keep = _distance_options(weights, **options)
        self._call("tm_signature_distance", self._other(other), opts, byref(d))
        del keep  # borrowed by the call only
        return d.value

    def match(self, other, weights=None, **options):
        """Match(distance, flow): the EMD and the flow realising it, largest masses first. weights and
        options as for distance."""
        b = self._other(other)
        opts, keep = _distance_options(weights, **options)
        count = c_size_t()
        d = c_double()
        self._call("tm_signature_match", b, opts, None, 0, byref(count), byref(d))
        buf = (C.tm_flow * max(count.value, 1))()
        self._call("tm_signature_match", b, opts, buf, count.value, byref(count), byref(d))
        del keep
        flow = [Flow(getattr(f, "from"), f.to, f.mass, f.cost) for f in buf[:count.value]]
        return Match(d.value, flow)

    @property
    def feature_count(self):
        n = c_size_t()
        self._call("tm_signature_feature_count", byref(n))
        return n.value

    def __len__(self):
        return self.feature_count

    @property
    def features(self):
        n = self.feature_count
        buf = (C.tm_feature * max(n, 1))()
        self._call("tm_signature_get_features", buf, n)
        kinds = {C.TM_FEATURE_POINT: "point", C.TM_FEATURE_RING: "ring"}
        return [Feature(kinds.get(f.kind, f.kind), f.vertex, f.region, tuple(f.position), f.weight, f.geodesic_sum)
                for f in buf[:n]]

    def vertex_regions(self):
        """The region of every vertex of the described mesh (only for a signature computed here)."""
        count = c_size_t()
        self._call("tm_signature_vertex_region_count", byref(count))
        n = count.value
        if n == 0:
            self._call("tm_signature_get_vertex_regions", None, 0)  # raises with the library's message
        buf = (c_uint32 * max(n, 1))()
        self._call("tm_signature_get_vertex_regions", buf, n)
        return _arrays.uint32s(buf, n)

    def serialize(self):
        """The self-describing, checksummed bytes (Context.signature_from_bytes reads them)."""
        size = c_size_t()
        self._call("tm_signature_serialize", None, 0, byref(size))
        buf = ctypes.create_string_buffer(size.value)
        self._call("tm_signature_serialize", buf, size.value, byref(size))
        return buf.raw[:size.value]

    def save(self, path):
        self._call("tm_signature_save", _path(path))


Hit = namedtuple("Hit", ["id", "distance"])
QueryStats = namedtuple("QueryStats", ["entries", "exact_evaluations", "lower_bounds", "nodes_visited", "refined"])


def _id(value):
    if isinstance(value, bool) or not isinstance(value, int) and not (
            _arrays.np is not None and isinstance(value, _arrays.np.integer)):
        raise TypeError("ids are integers, not %r" % (value,))
    if not 0 <= value < 2 ** 64:
        raise ValueError("ids lie in [0, 2^64), got %d" % value)
    return int(value)


class Index(_Owned):
    """A metric index over signatures of one metric kind (heat, bdla or d2): k-nearest and range
    queries give exactly a brute-force scan's ids and distances. Queries may run from many threads at once; add, remove and rebuild
    wait for them (the library's writer lock)."""

    _destroy_name = "tm_index_destroy"

    def __init__(self, context_handle, ptr, progress):
        super().__init__(context_handle, ptr)
        self._progress = progress  # the C index keeps the function pointer

    def _call(self, name, *args):
        ptr = self._live()
        self._ctx.check(getattr(lib(), name)(self._ctx.ptr, ptr, *args))

    def add(self, id, signature, label=None):
        if not isinstance(signature, Signature):
            raise TypeError("expected a Signature, not %s" % type(signature).__name__)
        self._call("tm_index_add", _id(id), signature._live())
        if label is not None:
            self.set_label(id, label)

    def add_batch(self, ids, signatures):
        """Adds every (id, signature) and rebuilds once; all or nothing."""
        ids = [_id(i) for i in ids]
        signatures = list(signatures)
        if len(ids) != len(signatures):
            raise ValueError("%d ids for %d signatures" % (len(ids), len(signatures)))
        for s in signatures:
            if not isinstance(s, Signature):
                raise TypeError("expected Signatures, not %s" % type(s).__name__)
        n = len(ids)
        id_buf = (ctypes.c_uint64 * max(n, 1))(*ids)
        sig_buf = (POINTER(C.tm_signature_s) * max(n, 1))(*[s._live() for s in signatures])
        self._progress.error = None
        self._progress.call(self._call, "tm_index_add_batch", id_buf, sig_buf, n)

    def remove(self, id):
        self._call("tm_index_remove", _id(id))

    def rebuild(self):
        self._call("tm_index_rebuild")

    def __len__(self):
        n = c_size_t()
        self._call("tm_index_size", byref(n))
        return n.value

    def __contains__(self, id):
        found = ctypes.c_int32()
        self._call("tm_index_contains", _id(id), byref(found))
        return bool(found.value)

    def ids(self):
        """The live ids, ascending."""
        while True:
            n = c_size_t()
            self._call("tm_index_ids", None, 0, byref(n))
            buf = (ctypes.c_uint64 * max(n.value, 1))()
            try:
                self._call("tm_index_ids", buf, n.value, byref(n))
            except Error as e:  # grown by another thread between the two calls
                if e.status == C.TM_ERROR_BUFFER_TOO_SMALL:
                    continue
                raise
            values = list(buf[:n.value])
            np = _arrays.np
            return np.array(values, dtype=np.uint64) if np is not None else values

    def info(self):
        """What the index holds and costs: a dict of kind, entries, tree_depth, signature_bytes,
        index_bytes (beyond the signatures), leaf_size, uses_flann, the four BDLA weights, the
        heat kind's spectrum weight, exact (False for the fused kind's filter-and-refine) and
        refine_factor (0 when exact)."""
        i = C.tm_index_info()
        i.struct_size = ctypes.sizeof(i)
        self._call("tm_index_get_info", byref(i))
        d = _defaults(C.tm_distance_options, "tm_distance_options_init")
        self._call("tm_index_get_distance_options", byref(d))
        return {"kind": {v: n for n, v in _KINDS.items()}.get(i.kind, i.kind), "entries": i.entries,
                "tree_depth": i.tree_depth, "signature_bytes": i.signature_bytes,
                "index_bytes": i.index_bytes, "leaf_size": i.leaf_size, "uses_flann": bool(i.uses_flann),
                "weights": (d.w_geodesic, d.w_curvature, d.w_area, d.w_distance),
                "heat_spectrum_weight": d.heat_spectrum_weight, "exact": bool(i.exact),
                "refine_factor": i.refine_factor}

    def verify(self):
        """Recomputes every distance the tree stores from the signatures; raises TopomatchError
        (TM_ERROR_CORRUPT_DATA) naming the first that disagrees. For indexes from untrusted sources:
        the saved form's checksum catches corruption, not a file rewritten with a fresh checksum."""
        self._call("tm_index_verify")

    def set_label(self, id, label):
        self._call("tm_index_set_label", _id(id), label.encode("utf-8"))

    def label(self, id):
        size = c_size_t()
        self._call("tm_index_get_label", _id(id), None, 0, byref(size))
        buf = ctypes.create_string_buffer(max(size.value, 1))
        self._call("tm_index_get_label", _id(id), buf, size.value, byref(size))
        return buf.value.decode("utf-8", "replace")

    @staticmethod
    def _stats():
        st = C.tm_index_query_stats()
        st.struct_size = ctypes.sizeof(st)
        return st

    @staticmethod
    def _result(buf, count, st, with_stats):
        hits = [Hit(h.id, h.distance) for h in buf[:count]]
        if not with_stats:
            return hits
        return hits, QueryStats(st.entries, st.exact_evaluations, st.lower_bounds, st.nodes_visited, st.refined)

    def knn(self, query, k, stats=False):
        """The k nearest entries as Hit(id, distance), nearest first (ties by id); with stats=True
        also what the query cost (QueryStats)."""
        if not isinstance(query, Signature):
            raise TypeError("expected a Signature, not %s" % type(query).__name__)
        if k < 0:
            raise ValueError("k must be >= 0")
        buf = (C.tm_index_hit * max(k, 1))()
        count = c_size_t()
        st = self._stats()
        self._call("tm_index_knn", query._live(), k, buf if k else None, k, byref(count), byref(st))
        return self._result(buf, count.value, st, stats)

    def range(self, query, radius, stats=False):
        """Every entry within radius, nearest first."""
        if not isinstance(query, Signature):
            raise TypeError("expected a Signature, not %s" % type(query).__name__)
        capacity = len(self)
        while True:
            buf = (C.tm_index_hit * max(capacity, 1))()
            count = c_size_t()
            st = self._stats()
            try:
                self._call("tm_index_range", query._live(), float(radius), buf, capacity, byref(count), byref(st))
            except Error as e:
                if e.status == C.TM_ERROR_BUFFER_TOO_SMALL and count.value > capacity:
                    capacity = count.value
                    continue
                raise
            return self._result(buf, count.value, st, stats)

    def query_mesh(self, mesh, k, stats=False, **describe):
        """Describes the mesh with the index's kind (describe options, heat_* ones too, as for
        Mesh.describe), then knn."""
        if not isinstance(mesh, Mesh):
            raise TypeError("expected a Mesh, not %s" % type(mesh).__name__)
        o = _defaults(C.tm_describe_options, "tm_describe_options_init")
        chain = _describe_fields(o, describe.pop("kind", self.info()["kind"]), describe)
        buf = (C.tm_index_hit * max(k, 1))()
        count = c_size_t()
        st = self._stats()
        self._call("tm_index_query_mesh", mesh._live(), byref(o), k, buf, k, byref(count), byref(st))
        del chain  # borrowed by the call only
        return self._result(buf, count.value, st, stats)

    def serialize(self):
        size = c_size_t()
        self._call("tm_index_serialize", None, 0, byref(size))
        buf = ctypes.create_string_buffer(max(size.value, 1))
        self._call("tm_index_serialize", buf, size.value, byref(size))
        return buf.raw[:size.value]

    def save(self, path):
        self._call("tm_index_save", _path(path))
