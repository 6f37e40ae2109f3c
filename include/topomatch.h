/*
 * topomatch: retrieval of deformable 3D models by their topology.
 *
 * The only public header. C99, every name prefixed tm_ / TM_. No C++ type appears here.
 *
 * Conventions
 * - Every function returns a tm_status (TM_OK = 0). On failure the calling thread's last-error
 *   message on the context says why (tm_context_last_error). Status values are fixed forever; a
 *   retired value stays reserved.
 * - Handles are opaque and typed. tm_X_destroy accepts NULL.
 * - Input pointers are borrowed for the duration of the call; the library copies what it keeps.
 *   Array outputs go into caller buffers whose required size a query function gives.
 * - Options structs begin with struct_size. Fill them with the exported tm_X_options_init(), then
 *   change fields. Structs only ever grow at the end; any struct_size >= the first release's is
 *   accepted. Passing NULL for options means the defaults.
 * - Threads: distinct handles are independent and may be used from different threads at once.
 *   A tm_context may be shared by threads: its last-error message is kept per thread and its log
 *   callback may be called from any thread that uses it. A tm_mesh is immutable after creation and
 *   may be read by many threads at once. The library starts no threads unless an option asks.
 */
#ifndef TOPOMATCH_H
#define TOPOMATCH_H

#include <stddef.h>
#include <stdint.h>

#define TOPOMATCH_VERSION_MAJOR 0
#define TOPOMATCH_VERSION_MINOR 1
#define TOPOMATCH_VERSION_PATCH 0
#define TOPOMATCH_VERSION \
  (TOPOMATCH_VERSION_MAJOR * 10000 + TOPOMATCH_VERSION_MINOR * 100 + TOPOMATCH_VERSION_PATCH)

#if defined(TOPOMATCH_BUILDING_LIBRARY)
#define TM_API __attribute__((visibility("default")))
#else
#define TM_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------------------- */
/* Status                                                                                          */

typedef int32_t tm_status;
enum {
  TM_OK = 0,
  TM_ERROR_INVALID_ARGUMENT = 1, /* a NULL pointer, a bad size, stride or option value */
  TM_ERROR_OUT_OF_MEMORY = 2,
  TM_ERROR_IO = 3,               /* a file cannot be opened, read or written */
  TM_ERROR_UNKNOWN_FORMAT = 4,   /* neither the extension nor the content tells the mesh format */
  TM_ERROR_MALFORMED = 5,        /* syntax error in the input; the message names the line or offset */
  TM_ERROR_TRUNCATED = 6,        /* the input ends before the data it declares */
  TM_ERROR_OUT_OF_RANGE = 7,     /* a face index is negative or not below the vertex count */
  TM_ERROR_NON_FINITE = 8,       /* a NaN or infinite coordinate */
  TM_ERROR_EMPTY_MESH = 9,       /* nothing usable: no faces, or every face degenerate */
  TM_ERROR_LIMIT_EXCEEDED = 10,  /* a count above a configured limit */
  TM_ERROR_INVALID_MESH = 11,    /* the mesh cannot serve the requested operation */
  TM_ERROR_BUFFER_TOO_SMALL = 12,/* a caller buffer is smaller than required */
  TM_ERROR_CANCELLED = 13,       /* a progress callback asked to stop */
  TM_ERROR_VERSION_MISMATCH = 14,/* saved data of an unsupported version or kind */
  TM_ERROR_CORRUPT_DATA = 15,    /* saved data fails its checksum or structure checks */
  TM_ERROR_INTERNAL = 16         /* a bug in topomatch: please report it */
};

/* A static English name of the status ("TM_ERROR_TRUNCATED"); unknown values give "TM_UNKNOWN". */
TM_API const char* tm_status_string(tm_status status);

/* ---------------------------------------------------------------------------------------------- */
/* Version                                                                                         */

/* TOPOMATCH_VERSION of the library actually loaded; compare with the header's to catch a mismatch. */
TM_API uint32_t tm_version(void);
/* "MAJOR.MINOR.PATCH" of the library actually loaded. */
TM_API const char* tm_version_string(void);

/* ---------------------------------------------------------------------------------------------- */
/* Context                                                                                         */

typedef struct tm_context_s tm_context;

enum { TM_LOG_ERROR = 1, TM_LOG_WARNING = 2, TM_LOG_INFO = 3, TM_LOG_DEBUG = 4 };

/* Receives messages of level <= log_level. Called on the thread that made the call. */
typedef void (*tm_log_fn)(void* user_data, int32_t level, const char* message);

typedef struct tm_context_options {
  uint32_t struct_size;
  int32_t log_level;        /* default TM_LOG_WARNING */
  tm_log_fn log_callback;   /* default NULL: no logging */
  void* log_user_data;
} tm_context_options;

TM_API void tm_context_options_init(tm_context_options* options);
/* options may be NULL. */
TM_API tm_status tm_context_create(const tm_context_options* options, tm_context** out_context);
/* Destroy a context only after every object created with it is destroyed. NULL is accepted. */
TM_API void tm_context_destroy(tm_context* context);
/* The calling thread's message for its last failed call on this context ("" if none). The pointer
 * stays valid until that thread's next call on the context. */
TM_API const char* tm_context_last_error(const tm_context* context);

/* ---------------------------------------------------------------------------------------------- */
/* Meshes                                                                                          */

typedef struct tm_mesh_s tm_mesh;

typedef int32_t tm_mesh_format;
enum { TM_FORMAT_AUTO = 0, TM_FORMAT_OBJ = 1, TM_FORMAT_OFF = 2, TM_FORMAT_PLY = 3, TM_FORMAT_STL = 4 };

/* How a mesh is repaired after it is read. Every step is on by default. */
typedef struct tm_mesh_options {
  uint32_t struct_size;
  int32_t weld_vertices;            /* merge vertices closer than weld_tolerance (default 1) */
  double weld_tolerance;            /* relative to the bounding-box diagonal (default 1e-7) */
  int32_t remove_degenerate_faces;  /* default 1 */
  int32_t remove_duplicate_faces;   /* default 1 */
  int32_t split_non_manifold;       /* split non-manifold edges and vertices (default 1) */
  int32_t fix_orientation;          /* consistent, outward orientation where orientable (default 1) */
  int32_t keep_largest_component;   /* default 0: keep every component */
  uint64_t max_vertices;            /* refuse inputs with more (default 2^27) */
  uint64_t max_faces;               /* refuse inputs with more (default 2^28) */
} tm_mesh_options;

TM_API void tm_mesh_options_init(tm_mesh_options* options);

/* Format from the extension (.obj .off .ply .stl), else sniffed from the content. */
TM_API tm_status tm_mesh_load(tm_context* context, const char* path, const tm_mesh_options* options,
                              tm_mesh** out_mesh);
/* The bytes need not be NUL-terminated. format TM_FORMAT_AUTO sniffs the content. */
TM_API tm_status tm_mesh_load_memory(tm_context* context, const void* data, size_t size,
                                     tm_mesh_format format, const tm_mesh_options* options,
                                     tm_mesh** out_mesh);

/* A borrowed view of an engine's vertex and index buffers. Exactly one of positions (float) and
 * positions_f64 (double) is non-NULL; vertex_stride is in bytes (0 means tightly packed).
 * indices hold index_count / 3 triangles. */
typedef struct tm_mesh_view {
  uint32_t struct_size;
  const float* positions;
  const double* positions_f64;
  size_t vertex_count;
  size_t vertex_stride;
  const uint32_t* indices;
  size_t index_count;
} tm_mesh_view;

TM_API void tm_mesh_view_init(tm_mesh_view* view);
TM_API tm_status tm_mesh_create(tm_context* context, const tm_mesh_view* view,
                                const tm_mesh_options* options, tm_mesh** out_mesh);
TM_API void tm_mesh_destroy(tm_mesh* mesh);

typedef struct tm_mesh_info {
  uint32_t struct_size;
  /* The repaired mesh. */
  uint64_t vertex_count;
  uint64_t face_count;
  uint64_t edge_count;
  uint32_t component_count;
  uint32_t boundary_loop_count;
  int64_t genus;
  int64_t euler_characteristic;
  double surface_area;
  double bbox_min[3];
  double bbox_max[3];
  /* What repair changed. */
  uint64_t input_vertex_count;
  uint64_t input_face_count;        /* triangles after triangulating polygons */
  uint32_t polygons_triangulated;
  uint32_t vertices_welded;
  uint32_t degenerate_faces_removed;
  uint32_t duplicate_faces_removed;
  uint32_t non_manifold_edges_split;
  uint32_t non_manifold_vertices_split;
  uint32_t faces_flipped;
  uint32_t components_removed;
  uint32_t unreferenced_vertices_removed;
  int32_t orientable;
} tm_mesh_info;

/* Set info->struct_size (sizeof(tm_mesh_info)) before the call; the library fills what fits. */
TM_API tm_status tm_mesh_get_info(tm_context* context, const tm_mesh* mesh, tm_mesh_info* info);
/* Repaired positions, 3 doubles per vertex; capacity counts doubles (>= 3 * vertex_count). */
TM_API tm_status tm_mesh_get_positions(tm_context* context, const tm_mesh* mesh, double* out,
                                       size_t capacity);
/* Repaired triangles, 3 indices each; capacity counts indices (>= 3 * face_count). */
TM_API tm_status tm_mesh_get_indices(tm_context* context, const tm_mesh* mesh, uint32_t* out,
                                     size_t capacity);

/* Writes the repaired mesh. format TM_FORMAT_AUTO takes it from the extension; binary applies to
 * PLY and STL. The file is written to a temporary name and renamed over path, so a failed save
 * never leaves a half-written file. */
TM_API tm_status tm_mesh_save(tm_context* context, const tm_mesh* mesh, const char* path,
                              tm_mesh_format format, int32_t binary);

/* ---------------------------------------------------------------------------------------------- */
/* Geodesics                                                                                       */

typedef int32_t tm_geodesic_method;
enum {
  TM_GEODESIC_DIJKSTRA = 0,      /* shortest paths along edges: fast, a few percent too long */
  TM_GEODESIC_HEAT = 1,          /* heat method: about 1% mean error on good triangulations, but
                                  * can collapse on meshes with many obtuse triangles */
  TM_GEODESIC_FAST_MARCHING = 2  /* fast marching on the triangles: under 1% mean error, robust */
};

/* Distance of every vertex from the nearest of the source vertices; +infinity on components
 * without a source. capacity counts doubles (>= vertex_count). The heat method factorises its
 * operators on each call (see tm_mesh_get_info for the size it works on). */
TM_API tm_status tm_mesh_geodesic_distance(tm_context* context, const tm_mesh* mesh, const uint32_t* sources,
                                           size_t source_count, tm_geodesic_method method, double* out,
                                           size_t capacity);
/* The two mutually farthest vertices of the largest component by repeated Dijkstra sweeps (the
 * diameter heuristic of Lazarus's level set diagram) and their edge-path distance. */
TM_API tm_status tm_mesh_farthest_pair(tm_context* context, const tm_mesh* mesh, uint32_t out_vertices[2],
                                       double* out_distance);
/* Integral geodesic G(v) = sum_q g(v,q) area(q) (thesis Eq. 4.1) at each of count vertices. */
TM_API tm_status tm_mesh_integral_geodesic(tm_context* context, const tm_mesh* mesh, const uint32_t* vertices,
                                           size_t count, tm_geodesic_method method, double* out);

typedef struct tm_centre_result {
  uint32_t struct_size;
  uint32_t vertex;              /* argmin of G over the largest component */
  double integral_geodesic;     /* G(vertex) */
  uint32_t evaluations;         /* distance fields computed */
} tm_centre_result;

/* The surface centre. exact = 0: the thesis's hierarchical partitioning (Sec. 5.3.2.2, about 25
 * evaluations); exact = 1: the argmin over all vertices (one field per vertex: slow). Set
 * result->struct_size before the call. */
TM_API tm_status tm_mesh_surface_centre(tm_context* context, const tm_mesh* mesh, tm_geodesic_method method,
                                        int32_t exact, tm_centre_result* result);

/* ---------------------------------------------------------------------------------------------- */
/* Synthetic articulated shapes (for tests, demos and benchmarks)                                  */

typedef int32_t tm_creature_class;
enum {
  TM_CREATURE_BIPED = 0,
  TM_CREATURE_QUADRUPED = 1,
  TM_CREATURE_HAND = 2,
  TM_CREATURE_OCTOPUS = 3,
  TM_CREATURE_SNAKE = 4,
  TM_CREATURE_TABLE = 5
};

typedef struct tm_creature_options {
  uint32_t struct_size;
  tm_creature_class creature;  /* default TM_CREATURE_BIPED */
  double limb_length_scale;    /* [0.5, 1.6], default 1 */
  double pose_amplitude;       /* [0, 1]: 0 rest pose, default 1 */
  uint64_t seed;               /* pose and noise; same seed, same mesh; default 1 */
  double resolution;           /* grid cells along the longest side, [40, 512], default 64 */
  double noise;                /* [0, 0.5] times the mean edge length along the normal, default 0 */
} tm_creature_options;

TM_API void tm_creature_options_init(tm_creature_options* options);
/* A closed, genus-0, articulated creature made as the iso-surface of a smooth union of capsules
 * around a posed skeleton, then passed through the same repair as loaded meshes. */
TM_API tm_status tm_mesh_create_creature(tm_context* context, const tm_creature_options* creature,
                                         const tm_mesh_options* options, tm_mesh** out_mesh);
/* "biped", "quadruped", ... for a tm_creature_class; NULL for an unknown value. */
TM_API const char* tm_creature_class_name(tm_creature_class creature);

/* ---------------------------------------------------------------------------------------------- */
/* Signatures (thesis chapter 5: Bi-Directional LSD Analysis features, compared by EMD)            */

typedef struct tm_signature_s tm_signature;

typedef int32_t tm_signature_kind;
enum { TM_SIGNATURE_BDLA = 1 };

/* How a mesh is described. A signature is immutable and may be read by many threads at once. */
typedef struct tm_describe_options {
  uint32_t struct_size;
  tm_signature_kind kind;            /* default TM_SIGNATURE_BDLA */
  uint32_t seed_count;               /* Modified LSD seeds: the farthest pair (Sec. 5.2), then more by
                                      * farthest-point sampling against the slicing-direction problem;
                                      * default 4, chosen by retrieval measurements (README) */
  double normal_angle_threshold_deg; /* Eq. 5.6 protrusion noise filter, default 50 */
} tm_describe_options;

/* How two signatures are compared: the weights W1..W4 of Eq. 5.18, which must sum to 1. */
typedef struct tm_distance_options {
  uint32_t struct_size;
  double w_geodesic;   /* normalised geodesic sum */
  double w_curvature;  /* K histogram */
  double w_area;       /* A histogram */
  double w_distance;   /* H histogram */
} tm_distance_options;

TM_API void tm_describe_options_init(tm_describe_options* options);
TM_API void tm_distance_options_init(tm_distance_options* options);

/* Describe a mesh. Deterministic: the same mesh and options give a byte-identical signature. */
TM_API tm_status tm_signature_compute(tm_context* context, const tm_mesh* mesh, const tm_describe_options* options,
                                      tm_signature** out_signature);
TM_API void tm_signature_destroy(tm_signature* signature);

/* EMD between two signatures (a metric). options may be NULL. */
TM_API tm_status tm_signature_distance(tm_context* context, const tm_signature* a, const tm_signature* b,
                                       const tm_distance_options* options, double* out_distance);

/* One entry of a correspondence: mass moved from feature `from` of a to feature `to` of b. */
typedef struct tm_flow {
  uint32_t from;
  uint32_t to;
  double mass;
  double cost; /* ground distance between the two features */
} tm_flow;

/* The distance and the flow that realises it, largest masses first. out may be NULL with
 * capacity 0 to ask for the count; *out_count is always set to the number of entries. */
TM_API tm_status tm_signature_match(tm_context* context, const tm_signature* a, const tm_signature* b,
                                    const tm_distance_options* options, tm_flow* out, size_t capacity,
                                    size_t* out_count, double* out_distance);

typedef int32_t tm_feature_kind;
enum { TM_FEATURE_POINT = 0, TM_FEATURE_RING = 1 };

typedef struct tm_feature {
  tm_feature_kind kind;   /* topological point (protrusion tip) or ring (region boundary) */
  uint32_t vertex;        /* tip, or the ring vertex nearest the ring's centroid */
  uint32_t region;        /* bounded region the feature belongs to */
  double position[3];     /* in the described mesh's coordinates */
  double weight;          /* effective area; the weights of a signature sum to 1 */
  double geodesic_sum;    /* normalised geodesic sum, Eq. 5.11 */
} tm_feature;

TM_API tm_status tm_signature_feature_count(tm_context* context, const tm_signature* signature, size_t* out_count);
TM_API tm_status tm_signature_get_features(tm_context* context, const tm_signature* signature, tm_feature* out,
                                           size_t capacity);
/* The region of every vertex of the described mesh (capacity >= vertex count). Only for a
 * signature computed in this process: a deserialised one has no regions (TM_ERROR_INVALID_ARGUMENT). */
TM_API tm_status tm_signature_get_vertex_regions(tm_context* context, const tm_signature* signature, uint32_t* out,
                                                 size_t capacity);

/* Serialised form: self-describing, versioned, checksummed, little-endian. With out == NULL only
 * *out_size is set (the bytes needed). */
TM_API tm_status tm_signature_serialize(tm_context* context, const tm_signature* signature, void* out, size_t capacity,
                                        size_t* out_size);
TM_API tm_status tm_signature_deserialize(tm_context* context, const void* data, size_t size,
                                          tm_signature** out_signature);
/* Written to a temporary file, flushed and renamed over path: a failure never leaves half a file. */
TM_API tm_status tm_signature_save(tm_context* context, const tm_signature* signature, const char* path);
TM_API tm_status tm_signature_load(tm_context* context, const char* path, tm_signature** out_signature);

#ifdef __cplusplus
}
#endif

#endif /* TOPOMATCH_H */
