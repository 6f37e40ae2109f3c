//! Raw declarations of `include/topomatch.h`, one for one: constants, scalar typedefs, opaque
//! handles, `#[repr(C)]` structs and the functions. `bindings/python/tests/test_rust_sys_match.py`
//! parses the header and this file and fails when they differ. Everything here is `unsafe` to
//! use; the safe wrapper is in `lib.rs`.
#![allow(non_camel_case_types)]

use std::os::raw::{c_char, c_void};

pub const TOPOMATCH_VERSION_MAJOR: u32 = 0;
pub const TOPOMATCH_VERSION_MINOR: u32 = 6;
pub const TOPOMATCH_VERSION_PATCH: u32 = 0;

pub const TM_OK: i32 = 0;
pub const TM_ERROR_INVALID_ARGUMENT: i32 = 1;
pub const TM_ERROR_OUT_OF_MEMORY: i32 = 2;
pub const TM_ERROR_IO: i32 = 3;
pub const TM_ERROR_UNKNOWN_FORMAT: i32 = 4;
pub const TM_ERROR_MALFORMED: i32 = 5;
pub const TM_ERROR_TRUNCATED: i32 = 6;
pub const TM_ERROR_OUT_OF_RANGE: i32 = 7;
pub const TM_ERROR_NON_FINITE: i32 = 8;
pub const TM_ERROR_EMPTY_MESH: i32 = 9;
pub const TM_ERROR_LIMIT_EXCEEDED: i32 = 10;
pub const TM_ERROR_INVALID_MESH: i32 = 11;
pub const TM_ERROR_BUFFER_TOO_SMALL: i32 = 12;
pub const TM_ERROR_CANCELLED: i32 = 13;
pub const TM_ERROR_VERSION_MISMATCH: i32 = 14;
pub const TM_ERROR_CORRUPT_DATA: i32 = 15;
pub const TM_ERROR_INTERNAL: i32 = 16;
pub const TM_LOG_ERROR: i32 = 1;
pub const TM_LOG_WARNING: i32 = 2;
pub const TM_LOG_INFO: i32 = 3;
pub const TM_LOG_DEBUG: i32 = 4;
pub const TM_FORMAT_AUTO: i32 = 0;
pub const TM_FORMAT_OBJ: i32 = 1;
pub const TM_FORMAT_OFF: i32 = 2;
pub const TM_FORMAT_PLY: i32 = 3;
pub const TM_FORMAT_STL: i32 = 4;
pub const TM_FORMAT_ASSIMP: i32 = 5;
pub const TM_GEODESIC_DIJKSTRA: i32 = 0;
pub const TM_GEODESIC_HEAT: i32 = 1;
pub const TM_GEODESIC_FAST_MARCHING: i32 = 2;
pub const TM_CREATURE_BIPED: i32 = 0;
pub const TM_CREATURE_QUADRUPED: i32 = 1;
pub const TM_CREATURE_HAND: i32 = 2;
pub const TM_CREATURE_OCTOPUS: i32 = 3;
pub const TM_CREATURE_SNAKE: i32 = 4;
pub const TM_CREATURE_TABLE: i32 = 5;
pub const TM_SIGNATURE_BDLA: i32 = 1;
pub const TM_SIGNATURE_D2: i32 = 2;
pub const TM_SIGNATURE_MLSD: i32 = 3;
pub const TM_SIGNATURE_STRINGS: i32 = 4;
pub const TM_SIGNATURE_MRG: i32 = 5;
pub const TM_SIGNATURE_FUSED: i32 = 6;
pub const TM_SIGNATURE_HEAT: i32 = 7;
pub const TM_SIGNATURE_TREESHA: i32 = 8;
pub const TM_FEATURE_POINT: i32 = 0;
pub const TM_FEATURE_RING: i32 = 1;
pub const TM_OPTIONS_HEAT_DESCRIBE: tm_options_type = 1;
pub const TM_OPTIONS_BDLA_DESCRIBE: tm_options_type = 2;
pub const TM_OPTIONS_D2_DESCRIBE: tm_options_type = 3;
pub const TM_OPTIONS_MLSD_DESCRIBE: tm_options_type = 4;
pub const TM_OPTIONS_STRINGS_DESCRIBE: tm_options_type = 5;
pub const TM_OPTIONS_MRG_DESCRIBE: tm_options_type = 6;
pub const TM_OPTIONS_HEAT_DISTANCE: tm_options_type = 7;
pub const TM_OPTIONS_FUSED_DISTANCE: tm_options_type = 8;
pub const TM_OPTIONS_MLSD_DISTANCE: tm_options_type = 9;
pub const TM_OPTIONS_STRINGS_DISTANCE: tm_options_type = 10;
pub const TM_OPTIONS_MRG_DISTANCE: tm_options_type = 11;
pub const TM_OPTIONS_TREESHA_DESCRIBE: tm_options_type = 12;
pub const TM_OPTIONS_TREESHA_DISTANCE: tm_options_type = 13;

pub type tm_status = i32;
pub type tm_mesh_format = i32;
pub type tm_geodesic_method = i32;
pub type tm_creature_class = i32;
pub type tm_signature_kind = i32;
pub type tm_feature_kind = i32;
/// The C enum `tm_options_type`, as the links' `uint32_t type` fields hold it.
pub type tm_options_type = u32;

// Opaque handles: only ever behind pointers.
#[repr(C)]
pub struct tm_context {
    _private: [u8; 0],
}
#[repr(C)]
pub struct tm_mesh {
    _private: [u8; 0],
}
#[repr(C)]
pub struct tm_signature {
    _private: [u8; 0],
}
#[repr(C)]
pub struct tm_index {
    _private: [u8; 0],
}

pub type tm_log_fn = Option<unsafe extern "C" fn(*mut c_void, i32, *const c_char)>;
pub type tm_progress_fn = Option<unsafe extern "C" fn(*mut c_void, f64, *const c_char) -> i32>;

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_context_options {
    pub struct_size: u32,
    pub log_level: i32,
    pub log_callback: Option<unsafe extern "C" fn(*mut c_void, i32, *const c_char)>,
    pub log_user_data: *mut c_void,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_mesh_options {
    pub struct_size: u32,
    pub weld_vertices: i32,
    pub weld_tolerance: f64,
    pub remove_degenerate_faces: i32,
    pub remove_duplicate_faces: i32,
    pub split_non_manifold: i32,
    pub fix_orientation: i32,
    pub keep_largest_component: i32,
    pub max_vertices: u64,
    pub max_faces: u64,
    pub max_memory_bytes: u64,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_mesh_view {
    pub struct_size: u32,
    pub positions: *const f32,
    pub positions_f64: *const f64,
    pub vertex_count: usize,
    pub vertex_stride: usize,
    pub indices: *const u32,
    pub index_count: usize,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_mesh_info {
    pub struct_size: u32,
    pub vertex_count: u64,
    pub face_count: u64,
    pub edge_count: u64,
    pub component_count: u32,
    pub boundary_loop_count: u32,
    pub genus: i64,
    pub euler_characteristic: i64,
    pub surface_area: f64,
    pub bbox_min: [f64; 3],
    pub bbox_max: [f64; 3],
    pub input_vertex_count: u64,
    pub input_face_count: u64,
    pub polygons_triangulated: u32,
    pub vertices_welded: u32,
    pub degenerate_faces_removed: u32,
    pub duplicate_faces_removed: u32,
    pub non_manifold_edges_split: u32,
    pub non_manifold_vertices_split: u32,
    pub faces_flipped: u32,
    pub components_removed: u32,
    pub unreferenced_vertices_removed: u32,
    pub orientable: i32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_centre_result {
    pub struct_size: u32,
    pub vertex: u32,
    pub integral_geodesic: f64,
    pub evaluations: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_creature_options {
    pub struct_size: u32,
    pub creature: tm_creature_class,
    pub limb_length_scale: f64,
    pub pose_amplitude: f64,
    pub seed: u64,
    pub resolution: f64,
    pub noise: f64,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_describe_options {
    pub struct_size: u32,
    pub kind: tm_signature_kind,
    pub seed_count: u32,
    pub normal_angle_threshold_deg: f64,
    pub d2_sample_pairs: u32,
    pub d2_bins: u32,
    pub d2_seed: u64,
    pub max_vertices: u64,
    pub max_faces: u64,
    pub max_memory_bytes: u64,
    pub progress: Option<unsafe extern "C" fn(*mut c_void, f64, *const c_char) -> i32>,
    pub progress_user_data: *mut c_void,
    pub strings_sdf_rays: u32,
    pub strings_exact_integral: i32,
    pub strings_cone_angle_deg: f64,
    pub strings_base_vertices: u32,
    pub mrg_resolution: u32,
    pub mrg_base_vertices: u32,
    pub heat_eigenpairs: u32,
    pub heat_spectrum: u32,
    pub next: *const c_void,
    pub proxy_vertices: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_options_link {
    pub struct_size: u32,
    pub r#type: u32,
    pub next: *const c_void,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_heat_describe_options {
    pub struct_size: u32,
    pub r#type: u32,
    pub next: *const c_void,
    pub eigenpairs: u32,
    pub times: u32,
    pub min_time: f64,
    pub max_time: f64,
    pub quantiles: u32,
    pub spectrum: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_bdla_describe_options {
    pub struct_size: u32,
    pub r#type: u32,
    pub next: *const c_void,
    pub seed_count: u32,
    pub distances: tm_geodesic_method,
    pub normal_angle_threshold_deg: f64,
    pub min_final_fraction: f64,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_d2_describe_options {
    pub struct_size: u32,
    pub r#type: u32,
    pub next: *const c_void,
    pub sample_pairs: u32,
    pub bins: u32,
    pub seed: u64,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_mlsd_describe_options {
    pub struct_size: u32,
    pub r#type: u32,
    pub next: *const c_void,
    pub min_branch_fraction: f64,
    pub centre_samples: u32,
    pub noise_filter: i32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_strings_describe_options {
    pub struct_size: u32,
    pub r#type: u32,
    pub next: *const c_void,
    pub sdf_rays: u32,
    pub exact_integral: i32,
    pub cone_angle_deg: f64,
    pub base_vertices: u32,
    pub tip_radius_factor: f64,
    pub node_spacing_factor: f64,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_mrg_describe_options {
    pub struct_size: u32,
    pub r#type: u32,
    pub next: *const c_void,
    pub resolution: u32,
    pub base_vertices: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_distance_options {
    pub struct_size: u32,
    pub w_geodesic: f64,
    pub w_curvature: f64,
    pub w_area: f64,
    pub w_distance: f64,
    pub mlsd_w_t: f64,
    pub mlsd_w_s: f64,
    pub strings_alpha: f64,
    pub mrg_weight: f64,
    pub fused_strings_weight: f64,
    pub fused_heat_exponent: f64,
    pub heat_spectrum_weight: f64,
    pub next: *const c_void,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_heat_distance_options {
    pub struct_size: u32,
    pub r#type: u32,
    pub next: *const c_void,
    pub spectrum_weight: f64,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_fused_distance_options {
    pub struct_size: u32,
    pub r#type: u32,
    pub next: *const c_void,
    pub strings_weight: f64,
    pub heat_exponent: f64,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_mlsd_distance_options {
    pub struct_size: u32,
    pub r#type: u32,
    pub next: *const c_void,
    pub w_t: f64,
    pub w_s: f64,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_strings_distance_options {
    pub struct_size: u32,
    pub r#type: u32,
    pub next: *const c_void,
    pub alpha: f64,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_mrg_distance_options {
    pub struct_size: u32,
    pub r#type: u32,
    pub next: *const c_void,
    pub weight: f64,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_treesha_describe_options {
    pub struct_size: u32,
    pub r#type: u32,
    pub next: *const c_void,
    pub eigenpairs: u32,
    pub times: u32,
    pub min_time_factor: f64,
    pub max_time_factor: f64,
    pub persistence: f64,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_treesha_distance_options {
    pub struct_size: u32,
    pub r#type: u32,
    pub next: *const c_void,
    pub sigma_degree: f64,
    pub sigma_area: f64,
    pub sigma_edge: f64,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_flow {
    pub from: u32,
    pub to: u32,
    pub mass: f64,
    pub cost: f64,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_feature {
    pub kind: tm_feature_kind,
    pub vertex: u32,
    pub region: u32,
    pub position: [f64; 3],
    pub weight: f64,
    pub geodesic_sum: f64,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_batch_options {
    pub struct_size: u32,
    pub num_threads: u32,
    pub progress: Option<unsafe extern "C" fn(*mut c_void, f64, *const c_char) -> i32>,
    pub progress_user_data: *mut c_void,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_capabilities_info {
    pub struct_size: u32,
    pub version: u32,
    pub signature_kinds: u64,
    pub metric_kinds: u64,
    pub indexable_kinds: u64,
    pub signature_format_version: u32,
    pub index_format_version: u32,
    pub with_flann: i32,
    pub with_assimp: i32,
    pub options_types: u64,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_signature_kind_info {
    pub struct_size: u32,
    pub kind: tm_signature_kind,
    pub name: *const c_char,
    pub is_metric: i32,
    pub indexable: i32,
    pub has_features: i32,
    pub has_correspondence: i32,
    pub format_version: u32,
    pub format_versions_read: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_index_info {
    pub struct_size: u32,
    pub entries: u64,
    pub tree_depth: u64,
    pub signature_bytes: u64,
    pub index_bytes: u64,
    pub leaf_size: u32,
    pub uses_flann: i32,
    pub kind: tm_signature_kind,
    pub reserved_0: u32,
    pub exact: i32,
    pub refine_factor: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_index_options {
    pub struct_size: u32,
    pub distance: *const tm_distance_options,
    pub leaf_size: u32,
    pub num_threads: u32,
    pub seed: u64,
    pub progress: Option<unsafe extern "C" fn(*mut c_void, f64, *const c_char) -> i32>,
    pub progress_user_data: *mut c_void,
    pub kind: tm_signature_kind,
    pub reserved_0: u32,
    pub refine_factor: u32,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_index_hit {
    pub id: u64,
    pub distance: f64,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct tm_index_query_stats {
    pub struct_size: u32,
    pub entries: u64,
    pub exact_evaluations: u64,
    pub lower_bounds: u64,
    pub nodes_visited: u64,
    pub refined: u64,
}

extern "C" {
    pub fn tm_status_string(status: tm_status) -> *const c_char;
    pub fn tm_version() -> u32;
    pub fn tm_version_string() -> *const c_char;
    pub fn tm_context_options_init(options: *mut tm_context_options, struct_size: usize) -> tm_status;
    pub fn tm_context_create(options: *const tm_context_options, out_context: *mut *mut tm_context) -> tm_status;
    pub fn tm_context_destroy(context: *mut tm_context);
    pub fn tm_context_last_error(context: *const tm_context) -> *const c_char;
    pub fn tm_mesh_options_init(options: *mut tm_mesh_options, struct_size: usize) -> tm_status;
    pub fn tm_mesh_load(
        context: *mut tm_context,
        path: *const c_char,
        options: *const tm_mesh_options,
        out_mesh: *mut *mut tm_mesh,
    ) -> tm_status;
    pub fn tm_mesh_load_memory(
        context: *mut tm_context,
        data: *const c_void,
        size: usize,
        format: tm_mesh_format,
        options: *const tm_mesh_options,
        out_mesh: *mut *mut tm_mesh,
    ) -> tm_status;
    pub fn tm_mesh_view_init(view: *mut tm_mesh_view, struct_size: usize) -> tm_status;
    pub fn tm_mesh_create(
        context: *mut tm_context,
        view: *const tm_mesh_view,
        options: *const tm_mesh_options,
        out_mesh: *mut *mut tm_mesh,
    ) -> tm_status;
    pub fn tm_mesh_destroy(mesh: *mut tm_mesh);
    pub fn tm_mesh_get_info(context: *mut tm_context, mesh: *const tm_mesh, info: *mut tm_mesh_info) -> tm_status;
    pub fn tm_mesh_get_positions(
        context: *mut tm_context,
        mesh: *const tm_mesh,
        out: *mut f64,
        capacity: usize,
    ) -> tm_status;
    pub fn tm_mesh_get_indices(
        context: *mut tm_context,
        mesh: *const tm_mesh,
        out: *mut u32,
        capacity: usize,
    ) -> tm_status;
    pub fn tm_mesh_save(
        context: *mut tm_context,
        mesh: *const tm_mesh,
        path: *const c_char,
        format: tm_mesh_format,
        binary: i32,
    ) -> tm_status;
    pub fn tm_mesh_geodesic_distance(
        context: *mut tm_context,
        mesh: *const tm_mesh,
        sources: *const u32,
        source_count: usize,
        method: tm_geodesic_method,
        out: *mut f64,
        capacity: usize,
    ) -> tm_status;
    pub fn tm_mesh_farthest_pair(
        context: *mut tm_context,
        mesh: *const tm_mesh,
        out_vertices: *mut u32,
        out_distance: *mut f64,
    ) -> tm_status;
    pub fn tm_mesh_integral_geodesic(
        context: *mut tm_context,
        mesh: *const tm_mesh,
        vertices: *const u32,
        count: usize,
        method: tm_geodesic_method,
        out: *mut f64,
    ) -> tm_status;
    pub fn tm_mesh_surface_centre(
        context: *mut tm_context,
        mesh: *const tm_mesh,
        method: tm_geodesic_method,
        exact: i32,
        result: *mut tm_centre_result,
    ) -> tm_status;
    pub fn tm_creature_options_init(options: *mut tm_creature_options, struct_size: usize) -> tm_status;
    pub fn tm_mesh_create_creature(
        context: *mut tm_context,
        creature: *const tm_creature_options,
        options: *const tm_mesh_options,
        out_mesh: *mut *mut tm_mesh,
    ) -> tm_status;
    pub fn tm_creature_class_name(creature: tm_creature_class) -> *const c_char;
    pub fn tm_describe_options_init(options: *mut tm_describe_options, struct_size: usize) -> tm_status;
    pub fn tm_heat_describe_options_init(options: *mut tm_heat_describe_options, struct_size: usize) -> tm_status;
    pub fn tm_distance_options_init(options: *mut tm_distance_options, struct_size: usize) -> tm_status;
    pub fn tm_bdla_describe_options_init(options: *mut tm_bdla_describe_options, struct_size: usize) -> tm_status;
    pub fn tm_d2_describe_options_init(options: *mut tm_d2_describe_options, struct_size: usize) -> tm_status;
    pub fn tm_mlsd_describe_options_init(options: *mut tm_mlsd_describe_options, struct_size: usize) -> tm_status;
    pub fn tm_strings_describe_options_init(options: *mut tm_strings_describe_options, struct_size: usize)
        -> tm_status;
    pub fn tm_mrg_describe_options_init(options: *mut tm_mrg_describe_options, struct_size: usize) -> tm_status;
    pub fn tm_heat_distance_options_init(options: *mut tm_heat_distance_options, struct_size: usize) -> tm_status;
    pub fn tm_fused_distance_options_init(options: *mut tm_fused_distance_options, struct_size: usize) -> tm_status;
    pub fn tm_mlsd_distance_options_init(options: *mut tm_mlsd_distance_options, struct_size: usize) -> tm_status;
    pub fn tm_strings_distance_options_init(options: *mut tm_strings_distance_options, struct_size: usize)
        -> tm_status;
    pub fn tm_mrg_distance_options_init(options: *mut tm_mrg_distance_options, struct_size: usize) -> tm_status;
    pub fn tm_treesha_describe_options_init(options: *mut tm_treesha_describe_options, struct_size: usize)
        -> tm_status;
    pub fn tm_treesha_distance_options_init(options: *mut tm_treesha_distance_options, struct_size: usize)
        -> tm_status;
    pub fn tm_signature_compute(
        context: *mut tm_context,
        mesh: *const tm_mesh,
        options: *const tm_describe_options,
        out_signature: *mut *mut tm_signature,
    ) -> tm_status;
    pub fn tm_signature_destroy(signature: *mut tm_signature);
    pub fn tm_signature_distance(
        context: *mut tm_context,
        a: *const tm_signature,
        b: *const tm_signature,
        options: *const tm_distance_options,
        out_distance: *mut f64,
    ) -> tm_status;
    pub fn tm_signature_match(
        context: *mut tm_context,
        a: *const tm_signature,
        b: *const tm_signature,
        options: *const tm_distance_options,
        out: *mut tm_flow,
        capacity: usize,
        out_count: *mut usize,
        out_distance: *mut f64,
    ) -> tm_status;
    pub fn tm_signature_get_kind(
        context: *mut tm_context,
        signature: *const tm_signature,
        out_kind: *mut tm_signature_kind,
    ) -> tm_status;
    pub fn tm_signature_feature_count(
        context: *mut tm_context,
        signature: *const tm_signature,
        out_count: *mut usize,
    ) -> tm_status;
    pub fn tm_signature_get_features(
        context: *mut tm_context,
        signature: *const tm_signature,
        out: *mut tm_feature,
        capacity: usize,
    ) -> tm_status;
    pub fn tm_signature_get_vertex_regions(
        context: *mut tm_context,
        signature: *const tm_signature,
        out: *mut u32,
        capacity: usize,
    ) -> tm_status;
    pub fn tm_signature_vertex_region_count(
        context: *mut tm_context,
        signature: *const tm_signature,
        out_count: *mut usize,
    ) -> tm_status;
    pub fn tm_signature_serialize(
        context: *mut tm_context,
        signature: *const tm_signature,
        out: *mut c_void,
        capacity: usize,
        out_size: *mut usize,
    ) -> tm_status;
    pub fn tm_signature_deserialize(
        context: *mut tm_context,
        data: *const c_void,
        size: usize,
        out_signature: *mut *mut tm_signature,
    ) -> tm_status;
    pub fn tm_signature_save(
        context: *mut tm_context,
        signature: *const tm_signature,
        path: *const c_char,
    ) -> tm_status;
    pub fn tm_signature_load(
        context: *mut tm_context,
        path: *const c_char,
        out_signature: *mut *mut tm_signature,
    ) -> tm_status;
    pub fn tm_capabilities(out: *mut tm_capabilities_info) -> tm_status;
    pub fn tm_signature_kind_get_info(kind: tm_signature_kind, out: *mut tm_signature_kind_info) -> tm_status;
    pub fn tm_batch_options_init(options: *mut tm_batch_options, struct_size: usize) -> tm_status;
    pub fn tm_signature_compute_batch(
        context: *mut tm_context,
        meshes: *const *const tm_mesh,
        count: usize,
        describe: *const tm_describe_options,
        batch: *const tm_batch_options,
        out_signatures: *mut *mut tm_signature,
    ) -> tm_status;
    pub fn tm_index_options_init(options: *mut tm_index_options, struct_size: usize) -> tm_status;
    pub fn tm_index_create(
        context: *mut tm_context,
        options: *const tm_index_options,
        out_index: *mut *mut tm_index,
    ) -> tm_status;
    pub fn tm_index_destroy(index: *mut tm_index);
    pub fn tm_index_add(
        context: *mut tm_context,
        index: *mut tm_index,
        id: u64,
        signature: *const tm_signature,
    ) -> tm_status;
    pub fn tm_index_add_batch(
        context: *mut tm_context,
        index: *mut tm_index,
        ids: *const u64,
        signatures: *const *const tm_signature,
        count: usize,
    ) -> tm_status;
    pub fn tm_index_remove(context: *mut tm_context, index: *mut tm_index, id: u64) -> tm_status;
    pub fn tm_index_rebuild(context: *mut tm_context, index: *mut tm_index) -> tm_status;
    pub fn tm_index_size(context: *mut tm_context, index: *const tm_index, out_size: *mut usize) -> tm_status;
    pub fn tm_index_get_info(context: *mut tm_context, index: *const tm_index, info: *mut tm_index_info) -> tm_status;
    pub fn tm_index_get_distance_options(
        context: *mut tm_context,
        index: *const tm_index,
        out: *mut tm_distance_options,
    ) -> tm_status;
    pub fn tm_index_verify(context: *mut tm_context, index: *const tm_index) -> tm_status;
    pub fn tm_index_contains(
        context: *mut tm_context,
        index: *const tm_index,
        id: u64,
        out_contains: *mut i32,
    ) -> tm_status;
    pub fn tm_index_ids(
        context: *mut tm_context,
        index: *const tm_index,
        out: *mut u64,
        capacity: usize,
        out_count: *mut usize,
    ) -> tm_status;
    pub fn tm_index_set_label(
        context: *mut tm_context,
        index: *mut tm_index,
        id: u64,
        label: *const c_char,
    ) -> tm_status;
    pub fn tm_index_get_label(
        context: *mut tm_context,
        index: *const tm_index,
        id: u64,
        out: *mut c_char,
        capacity: usize,
        out_size: *mut usize,
    ) -> tm_status;
    pub fn tm_index_knn(
        context: *mut tm_context,
        index: *const tm_index,
        query: *const tm_signature,
        k: usize,
        out: *mut tm_index_hit,
        capacity: usize,
        out_count: *mut usize,
        stats: *mut tm_index_query_stats,
    ) -> tm_status;
    pub fn tm_index_range(
        context: *mut tm_context,
        index: *const tm_index,
        query: *const tm_signature,
        radius: f64,
        out: *mut tm_index_hit,
        capacity: usize,
        out_count: *mut usize,
        stats: *mut tm_index_query_stats,
    ) -> tm_status;
    pub fn tm_index_query_mesh(
        context: *mut tm_context,
        index: *const tm_index,
        mesh: *const tm_mesh,
        describe: *const tm_describe_options,
        k: usize,
        out: *mut tm_index_hit,
        capacity: usize,
        out_count: *mut usize,
        stats: *mut tm_index_query_stats,
    ) -> tm_status;
    pub fn tm_index_serialize(
        context: *mut tm_context,
        index: *const tm_index,
        out: *mut c_void,
        capacity: usize,
        out_size: *mut usize,
    ) -> tm_status;
    pub fn tm_index_deserialize(
        context: *mut tm_context,
        data: *const c_void,
        size: usize,
        out_index: *mut *mut tm_index,
    ) -> tm_status;
    pub fn tm_index_save(context: *mut tm_context, index: *const tm_index, path: *const c_char) -> tm_status;
    pub fn tm_index_load(context: *mut tm_context, path: *const c_char, out_index: *mut *mut tm_index) -> tm_status;
}
