"""Raw ctypes declarations of include/topomatch.h: structs, constants and every function.

Mechanical on purpose: tests/test_header_match.py parses the header and fails when anything here
(a function's name, argument count and types, a struct's fields, sizes and offsets, a constant)
no longer matches it. Nothing here knows about exceptions or object lifetimes; see _core.py.
"""

import ctypes
import ctypes.util
import os
from ctypes import (POINTER, Structure, c_char_p, c_double, c_float, c_int32, c_int64, c_size_t, c_uint32,
                    c_uint64, c_void_p, CFUNCTYPE)

# The header this binding was written against (TOPOMATCH_VERSION_MAJOR/MINOR/PATCH).
HEADER_VERSION = (0, 6, 0)

# ------------------------------------------------------------------------------------------------
# Constants

TM_OK = 0
TM_ERROR_INVALID_ARGUMENT = 1
TM_ERROR_OUT_OF_MEMORY = 2
TM_ERROR_IO = 3
TM_ERROR_UNKNOWN_FORMAT = 4
TM_ERROR_MALFORMED = 5
TM_ERROR_TRUNCATED = 6
TM_ERROR_OUT_OF_RANGE = 7
TM_ERROR_NON_FINITE = 8
TM_ERROR_EMPTY_MESH = 9
TM_ERROR_LIMIT_EXCEEDED = 10
TM_ERROR_INVALID_MESH = 11
TM_ERROR_BUFFER_TOO_SMALL = 12
TM_ERROR_CANCELLED = 13
TM_ERROR_VERSION_MISMATCH = 14
TM_ERROR_CORRUPT_DATA = 15
TM_ERROR_INTERNAL = 16

TM_LOG_ERROR = 1
TM_LOG_WARNING = 2
TM_LOG_INFO = 3
TM_LOG_DEBUG = 4

TM_FORMAT_AUTO = 0
TM_FORMAT_OBJ = 1
TM_FORMAT_OFF = 2
TM_FORMAT_PLY = 3
TM_FORMAT_STL = 4
TM_FORMAT_ASSIMP = 5

TM_GEODESIC_DIJKSTRA = 0
TM_GEODESIC_HEAT = 1
TM_GEODESIC_FAST_MARCHING = 2

TM_CREATURE_BIPED = 0
TM_CREATURE_QUADRUPED = 1
TM_CREATURE_HAND = 2
TM_CREATURE_OCTOPUS = 3
TM_CREATURE_SNAKE = 4
TM_CREATURE_TABLE = 5

TM_SIGNATURE_BDLA = 1
TM_SIGNATURE_D2 = 2
TM_SIGNATURE_MLSD = 3
TM_SIGNATURE_STRINGS = 4
TM_SIGNATURE_MRG = 5
TM_SIGNATURE_FUSED = 6
TM_SIGNATURE_HEAT = 7
TM_SIGNATURE_TREESHA = 8

TM_FEATURE_POINT = 0
TM_FEATURE_RING = 1

# tm_options_type: the type of a per-kind options struct (a link) chained from
# tm_describe_options.next (the *_DESCRIBE ones) or tm_distance_options.next (the *_DISTANCE ones)
TM_OPTIONS_HEAT_DESCRIBE = 1
TM_OPTIONS_BDLA_DESCRIBE = 2
TM_OPTIONS_D2_DESCRIBE = 3
TM_OPTIONS_MLSD_DESCRIBE = 4
TM_OPTIONS_STRINGS_DESCRIBE = 5
TM_OPTIONS_MRG_DESCRIBE = 6
TM_OPTIONS_HEAT_DISTANCE = 7
TM_OPTIONS_FUSED_DISTANCE = 8
TM_OPTIONS_MLSD_DISTANCE = 9
TM_OPTIONS_STRINGS_DISTANCE = 10
TM_OPTIONS_MRG_DISTANCE = 11
TM_OPTIONS_TREESHA_DESCRIBE = 12
TM_OPTIONS_TREESHA_DISTANCE = 13

# ------------------------------------------------------------------------------------------------
# Scalar typedefs (all int32_t in the header)

tm_status = c_int32
tm_mesh_format = c_int32
tm_geodesic_method = c_int32
tm_creature_class = c_int32
tm_signature_kind = c_int32
tm_feature_kind = c_int32

# ------------------------------------------------------------------------------------------------
# Opaque handles: typed, so a mesh cannot be passed where a signature is expected.


class tm_context_s(Structure):
    pass


class tm_mesh_s(Structure):
    pass


class tm_signature_s(Structure):
    pass


class tm_index_s(Structure):
    pass


tm_log_fn = CFUNCTYPE(None, c_void_p, c_int32, c_char_p)
tm_progress_fn = CFUNCTYPE(c_int32, c_void_p, c_double, c_char_p)

# ------------------------------------------------------------------------------------------------
# Structs, field for field as in the header.


class tm_context_options(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("log_level", c_int32),
        ("log_callback", tm_log_fn),
        ("log_user_data", c_void_p),
    ]


class tm_mesh_options(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("weld_vertices", c_int32),
        ("weld_tolerance", c_double),
        ("remove_degenerate_faces", c_int32),
        ("remove_duplicate_faces", c_int32),
        ("split_non_manifold", c_int32),
        ("fix_orientation", c_int32),
        ("keep_largest_component", c_int32),
        ("max_vertices", c_uint64),
        ("max_faces", c_uint64),
        ("max_memory_bytes", c_uint64),
    ]


class tm_mesh_view(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("positions", POINTER(c_float)),
        ("positions_f64", POINTER(c_double)),
        ("vertex_count", c_size_t),
        ("vertex_stride", c_size_t),
        ("indices", POINTER(c_uint32)),
        ("index_count", c_size_t),
    ]


class tm_mesh_info(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("vertex_count", c_uint64),
        ("face_count", c_uint64),
        ("edge_count", c_uint64),
        ("component_count", c_uint32),
        ("boundary_loop_count", c_uint32),
        ("genus", c_int64),
        ("euler_characteristic", c_int64),
        ("surface_area", c_double),
        ("bbox_min", c_double * 3),
        ("bbox_max", c_double * 3),
        ("input_vertex_count", c_uint64),
        ("input_face_count", c_uint64),
        ("polygons_triangulated", c_uint32),
        ("vertices_welded", c_uint32),
        ("degenerate_faces_removed", c_uint32),
        ("duplicate_faces_removed", c_uint32),
        ("non_manifold_edges_split", c_uint32),
        ("non_manifold_vertices_split", c_uint32),
        ("faces_flipped", c_uint32),
        ("components_removed", c_uint32),
        ("unreferenced_vertices_removed", c_uint32),
        ("orientable", c_int32),
    ]


class tm_centre_result(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("vertex", c_uint32),
        ("integral_geodesic", c_double),
        ("evaluations", c_uint32),
    ]


class tm_creature_options(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("creature", tm_creature_class),
        ("limb_length_scale", c_double),
        ("pose_amplitude", c_double),
        ("seed", c_uint64),
        ("resolution", c_double),
        ("noise", c_double),
    ]


class tm_describe_options(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("kind", tm_signature_kind),
        ("seed_count", c_uint32),
        ("normal_angle_threshold_deg", c_double),
        ("d2_sample_pairs", c_uint32),
        ("d2_bins", c_uint32),
        ("d2_seed", c_uint64),
        ("max_vertices", c_uint64),
        ("max_faces", c_uint64),
        ("max_memory_bytes", c_uint64),
        ("progress", tm_progress_fn),
        ("progress_user_data", c_void_p),
        ("strings_sdf_rays", c_uint32),
        ("strings_exact_integral", c_int32),
        ("strings_cone_angle_deg", c_double),
        ("strings_base_vertices", c_uint32),
        ("mrg_resolution", c_uint32),
        ("mrg_base_vertices", c_uint32),
        ("heat_eigenpairs", c_uint32),
        ("heat_spectrum", c_uint32),
        ("next", c_void_p),  # 0.4.0: the chain of per-kind options (tm_heat_describe_options, ...)
        ("proxy_vertices", c_uint32),
    ]


class tm_options_link(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("type", c_uint32),
        ("next", c_void_p),
    ]


class tm_heat_describe_options(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("type", c_uint32),
        ("next", c_void_p),
        ("eigenpairs", c_uint32),
        ("times", c_uint32),
        ("min_time", c_double),
        ("max_time", c_double),
        ("quantiles", c_uint32),
        ("spectrum", c_uint32),
    ]


class tm_bdla_describe_options(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("type", c_uint32),
        ("next", c_void_p),
        ("seed_count", c_uint32),
        ("distances", tm_geodesic_method),
        ("normal_angle_threshold_deg", c_double),
        ("min_final_fraction", c_double),
    ]


class tm_d2_describe_options(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("type", c_uint32),
        ("next", c_void_p),
        ("sample_pairs", c_uint32),
        ("bins", c_uint32),
        ("seed", c_uint64),
    ]


class tm_mlsd_describe_options(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("type", c_uint32),
        ("next", c_void_p),
        ("min_branch_fraction", c_double),
        ("centre_samples", c_uint32),
        ("noise_filter", c_int32),
    ]


class tm_strings_describe_options(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("type", c_uint32),
        ("next", c_void_p),
        ("sdf_rays", c_uint32),
        ("exact_integral", c_int32),
        ("cone_angle_deg", c_double),
        ("base_vertices", c_uint32),
        ("tip_radius_factor", c_double),
        ("node_spacing_factor", c_double),
    ]


class tm_mrg_describe_options(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("type", c_uint32),
        ("next", c_void_p),
        ("resolution", c_uint32),
        ("base_vertices", c_uint32),
    ]


class tm_distance_options(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("w_geodesic", c_double),
        ("w_curvature", c_double),
        ("w_area", c_double),
        ("w_distance", c_double),
        ("mlsd_w_t", c_double),
        ("mlsd_w_s", c_double),
        ("strings_alpha", c_double),
        ("mrg_weight", c_double),
        ("fused_strings_weight", c_double),
        ("fused_heat_exponent", c_double),
        ("heat_spectrum_weight", c_double),
        ("next", c_void_p),  # 0.5.0: the chain of per-kind distance options (tm_heat_distance_options, ...)
    ]


class tm_heat_distance_options(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("type", c_uint32),
        ("next", c_void_p),
        ("spectrum_weight", c_double),
    ]


class tm_fused_distance_options(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("type", c_uint32),
        ("next", c_void_p),
        ("strings_weight", c_double),
        ("heat_exponent", c_double),
    ]


class tm_mlsd_distance_options(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("type", c_uint32),
        ("next", c_void_p),
        ("w_t", c_double),
        ("w_s", c_double),
    ]


class tm_strings_distance_options(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("type", c_uint32),
        ("next", c_void_p),
        ("alpha", c_double),
    ]


class tm_mrg_distance_options(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("type", c_uint32),
        ("next", c_void_p),
        ("weight", c_double),
    ]


class tm_treesha_describe_options(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("type", c_uint32),
        ("next", c_void_p),
        ("eigenpairs", c_uint32),
        ("times", c_uint32),
        ("min_time_factor", c_double),
        ("max_time_factor", c_double),
        ("persistence", c_double),
    ]


class tm_treesha_distance_options(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("type", c_uint32),
        ("next", c_void_p),
        ("sigma_degree", c_double),
        ("sigma_area", c_double),
        ("sigma_edge", c_double),
    ]


class tm_flow(Structure):
    _fields_ = [
        ("from", c_uint32),
        ("to", c_uint32),
        ("mass", c_double),
        ("cost", c_double),
    ]


class tm_feature(Structure):
    _fields_ = [
        ("kind", tm_feature_kind),
        ("vertex", c_uint32),
        ("region", c_uint32),
        ("position", c_double * 3),
        ("weight", c_double),
        ("geodesic_sum", c_double),
    ]


class tm_index_options(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("distance", POINTER(tm_distance_options)),
        ("leaf_size", c_uint32),
        ("num_threads", c_uint32),
        ("seed", c_uint64),
        ("progress", tm_progress_fn),
        ("progress_user_data", c_void_p),
        ("kind", tm_signature_kind),
        ("reserved_0", c_uint32),
        ("refine_factor", c_uint32),
    ]


class tm_batch_options(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("num_threads", c_uint32),
        ("progress", tm_progress_fn),
        ("progress_user_data", c_void_p),
    ]


class tm_index_info(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("entries", c_uint64),
        ("tree_depth", c_uint64),
        ("signature_bytes", c_uint64),
        ("index_bytes", c_uint64),
        ("leaf_size", c_uint32),
        ("uses_flann", c_int32),
        ("kind", tm_signature_kind),
        ("reserved_0", c_uint32),
        ("exact", c_int32),
        ("refine_factor", c_uint32),
    ]


class tm_index_hit(Structure):
    _fields_ = [
        ("id", c_uint64),
        ("distance", c_double),
    ]


class tm_index_query_stats(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("entries", c_uint64),
        ("exact_evaluations", c_uint64),
        ("lower_bounds", c_uint64),
        ("nodes_visited", c_uint64),
        ("refined", c_uint64),
    ]


class tm_capabilities_info(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("version", c_uint32),
        ("signature_kinds", c_uint64),
        ("metric_kinds", c_uint64),
        ("indexable_kinds", c_uint64),
        ("signature_format_version", c_uint32),
        ("index_format_version", c_uint32),
        ("with_flann", c_int32),
        ("with_assimp", c_int32),
        ("options_types", c_uint64),
    ]


class tm_signature_kind_info(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("kind", tm_signature_kind),
        ("name", c_char_p),
        ("is_metric", c_int32),
        ("indexable", c_int32),
        ("has_features", c_int32),
        ("has_correspondence", c_int32),
        ("format_version", c_uint32),
        ("format_versions_read", c_uint32),
    ]


# ------------------------------------------------------------------------------------------------
# Functions: name -> (restype, argtypes)

_ctx = POINTER(tm_context_s)
_mesh = POINTER(tm_mesh_s)
_sig = POINTER(tm_signature_s)
_index = POINTER(tm_index_s)
_stats = POINTER(tm_index_query_stats)

FUNCTIONS = {
    "tm_status_string": (c_char_p, [tm_status]),
    "tm_version": (c_uint32, []),
    "tm_version_string": (c_char_p, []),
    # context
    "tm_context_options_init": (tm_status, [POINTER(tm_context_options), c_size_t]),
    "tm_context_create": (tm_status, [POINTER(tm_context_options), POINTER(_ctx)]),
    "tm_context_destroy": (None, [_ctx]),
    "tm_context_last_error": (c_char_p, [_ctx]),
    # meshes
    "tm_mesh_options_init": (tm_status, [POINTER(tm_mesh_options), c_size_t]),
    "tm_mesh_load": (tm_status, [_ctx, c_char_p, POINTER(tm_mesh_options), POINTER(_mesh)]),
    "tm_mesh_load_memory": (tm_status, [_ctx, c_void_p, c_size_t, tm_mesh_format, POINTER(tm_mesh_options),
                                        POINTER(_mesh)]),
    "tm_mesh_view_init": (tm_status, [POINTER(tm_mesh_view), c_size_t]),
    "tm_mesh_create": (tm_status, [_ctx, POINTER(tm_mesh_view), POINTER(tm_mesh_options), POINTER(_mesh)]),
    "tm_mesh_destroy": (None, [_mesh]),
    "tm_mesh_get_info": (tm_status, [_ctx, _mesh, POINTER(tm_mesh_info)]),
    "tm_mesh_get_positions": (tm_status, [_ctx, _mesh, POINTER(c_double), c_size_t]),
    "tm_mesh_get_indices": (tm_status, [_ctx, _mesh, POINTER(c_uint32), c_size_t]),
    "tm_mesh_save": (tm_status, [_ctx, _mesh, c_char_p, tm_mesh_format, c_int32]),
    # geodesics
    "tm_mesh_geodesic_distance": (tm_status, [_ctx, _mesh, POINTER(c_uint32), c_size_t, tm_geodesic_method,
                                              POINTER(c_double), c_size_t]),
    "tm_mesh_farthest_pair": (tm_status, [_ctx, _mesh, POINTER(c_uint32), POINTER(c_double)]),
    "tm_mesh_integral_geodesic": (tm_status, [_ctx, _mesh, POINTER(c_uint32), c_size_t, tm_geodesic_method,
                                              POINTER(c_double)]),
    "tm_mesh_surface_centre": (tm_status, [_ctx, _mesh, tm_geodesic_method, c_int32, POINTER(tm_centre_result)]),
    # creatures
    "tm_creature_options_init": (tm_status, [POINTER(tm_creature_options), c_size_t]),
    "tm_mesh_create_creature": (tm_status, [_ctx, POINTER(tm_creature_options), POINTER(tm_mesh_options),
                                            POINTER(_mesh)]),
    "tm_creature_class_name": (c_char_p, [tm_creature_class]),
    # signatures
    "tm_describe_options_init": (tm_status, [POINTER(tm_describe_options), c_size_t]),
    "tm_heat_describe_options_init": (tm_status, [POINTER(tm_heat_describe_options), c_size_t]),
    "tm_distance_options_init": (tm_status, [POINTER(tm_distance_options), c_size_t]),
    "tm_bdla_describe_options_init": (tm_status, [POINTER(tm_bdla_describe_options), c_size_t]),
    "tm_d2_describe_options_init": (tm_status, [POINTER(tm_d2_describe_options), c_size_t]),
    "tm_mlsd_describe_options_init": (tm_status, [POINTER(tm_mlsd_describe_options), c_size_t]),
    "tm_strings_describe_options_init": (tm_status, [POINTER(tm_strings_describe_options), c_size_t]),
    "tm_mrg_describe_options_init": (tm_status, [POINTER(tm_mrg_describe_options), c_size_t]),
    "tm_heat_distance_options_init": (tm_status, [POINTER(tm_heat_distance_options), c_size_t]),
    "tm_fused_distance_options_init": (tm_status, [POINTER(tm_fused_distance_options), c_size_t]),
    "tm_mlsd_distance_options_init": (tm_status, [POINTER(tm_mlsd_distance_options), c_size_t]),
    "tm_strings_distance_options_init": (tm_status, [POINTER(tm_strings_distance_options), c_size_t]),
    "tm_mrg_distance_options_init": (tm_status, [POINTER(tm_mrg_distance_options), c_size_t]),
    "tm_treesha_describe_options_init": (tm_status, [POINTER(tm_treesha_describe_options), c_size_t]),
    "tm_treesha_distance_options_init": (tm_status, [POINTER(tm_treesha_distance_options), c_size_t]),
    "tm_signature_compute": (tm_status, [_ctx, _mesh, POINTER(tm_describe_options), POINTER(_sig)]),
    "tm_signature_destroy": (None, [_sig]),
    "tm_signature_distance": (tm_status, [_ctx, _sig, _sig, POINTER(tm_distance_options), POINTER(c_double)]),
    "tm_signature_match": (tm_status, [_ctx, _sig, _sig, POINTER(tm_distance_options), POINTER(tm_flow), c_size_t,
                                       POINTER(c_size_t), POINTER(c_double)]),
    "tm_signature_get_kind": (tm_status, [_ctx, _sig, POINTER(tm_signature_kind)]),
    "tm_signature_feature_count": (tm_status, [_ctx, _sig, POINTER(c_size_t)]),
    "tm_signature_get_features": (tm_status, [_ctx, _sig, POINTER(tm_feature), c_size_t]),
    "tm_signature_get_vertex_regions": (tm_status, [_ctx, _sig, POINTER(c_uint32), c_size_t]),
    "tm_signature_vertex_region_count": (tm_status, [_ctx, _sig, POINTER(c_size_t)]),
    "tm_signature_serialize": (tm_status, [_ctx, _sig, c_void_p, c_size_t, POINTER(c_size_t)]),
    "tm_signature_deserialize": (tm_status, [_ctx, c_void_p, c_size_t, POINTER(_sig)]),
    "tm_signature_save": (tm_status, [_ctx, _sig, c_char_p]),
    "tm_signature_load": (tm_status, [_ctx, c_char_p, POINTER(_sig)]),
    # metric index
    "tm_capabilities": (tm_status, [POINTER(tm_capabilities_info)]),
    "tm_signature_kind_get_info": (tm_status, [tm_signature_kind, POINTER(tm_signature_kind_info)]),

    "tm_batch_options_init": (tm_status, [POINTER(tm_batch_options), c_size_t]),
    "tm_signature_compute_batch": (tm_status, [_ctx, POINTER(_mesh), c_size_t, POINTER(tm_describe_options),
                                               POINTER(tm_batch_options), POINTER(_sig)]),
    "tm_index_options_init": (tm_status, [POINTER(tm_index_options), c_size_t]),
    "tm_index_create": (tm_status, [_ctx, POINTER(tm_index_options), POINTER(_index)]),
    "tm_index_destroy": (None, [_index]),
    "tm_index_add": (tm_status, [_ctx, _index, c_uint64, _sig]),
    "tm_index_add_batch": (tm_status, [_ctx, _index, POINTER(c_uint64), POINTER(_sig), c_size_t]),
    "tm_index_remove": (tm_status, [_ctx, _index, c_uint64]),
    "tm_index_rebuild": (tm_status, [_ctx, _index]),
    "tm_index_size": (tm_status, [_ctx, _index, POINTER(c_size_t)]),
    "tm_index_get_info": (tm_status, [_ctx, _index, POINTER(tm_index_info)]),
    "tm_index_get_distance_options": (tm_status, [_ctx, _index, POINTER(tm_distance_options)]),
    "tm_index_verify": (tm_status, [_ctx, _index]),
    "tm_index_contains": (tm_status, [_ctx, _index, c_uint64, POINTER(c_int32)]),
    "tm_index_ids": (tm_status, [_ctx, _index, POINTER(c_uint64), c_size_t, POINTER(c_size_t)]),
    "tm_index_set_label": (tm_status, [_ctx, _index, c_uint64, c_char_p]),
    "tm_index_get_label": (tm_status, [_ctx, _index, c_uint64, c_char_p, c_size_t, POINTER(c_size_t)]),
    "tm_index_knn": (tm_status, [_ctx, _index, _sig, c_size_t, POINTER(tm_index_hit), c_size_t, POINTER(c_size_t),
                                 _stats]),
    "tm_index_range": (tm_status, [_ctx, _index, _sig, c_double, POINTER(tm_index_hit), c_size_t, POINTER(c_size_t),
                                   _stats]),
    "tm_index_query_mesh": (tm_status, [_ctx, _index, _mesh, POINTER(tm_describe_options), c_size_t,
                                        POINTER(tm_index_hit), c_size_t, POINTER(c_size_t), _stats]),
    "tm_index_serialize": (tm_status, [_ctx, _index, c_void_p, c_size_t, POINTER(c_size_t)]),
    "tm_index_deserialize": (tm_status, [_ctx, c_void_p, c_size_t, POINTER(_index)]),
    "tm_index_save": (tm_status, [_ctx, _index, c_char_p]),
    "tm_index_load": (tm_status, [_ctx, c_char_p, POINTER(_index)]),
}

# ------------------------------------------------------------------------------------------------
# Loading


class LibraryNotFound(ImportError):
    pass


def _candidates():
    here = os.path.dirname(os.path.abspath(__file__))
    # Bundled by `pip install` (pyproject.toml): built with this very binding, so it comes first.
    yield os.path.join(here, "libtopomatch.so")
    env = os.environ.get("TOPOMATCH_LIBRARY")
    if env:
        # A file, or a folder holding libtopomatch.so (a build or an installed lib directory); when
        # set it is the only other place tried, so a wrong setting fails instead of picking another.
        yield os.path.join(env, "libtopomatch.so") if os.path.isdir(env) else env
        return
    yield os.path.join(here, "libtopomatch.so.%d" % HEADER_VERSION[0])
    # Installed by CMake: <prefix>/lib/python3/dist-packages/topomatch -> <prefix>/lib
    yield os.path.normpath(os.path.join(here, "..", "..", "..", "libtopomatch.so.%d" % HEADER_VERSION[0]))
    found = ctypes.util.find_library("topomatch")
    if found:
        yield found


def load_library():
    """The shared library with every function of FUNCTIONS declared, checked against HEADER_VERSION."""
    tried = []
    lib = None
    for path in _candidates():
        tried.append(path)
        if os.path.sep in path and not os.path.exists(path):
            continue
        try:
            lib = ctypes.CDLL(path)
            break
        except OSError as e:
            tried[-1] += " (%s)" % e
    if lib is None:
        raise LibraryNotFound("libtopomatch.so not found; pip install ./bindings/python bundles it, or set "
                              "TOPOMATCH_LIBRARY to the library or its folder. Tried: " + ", ".join(tried))
    missing = [name for name in FUNCTIONS if not hasattr(lib, name)]
    if missing:
        raise LibraryNotFound("%s lacks %s: it is older than this binding" % (lib._name, ", ".join(missing)))
    for name, (restype, argtypes) in FUNCTIONS.items():
        fn = getattr(lib, name)
        fn.restype = restype
        fn.argtypes = argtypes
    version = lib.tm_version()
    major, minor = version // 10000, version // 100 % 100
    if major != HEADER_VERSION[0] or minor < HEADER_VERSION[1]:
        raise LibraryNotFound("%s is topomatch %s; this binding needs %d.%d or a later %d.x" %
                              (lib._name, lib.tm_version_string().decode(), HEADER_VERSION[0], HEADER_VERSION[1],
                               HEADER_VERSION[0]))
    return lib
