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
 *   One exception: an index keeps tm_index_options.progress and progress_user_data until
 *   tm_index_destroy (see there).
 * - Array outputs go into caller buffers: out, capacity (in elements, bytes for byte outputs) and,
 *   where the function has one, out_count (or out_size). One convention for all of them:
 *   *out_count is set to the length of the whole result on TM_OK and on
 *   TM_ERROR_BUFFER_TOO_SMALL; out = NULL with capacity = 0 is a size query (TM_OK, nothing
 *   written); a capacity below the length is TM_ERROR_BUFFER_TOO_SMALL with nothing written; out =
 *   NULL with capacity > 0 is TM_ERROR_INVALID_ARGUMENT. A size query, and a short buffer, do no
 *   more work than the length needs: tm_index_knn and tm_index_query_mesh answer min(k, size)
 *   without describing or searching, the serialize functions compute their size from the counts
 *   without encoding, while tm_index_range and tm_signature_match must run to know their length.
 *   The functions without out_count take their length from a count function:
 *     tm_mesh_get_positions      3 x tm_mesh_info.vertex_count (tm_mesh_get_info)
 *     tm_mesh_get_indices        3 x tm_mesh_info.face_count
 *     tm_mesh_geodesic_distance  tm_mesh_info.vertex_count
 *     tm_signature_get_features  tm_signature_feature_count
 *     tm_signature_get_vertex_regions  tm_signature_vertex_region_count (0.4.0)
 *   For them out = NULL with capacity = 0 is TM_OK when that length is 0 and
 *   TM_ERROR_BUFFER_TOO_SMALL (the message names the length) otherwise, as is any capacity below it.
 * - Options structs begin with struct_size. Fill them with the exported init, then change fields:
 *       tm_mesh_options o; tm_mesh_options_init(&o, sizeof o);
 *   Structs only ever grow at the end, and the library knows the layout of every released
 *   header: a struct_size selects the newest layout whose fields all fit in it (its last field's
 *   offset + size <= struct_size), and the library reads, and writes, only that layout's whole
 *   fields; the fields after it keep the library's defaults. A struct's tail padding is never read,
 *   so a field later placed there is not taken from an older host's padding. Any struct_size >= the
 *   first release's is accepted; below it, or NULL, is TM_ERROR_INVALID_ARGUMENT and nothing is
 *   written. tm_X_options_init(options, struct_size) (and tm_mesh_view_init) writes the defaults of
 *   that layout's fields and struct_size = min(struct_size, the library's sizeof), so a host
 *   built against an older, smaller header is never written past, and bytes beyond the library's
 *   struct are left untouched; these calls take no context, so their message is
 *   tm_context_last_error(NULL). Passing NULL for options means the defaults.
 * - Structs the library fills (tm_mesh_info, tm_centre_result, tm_index_info,
 *   tm_index_query_stats, ...): set struct_size (sizeof) before the call; the same rule says which
 *   fields are written, and struct_size is set to min(struct_size, the library's sizeof).
 * - Threads: distinct handles are independent and may be used from different threads at once.
 *   A tm_context may be shared by threads: its last-error message is kept per thread and its log
 *   callback is called on the thread that made the call (so from every thread that uses the
 *   context, never from a thread of the library's own). A tm_mesh is immutable after creation and
 *   may be read by many threads at once. The library starts no threads unless an option asks
 *   (num_threads > 1 in tm_batch_options or tm_index_options), and host callbacks (log,
 *   progress) run on the calling thread only, also when it does.
 * - What a build has (its signature kinds, which of them are metrics and indexable, the saved
 *   formats it reads and writes, FLANN, Assimp): tm_capabilities and tm_signature_kind_get_info.
 *
 * Changes (pre-1.0: the minor version marks an ABI change; compare tm_version() with
 * TOPOMATCH_VERSION)
 * - 0.6.0: TM_SIGNATURE_TREESHA (seed 004's TreeSha, indexed exactly: the index's saved format
 *   version 4 holds kinds kept as whole signatures), its describe and distance links
 *   (tm_treesha_describe_options, tm_treesha_distance_options: tm_options_type 12 and 13).
 * - 0.5.0: every kind's options as links (tm_options_type 2..11, each struct with its exported
 *   _init): the describe links tm_bdla_, tm_d2_, tm_mlsd_, tm_strings_ and tm_mrg_describe_options
 *   beside 0.4.0's heat one, and the distance links tm_heat_, tm_fused_, tm_mlsd_, tm_strings_ and
 *   tm_mrg_distance_options, chained from tm_distance_options.next (appended: 104 bytes; a caller of
 *   an older layout, 96 bytes, chains nothing). A link's fields replace the shared fields of the
 *   same meaning, which stay for older callers; the shared structs no longer grow for a kind. New
 *   parameters, only in links: BDLA's min_final_fraction and distances, MLSD's min_branch_fraction,
 *   centre_samples and noise_filter, strings' tip_radius_factor and node_spacing_factor. One reader
 *   for both chains: a link of the other chain is refused, and so is, now, a link out of range
 *   whatever the kind described (0.4.0 checked a heat link only when describing HEAT or FUSED).
 *   tm_index_get_distance_options fills the distance links chained from out->next.
 *   tm_capabilities_info.options_types (appended: 56 bytes): the link types this build reads.
 * - 0.4.0: tm_signature_vertex_region_count, the length tm_signature_get_vertex_regions writes
 *   (the one array output that had no way to learn its length). Cheaper calls, same results:
 *   tm_signature_serialize and tm_index_serialize answer a size query (out = NULL) and a short
 *   buffer from the counts, without encoding; tm_index_knn answers a short buffer, and
 *   tm_index_query_mesh a size query or a short buffer, with min(k, size) before describing or
 *   searching (tm_index_query_mesh now refuses out = NULL with capacity > 0, as the others do).
 *   A saved empty HEAT or D2 index (one that never held an entry) loads; 0.3.0 wrote it but refused
 *   it as corrupt. Per-kind options chained from tm_describe_options.next (appended; a caller
 *   whose struct_size ends before it chains nothing): tm_heat_describe_options, the heat kind's
 *   every describe parameter (eigenpairs, the diffusion times, quantiles, spectrum). A kind's new
 *   parameters arrive as such links from now on; the shared structs no longer grow for them.
 *   tm_index_add_batch with num_threads 0 or 1 reports progress during the tree build too (from
 *   inside it, on the calling thread), not only at 0 and 1, and a nonzero return at 1 cancels as
 *   it does with build threads.
 * - 0.3.0: the index holds any metric kind (tm_index_options.kind, tm_index_info.kind; the saved
 *   index format version 2 for HEAT and D2, BDLA indexes are still written as version 1); the
 *   default kind is TM_SIGNATURE_HEAT (tm_describe_options_init, a NULL tm_describe_options,
 *   tm_index_options_init): a caller that relied on the BDLA default without setting kind now
 *   gets heat signatures, whatever its layout (set kind = TM_SIGNATURE_BDLA to keep them), while
 *   tm_index_options of the 0.2 layout (48 bytes) still make a BDLA index. tm_index_query_mesh with NULL describe options
 *   describes with the index's kind. tm_capabilities and tm_signature_kind_get_info. Every released layout of every struct
 *   is known to the library (the rule above): 0.2.0 read the tail padding of the 112-byte
 *   tm_describe_options (the layout ending at mrg_base_vertices) as heat_eigenpairs, and wrote
 *   tm_centre_result without looking at its struct_size. One array-output convention:
 *   tm_index_knn's size query (out = NULL, capacity 0) is TM_OK with the count, as
 *   tm_index_range's was (it was TM_ERROR_BUFFER_TOO_SMALL); tm_signature_get_features,
 *   tm_signature_get_vertex_regions and tm_mesh_geodesic_distance take out = NULL with capacity 0
 *   like the other functions without out_count (TM_ERROR_BUFFER_TOO_SMALL for a non-empty result,
 *   was TM_ERROR_INVALID_ARGUMENT). Every function is noexcept to C++ (TM_NOEXCEPT); the error
 *   path allocates nothing and the last-error messages are per-thread fixed buffers, not a map
 *   behind a mutex.
 * - 0.2.0: sized tm_X_options_init (struct_size argument); tm_index_options takes the distance
 *   options by pointer and tm_index_info no longer holds them (0.1.0's layouts of those two are
 *   not accepted); the STRINGS, MRG, FUSED and HEAT kinds, their options appended to
 *   tm_describe_options and tm_distance_options, and tm_index_get_distance_options.
 */
#ifndef TOPOMATCH_H
#define TOPOMATCH_H

#include <stddef.h>
#include <stdint.h>

#define TOPOMATCH_VERSION_MAJOR 0
#define TOPOMATCH_VERSION_MINOR 6
#define TOPOMATCH_VERSION_PATCH 0
#define TOPOMATCH_VERSION \
  (TOPOMATCH_VERSION_MAJOR * 10000 + TOPOMATCH_VERSION_MINOR * 100 + TOPOMATCH_VERSION_PATCH)

/* Every function is noexcept to C++ callers: no exception leaves the library. */
#if defined(__cplusplus) && __cplusplus >= 201103L
#define TM_NOEXCEPT noexcept
#else
#define TM_NOEXCEPT
#endif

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
TM_API const char* tm_status_string(tm_status status) TM_NOEXCEPT;

/* ---------------------------------------------------------------------------------------------- */
/* Version                                                                                         */

/* TOPOMATCH_VERSION of the library actually loaded; compare with the header's to catch a mismatch. */
TM_API uint32_t tm_version(void) TM_NOEXCEPT;
/* "MAJOR.MINOR.PATCH" of the library actually loaded. */
TM_API const char* tm_version_string(void) TM_NOEXCEPT;

/* ---------------------------------------------------------------------------------------------- */
/* Context                                                                                         */

typedef struct tm_context_s tm_context;

enum { TM_LOG_ERROR = 1, TM_LOG_WARNING = 2, TM_LOG_INFO = 3, TM_LOG_DEBUG = 4 };

/* Receives messages of level <= log_level. Called on the thread that made the call, never on a
 * library thread: tm_signature_compute_batch holds its workers' lines back and passes them on the
 * calling thread, in mesh order, as the meshes before them are done (all by the time it returns). */
typedef void (*tm_log_fn)(void* user_data, int32_t level, const char* message);

typedef struct tm_context_options {
  uint32_t struct_size;
  int32_t log_level;        /* default TM_LOG_WARNING */
  tm_log_fn log_callback;   /* default NULL: no logging */
  void* log_user_data;
} tm_context_options;

TM_API tm_status tm_context_options_init(tm_context_options* options, size_t struct_size) TM_NOEXCEPT;
/* options may be NULL. */
TM_API tm_status tm_context_create(const tm_context_options* options, tm_context** out_context) TM_NOEXCEPT;
/* Destroy a context only after every object created with it is destroyed. NULL is accepted. */
TM_API void tm_context_destroy(tm_context* context) TM_NOEXCEPT;
/* The calling thread's message for its last failed call on this context ("" if none), at most 1023
 * bytes. The pointer stays valid until that thread's next call on the context; a thread keeps the
 * messages of the 8 contexts it used last (an older one's reads ""). context NULL: the message of
 * the thread's last failed call that takes no context (an init function, tm_context_create,
 * tm_capabilities). Failing calls allocate nothing and take no lock to set it. */
TM_API const char* tm_context_last_error(const tm_context* context) TM_NOEXCEPT;

/* ---------------------------------------------------------------------------------------------- */
/* Meshes                                                                                          */

typedef struct tm_mesh_s tm_mesh;

typedef int32_t tm_mesh_format;
/* TM_FORMAT_ASSIMP: glTF 2.0, FBX, COLLADA, 3DS and the other formats Assimp reads (load only),
 * when the library is built with it (TOPOMATCH_WITH_ASSIMP; tm_mesh_load then also takes them by
 * extension, and binary glTF / FBX are recognised by their content). Without it: TM_ERROR_UNKNOWN_FORMAT. */
enum { TM_FORMAT_AUTO = 0, TM_FORMAT_OBJ = 1, TM_FORMAT_OFF = 2, TM_FORMAT_PLY = 3, TM_FORMAT_STL = 4, TM_FORMAT_ASSIMP = 5 };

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
  /* Bytes a load or create may hold (the file's bytes, then an estimate of the soup and the
   * repaired mesh from the declared counts, 200 bytes per vertex and per face, checked before
   * allocating); beyond it TM_ERROR_LIMIT_EXCEEDED. Default 0: no budget beyond max_vertices and
   * max_faces. */
  uint64_t max_memory_bytes;
} tm_mesh_options;

TM_API tm_status tm_mesh_options_init(tm_mesh_options* options, size_t struct_size) TM_NOEXCEPT;

/* Format from the extension (.obj .off .ply .stl), else sniffed from the content. */
TM_API tm_status tm_mesh_load(tm_context* context, const char* path, const tm_mesh_options* options,
                              tm_mesh** out_mesh) TM_NOEXCEPT;
/* The bytes need not be NUL-terminated. format TM_FORMAT_AUTO sniffs the content. */
TM_API tm_status tm_mesh_load_memory(tm_context* context, const void* data, size_t size,
                                     tm_mesh_format format, const tm_mesh_options* options,
                                     tm_mesh** out_mesh) TM_NOEXCEPT;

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

TM_API tm_status tm_mesh_view_init(tm_mesh_view* view, size_t struct_size) TM_NOEXCEPT;
TM_API tm_status tm_mesh_create(tm_context* context, const tm_mesh_view* view,
                                const tm_mesh_options* options, tm_mesh** out_mesh) TM_NOEXCEPT;
TM_API void tm_mesh_destroy(tm_mesh* mesh) TM_NOEXCEPT;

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

/* Set info->struct_size (sizeof(tm_mesh_info)) before the call; the library fills the fields of
 * that layout (see Conventions). */
TM_API tm_status tm_mesh_get_info(tm_context* context, const tm_mesh* mesh, tm_mesh_info* info) TM_NOEXCEPT;
/* Repaired positions, 3 doubles per vertex; capacity counts doubles (>= 3 * vertex_count). */
TM_API tm_status tm_mesh_get_positions(tm_context* context, const tm_mesh* mesh, double* out,
                                       size_t capacity) TM_NOEXCEPT;
/* Repaired triangles, 3 indices each; capacity counts indices (>= 3 * face_count). */
TM_API tm_status tm_mesh_get_indices(tm_context* context, const tm_mesh* mesh, uint32_t* out,
                                     size_t capacity) TM_NOEXCEPT;

/* Writes the repaired mesh. format TM_FORMAT_AUTO takes it from the extension; binary applies to
 * PLY and STL. The file is written to a temporary name and renamed over path, so a failed save
 * never leaves a half-written file. */
TM_API tm_status tm_mesh_save(tm_context* context, const tm_mesh* mesh, const char* path,
                              tm_mesh_format format, int32_t binary) TM_NOEXCEPT;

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
                                           size_t capacity) TM_NOEXCEPT;
/* The two mutually farthest vertices of the largest component by repeated Dijkstra sweeps (the
 * diameter heuristic of Lazarus's level set diagram) and their edge-path distance. */
TM_API tm_status tm_mesh_farthest_pair(tm_context* context, const tm_mesh* mesh, uint32_t out_vertices[2],
                                       double* out_distance) TM_NOEXCEPT;
/* Integral geodesic G(v) = sum_q g(v,q) area(q) (thesis Eq. 4.1) at each of count vertices. */
TM_API tm_status tm_mesh_integral_geodesic(tm_context* context, const tm_mesh* mesh, const uint32_t* vertices,
                                           size_t count, tm_geodesic_method method, double* out) TM_NOEXCEPT;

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
                                        int32_t exact, tm_centre_result* result) TM_NOEXCEPT;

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

TM_API tm_status tm_creature_options_init(tm_creature_options* options, size_t struct_size) TM_NOEXCEPT;
/* A closed, genus-0, articulated creature made as the iso-surface of a smooth union of capsules
 * around a posed skeleton, then passed through the same repair as loaded meshes. */
TM_API tm_status tm_mesh_create_creature(tm_context* context, const tm_creature_options* creature,
                                         const tm_mesh_options* options, tm_mesh** out_mesh) TM_NOEXCEPT;
/* "biped", "quadruped", ... for a tm_creature_class; NULL for an unknown value. */
TM_API const char* tm_creature_class_name(tm_creature_class creature) TM_NOEXCEPT;

/* ---------------------------------------------------------------------------------------------- */
/* Signatures (thesis chapter 5: Bi-Directional LSD Analysis features, compared by EMD)            */

typedef struct tm_signature_s tm_signature;

typedef int32_t tm_signature_kind;
/* The methods, switched by tm_describe_options.kind; two signatures of different kinds cannot be
 * compared (TM_ERROR_INVALID_ARGUMENT).
 *   BDLA: thesis chapter 5 (Bi-Directional LSD Analysis features, EMD), a metric.
 *   D2:   Osada et al. 2001 shape distribution (random surface point-pair distances over their
 *         mean, histogram), L1 distance in [0, 2], a metric; rigid (pose-sensitive); no features.
 *   MLSD: thesis chapter 4 (Modified LSD maxima and saddles, geodesic sum and curvature
 *         distribution, maximum-weight bipartite matching, Eq. 4.7-4.11); distance = 1 - Eq. 4.11
 *         in [0, 1], symmetric, 0 for identical signatures, triangle inequality not guaranteed.
 *   STRINGS: Hong & Kim (topological strings from the protrusion tips to the surface centre, the
 *         Shape Diameter Function at nodes along them, Hungarian matching with mean padding, their
 *         Eq. 1-5); distance >= 0, symmetric, 0 for identical signatures, not a metric.
 *   MRG:  Hilaga et al. 2001 multiresolution Reeb graph of the normalised integral geodesic (the
 *         thesis's chapter-6 comparison), coarse-to-fine topology matching; distance = 1 - SIM in
 *         [0, 1], symmetric, 0 for identical signatures, triangle inequality not guaranteed.
 *   FUSED: the BDLA features, the STRINGS strings and the HEAT descriptor of the same mesh (each
 *         part as its own kind computes it); distance = (BDLA's EMD + fused_strings_weight x the
 *         STRINGS distance) x HEAT distance ^ fused_heat_exponent (files saved before format
 *         version 2 have no heat part: two of them compare without the factor, one of them
 *         against a newer one is TM_ERROR_INVALID_ARGUMENT; files of version 2 have a heat part
 *         without the eigenvalues and compare likewise among themselves only),
 *         symmetric, 0 for identical signatures, not a metric (the index takes BDLA only). Its
 *         features (tm_signature_get_features) and flow (tm_signature_match) are BDLA's.
 *   HEAT: the heat kernel signature (Sun, Ovsjanikov & Guibas 2009; the autodiffusion function
 *         of TreeSha): from the 60 smallest eigenpairs of the cotangent Laplacian of the
 *         unit-area mesh, the area-weighted 5%..95% quantiles of log HKS at 7 times in
 *         [10^-2.2, 10^0.2], and the eigenvalues lambda_1..lambda_20 (ShapeDNA's numbers);
 *         distance = the quantiles' mean absolute difference + heat_spectrum_weight x the L2
 *         distance of lambda_i / i, a metric; isometry- and scale-invariant; no features and no
 *         correspondence. Files saved before format version 3 have no eigenvalues: two of them
 *         compare by the quantiles alone, one of them against a newer one is
 *         TM_ERROR_INVALID_ARGUMENT.
 *   TREESHA (0.6.0): TreeSha (seed 004): the tree of the autodiffusion function's maxima across
 *         10 heat scales (persistence-filtered maxima, their basins, linked across consecutive
 *         scales), node attributes degree and basin area, edge weights the scales an edge spans;
 *         distance = sqrt(2 - 2 k(a, b)) of the normalised root-to-leaves shortest-path graph
 *         kernel with Gaussian node and edge kernels, a metric (the kernel is positive definite),
 *         indexed exactly; isometry- and scale-invariant; no features and no correspondence. */
enum {
  TM_SIGNATURE_BDLA = 1,
  TM_SIGNATURE_D2 = 2,
  TM_SIGNATURE_MLSD = 3,
  TM_SIGNATURE_STRINGS = 4,
  TM_SIGNATURE_MRG = 5,
  TM_SIGNATURE_FUSED = 6,
  TM_SIGNATURE_HEAT = 7,
  TM_SIGNATURE_TREESHA = 8 /* 0.6.0 */
};

/* Progress of a long call: fraction in [0, 1] and the stage about to run (a static string).
 * Return 0 to go on, nonzero to cancel. */
typedef int32_t (*tm_progress_fn)(void* user_data, double fraction, const char* stage);

/* How a mesh is described. A signature is immutable and may be read by many threads at once. */
typedef struct tm_describe_options {
  uint32_t struct_size;
  tm_signature_kind kind;            /* default TM_SIGNATURE_HEAT (since 0.3.0) */
  /* TM_SIGNATURE_BDLA (and FUSED's BDLA part); tm_bdla_describe_options replaces both: */
  uint32_t seed_count;               /* Modified LSD seeds: the farthest pair (Sec. 5.2), then more by
                                      * farthest-point sampling against the slicing-direction problem;
                                      * default 4, chosen by retrieval measurements (README) */
  double normal_angle_threshold_deg; /* Eq. 5.6 protrusion noise filter, default 50 */
  /* TM_SIGNATURE_D2 only (seed_count and normal_angle_threshold_deg are BDLA's);
   * tm_d2_describe_options replaces the three: */
  uint32_t d2_sample_pairs;          /* random point pairs, [1, 1e7], default 200000 */
  uint32_t d2_bins;                  /* histogram bins over [0, 3) x mean distance, [1, 4096], default 64 */
  uint64_t d2_seed;                  /* the sampler's seed: same mesh and seed, same signature */
  /* Limits, checked before any work (TM_ERROR_LIMIT_EXCEEDED with a message); 0 means none, the
   * default. max_memory_bytes bounds the estimated peak memory of the call (about 0.7 KB per
   * vertex with four seeds). */
  uint64_t max_vertices;
  uint64_t max_faces;
  uint64_t max_memory_bytes;
  /* Called on the calling thread at each stage with the fraction done (0 to 1) and the stage
   * about to run; a nonzero return stops the call with TM_ERROR_CANCELLED, nothing allocated is
   * kept. Default NULL. */
  tm_progress_fn progress;
  void* progress_user_data;
  /* TM_SIGNATURE_STRINGS (and FUSED's strings part); tm_strings_describe_options replaces the four: */
  uint32_t strings_sdf_rays;         /* Shape Diameter Function rays per face, [1, 1024], default 30 */
  int32_t strings_exact_integral;    /* 0: integral geodesic from sampled base vertices (Hilaga), the
                                      * default; 1: exact, one field per vertex (slow) */
  double strings_cone_angle_deg;     /* SDF cone opening angle, (0, 180), default 120 */
  uint32_t strings_base_vertices;    /* base vertices of the sampled integral geodesic, [1, 65536],
                                      * default 128 */
  /* TM_SIGNATURE_MRG only; tm_mrg_describe_options replaces both: */
  uint32_t mrg_resolution;     /* R: 2^R mu intervals at the finest level, [1, 10], default 6 (64) */
  uint32_t mrg_base_vertices;  /* base vertices of the sampled integral geodesic, [1, 65536], default 128 */
  /* TM_SIGNATURE_HEAT and the heat part of TM_SIGNATURE_FUSED; tm_heat_describe_options replaces
   * both. Added after mrg_base_vertices: a caller whose struct_size ends before them gets the
   * defaults. */
  uint32_t heat_eigenpairs;    /* smallest Laplacian eigenpairs in the heat kernel's sum, [1, 1000], default 60 */
  uint32_t heat_spectrum;      /* eigenvalues lambda_1 .. lambda_n kept beside the quantiles, below
                                * heat_eigenpairs, default 20 (chosen by retrieval measurements,
                                * README); 0 keeps none (the descriptor of format version 1) */
  /* 0.4.0: a chain of per-kind describe links (tm_heat_describe_options, tm_bdla_describe_options,
   * ...), NULL for none; borrowed for the call. Each link starts with struct_size, type (a
   * tm_options_type) and next, and its fields replace the shared fields of the same meaning above.
   * The shared fields are checked before the chain is read, replaced or not (so a struct of garbage
   * is refused before its next is followed), except heat_eigenpairs and heat_spectrum when a heat
   * link replaces them (0.4.0's rule). A link is checked whatever the kind described, and the kinds
   * it is not for ignore it. Refused (TM_ERROR_INVALID_ARGUMENT, the message names the link and
   * field): an unknown type, a chain of more than 16 links, a distance link (one of
   * tm_distance_options' chain), a type given twice, a struct_size below the link's first release,
   * a value out of range. */
  const void* next;
  /* 0.5.0: multiresolution describe: a mesh of more than proxy_vertices vertices is described
   * through a proxy of at most that many, made by quadric edge collapse with its topology kept, so
   * the cost stops growing with the mesh; 0 describes the mesh itself, else at least 4; the
   * default is 5000. The limits above apply to the mesh as given; feature vertex ids and vertex
   * regions are the mesh's (each proxy vertex stands for its nearest original vertex). */
  uint32_t proxy_vertices;
} tm_describe_options;

/* The types of the per-kind options structs (links) chained from tm_describe_options.next (the
 * *_DESCRIBE ones) and tm_distance_options.next (the *_DISTANCE ones). Values are never reused;
 * tm_capabilities_info.options_types says which this build reads. */
typedef enum tm_options_type {
  TM_OPTIONS_HEAT_DESCRIBE = 1,     /* tm_heat_describe_options (0.4.0) */
  TM_OPTIONS_BDLA_DESCRIBE = 2,     /* tm_bdla_describe_options (0.5.0) */
  TM_OPTIONS_D2_DESCRIBE = 3,       /* tm_d2_describe_options (0.5.0) */
  TM_OPTIONS_MLSD_DESCRIBE = 4,     /* tm_mlsd_describe_options (0.5.0) */
  TM_OPTIONS_STRINGS_DESCRIBE = 5,  /* tm_strings_describe_options (0.5.0) */
  TM_OPTIONS_MRG_DESCRIBE = 6,      /* tm_mrg_describe_options (0.5.0) */
  TM_OPTIONS_HEAT_DISTANCE = 7,     /* tm_heat_distance_options (0.5.0) */
  TM_OPTIONS_FUSED_DISTANCE = 8,    /* tm_fused_distance_options (0.5.0) */
  TM_OPTIONS_MLSD_DISTANCE = 9,     /* tm_mlsd_distance_options (0.5.0) */
  TM_OPTIONS_STRINGS_DISTANCE = 10, /* tm_strings_distance_options (0.5.0) */
  TM_OPTIONS_MRG_DISTANCE = 11,     /* tm_mrg_distance_options (0.5.0) */
  TM_OPTIONS_TREESHA_DESCRIBE = 12, /* tm_treesha_describe_options (0.6.0) */
  TM_OPTIONS_TREESHA_DISTANCE = 13  /* tm_treesha_distance_options (0.6.0) */
} tm_options_type;

/* What every chained options struct starts with. Fill a link with its _init (which sets type and
 * next = NULL), change fields, and point the shared struct's next (or the previous link's) at it.
 * Links follow the struct_size rule of Conventions like every options struct. */
typedef struct tm_options_link {
  uint32_t struct_size;
  uint32_t type; /* tm_options_type */
  const void* next;
} tm_options_link;

/* 0.4.0: the heat kind's describe parameters (TM_SIGNATURE_HEAT and the heat part of
 * TM_SIGNATURE_FUSED); ignored for the other kinds. Fill with tm_heat_describe_options_init. */
typedef struct tm_heat_describe_options {
  uint32_t struct_size;
  uint32_t type;       /* TM_OPTIONS_HEAT_DESCRIBE (set by the init) */
  const void* next;    /* the next link, or NULL */
  uint32_t eigenpairs; /* smallest Laplacian eigenpairs in the heat kernel's sum, [1, 1000], default 60 */
  uint32_t times;      /* diffusion times, log-spaced in [min_time, max_time], [1, 64], default 7 */
  double min_time;     /* for the unit-area mesh, > 0, default 10^-2.2 */
  double max_time;     /* >= min_time, finite (equal to it when times = 1), default 10^0.2 */
  uint32_t quantiles;  /* area-weighted quantiles of the signature per time, [1, 64], default 10 */
  uint32_t spectrum;   /* eigenvalues kept beside the quantiles, below eigenpairs, default 20; 0 keeps
                        * none (the descriptor of format version 1) */
} tm_heat_describe_options;

/* 0.5.0: the BDLA kind's describe parameters (TM_SIGNATURE_BDLA and the BDLA part of
 * TM_SIGNATURE_FUSED), in place of tm_describe_options.seed_count and normal_angle_threshold_deg. */
typedef struct tm_bdla_describe_options {
  uint32_t struct_size;
  uint32_t type;                     /* TM_OPTIONS_BDLA_DESCRIBE (set by the init) */
  const void* next;                  /* the next link, or NULL */
  uint32_t seed_count;               /* Modified LSD seeds, [2, 64], default 4 */
  tm_geodesic_method distances;      /* the fields of the features' bands and geodesic sums:
                                      * DIJKSTRA (the default), HEAT or FAST_MARCHING */
  double normal_angle_threshold_deg; /* Eq. 5.6 protrusion noise filter, [0, 180], default 50 */
  double min_final_fraction;         /* a segment region is cut only if the final region (the body)
                                      * keeps this share of the area, [0, 1], default 0.3 */
} tm_bdla_describe_options;

/* 0.5.0: the D2 kind's describe parameters, in place of tm_describe_options.d2_*. */
typedef struct tm_d2_describe_options {
  uint32_t struct_size;
  uint32_t type;         /* TM_OPTIONS_D2_DESCRIBE (set by the init) */
  const void* next;      /* the next link, or NULL */
  uint32_t sample_pairs; /* random point pairs, [1, 1e7], default 200000 */
  uint32_t bins;         /* histogram bins over [0, 3) x mean distance, [1, 4096], default 64 */
  uint64_t seed;         /* the sampler's seed: same mesh and seed, same signature */
} tm_d2_describe_options;

/* 0.5.0: the MLSD kind's describe parameters (the shared struct has none). */
typedef struct tm_mlsd_describe_options {
  uint32_t struct_size;
  uint32_t type;              /* TM_OPTIONS_MLSD_DESCRIBE (set by the init) */
  const void* next;           /* the next link, or NULL */
  double min_branch_fraction; /* a branch shorter than this share of the sweep is dropped with its
                               * saddle, [0, 1), default 0.05; 0: the thesis's noise rule only */
  uint32_t centre_samples;    /* bases of the sampled surface centre (G_min), [1, 65536], default 24 */
  int32_t noise_filter;       /* 1 (default): the thesis's rule, two critical points one vertex apart
                               * are noise; 0: off */
} tm_mlsd_describe_options;

/* 0.5.0: the strings kind's describe parameters (TM_SIGNATURE_STRINGS and the strings part of
 * TM_SIGNATURE_FUSED), in place of tm_describe_options.strings_*. */
typedef struct tm_strings_describe_options {
  uint32_t struct_size;
  uint32_t type;              /* TM_OPTIONS_STRINGS_DESCRIBE (set by the init) */
  const void* next;           /* the next link, or NULL */
  uint32_t sdf_rays;          /* Shape Diameter Function rays per face, [1, 1024], default 30 */
  int32_t exact_integral;     /* 0 (default): integral geodesic from sampled base vertices; 1: exact */
  double cone_angle_deg;      /* SDF cone opening angle, (0, 180), default 120 */
  uint32_t base_vertices;     /* bases of the sampled integral geodesic, [1, 65536], default 128 */
  double tip_radius_factor;   /* tips are the maxima within this x sqrt(0.005 area), > 0, default 3 */
  double node_spacing_factor; /* a node every this x sqrt(0.005 area), > 0, default 0.75 */
} tm_strings_describe_options;

/* 0.5.0: the MRG kind's describe parameters, in place of tm_describe_options.mrg_*. */
typedef struct tm_mrg_describe_options {
  uint32_t struct_size;
  uint32_t type;          /* TM_OPTIONS_MRG_DESCRIBE (set by the init) */
  const void* next;       /* the next link, or NULL */
  uint32_t resolution;    /* R: 2^R mu intervals at the finest level, [1, 10], default 6 */
  uint32_t base_vertices; /* bases of the sampled integral geodesic, [1, 65536], default 128 */
} tm_mrg_describe_options;

/* 0.6.0: the TreeSha kind's describe parameters (the shared struct has none). The times are
 * log-spaced in [min_time_factor ln 10 / lambda_max, max_time_factor ln 10 / lambda_1] of the
 * unit-area mesh (TreeSha's Sec. 3.2). */
typedef struct tm_treesha_describe_options {
  uint32_t struct_size;
  uint32_t type;          /* TM_OPTIONS_TREESHA_DESCRIBE (set by the init) */
  const void* next;       /* the next link, or NULL */
  uint32_t eigenpairs;    /* smallest Laplacian eigenpairs in the ADF's sum, [2, 1000], default 60 */
  uint32_t times;         /* heat scales, [2, 64], default 10 */
  double min_time_factor; /* finite, > 0, below max_time_factor, default 0.4 */
  double max_time_factor; /* finite, above min_time_factor, default 4 */
  double persistence;     /* maxima kept: persistence above this x the scale's mean ADF, [0, 1],
                           * default 0.3 */
} tm_treesha_describe_options;

/* How two signatures are compared: the weights W1..W4 of Eq. 5.18, which must sum to 1. */
typedef struct tm_distance_options {
  uint32_t struct_size;
  double w_geodesic;   /* normalised geodesic sum */
  double w_curvature;  /* K histogram */
  double w_area;       /* A histogram */
  double w_distance;   /* H histogram */
  /* TM_SIGNATURE_MLSD only (W1..W4 are BDLA's and are ignored for the other kinds);
   * tm_mlsd_distance_options replaces both: */
  double mlsd_w_t;     /* Eq. 4.7 weight of the geodesic sum against the curvature, [0, 1], default 0.5 */
  double mlsd_w_s;     /* Eq. 4.11 weight of the saddles against the maxima, [0, 1], default 0.5 */
  /* TM_SIGNATURE_STRINGS (and FUSED's strings part); tm_strings_distance_options.alpha replaces it: */
  double strings_alpha; /* Eq. 4 penalty slope of the extended part of the shorter string, >= 0,
                         * default 0.2 */
  /* TM_SIGNATURE_MRG only: w of Hilaga's sim = w min(area) + (1 - w) min(length), [0, 1], default 0.5
   * (tm_mrg_distance_options.weight replaces it) */
  double mrg_weight;
  /* TM_SIGNATURE_FUSED only (it also uses W1..W4 and strings_alpha): the weight of the strings
   * distance added to the EMD, >= 0, default 0.4 (chosen by retrieval measurements, README;
   * tm_fused_distance_options replaces it and fused_heat_exponent) */
  double fused_strings_weight;
  /* TM_SIGNATURE_FUSED with a heat part: (EMD + fused_strings_weight x strings distance) is
   * multiplied by the heat distance to this power, >= 0, 0 leaves the heat part out, default 0.5
   * (chosen by retrieval measurements, README). Added after fused_strings_weight: a caller whose
   * struct_size ends before it gets the default. */
  double fused_heat_exponent;
  /* TM_SIGNATURE_HEAT and the heat part of TM_SIGNATURE_FUSED: the weight of the spectrum term
   * (ShapeDNA's L2 distance of lambda_i / i) added to the mean quantile difference, >= 0, 0 leaves
   * it out, default 0.008 (chosen by retrieval measurements, README). Added after
   * fused_heat_exponent: a caller whose struct_size ends before it gets the default.
   * tm_heat_distance_options.spectrum_weight replaces it. */
  double heat_spectrum_weight;
  /* 0.5.0: a chain of per-kind distance links (tm_heat_distance_options, ...), NULL for none;
   * borrowed for the call (tm_index_create: for that call). A link's fields replace the shared
   * fields of the same meaning above. The shared fields are checked first, replaced or not (so a
   * struct of garbage is refused before its next is followed); then the chain is read and refused
   * as tm_describe_options.next's is (a describe link here is refused too). A caller whose
   * struct_size ends before next (96 bytes, 0.4.0's) chains nothing. */
  const void* next;
} tm_distance_options;

/* 0.5.0: the distance links. Each is checked whatever the kinds compared; the kinds it is not for
 * ignore it. Fill with its _init. */
/* TM_SIGNATURE_HEAT and the heat part of TM_SIGNATURE_FUSED (heat_spectrum_weight). */
typedef struct tm_heat_distance_options {
  uint32_t struct_size;
  uint32_t type;          /* TM_OPTIONS_HEAT_DISTANCE (set by the init) */
  const void* next;       /* the next link, or NULL */
  double spectrum_weight; /* the spectrum term's weight, >= 0, finite, default 0.008 */
} tm_heat_distance_options;

/* TM_SIGNATURE_FUSED (fused_strings_weight, fused_heat_exponent). Its parts' own options are the
 * BDLA weights W1..W4, the strings link's alpha and the heat link's spectrum_weight. */
typedef struct tm_fused_distance_options {
  uint32_t struct_size;
  uint32_t type;         /* TM_OPTIONS_FUSED_DISTANCE (set by the init) */
  const void* next;      /* the next link, or NULL */
  double strings_weight; /* the strings distance's weight in the sum, >= 0, finite, default 0.4 */
  double heat_exponent;  /* the heat factor's power, >= 0, finite, 0 leaves it out, default 0.5 */
} tm_fused_distance_options;

/* TM_SIGNATURE_MLSD (mlsd_w_t, mlsd_w_s). */
typedef struct tm_mlsd_distance_options {
  uint32_t struct_size;
  uint32_t type;    /* TM_OPTIONS_MLSD_DISTANCE (set by the init) */
  const void* next; /* the next link, or NULL */
  double w_t;       /* Eq. 4.7 weight of the geodesic sum against the curvature, [0, 1], default 0.5 */
  double w_s;       /* Eq. 4.11 weight of the saddles against the maxima, [0, 1], default 0.5 */
} tm_mlsd_distance_options;

/* TM_SIGNATURE_STRINGS and the strings part of TM_SIGNATURE_FUSED (strings_alpha). */
typedef struct tm_strings_distance_options {
  uint32_t struct_size;
  uint32_t type;    /* TM_OPTIONS_STRINGS_DISTANCE (set by the init) */
  const void* next; /* the next link, or NULL */
  double alpha;     /* Eq. 4 penalty slope of the shorter string's extension, >= 0, finite, default 0.2 */
} tm_strings_distance_options;

/* TM_SIGNATURE_MRG (mrg_weight). */
typedef struct tm_mrg_distance_options {
  uint32_t struct_size;
  uint32_t type;    /* TM_OPTIONS_MRG_DISTANCE (set by the init) */
  const void* next; /* the next link, or NULL */
  double weight;    /* w of sim = w min(area) + (1 - w) min(length), [0, 1], default 0.5 */
} tm_mrg_distance_options;

/* 0.6.0: TM_SIGNATURE_TREESHA: the widths of the graph kernel's Gaussians. */
typedef struct tm_treesha_distance_options {
  uint32_t struct_size;
  uint32_t type;       /* TM_OPTIONS_TREESHA_DISTANCE (set by the init) */
  const void* next;    /* the next link, or NULL */
  double sigma_degree; /* node degrees, finite, > 0, default 3 */
  double sigma_area;   /* basin area shares, finite, > 0, default 0.0256 */
  double sigma_edge;   /* edge weights (scales spanned), finite, > 0, default 3 */
} tm_treesha_distance_options;

TM_API tm_status tm_describe_options_init(tm_describe_options* options, size_t struct_size) TM_NOEXCEPT;
/* 0.4.0: the library's heat describe parameters and type = TM_OPTIONS_HEAT_DESCRIBE, next = NULL. */
TM_API tm_status tm_heat_describe_options_init(tm_heat_describe_options* options, size_t struct_size) TM_NOEXCEPT;
TM_API tm_status tm_distance_options_init(tm_distance_options* options, size_t struct_size) TM_NOEXCEPT;
/* 0.5.0: each link's library defaults (those of the shared fields it replaces), its type, next = NULL. */
TM_API tm_status tm_bdla_describe_options_init(tm_bdla_describe_options* options, size_t struct_size) TM_NOEXCEPT;
TM_API tm_status tm_d2_describe_options_init(tm_d2_describe_options* options, size_t struct_size) TM_NOEXCEPT;
TM_API tm_status tm_mlsd_describe_options_init(tm_mlsd_describe_options* options, size_t struct_size) TM_NOEXCEPT;
TM_API tm_status tm_strings_describe_options_init(tm_strings_describe_options* options,
                                                  size_t struct_size) TM_NOEXCEPT;
TM_API tm_status tm_mrg_describe_options_init(tm_mrg_describe_options* options, size_t struct_size) TM_NOEXCEPT;
TM_API tm_status tm_heat_distance_options_init(tm_heat_distance_options* options, size_t struct_size) TM_NOEXCEPT;
TM_API tm_status tm_fused_distance_options_init(tm_fused_distance_options* options, size_t struct_size) TM_NOEXCEPT;
TM_API tm_status tm_mlsd_distance_options_init(tm_mlsd_distance_options* options, size_t struct_size) TM_NOEXCEPT;
TM_API tm_status tm_strings_distance_options_init(tm_strings_distance_options* options,
                                                  size_t struct_size) TM_NOEXCEPT;
TM_API tm_status tm_mrg_distance_options_init(tm_mrg_distance_options* options, size_t struct_size) TM_NOEXCEPT;
/* 0.6.0: the TreeSha links' library defaults, their types, next = NULL. */
TM_API tm_status tm_treesha_describe_options_init(tm_treesha_describe_options* options,
                                                  size_t struct_size) TM_NOEXCEPT;
TM_API tm_status tm_treesha_distance_options_init(tm_treesha_distance_options* options,
                                                  size_t struct_size) TM_NOEXCEPT;

/* Describe a mesh. Deterministic: the same mesh and options give a byte-identical signature. */
TM_API tm_status tm_signature_compute(tm_context* context, const tm_mesh* mesh, const tm_describe_options* options,
                                      tm_signature** out_signature) TM_NOEXCEPT;
TM_API void tm_signature_destroy(tm_signature* signature) TM_NOEXCEPT;

/* EMD between two signatures (a metric). options may be NULL. */
TM_API tm_status tm_signature_distance(tm_context* context, const tm_signature* a, const tm_signature* b,
                                       const tm_distance_options* options, double* out_distance) TM_NOEXCEPT;

/* One entry of a correspondence: mass moved from feature `from` of a to feature `to` of b. */
typedef struct tm_flow {
  uint32_t from;
  uint32_t to;
  double mass;
  double cost; /* ground distance between the two features */
} tm_flow;

/* The distance and the flow that realises it, largest masses first. out may be NULL with
 * capacity 0 to ask for the count; *out_count is always set to the number of entries.
 * MLSD: one entry per matched pair of points (maxima pairs, then saddle pairs), mass = the
 * pair's share of the similarity (W_s or 1 - W_s over the larger set's size), cost = Eq. 4.7.
 * STRINGS: one entry per assigned pair of strings (from, to: string indices), mass = 1 / the
 * larger string count, cost = Eq. 3; the padded assignments of Eq. 5 are not listed, so when the
 * counts differ the masses sum to less than 1.
 * MRG: one entry per matched pair of finest-level Reeb graph nodes (from/to as in
 * tm_signature_get_features), mass = the pair's part of the similarity SIM, cost = the weighted
 * difference of their area and length shares; coarser levels' pairs are not listed.
 * D2 has no correspondence: TM_ERROR_INVALID_ARGUMENT. */
TM_API tm_status tm_signature_match(tm_context* context, const tm_signature* a, const tm_signature* b,
                                    const tm_distance_options* options, tm_flow* out, size_t capacity,
                                    size_t* out_count, double* out_distance) TM_NOEXCEPT;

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

/* BDLA: one entry per topological point and ring. MLSD: one per topological point, in the
 * order maxima then saddles: kind TM_FEATURE_POINT, vertex and position of the point, region =
 * 0 for a local maximum point (the LSD's source or a maximum) and 1 for a saddle, weight = 1 /
 * count, geodesic_sum = its G_norm (Eq. 4.2). STRINGS: one per string, in string order (tips of
 * decreasing integral geodesic): kind TM_FEATURE_POINT, vertex and position of its protrusion tip,
 * region = its node count, weight = 1 / count, geodesic_sum = the tip's normalised integral
 * geodesic. MRG: one per node of the finest resolution, in the order of their mu interval: kind
 * TM_FEATURE_POINT, vertex = UINT32_MAX (a node is a region, not a vertex), region = its mu
 * interval, position = the region's area-weighted centroid, weight = its share of the area,
 * geodesic_sum = the middle of its mu extent. D2: no features (count 0). */
TM_API tm_status tm_signature_get_kind(tm_context* context, const tm_signature* signature, tm_signature_kind* out_kind) TM_NOEXCEPT;
TM_API tm_status tm_signature_feature_count(tm_context* context, const tm_signature* signature, size_t* out_count) TM_NOEXCEPT;
TM_API tm_status tm_signature_get_features(tm_context* context, const tm_signature* signature, tm_feature* out,
                                           size_t capacity) TM_NOEXCEPT;
/* The region of every vertex of the described mesh (capacity >= vertex count). Only for a
 * BDLA signature computed in this process: a deserialised one, D2, MLSD and STRINGS have no regions
 * (TM_ERROR_INVALID_ARGUMENT). */
TM_API tm_status tm_signature_get_vertex_regions(tm_context* context, const tm_signature* signature, uint32_t* out,
                                                 size_t capacity) TM_NOEXCEPT;
/* 0.4.0: the values tm_signature_get_vertex_regions writes (the described mesh's vertex count);
 * 0 for a signature without regions. */
TM_API tm_status tm_signature_vertex_region_count(tm_context* context, const tm_signature* signature,
                                                  size_t* out_count) TM_NOEXCEPT;

/* Serialised form: self-describing, versioned, checksummed, little-endian. *out_size is the bytes
 * needed; out = NULL with capacity 0 (a size query) and a short buffer compute it without encoding. */
TM_API tm_status tm_signature_serialize(tm_context* context, const tm_signature* signature, void* out, size_t capacity,
                                        size_t* out_size) TM_NOEXCEPT;
TM_API tm_status tm_signature_deserialize(tm_context* context, const void* data, size_t size,
                                          tm_signature** out_signature) TM_NOEXCEPT;
/* Written to a temporary file, flushed and renamed over path: a failure never leaves half a file. */
TM_API tm_status tm_signature_save(tm_context* context, const tm_signature* signature, const char* path) TM_NOEXCEPT;
TM_API tm_status tm_signature_load(tm_context* context, const char* path, tm_signature** out_signature) TM_NOEXCEPT;

/* ---------------------------------------------------------------------------------------------- */
/* Batch description on several threads                                                           */

typedef struct tm_batch_options {
  uint32_t struct_size;
  uint32_t num_threads;     /* 0 or 1: the calling thread only (default 0); at most 256 */
  tm_progress_fn progress;  /* called on the calling thread after each mesh; nonzero cancels */
  void* progress_user_data;
} tm_batch_options;

TM_API tm_status tm_batch_options_init(tm_batch_options* options, size_t struct_size) TM_NOEXCEPT;
/* Describes count meshes into out_signatures[0..count) (each as tm_signature_compute would; the
 * describe options' own progress callback, if any, is not called). The context's log lines of
 * every mesh reach the log callback on the calling thread, in mesh order, before the call returns. All or nothing: on the first
 * error, or TM_ERROR_CANCELLED, every signature made is freed, out_signatures are all NULL, and the
 * status and message are those of the first failure (with the mesh's position). */
TM_API tm_status tm_signature_compute_batch(tm_context* context, const tm_mesh* const* meshes, size_t count,
                                            const tm_describe_options* describe, const tm_batch_options* batch,
                                            tm_signature** out_signatures) TM_NOEXCEPT;

/* ---------------------------------------------------------------------------------------------- */
/* Capabilities: what this build of the library has                                               */

/* Bit k (1 << k) of a kind mask stands for tm_signature_kind k. */
typedef struct tm_capabilities_info {
  uint32_t struct_size;
  uint32_t version;                  /* TOPOMATCH_VERSION of the library, as tm_version() */
  uint64_t signature_kinds;          /* kinds this build describes, compares, saves and loads */
  uint64_t metric_kinds;             /* those whose distance is a metric (triangle inequality) */
  uint64_t indexable_kinds;          /* those a tm_index holds */
  uint32_t signature_format_version; /* the newest saved-signature format version it reads */
  uint32_t index_format_version;     /* the newest saved-index format version it reads and writes */
  int32_t with_flann;                /* 1: built with FLANN (the index's prefilter may be its kd-tree) */
  int32_t with_assimp;               /* 1: built with Assimp (TM_FORMAT_ASSIMP loads glTF, FBX, ...) */
  uint64_t options_types;            /* 0.5.0: bit t (1 << t) set for each tm_options_type it reads */
} tm_capabilities_info;

/* Fills out (set out->struct_size first; the struct_size rule of Conventions). Takes no context:
 * a failure's message is tm_context_last_error(NULL). */
TM_API tm_status tm_capabilities(tm_capabilities_info* out) TM_NOEXCEPT;

/* One signature kind as this build has it. */
typedef struct tm_signature_kind_info {
  uint32_t struct_size;
  tm_signature_kind kind;
  const char* name;              /* "bdla", "d2", "mlsd", "strings", "mrg", "fused", "heat" (static) */
  int32_t is_metric;             /* 1: its distance is a metric */
  int32_t indexable;             /* 1: a tm_index holds it */
  int32_t has_features;          /* 1: tm_signature_get_features lists entries */
  int32_t has_correspondence;    /* 1: tm_signature_match gives a flow */
  uint32_t format_version;       /* the saved-form format version written with the default options */
  uint32_t format_versions_read; /* bit v (1 << v) set: saved forms of format version v load */
} tm_signature_kind_info;

/* TM_ERROR_INVALID_ARGUMENT for a kind this build does not have (tm_capabilities lists them);
 * takes no context: the message is tm_context_last_error(NULL). */
TM_API tm_status tm_signature_kind_get_info(tm_signature_kind kind, tm_signature_kind_info* out) TM_NOEXCEPT;

/* ---------------------------------------------------------------------------------------------- */
/* Metric index (thesis Sec. 7.2): exact k-nearest and range search over one metric kind           */
/*
 * An index holds signatures of one kind whose distance is a metric (tm_signature_kind_info's
 * indexable: HEAT, the default, BDLA and D2), so a vantage-point tree prunes by the triangle
 * inequality, and a per-kind lower bound (BDLA: the weighted-centroid bound; HEAT and D2: sums of
 * groups of values) skips most other evaluations. Results are exactly those of a brute-force
 * scan: same ids, same distances (bit for bit what tm_signature_distance(query, entry) returns with
 * the index's distance options), ties by id. A signature or query of another kind is refused
 * (TM_ERROR_INVALID_ARGUMENT), and so is an index of a kind that is not a metric.
 *
 * Thread safety: queries (knn, range, query_mesh, size, contains, get_label, save, serialize) may
 * run from many threads at once on one index; add, add_batch, remove and rebuild take a writer
 * lock and may run concurrently with them (they wait). The index starts threads only in
 * tm_index_add_batch with num_threads > 1; with 0 or 1 everything, progress included, runs on the
 * calling thread. */

typedef struct tm_index_s tm_index;

typedef struct tm_index_options {
  uint32_t struct_size;
  /* The ground distance, fixed for the index's life; NULL (the default): the library's defaults.
   * Borrowed for tm_index_create only. A pointer, not a member, so that tm_distance_options can
   * grow without moving the fields below. */
  const tm_distance_options* distance;
  uint32_t leaf_size;           /* entries per tree leaf, [1, 4096], default 16 */
  uint32_t num_threads;         /* threads for tm_index_add_batch's tree build; 0 or 1: none, default 0 */
  uint64_t seed;                /* vantage-point sampling, default 1: same input, same index */
  /* Progress of every later tm_index_add_batch on this index: unlike the rest of this struct's
   * pointers, the index keeps the function pointer and progress_user_data (copied, not the struct)
   * until tm_index_destroy, so user_data must stay valid that long. Called only on the thread
   * calling tm_index_add_batch, with stage "index build": at 0, about every 0.1 s while the tree
   * is built (from inside the build with num_threads 0 or 1, which starts no thread; polled while
   * the build threads work with more) and at 1; nonzero cancels at any of them, the last included
   * (the index is then as before the call). */
  tm_progress_fn progress;
  void* progress_user_data;
  /* 0.3.0: the kind every entry and query is; default TM_SIGNATURE_HEAT (tm_index_options_init).
   * A caller of an older layout (struct_size 48) gets TM_SIGNATURE_BDLA, what its index held. */
  tm_signature_kind kind;
  /* 0.5.0. reserved_0: the 4 bytes 0.3.0 and 0.4.0 left as padding, never read (set 0).
   * refine_factor: for a kind served by filter-and-refine (TM_SIGNATURE_FUSED, whose distance is
   * not a metric): a k-nearest query re-ranks refine_factor x k candidates of its filter kind
   * (heat) by its own distance, [1, 1000], default 10 (0 also means 10); ignored for the exact
   * kinds. Such an index is not exact: tm_index_info.exact is 0 and tm_index_range is refused. */
  uint32_t reserved_0;
  uint32_t refine_factor;
} tm_index_options;

typedef struct tm_index_hit {
  uint64_t id;
  double distance;
} tm_index_hit;

/* What one query cost: exact EMD evaluations against the live entries searched. */
typedef struct tm_index_query_stats {
  uint32_t struct_size;
  uint64_t entries;
  uint64_t exact_evaluations;
  uint64_t lower_bounds;      /* centroid bounds computed */
  uint64_t nodes_visited;
  uint64_t refined;           /* 0.5.0: filter-and-refine candidates re-ranked by the kind's own distance */
} tm_index_query_stats;

TM_API tm_status tm_index_options_init(tm_index_options* options, size_t struct_size) TM_NOEXCEPT;
TM_API tm_status tm_index_create(tm_context* context, const tm_index_options* options, tm_index** out_index) TM_NOEXCEPT;
TM_API void tm_index_destroy(tm_index* index) TM_NOEXCEPT;

/* Adds a copy of a BDLA signature under a user id (TM_ERROR_INVALID_ARGUMENT if the id is present). */
TM_API tm_status tm_index_add(tm_context* context, tm_index* index, uint64_t id, const tm_signature* signature) TM_NOEXCEPT;
/* Adds count signatures and rebuilds the tree once, with the options' threads and progress (the
 * callback the index kept from tm_index_create; see tm_index_options.progress).
 * All or nothing: on any error, or TM_ERROR_CANCELLED, the index is as before. */
TM_API tm_status tm_index_add_batch(tm_context* context, tm_index* index, const uint64_t* ids,
                                    const tm_signature* const* signatures, size_t count) TM_NOEXCEPT;
/* TM_ERROR_OUT_OF_RANGE if the id is not present. */
TM_API tm_status tm_index_remove(tm_context* context, tm_index* index, uint64_t id) TM_NOEXCEPT;
/* Drops removed entries and rebalances (also done automatically when the tree degrades). */
TM_API tm_status tm_index_rebuild(tm_context* context, tm_index* index) TM_NOEXCEPT;
TM_API tm_status tm_index_size(tm_context* context, const tm_index* index, size_t* out_size) TM_NOEXCEPT;

/* What an index holds and costs. Set struct_size before the call. */
typedef struct tm_index_info {
  uint32_t struct_size;
  uint64_t entries;          /* live entries */
  uint64_t tree_depth;
  uint64_t signature_bytes;  /* the packed signatures */
  uint64_t index_bytes;      /* everything else: ids, centroid codes, tree, id table, labels, prefilter */
  uint32_t leaf_size;
  int32_t uses_flann;        /* the centroid prefilter is FLANN's kd-tree (1) or a scan (0) */
  tm_signature_kind kind;    /* 0.3.0: the kind of every entry */
  uint32_t reserved_0;       /* 0.5.0: written 0 (0.3.0's and 0.4.0's padding) */
  int32_t exact;             /* 0.5.0: 1 when queries equal a brute-force scan; 0 for filter-and-refine */
  uint32_t refine_factor;    /* 0.5.0: the filter-and-refine factor (tm_index_options); 0 when exact */
} tm_index_info;
/* info->struct_size bytes at most are written (any size from the first release's on). */
TM_API tm_status tm_index_get_info(tm_context* context, const tm_index* index, tm_index_info* info) TM_NOEXCEPT;
/* The index's distance options, every kind's (the shared fields, and from 0.5.0 each distance link
 * chained from out->next: those links are written too, so they must be writable, and are refused
 * as an input chain would be). Set out->struct_size first (tm_distance_options_init does); at most
 * that many bytes are written; out's next and its links' type and next are kept. */
TM_API tm_status tm_index_get_distance_options(tm_context* context, const tm_index* index, tm_distance_options* out) TM_NOEXCEPT;
/* Recomputes every distance the index's tree stores from its signatures and fails with
 * TM_ERROR_CORRUPT_DATA, naming the first that disagrees. The saved form's checksum catches
 * corruption, not a file rewritten with a fresh checksum: an index from an untrusted source whose
 * tree ranges were altered loads and then answers wrongly, unless verified. Costs about
 * entries x tree depth EMDs, on the index's num_threads threads. */
TM_API tm_status tm_index_verify(tm_context* context, const tm_index* index) TM_NOEXCEPT;
TM_API tm_status tm_index_contains(tm_context* context, const tm_index* index, uint64_t id, int32_t* out_contains) TM_NOEXCEPT;
/* The live ids, ascending: out may be NULL with capacity 0 to ask for the count (*out_count). */
TM_API tm_status tm_index_ids(tm_context* context, const tm_index* index, uint64_t* out, size_t capacity,
                              size_t* out_count) TM_NOEXCEPT;

/* An optional label per entry (a path, an asset name), saved with the index. get_label writes a
 * NUL-terminated string; *out_size is the bytes needed including the NUL. */
TM_API tm_status tm_index_set_label(tm_context* context, tm_index* index, uint64_t id, const char* label) TM_NOEXCEPT;
TM_API tm_status tm_index_get_label(tm_context* context, const tm_index* index, uint64_t id, char* out,
                                    size_t capacity, size_t* out_size) TM_NOEXCEPT;

/* The k nearest entries, nearest first, into out (capacity >= min(k, size)); *out_count =
 * min(k, size). out = NULL with capacity 0: only *out_count, without searching (stats, if given,
 * are zeros); a capacity below min(k, size) likewise, with TM_ERROR_BUFFER_TOO_SMALL. stats may be
 * NULL (else set its struct_size). */
TM_API tm_status tm_index_knn(tm_context* context, const tm_index* index, const tm_signature* query, size_t k,
                              tm_index_hit* out, size_t capacity, size_t* out_count, tm_index_query_stats* stats) TM_NOEXCEPT;
/* Every entry within radius, nearest first (the array convention of Conventions; a size query runs
 * the search). */
TM_API tm_status tm_index_range(tm_context* context, const tm_index* index, const tm_signature* query, double radius,
                                tm_index_hit* out, size_t capacity, size_t* out_count, tm_index_query_stats* stats) TM_NOEXCEPT;
/* Describes the mesh (options may be NULL: the index's kind with its defaults), then tm_index_knn.
 * A size query or a capacity below min(k, size) is answered as tm_index_knn's, before describing. */
TM_API tm_status tm_index_query_mesh(tm_context* context, const tm_index* index, const tm_mesh* mesh,
                                     const tm_describe_options* describe, size_t k, tm_index_hit* out,
                                     size_t capacity, size_t* out_count, tm_index_query_stats* stats) TM_NOEXCEPT;

/* Saved form: magic, version, byte order, kind, distance parameters, counts, CRC-32C. save writes
 * a temporary file, syncs it and renames it over path. load rejects corrupt, truncated or
 * incompatible data with a status. serialize: *out_size is the bytes needed; a size query (out =
 * NULL, capacity 0) and a short buffer compute it from the counts, without encoding. */
TM_API tm_status tm_index_serialize(tm_context* context, const tm_index* index, void* out, size_t capacity,
                                    size_t* out_size) TM_NOEXCEPT;
TM_API tm_status tm_index_deserialize(tm_context* context, const void* data, size_t size, tm_index** out_index) TM_NOEXCEPT;
TM_API tm_status tm_index_save(tm_context* context, const tm_index* index, const char* path) TM_NOEXCEPT;
TM_API tm_status tm_index_load(tm_context* context, const char* path, tm_index** out_index) TM_NOEXCEPT;

#ifdef __cplusplus
}
#endif

#endif /* TOPOMATCH_H */
