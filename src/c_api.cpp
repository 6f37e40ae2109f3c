// The C ABI: the only file that defines tm_* functions. Each entry point validates its arguments
// and runs its body inside TM_TRY / TM_CATCH, which turns every exception into a tm_status and a
// per-thread message on the context, so nothing escapes into the host (embree's RTC_CATCH_*).
#include "topomatch.h"

#include "core/error.h"
#include "core/file_io.h"
#include "geodesic/dijkstra.h"
#include "geodesic/farthest_pair.h"
#include "geodesic/fast_marching.h"
#include "geodesic/heat_method.h"
#include "geodesic/integral_geodesic.h"
#include "geodesic/surface_centre.h"
#include "geometry/measures.h"
#include "index/index_io.h"
#include "index/signature_index.h"
#include "io/mesh_io.h"
#include "kinds/kind_table.h"
#include "kinds/signature_distance.h"
#include "mesh/repair.h"
#include "mesh/topology.h"
#include "kinds/describe.h"
#include "kinds/signature_io.h"
#include "synth/articulated.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdarg>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <new>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

namespace tp = topomatch;

static_assert(TM_ERROR_INVALID_ARGUMENT == static_cast<int>(tp::ErrorCode::kInvalidArgument), "status");
static_assert(TM_ERROR_OUT_OF_MEMORY == static_cast<int>(tp::ErrorCode::kOutOfMemory), "status");
static_assert(TM_ERROR_IO == static_cast<int>(tp::ErrorCode::kIo), "status");
static_assert(TM_ERROR_UNKNOWN_FORMAT == static_cast<int>(tp::ErrorCode::kUnknownFormat), "status");
static_assert(TM_ERROR_MALFORMED == static_cast<int>(tp::ErrorCode::kMalformed), "status");
static_assert(TM_ERROR_TRUNCATED == static_cast<int>(tp::ErrorCode::kTruncated), "status");
static_assert(TM_ERROR_OUT_OF_RANGE == static_cast<int>(tp::ErrorCode::kOutOfRange), "status");
static_assert(TM_ERROR_NON_FINITE == static_cast<int>(tp::ErrorCode::kNonFinite), "status");
static_assert(TM_ERROR_EMPTY_MESH == static_cast<int>(tp::ErrorCode::kEmptyMesh), "status");
static_assert(TM_ERROR_LIMIT_EXCEEDED == static_cast<int>(tp::ErrorCode::kLimitExceeded), "status");
static_assert(TM_ERROR_INVALID_MESH == static_cast<int>(tp::ErrorCode::kInvalidMesh), "status");
static_assert(TM_ERROR_BUFFER_TOO_SMALL == static_cast<int>(tp::ErrorCode::kBufferTooSmall), "status");
static_assert(TM_ERROR_CANCELLED == static_cast<int>(tp::ErrorCode::kCancelled), "status");
static_assert(TM_ERROR_VERSION_MISMATCH == static_cast<int>(tp::ErrorCode::kVersionMismatch), "status");
static_assert(TM_ERROR_CORRUPT_DATA == static_cast<int>(tp::ErrorCode::kCorruptData), "status");
static_assert(TM_ERROR_INTERNAL == static_cast<int>(tp::ErrorCode::kInternal), "status");
static_assert(TM_FORMAT_OBJ == static_cast<int>(tp::MeshFormat::kObj) &&
                  TM_FORMAT_OFF == static_cast<int>(tp::MeshFormat::kOff) &&
                  TM_FORMAT_PLY == static_cast<int>(tp::MeshFormat::kPly) &&
                  TM_FORMAT_STL == static_cast<int>(tp::MeshFormat::kStl) &&
                  TM_FORMAT_AUTO == static_cast<int>(tp::MeshFormat::kAuto) &&
                  TM_FORMAT_ASSIMP == static_cast<int>(tp::MeshFormat::kAssimp),
              "format values");

namespace {

// The error path allocates nothing and takes no lock: each thread keeps, in fixed buffers, the last
// message of each of the last kErrorSlots contexts it used (a context is known by an id never
// reused, so a new context at a freed one's address starts empty), and the message of its last
// failed call without a context. Longer messages are cut to kMessageBytes - 1 bytes.
constexpr size_t kMessageBytes = 1024;
constexpr size_t kErrorSlots = 8;

struct ErrorSlot {
  uint64_t context;  // 0: free
  uint64_t used;     // the thread's clock at its last use
  char message[kMessageBytes];
};

struct ThreadErrors {
  ErrorSlot slots[kErrorSlots];
  uint64_t clock;
  char no_context[kMessageBytes];
};

thread_local ThreadErrors t_errors;  // trivial, so zero-initialised without a constructor or guard
std::atomic<uint64_t> g_next_context_id{1};

ErrorSlot* find_slot(uint64_t context) noexcept {
  for (ErrorSlot& s : t_errors.slots)
    if (s.context == context) return &s;
  return nullptr;
}

// The calling thread's slot for a context, taking the least recently used one if it has none.
ErrorSlot& claim_slot(uint64_t context) noexcept {
  ErrorSlot* slot = find_slot(context);
  if (!slot) {
    slot = &t_errors.slots[0];
    for (ErrorSlot& s : t_errors.slots)
      if (s.used < slot->used) slot = &s;
    slot->context = context;
    slot->message[0] = '\0';
  }
  slot->used = ++t_errors.clock;
  return *slot;
}

// A log line held back on a batch's worker thread, to be passed to the host on the calling thread.
struct HeldLog {
  int32_t level;
  std::string message;
};

// Set on a thread while it describes one mesh of a batch: the context's log lines go here instead of
// to the host, which hears them on the calling thread, in mesh order (the header's thread contract).
thread_local std::vector<HeldLog>* t_held_log = nullptr;

}  // namespace

struct tm_context_s {
  tm_context_options options;
  const uint64_t id = g_next_context_id.fetch_add(1, std::memory_order_relaxed);

  void clear_error() const noexcept {
    if (ErrorSlot* s = find_slot(id)) s->message[0] = '\0';
  }
  bool logs(int32_t level) const noexcept { return options.log_callback && level <= options.log_level; }
  void log(int32_t level, const char* message) const noexcept {
    if (!logs(level)) return;
    if (t_held_log) {
      try {
        t_held_log->push_back({level, message});
      } catch (...) {  // out of memory: the line is lost, the call goes on
      }
      return;
    }
    options.log_callback(options.log_user_data, level, message);
  }
};

struct tm_signature_s {
  tp::Signature signature;
  std::vector<uint32_t> region_of_vertex;  // empty when deserialised
};

struct tm_mesh_s {
  tp::SurfaceMesh mesh;
  tp::RepairReport report;
  uint32_t polygons_triangulated = 0;
  tp::MeshTopology topology;
  tp::BoundingBox box;
  double area = 0;
};

namespace {

void clear_no_context_error() noexcept {
  t_errors.no_context[0] = '\0';
}

// Sets the calling thread's message for ctx (NULL: its context-less one, which tm_context_last_error
// (NULL) returns for the *_init functions and tm_context_create) from a printf format, logs it, and
// returns status. Allocates nothing, so it is safe in a handler of std::bad_alloc.
__attribute__((format(printf, 3, 4))) tm_status report(const tm_context* ctx, tm_status status, const char* format,
                                                       ...) noexcept {
  char* message = ctx ? claim_slot(ctx->id).message : t_errors.no_context;
  va_list args;
  va_start(args, format);
  std::vsnprintf(message, kMessageBytes, format, args);
  va_end(args);
  if (ctx && ctx->logs(TM_LOG_ERROR)) {
    char line[kMessageBytes + 40];
    std::snprintf(line, sizeof line, "%s: %s", tm_status_string(status), message);
    ctx->log(TM_LOG_ERROR, line);
  }
  return status;
}

#define TM_TRY try {
#define TM_CATCH(ctx)                                                                 \
  }                                                                                   \
  catch (const tp::Error& e) {                                                        \
    return report(ctx, static_cast<tm_status>(e.code()), "%s", e.what());             \
  }                                                                                   \
  catch (const std::bad_alloc&) {                                                     \
    return report(ctx, TM_ERROR_OUT_OF_MEMORY, "out of memory");                      \
  }                                                                                   \
  catch (const std::length_error& e) {                                                \
    return report(ctx, TM_ERROR_OUT_OF_MEMORY, "allocation too large: %s", e.what()); \
  }                                                                                   \
  catch (const std::exception& e) {                                                   \
    return report(ctx, TM_ERROR_INTERNAL, "internal error: %s", e.what());            \
  }                                                                                   \
  catch (...) {                                                                       \
    return report(ctx, TM_ERROR_INTERNAL, "internal error: unknown exception");       \
  }

#define TM_REQUIRE(ctx, cond, ...)                                           \
  do {                                                                       \
    if (!(cond)) return report(ctx, TM_ERROR_INVALID_ARGUMENT, __VA_ARGS__); \
  } while (0)

// ---------------------------------------------------------------------------------------------
// Frozen struct layouts (STYLE.md, "Struct layouts that stay frozen")
//
// Per struct, the end (offset + size of its last field) of every layout a released header had,
// oldest first, as literals taken from the headers of git history (x86-64 / LP64). Not sizeof:
// sizeof moves when a field lands in an old layout's tail padding (heat_eigenpairs sits at
// 108..112, inside the 112 bytes of the layout before it), so a caller's layout is the newest
// whose end fits in its struct_size, and only that layout's whole fields are read or written;
// the fields after it keep the library's defaults, and the caller's tail padding is never read.
//
// Appending a field to a struct in the header: add the new end under the current version in the
// struct's block (and its static_assert). The checks after each block fail to compile until the
// list ends at the header's last field, and refuse a layout that ends inside the previous one's
// padding (a host of that older layout could not be told apart from one of the new).
template <class T>
struct Layouts;

#define TM_FIELD_END(T, field) (offsetof(T, field) + sizeof(static_cast<T*>(nullptr)->field))

constexpr size_t round_up(size_t n, size_t a) {
  return (n + a - 1) / a * a;
}

template <class T, size_t N>
constexpr bool layouts_are_sound(const size_t (&ends)[N]) {
  for (size_t i = 0; i + 1 < N; ++i)
    if (ends[i + 1] <= round_up(ends[i], alignof(T))) return false;
  return ends[0] > sizeof(uint32_t) && round_up(ends[N - 1], alignof(T)) == sizeof(T);
}

// tm_context_options
template <>
struct Layouts<tm_context_options> {
  static constexpr size_t ends[] = {
      24,  // 0.1.0 .. 0.3.0: log_user_data
  };
};
static_assert(Layouts<tm_context_options>::ends[0] == TM_FIELD_END(tm_context_options, log_user_data), "layout");

// tm_mesh_options
template <>
struct Layouts<tm_mesh_options> {
  static constexpr size_t ends[] = {
      56,  // 0.1.0 (32c77e1): max_faces
      64,  // 0.1.0 (43e79fd) .. 0.3.0: max_memory_bytes
  };
};
static_assert(Layouts<tm_mesh_options>::ends[0] == TM_FIELD_END(tm_mesh_options, max_faces), "layout");
static_assert(Layouts<tm_mesh_options>::ends[1] == TM_FIELD_END(tm_mesh_options, max_memory_bytes), "layout");

// tm_mesh_view
template <>
struct Layouts<tm_mesh_view> {
  static constexpr size_t ends[] = {
      56,  // 0.1.0 .. 0.3.0: index_count
  };
};
static_assert(Layouts<tm_mesh_view>::ends[0] == TM_FIELD_END(tm_mesh_view, index_count), "layout");

// tm_mesh_info (written)
template <>
struct Layouts<tm_mesh_info> {
  static constexpr size_t ends[] = {
      168,  // 0.1.0 .. 0.3.0: orientable
  };
};
static_assert(Layouts<tm_mesh_info>::ends[0] == TM_FIELD_END(tm_mesh_info, orientable), "layout");

// tm_centre_result (written)
template <>
struct Layouts<tm_centre_result> {
  static constexpr size_t ends[] = {
      20,  // 0.1.0 (7cb2c35) .. 0.3.0: evaluations (sizeof 24)
  };
};
static_assert(Layouts<tm_centre_result>::ends[0] == TM_FIELD_END(tm_centre_result, evaluations), "layout");

// tm_creature_options
template <>
struct Layouts<tm_creature_options> {
  static constexpr size_t ends[] = {
      48,  // 0.1.0 (7cb2c35) .. 0.3.0: noise
  };
};
static_assert(Layouts<tm_creature_options>::ends[0] == TM_FIELD_END(tm_creature_options, noise), "layout");

// tm_describe_options
template <>
struct Layouts<tm_describe_options> {
  static constexpr size_t ends[] = {
      24,   // 0.1.0 (b642360): normal_angle_threshold_deg
      80,   // 0.1.0 (43e79fd), 0.2.0 (80a7be7): progress_user_data
      100,  // 0.1.0 (6f998b7), 0.2.0: strings_base_vertices (sizeof 104)
      108,  // 0.2.0 (061ace3): mrg_base_vertices (sizeof 112)
      116,  // 0.2.0 (c93ea58) .. 0.3.0: heat_spectrum (sizeof 120)
      128,  // 0.4.0: next
      132,  // 0.5.0: proxy_vertices (sizeof 136)
  };
};
static_assert(Layouts<tm_describe_options>::ends[0] == TM_FIELD_END(tm_describe_options, normal_angle_threshold_deg),
              "layout");
static_assert(Layouts<tm_describe_options>::ends[1] == TM_FIELD_END(tm_describe_options, progress_user_data), "layout");
static_assert(Layouts<tm_describe_options>::ends[2] == TM_FIELD_END(tm_describe_options, strings_base_vertices),
              "layout");
static_assert(Layouts<tm_describe_options>::ends[3] == TM_FIELD_END(tm_describe_options, mrg_base_vertices), "layout");
static_assert(Layouts<tm_describe_options>::ends[4] == TM_FIELD_END(tm_describe_options, heat_spectrum), "layout");
static_assert(Layouts<tm_describe_options>::ends[5] == TM_FIELD_END(tm_describe_options, next), "layout");
static_assert(Layouts<tm_describe_options>::ends[6] == TM_FIELD_END(tm_describe_options, proxy_vertices), "layout");

// tm_heat_describe_options (a link chained from tm_describe_options.next)
template <>
struct Layouts<tm_heat_describe_options> {
  static constexpr size_t ends[] = {
      48,  // 0.4.0: spectrum
  };
};
static_assert(Layouts<tm_heat_describe_options>::ends[0] == TM_FIELD_END(tm_heat_describe_options, spectrum), "layout");

// The links of 0.5.0, chained from tm_describe_options.next and tm_distance_options.next.
template <>
struct Layouts<tm_bdla_describe_options> {
  static constexpr size_t ends[] = {
      40,  // 0.5.0: min_final_fraction
  };
};
static_assert(Layouts<tm_bdla_describe_options>::ends[0] == TM_FIELD_END(tm_bdla_describe_options, min_final_fraction),
              "layout");
template <>
struct Layouts<tm_d2_describe_options> {
  static constexpr size_t ends[] = {
      32,  // 0.5.0: seed
  };
};
static_assert(Layouts<tm_d2_describe_options>::ends[0] == TM_FIELD_END(tm_d2_describe_options, seed), "layout");
template <>
struct Layouts<tm_mlsd_describe_options> {
  static constexpr size_t ends[] = {
      32,  // 0.5.0: noise_filter
  };
};
static_assert(Layouts<tm_mlsd_describe_options>::ends[0] == TM_FIELD_END(tm_mlsd_describe_options, noise_filter),
              "layout");
template <>
struct Layouts<tm_strings_describe_options> {
  static constexpr size_t ends[] = {
      56,  // 0.5.0: node_spacing_factor
  };
};
static_assert(Layouts<tm_strings_describe_options>::ends[0] ==
                  TM_FIELD_END(tm_strings_describe_options, node_spacing_factor),
              "layout");
template <>
struct Layouts<tm_mrg_describe_options> {
  static constexpr size_t ends[] = {
      24,  // 0.5.0: base_vertices
  };
};
static_assert(Layouts<tm_mrg_describe_options>::ends[0] == TM_FIELD_END(tm_mrg_describe_options, base_vertices),
              "layout");
template <>
struct Layouts<tm_heat_distance_options> {
  static constexpr size_t ends[] = {
      24,  // 0.5.0: spectrum_weight
  };
};
static_assert(Layouts<tm_heat_distance_options>::ends[0] == TM_FIELD_END(tm_heat_distance_options, spectrum_weight),
              "layout");
template <>
struct Layouts<tm_fused_distance_options> {
  static constexpr size_t ends[] = {
      32,  // 0.5.0: heat_exponent
  };
};
static_assert(Layouts<tm_fused_distance_options>::ends[0] == TM_FIELD_END(tm_fused_distance_options, heat_exponent),
              "layout");
template <>
struct Layouts<tm_mlsd_distance_options> {
  static constexpr size_t ends[] = {
      32,  // 0.5.0: w_s
  };
};
static_assert(Layouts<tm_mlsd_distance_options>::ends[0] == TM_FIELD_END(tm_mlsd_distance_options, w_s), "layout");
template <>
struct Layouts<tm_strings_distance_options> {
  static constexpr size_t ends[] = {
      24,  // 0.5.0: alpha
  };
};
static_assert(Layouts<tm_strings_distance_options>::ends[0] == TM_FIELD_END(tm_strings_distance_options, alpha),
              "layout");
template <>
struct Layouts<tm_mrg_distance_options> {
  static constexpr size_t ends[] = {
      24,  // 0.5.0: weight
  };
};
static_assert(Layouts<tm_mrg_distance_options>::ends[0] == TM_FIELD_END(tm_mrg_distance_options, weight), "layout");

// tm_distance_options (read, and written by tm_index_get_distance_options)
template <>
struct Layouts<tm_distance_options> {
  static constexpr size_t ends[] = {
      40,   // 0.1.0 (b642360): w_distance
      56,   // 0.1.0 (43e79fd), 0.2.0 (80a7be7): mlsd_w_s
      64,   // 0.1.0 (6f998b7), 0.2.0: strings_alpha
      72,   // 0.2.0 (061ace3): mrg_weight
      80,   // 0.2.0 (b495b0c): fused_strings_weight
      88,   // 0.2.0 (8df4057): fused_heat_exponent
      96,   // 0.2.0 (418c828) .. 0.4.0: heat_spectrum_weight
      104,  // 0.5.0: next
  };
};
static_assert(Layouts<tm_distance_options>::ends[0] == TM_FIELD_END(tm_distance_options, w_distance), "layout");
static_assert(Layouts<tm_distance_options>::ends[1] == TM_FIELD_END(tm_distance_options, mlsd_w_s), "layout");
static_assert(Layouts<tm_distance_options>::ends[2] == TM_FIELD_END(tm_distance_options, strings_alpha), "layout");
static_assert(Layouts<tm_distance_options>::ends[3] == TM_FIELD_END(tm_distance_options, mrg_weight), "layout");
static_assert(Layouts<tm_distance_options>::ends[4] == TM_FIELD_END(tm_distance_options, fused_strings_weight),
              "layout");
static_assert(Layouts<tm_distance_options>::ends[5] == TM_FIELD_END(tm_distance_options, fused_heat_exponent),
              "layout");
static_assert(Layouts<tm_distance_options>::ends[6] == TM_FIELD_END(tm_distance_options, heat_spectrum_weight),
              "layout");
static_assert(Layouts<tm_distance_options>::ends[7] == TM_FIELD_END(tm_distance_options, next), "layout");

// tm_batch_options
template <>
struct Layouts<tm_batch_options> {
  static constexpr size_t ends[] = {
      24,  // 0.1.0 (43e79fd) .. 0.3.0: progress_user_data
  };
};
static_assert(Layouts<tm_batch_options>::ends[0] == TM_FIELD_END(tm_batch_options, progress_user_data), "layout");

// tm_index_options. 0.1.0's (96 and 104 bytes) embedded tm_distance_options; 0.2.0 (767ba85) took
// it by pointer, so its layouts start there (a 0.1.0 host's index options are not readable).
template <>
struct Layouts<tm_index_options> {
  static constexpr size_t ends[] = {
      48,  // 0.2.0 (767ba85): progress_user_data
      52,  // 0.3.0, 0.4.0: kind
      60,  // 0.5.0: refine_factor
  };
};
static_assert(Layouts<tm_index_options>::ends[0] == TM_FIELD_END(tm_index_options, progress_user_data), "layout");
static_assert(Layouts<tm_index_options>::ends[1] == TM_FIELD_END(tm_index_options, kind), "layout");
static_assert(Layouts<tm_index_options>::ends[2] == TM_FIELD_END(tm_index_options, refine_factor), "layout");

// tm_index_query_stats (written)
template <>
struct Layouts<tm_index_query_stats> {
  static constexpr size_t ends[] = {
      40,  // 0.1.0 (43e79fd) .. 0.4.0: nodes_visited
      48,  // 0.5.0: refined
  };
};
static_assert(Layouts<tm_index_query_stats>::ends[0] == TM_FIELD_END(tm_index_query_stats, nodes_visited), "layout");
static_assert(Layouts<tm_index_query_stats>::ends[1] == TM_FIELD_END(tm_index_query_stats, refined), "layout");

// tm_index_info (written). 0.1.0's embedded the distance options; 0.2.0 (767ba85) moved them out.
template <>
struct Layouts<tm_index_info> {
  static constexpr size_t ends[] = {
      48,  // 0.2.0 (767ba85): uses_flann
      52,  // 0.3.0, 0.4.0: kind
      64,  // 0.5.0: exact, refine_factor
  };
};
static_assert(Layouts<tm_index_info>::ends[0] == TM_FIELD_END(tm_index_info, uses_flann), "layout");
static_assert(Layouts<tm_index_info>::ends[1] == TM_FIELD_END(tm_index_info, kind), "layout");
static_assert(Layouts<tm_index_info>::ends[2] == TM_FIELD_END(tm_index_info, refine_factor), "layout");

// tm_capabilities_info (written)
template <>
struct Layouts<tm_capabilities_info> {
  static constexpr size_t ends[] = {
      48,  // 0.3.0, 0.4.0: with_assimp
      56,  // 0.5.0: options_types
  };
};
static_assert(Layouts<tm_capabilities_info>::ends[0] == TM_FIELD_END(tm_capabilities_info, with_assimp), "layout");
static_assert(Layouts<tm_capabilities_info>::ends[1] == TM_FIELD_END(tm_capabilities_info, options_types), "layout");

// tm_signature_kind_info (written)
template <>
struct Layouts<tm_signature_kind_info> {
  static constexpr size_t ends[] = {
      40,  // 0.3.0: format_versions_read
  };
};
static_assert(Layouts<tm_signature_kind_info>::ends[0] == TM_FIELD_END(tm_signature_kind_info, format_versions_read),
              "layout");

#define TM_CHECK_LAYOUTS(T) static_assert(layouts_are_sound<T>(Layouts<T>::ends), #T ": layouts")
TM_CHECK_LAYOUTS(tm_context_options);
TM_CHECK_LAYOUTS(tm_mesh_options);
TM_CHECK_LAYOUTS(tm_mesh_view);
TM_CHECK_LAYOUTS(tm_mesh_info);
TM_CHECK_LAYOUTS(tm_centre_result);
TM_CHECK_LAYOUTS(tm_creature_options);
TM_CHECK_LAYOUTS(tm_describe_options);
TM_CHECK_LAYOUTS(tm_heat_describe_options);
TM_CHECK_LAYOUTS(tm_bdla_describe_options);
TM_CHECK_LAYOUTS(tm_d2_describe_options);
TM_CHECK_LAYOUTS(tm_mlsd_describe_options);
TM_CHECK_LAYOUTS(tm_strings_describe_options);
TM_CHECK_LAYOUTS(tm_mrg_describe_options);
TM_CHECK_LAYOUTS(tm_heat_distance_options);
TM_CHECK_LAYOUTS(tm_fused_distance_options);
TM_CHECK_LAYOUTS(tm_mlsd_distance_options);
TM_CHECK_LAYOUTS(tm_strings_distance_options);
TM_CHECK_LAYOUTS(tm_mrg_distance_options);
TM_CHECK_LAYOUTS(tm_distance_options);
TM_CHECK_LAYOUTS(tm_batch_options);
TM_CHECK_LAYOUTS(tm_index_options);
TM_CHECK_LAYOUTS(tm_index_query_stats);
TM_CHECK_LAYOUTS(tm_index_info);
TM_CHECK_LAYOUTS(tm_capabilities_info);
TM_CHECK_LAYOUTS(tm_signature_kind_info);
#undef TM_CHECK_LAYOUTS

// The end of the caller's layout: the newest released layout that fits in struct_size; 0 when
// struct_size is below the first release's.
template <class T>
constexpr size_t caller_end(size_t struct_size) {
  size_t end = 0;
  for (size_t e : Layouts<T>::ends)
    if (e <= struct_size) end = e;
  return end;
}

template <class T>
constexpr size_t first_release_size() {
  return Layouts<T>::ends[0];
}

// An options struct from the caller: its layout's fields over the library's defaults (NULL: the
// defaults). False when its struct_size is below the first release's.
template <class T>
bool read_options(const T* in, T& out) {
  if (!in) return true;
  const size_t end = caller_end<T>(in->struct_size);
  if (end == 0) return false;
  std::memcpy(&out, in, end);
  out.struct_size = sizeof(T);
  return true;
}

// A struct the library fills for the caller: the fields of the caller's layout (the caller checked
// its struct_size with caller_end first), and struct_size = the bytes of it the library knows.
template <class T>
void write_result(T* out, const T& value) {
  const uint32_t caller_size = out->struct_size;
  const size_t end = caller_end<T>(caller_size);
  std::memcpy(out, &value, end);
  const uint32_t size = static_cast<uint32_t>(std::min<size_t>(caller_size, sizeof(T)));
  std::memcpy(out, &size, sizeof size);  // struct_size is every struct's first member
}

// The sized init of the header's options convention: the library's defaults for the fields of the
// caller's layout, so a host compiled against an older (smaller) header keeps its stack (and its
// tail padding), and one compiled against a newer (larger) header keeps the bytes past ours.
template <class T>
tm_status write_defaults(T* out, size_t struct_size, const T& defaults, const char* name) {
  clear_no_context_error();
  if (!out) return report(nullptr, TM_ERROR_INVALID_ARGUMENT, "%s is NULL", name);
  const size_t end = caller_end<T>(struct_size);
  if (end == 0)
    return report(nullptr, TM_ERROR_INVALID_ARGUMENT,
                  "%s: struct_size %zu is below the first release's %zu (pass sizeof the struct)", name, struct_size,
                  first_release_size<T>());
  std::memcpy(out, &defaults, end);
  const uint32_t size = static_cast<uint32_t>(std::min(struct_size, sizeof(T)));
  std::memcpy(out, &size, sizeof size);
  return TM_OK;
}

tm_context_options context_defaults() {
  tm_context_options o;
  std::memset(&o, 0, sizeof o);
  o.struct_size = sizeof o;
  o.log_level = TM_LOG_WARNING;
  return o;
}

tm_mesh_options mesh_defaults() {
  tm_mesh_options o;
  std::memset(&o, 0, sizeof o);
  const tp::RepairOptions r;
  const tp::LoadLimits l;
  o.struct_size = sizeof o;
  o.weld_vertices = r.weld_vertices;
  o.weld_tolerance = r.weld_tolerance;
  o.remove_degenerate_faces = r.remove_degenerate_faces;
  o.remove_duplicate_faces = r.remove_duplicate_faces;
  o.split_non_manifold = r.split_non_manifold;
  o.fix_orientation = r.fix_orientation;
  o.keep_largest_component = r.keep_largest_component;
  o.max_vertices = l.max_vertices;
  o.max_faces = l.max_faces;
  o.max_memory_bytes = l.max_memory_bytes;
  return o;
}

tm_mesh_view view_defaults() {
  tm_mesh_view v;
  std::memset(&v, 0, sizeof v);
  v.struct_size = sizeof v;
  return v;
}

tm_creature_options creature_defaults() {
  tm_creature_options o;
  std::memset(&o, 0, sizeof o);
  const tp::CreatureOptions d;
  o.struct_size = sizeof o;
  o.creature = static_cast<tm_creature_class>(d.creature);
  o.limb_length_scale = d.limb_length_scale;
  o.pose_amplitude = d.pose_amplitude;
  o.seed = d.seed;
  o.resolution = d.resolution;
  o.noise = d.noise;
  return o;
}

tm_describe_options describe_defaults() {
  tm_describe_options o;
  std::memset(&o, 0, sizeof o);
  const tp::DescribeOptions d;
  o.struct_size = sizeof o;
  o.kind = static_cast<tm_signature_kind>(tp::kDefaultSignatureKind);
  o.seed_count = d.topology.seed_count;
  o.normal_angle_threshold_deg = d.topology.normal_angle_threshold_deg;
  o.d2_sample_pairs = d.d2.sample_pairs;
  o.d2_bins = d.d2.bins;
  o.d2_seed = d.d2.seed;
  o.strings_sdf_rays = d.strings.sdf.rays;
  o.strings_exact_integral = d.strings.exact_integral_geodesic ? 1 : 0;
  o.strings_cone_angle_deg = d.strings.sdf.cone_angle_deg;
  o.strings_base_vertices = d.strings.base_vertices;
  o.mrg_resolution = d.mrg.graph.resolution;
  o.mrg_base_vertices = d.mrg.integral.base_vertices;
  o.heat_eigenpairs = d.heat.eigenpairs;
  o.heat_spectrum = d.heat.spectrum;
  o.proxy_vertices = d.proxy_vertices;
  return o;
}

tm_heat_describe_options heat_describe_defaults() {
  tm_heat_describe_options o;
  std::memset(&o, 0, sizeof o);
  const tp::HeatKernelOptions d;
  o.struct_size = sizeof o;
  o.type = TM_OPTIONS_HEAT_DESCRIBE;
  o.next = nullptr;
  o.eigenpairs = d.eigenpairs;
  o.times = d.times;
  o.min_time = d.min_time;
  o.max_time = d.max_time;
  o.quantiles = d.quantiles;
  o.spectrum = d.spectrum;
  return o;
}

tm_geodesic_method to_method(tp::GeodesicSolver solver) {
  return solver == tp::GeodesicSolver::kDijkstra     ? TM_GEODESIC_DIJKSTRA
         : solver == tp::GeodesicSolver::kHeatMethod ? TM_GEODESIC_HEAT
                                                     : TM_GEODESIC_FAST_MARCHING;
}

tp::GeodesicSolver to_solver(tm_geodesic_method method) {
  return method == TM_GEODESIC_DIJKSTRA ? tp::GeodesicSolver::kDijkstra
         : method == TM_GEODESIC_HEAT   ? tp::GeodesicSolver::kHeatMethod
                                        : tp::GeodesicSolver::kFastMarching;
}

// Every link's defaults are those of describe (tp::DescribeOptions) or of the distance
// (tp::DistanceOptions), the same values the shared structs' defaults come from.
template <class T>
T link_head(uint32_t type) {
  T o;
  std::memset(&o, 0, sizeof o);
  o.struct_size = sizeof o;
  o.type = type;
  o.next = nullptr;
  return o;
}

tm_bdla_describe_options bdla_describe_defaults() {
  auto o = link_head<tm_bdla_describe_options>(TM_OPTIONS_BDLA_DESCRIBE);
  const tp::DescribeOptions d;
  o.seed_count = d.topology.seed_count;
  o.distances = to_method(d.features.distances);
  o.normal_angle_threshold_deg = d.topology.normal_angle_threshold_deg;
  o.min_final_fraction = d.topology.min_final_fraction;
  return o;
}

tm_d2_describe_options d2_describe_defaults() {
  auto o = link_head<tm_d2_describe_options>(TM_OPTIONS_D2_DESCRIBE);
  const tp::D2Options d;
  o.sample_pairs = d.sample_pairs;
  o.bins = d.bins;
  o.seed = d.seed;
  return o;
}

tm_mlsd_describe_options mlsd_describe_defaults() {
  auto o = link_head<tm_mlsd_describe_options>(TM_OPTIONS_MLSD_DESCRIBE);
  const tp::MlsdFeatureOptions d;
  o.min_branch_fraction = d.min_branch_fraction;
  o.centre_samples = d.centre_samples;
  o.noise_filter = d.lsd.noise_filter ? 1 : 0;
  return o;
}

tm_strings_describe_options strings_describe_defaults() {
  auto o = link_head<tm_strings_describe_options>(TM_OPTIONS_STRINGS_DESCRIBE);
  const tp::TopologicalStringOptions d;
  o.sdf_rays = d.sdf.rays;
  o.exact_integral = d.exact_integral_geodesic ? 1 : 0;
  o.cone_angle_deg = d.sdf.cone_angle_deg;
  o.base_vertices = d.base_vertices;
  o.tip_radius_factor = d.tip_radius_factor;
  o.node_spacing_factor = d.node_spacing_factor;
  return o;
}

tm_mrg_describe_options mrg_describe_defaults() {
  auto o = link_head<tm_mrg_describe_options>(TM_OPTIONS_MRG_DESCRIBE);
  const tp::MrgFeatureOptions d;
  o.resolution = d.graph.resolution;
  o.base_vertices = d.integral.base_vertices;
  return o;
}

tm_heat_distance_options heat_distance_defaults() {
  auto o = link_head<tm_heat_distance_options>(TM_OPTIONS_HEAT_DISTANCE);
  o.spectrum_weight = tp::HeatDistanceOptions{}.spectrum_weight;
  return o;
}

tm_fused_distance_options fused_distance_defaults() {
  auto o = link_head<tm_fused_distance_options>(TM_OPTIONS_FUSED_DISTANCE);
  o.strings_weight = tp::FusedDistanceOptions{}.strings_weight;
  o.heat_exponent = tp::FusedDistanceOptions{}.heat_exponent;
  return o;
}

tm_mlsd_distance_options mlsd_distance_defaults() {
  auto o = link_head<tm_mlsd_distance_options>(TM_OPTIONS_MLSD_DISTANCE);
  o.w_t = tp::MlsdDistanceOptions{}.w_t;
  o.w_s = tp::MlsdDistanceOptions{}.w_s;
  return o;
}

tm_strings_distance_options strings_distance_defaults() {
  auto o = link_head<tm_strings_distance_options>(TM_OPTIONS_STRINGS_DISTANCE);
  o.alpha = tp::StringDistanceOptions{}.alpha;
  return o;
}

tm_mrg_distance_options mrg_distance_defaults() {
  auto o = link_head<tm_mrg_distance_options>(TM_OPTIONS_MRG_DISTANCE);
  o.weight = tp::ReebDistanceOptions{}.weight;
  return o;
}

// ---------------------------------------------------------------------------------------------
// Chained per-kind options (STYLE.md, "Kinds as plug-ins"): one reader for both chains, with the
// links' table below; a new link is its struct, its defaults, its Layouts block and its row.

// The links read from one chain, each over its defaults; `given` has bit t for each type t read.
struct OptionLinks {
  uint32_t given = 0;
  tm_heat_describe_options heat_describe = heat_describe_defaults();
  tm_bdla_describe_options bdla_describe = bdla_describe_defaults();
  tm_d2_describe_options d2_describe = d2_describe_defaults();
  tm_mlsd_describe_options mlsd_describe = mlsd_describe_defaults();
  tm_strings_describe_options strings_describe = strings_describe_defaults();
  tm_mrg_describe_options mrg_describe = mrg_describe_defaults();
  tm_heat_distance_options heat_distance = heat_distance_defaults();
  tm_fused_distance_options fused_distance = fused_distance_defaults();
  tm_mlsd_distance_options mlsd_distance = mlsd_distance_defaults();
  tm_strings_distance_options strings_distance = strings_distance_defaults();
  tm_mrg_distance_options mrg_distance = mrg_distance_defaults();
  bool has(uint32_t type) const { return (given >> type) & 1u; }
};

enum class Chain : uint8_t { kDescribe, kDistance };

const char* chain_name(Chain chain) {
  return chain == Chain::kDescribe ? "tm_describe_options" : "tm_distance_options";
}

struct LinkType {
  uint32_t type;
  Chain chain;              // the shared struct whose next it hangs from
  const char* type_name;    // "TM_OPTIONS_HEAT_DESCRIBE"
  const char* struct_name;  // "tm_heat_describe_options"
  size_t first_release;     // Layouts<T>::ends[0]
  // The caller's link over its defaults in links (false: struct_size below the first release).
  bool (*read)(const void* link, OptionLinks& links);
  // values' link of this type into the caller's (its struct_size checked), keeping its type and next.
  void (*write)(void* link, const OptionLinks& values);
};

template <class T, T OptionLinks::*Member>
bool read_link(const void* link, OptionLinks& links) {
  return read_options(static_cast<const T*>(link), links.*Member);
}

template <class T, T OptionLinks::*Member>
void write_link(void* link, const OptionLinks& values) {
  T* out = static_cast<T*>(link);
  T v = values.*Member;
  std::memcpy(&v.type, &out->type, sizeof v.type);
  std::memcpy(&v.next, &out->next, sizeof v.next);
  write_result(out, v);
}

#define TM_LINK(T, member, TYPE, chain)                                              \
  {                                                                                  \
    TYPE, chain, #TYPE, #T, Layouts<T>::ends[0], read_link<T, &OptionLinks::member>, \
        write_link<T, &OptionLinks::member>                                          \
  }

const LinkType kLinkTypes[] = {
    TM_LINK(tm_heat_describe_options, heat_describe, TM_OPTIONS_HEAT_DESCRIBE, Chain::kDescribe),
    TM_LINK(tm_bdla_describe_options, bdla_describe, TM_OPTIONS_BDLA_DESCRIBE, Chain::kDescribe),
    TM_LINK(tm_d2_describe_options, d2_describe, TM_OPTIONS_D2_DESCRIBE, Chain::kDescribe),
    TM_LINK(tm_mlsd_describe_options, mlsd_describe, TM_OPTIONS_MLSD_DESCRIBE, Chain::kDescribe),
    TM_LINK(tm_strings_describe_options, strings_describe, TM_OPTIONS_STRINGS_DESCRIBE, Chain::kDescribe),
    TM_LINK(tm_mrg_describe_options, mrg_describe, TM_OPTIONS_MRG_DESCRIBE, Chain::kDescribe),
    TM_LINK(tm_heat_distance_options, heat_distance, TM_OPTIONS_HEAT_DISTANCE, Chain::kDistance),
    TM_LINK(tm_fused_distance_options, fused_distance, TM_OPTIONS_FUSED_DISTANCE, Chain::kDistance),
    TM_LINK(tm_mlsd_distance_options, mlsd_distance, TM_OPTIONS_MLSD_DISTANCE, Chain::kDistance),
    TM_LINK(tm_strings_distance_options, strings_distance, TM_OPTIONS_STRINGS_DISTANCE, Chain::kDistance),
    TM_LINK(tm_mrg_distance_options, mrg_distance, TM_OPTIONS_MRG_DISTANCE, Chain::kDistance),
};
#undef TM_LINK

constexpr uint32_t kLinkTypeCount = sizeof kLinkTypes / sizeof kLinkTypes[0];
static_assert(kLinkTypeCount < 32, "OptionLinks::given holds a bit per type");

// The row of a type, or nullptr.
const LinkType* find_link_type(uint32_t type) {
  for (const LinkType& t : kLinkTypes)
    if (t.type == type) return &t;
  return nullptr;
}

uint64_t link_type_mask() {
  uint64_t m = 0;
  for (const LinkType& t : kLinkTypes) m |= uint64_t{1} << t.type;
  return m;
}

constexpr int kMaxOptionLinks = 16;

// The links of one chain, in chain order (for writing into them).
struct ChainLinks {
  const void* link[kMaxOptionLinks];
  const LinkType* type[kMaxOptionLinks];
  int count = 0;
};

// Reads the chain that starts at next (the `chain` struct's next) into links. False, with the
// status reported, for an unknown type, a chain of more than kMaxOptionLinks links (a loop), a
// link of the other chain, a type given twice or a link below its first release. Only a known
// link's next is followed, and the length is checked before anything else about the links, so a
// loop is named as one.
bool read_links(const tm_context* ctx, Chain chain, const void* next, OptionLinks& links, ChainLinks* out,
                tm_status& status) {
  ChainLinks found;
  const char* name = chain_name(chain);
  for (; next; ++found.count) {
    if (found.count == kMaxOptionLinks) {
      status = report(ctx, TM_ERROR_INVALID_ARGUMENT, "%s.next: a chain of more than %d links (a loop?)", name,
                      kMaxOptionLinks);
      return false;
    }
    tm_options_link head;
    std::memcpy(&head, next, sizeof head);
    const LinkType* t = find_link_type(head.type);
    if (!t) {
      status = report(ctx, TM_ERROR_INVALID_ARGUMENT,
                      "%s.next: link %d: unknown options type %u (this library reads tm_options_type 1 to %u; "
                      "tm_capabilities_info.options_types)",
                      name, found.count + 1, head.type, kLinkTypeCount);
      return false;
    }
    found.link[found.count] = next;
    found.type[found.count] = t;
    next = head.next;
  }
  for (int i = 0; i < found.count; ++i) {
    const LinkType& t = *found.type[i];
    if (t.chain != chain) {
      status =
          report(ctx, TM_ERROR_INVALID_ARGUMENT, "%s.next: link %d: type %s (%s) belongs to %s.next, not to %s.next",
                 name, i + 1, t.type_name, t.struct_name, chain_name(t.chain), name);
      return false;
    }
    if (links.has(t.type)) {
      status =
          report(ctx, TM_ERROR_INVALID_ARGUMENT, "%s.next: link %d: type %s given twice", name, i + 1, t.type_name);
      return false;
    }
    if (!t.read(found.link[i], links)) {
      uint32_t size = 0;
      std::memcpy(&size, found.link[i], sizeof size);
      status =
          report(ctx, TM_ERROR_INVALID_ARGUMENT, "%s.struct_size %u is below the first release's %zu (use %s_init)",
                 t.struct_name, size, t.first_release, t.struct_name);
      return false;
    }
    links.given |= 1u << t.type;
  }
  if (out) *out = found;
  return true;
}

// A check function of the library on one link's values: its message, after the link's name.
template <class Check>
bool check_link(const tm_context* ctx, const char* link, const Check& check, tm_status& st) {
  try {
    check();
  } catch (const tp::Error& e) {
    st = report(ctx, TM_ERROR_INVALID_ARGUMENT, "%s: %s", link, e.what());
    return false;
  }
  return true;
}

tm_distance_options distance_defaults() {
  tm_distance_options o;
  std::memset(&o, 0, sizeof o);
  const tp::GroundDistanceOptions d;
  o.struct_size = sizeof o;
  o.w_geodesic = d.w_geodesic;
  o.w_curvature = d.w_curvature;
  o.w_area = d.w_area;
  o.w_distance = d.w_distance;
  const tp::MlsdDistanceOptions m;
  o.mlsd_w_t = m.w_t;
  o.mlsd_w_s = m.w_s;
  o.strings_alpha = tp::StringDistanceOptions{}.alpha;
  o.mrg_weight = tp::ReebDistanceOptions{}.weight;
  o.fused_strings_weight = tp::FusedDistanceOptions{}.strings_weight;
  o.fused_heat_exponent = tp::FusedDistanceOptions{}.heat_exponent;
  o.heat_spectrum_weight = tp::HeatDistanceOptions{}.spectrum_weight;
  o.next = nullptr;
  return o;
}

tm_batch_options batch_defaults() {
  tm_batch_options o;
  std::memset(&o, 0, sizeof o);
  o.struct_size = sizeof o;
  return o;
}

tm_index_options index_defaults() {
  tm_index_options o;
  std::memset(&o, 0, sizeof o);
  const tp::IndexOptions d;
  o.struct_size = sizeof o;
  o.distance = nullptr;
  o.leaf_size = d.leaf_size;
  o.num_threads = 0;
  o.seed = d.seed;
  o.kind = static_cast<tm_signature_kind>(tp::kDefaultSignatureKind);
  o.refine_factor = d.refine_factor;
  return o;
}

struct MeshSettings {
  tp::RepairOptions repair;
  tp::LoadLimits limits;
};

bool to_settings(const tm_context* ctx, const tm_mesh_options* options, MeshSettings& s, tm_status& status) {
  tm_mesh_options o = mesh_defaults();
  if (!read_options(options, o)) {
    status = report(ctx, TM_ERROR_INVALID_ARGUMENT,
                    "tm_mesh_options.struct_size is below the first release's (use tm_mesh_options_init)");
    return false;
  }
  if (!(o.weld_tolerance >= 0) || !std::isfinite(o.weld_tolerance) || o.weld_tolerance > 0.1) {
    status = report(ctx, TM_ERROR_INVALID_ARGUMENT, "weld_tolerance must be finite and in [0, 0.1]");
    return false;
  }
  s.repair.weld_vertices = o.weld_vertices != 0;
  s.repair.weld_tolerance = o.weld_tolerance;
  s.repair.remove_degenerate_faces = o.remove_degenerate_faces != 0;
  s.repair.remove_duplicate_faces = o.remove_duplicate_faces != 0;
  s.repair.split_non_manifold = o.split_non_manifold != 0;
  s.repair.fix_orientation = o.fix_orientation != 0;
  s.repair.keep_largest_component = o.keep_largest_component != 0;
  s.limits.max_vertices = o.max_vertices;
  s.limits.max_faces = o.max_faces;
  s.limits.max_memory_bytes = o.max_memory_bytes;
  return true;
}

tm_mesh* make_mesh(const tp::TriangleSoup& soup, const MeshSettings& s) {
  tp::RepairedMesh repaired = tp::repair_mesh(soup, s.repair);
  auto* m = new tm_mesh_s();
  m->mesh = std::move(repaired.mesh);
  m->report = repaired.report;
  m->polygons_triangulated = soup.polygons_triangulated;
  m->topology = tp::mesh_topology(m->mesh);
  m->box = tp::bounding_box(m->mesh);
  m->area = tp::total_area(m->mesh);
  return m;
}

void log_repair(const tm_context* ctx, const tm_mesh* m) {
  const tp::RepairReport& r = m->report;
  if (ctx->logs(TM_LOG_INFO) &&
      (r.vertices_welded || r.degenerate_faces_removed || r.duplicate_faces_removed || r.non_manifold_edges_split ||
       r.non_manifold_vertices_split || r.faces_flipped || r.components_removed))
    ctx->log(TM_LOG_INFO, ("repair: welded " + std::to_string(r.vertices_welded) + " vertices, removed " +
                           std::to_string(r.degenerate_faces_removed) + " degenerate and " +
                           std::to_string(r.duplicate_faces_removed) + " duplicate faces, split " +
                           std::to_string(r.non_manifold_edges_split) + " edges and " +
                           std::to_string(r.non_manifold_vertices_split) + " vertices, flipped " +
                           std::to_string(r.faces_flipped) + " faces")
                              .c_str());
}

// A mask of the kinds of kinds/kind_table.h for which `has` holds (every kind when it is null).
uint64_t kind_mask(bool (*has)(const tp::KindEntry&)) {
  size_t n = 0;
  const tp::KindEntry* const* kinds = tp::kind_entries(&n);
  uint64_t m = 0;
  for (size_t i = 0; i < n; ++i)
    if (!has || has(*kinds[i])) m |= uint64_t{1} << static_cast<uint32_t>(kinds[i]->kind);
  return m;
}

}  // namespace

extern "C" {

const char* tm_status_string(tm_status status) noexcept {
  switch (status) {
    case TM_OK:
      return "TM_OK";
    case TM_ERROR_INVALID_ARGUMENT:
      return "TM_ERROR_INVALID_ARGUMENT";
    case TM_ERROR_OUT_OF_MEMORY:
      return "TM_ERROR_OUT_OF_MEMORY";
    case TM_ERROR_IO:
      return "TM_ERROR_IO";
    case TM_ERROR_UNKNOWN_FORMAT:
      return "TM_ERROR_UNKNOWN_FORMAT";
    case TM_ERROR_MALFORMED:
      return "TM_ERROR_MALFORMED";
    case TM_ERROR_TRUNCATED:
      return "TM_ERROR_TRUNCATED";
    case TM_ERROR_OUT_OF_RANGE:
      return "TM_ERROR_OUT_OF_RANGE";
    case TM_ERROR_NON_FINITE:
      return "TM_ERROR_NON_FINITE";
    case TM_ERROR_EMPTY_MESH:
      return "TM_ERROR_EMPTY_MESH";
    case TM_ERROR_LIMIT_EXCEEDED:
      return "TM_ERROR_LIMIT_EXCEEDED";
    case TM_ERROR_INVALID_MESH:
      return "TM_ERROR_INVALID_MESH";
    case TM_ERROR_BUFFER_TOO_SMALL:
      return "TM_ERROR_BUFFER_TOO_SMALL";
    case TM_ERROR_CANCELLED:
      return "TM_ERROR_CANCELLED";
    case TM_ERROR_VERSION_MISMATCH:
      return "TM_ERROR_VERSION_MISMATCH";
    case TM_ERROR_CORRUPT_DATA:
      return "TM_ERROR_CORRUPT_DATA";
    case TM_ERROR_INTERNAL:
      return "TM_ERROR_INTERNAL";
    default:
      return "TM_UNKNOWN";
  }
}

uint32_t tm_version(void) noexcept {
  return TOPOMATCH_VERSION;
}

const char* tm_version_string(void) noexcept {
#define TM_STR2(x) #x
#define TM_STR(x) TM_STR2(x)
  return TM_STR(TOPOMATCH_VERSION_MAJOR) "." TM_STR(TOPOMATCH_VERSION_MINOR) "." TM_STR(TOPOMATCH_VERSION_PATCH);
#undef TM_STR
#undef TM_STR2
}

tm_status tm_capabilities(tm_capabilities_info* out) noexcept {
  clear_no_context_error();
  if (!out) return report(nullptr, TM_ERROR_INVALID_ARGUMENT, "tm_capabilities: out is NULL");
  if (caller_end<tm_capabilities_info>(out->struct_size) == 0)
    return report(nullptr, TM_ERROR_INVALID_ARGUMENT,
                  "tm_capabilities_info.struct_size is below the first release's (set it to sizeof)");
  tm_capabilities_info c;
  std::memset(&c, 0, sizeof c);
  c.struct_size = sizeof c;
  c.version = TOPOMATCH_VERSION;
  c.signature_kinds = kind_mask(nullptr);
  c.metric_kinds = kind_mask([](const tp::KindEntry& k) { return k.metric; });
  c.indexable_kinds = kind_mask([](const tp::KindEntry& k) { return k.index != tp::IndexStorage::kNone; });
  c.signature_format_version = tp::kSignatureFormatVersion;
  c.index_format_version = tp::kIndexFormatVersion;
#ifdef TOPOMATCH_HAVE_FLANN
  c.with_flann = 1;
#endif
#ifdef TOPOMATCH_HAVE_ASSIMP
  c.with_assimp = 1;
#endif
  c.options_types = link_type_mask();
  write_result(out, c);
  return TM_OK;
}

tm_status tm_signature_kind_get_info(tm_signature_kind kind, tm_signature_kind_info* out) noexcept {
  clear_no_context_error();
  if (!out) return report(nullptr, TM_ERROR_INVALID_ARGUMENT, "tm_signature_kind_get_info: out is NULL");
  if (caller_end<tm_signature_kind_info>(out->struct_size) == 0)
    return report(nullptr, TM_ERROR_INVALID_ARGUMENT,
                  "tm_signature_kind_info.struct_size is below the first release's (set it to sizeof)");
  const tp::KindEntry* k = kind >= 0 ? tp::find_kind(static_cast<tp::SignatureKind>(kind)) : nullptr;
  if (!k) return report(nullptr, TM_ERROR_INVALID_ARGUMENT, "unknown tm_signature_kind (see tm_capabilities)");
  tm_signature_kind_info i;
  std::memset(&i, 0, sizeof i);
  i.struct_size = sizeof i;
  i.kind = static_cast<tm_signature_kind>(k->kind);
  i.name = k->name;
  i.is_metric = k->metric;
  i.indexable = k->index != tp::IndexStorage::kNone;
  i.has_features = k->features;
  i.has_correspondence = k->correspondence;
  i.format_version = k->format_version;
  i.format_versions_read = k->versions_read;
  write_result(out, i);
  return TM_OK;
}

tm_status tm_context_options_init(tm_context_options* options, size_t struct_size) noexcept {
  TM_TRY
  return write_defaults(options, struct_size, context_defaults(), "tm_context_options");
  TM_CATCH(nullptr)
}

tm_status tm_context_create(const tm_context_options* options, tm_context** out_context) noexcept {
  clear_no_context_error();
  if (!out_context) return report(nullptr, TM_ERROR_INVALID_ARGUMENT, "out_context is NULL");
  *out_context = nullptr;
  tm_context_options o = context_defaults();
  if (!read_options(options, o))
    return report(nullptr, TM_ERROR_INVALID_ARGUMENT,
                  "tm_context_options.struct_size is below the first release's (use tm_context_options_init)");
  TM_TRY
  auto* ctx = new tm_context_s();
  ctx->options = o;
  *out_context = ctx;
  return TM_OK;
  TM_CATCH(nullptr)
}

void tm_context_destroy(tm_context* context) noexcept {
  delete context;
}

const char* tm_context_last_error(const tm_context* context) noexcept {
  if (!context) return t_errors.no_context;
  const ErrorSlot* s = find_slot(context->id);
  return s ? s->message : "";
}

tm_status tm_mesh_options_init(tm_mesh_options* options, size_t struct_size) noexcept {
  TM_TRY
  return write_defaults(options, struct_size, mesh_defaults(), "tm_mesh_options");
  TM_CATCH(nullptr)
}

tm_status tm_mesh_view_init(tm_mesh_view* view, size_t struct_size) noexcept {
  TM_TRY
  return write_defaults(view, struct_size, view_defaults(), "tm_mesh_view");
  TM_CATCH(nullptr)
}

tm_status tm_mesh_load(tm_context* context, const char* path, const tm_mesh_options* options,
                       tm_mesh** out_mesh) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, out_mesh, "out_mesh is NULL");
  *out_mesh = nullptr;
  TM_REQUIRE(context, path && *path, "path is NULL or empty");
  MeshSettings s;
  tm_status st;
  if (!to_settings(context, options, s, st)) return st;
  TM_TRY
  const tp::TriangleSoup soup = tp::read_mesh_file(path, tp::MeshFormat::kAuto, s.limits);
  *out_mesh = make_mesh(soup, s);
  log_repair(context, *out_mesh);
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_mesh_load_memory(tm_context* context, const void* data, size_t size, tm_mesh_format format,
                              const tm_mesh_options* options, tm_mesh** out_mesh) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, out_mesh, "out_mesh is NULL");
  *out_mesh = nullptr;
  TM_REQUIRE(context, data || size == 0, "data is NULL");
  TM_REQUIRE(context, format >= TM_FORMAT_AUTO && format <= TM_FORMAT_ASSIMP, "unknown tm_mesh_format value");
  MeshSettings s;
  tm_status st;
  if (!to_settings(context, options, s, st)) return st;
  TM_TRY
  const tp::TriangleSoup soup =
      tp::read_mesh(static_cast<const uint8_t*>(data), size, static_cast<tp::MeshFormat>(format), s.limits);
  *out_mesh = make_mesh(soup, s);
  log_repair(context, *out_mesh);
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_mesh_create(tm_context* context, const tm_mesh_view* view_in, const tm_mesh_options* options,
                         tm_mesh** out_mesh) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, out_mesh, "out_mesh is NULL");
  *out_mesh = nullptr;
  TM_REQUIRE(context, view_in, "view is NULL");
  tm_mesh_view view_copy = view_defaults();
  TM_REQUIRE(context, read_options(view_in, view_copy),
             "tm_mesh_view.struct_size is below the first release's (use tm_mesh_view_init)");
  const tm_mesh_view* const view = &view_copy;
  TM_REQUIRE(context, (view->positions != nullptr) != (view->positions_f64 != nullptr),
             "exactly one of view->positions and view->positions_f64 must be set");
  TM_REQUIRE(context, view->indices || view->index_count == 0, "view->indices is NULL");
  TM_REQUIRE(context, view->index_count % 3 == 0, "view->index_count is not a multiple of 3");
  const size_t scalar = view->positions ? sizeof(float) : sizeof(double);
  const size_t stride = view->vertex_stride ? view->vertex_stride : 3 * scalar;
  TM_REQUIRE(context, stride >= 3 * scalar, "view->vertex_stride is smaller than three coordinates");
  TM_REQUIRE(context, stride % scalar == 0, "view->vertex_stride is not a multiple of the coordinate size");
  MeshSettings s;
  tm_status st;
  if (!to_settings(context, options, s, st)) return st;
  if (view->vertex_count > s.limits.max_vertices)
    return report(context, TM_ERROR_LIMIT_EXCEEDED, "vertex_count exceeds max_vertices");
  if (view->index_count / 3 > s.limits.max_faces)
    return report(context, TM_ERROR_LIMIT_EXCEEDED, "index_count / 3 exceeds max_faces");
  if (s.limits.max_memory_bytes != 0 &&
      tp::io_detail::load_memory_estimate(view->vertex_count, view->index_count / 3) > s.limits.max_memory_bytes)
    return report(context, TM_ERROR_LIMIT_EXCEEDED, "the mesh needs about %llu bytes to repair, over max_memory_bytes",
                  static_cast<unsigned long long>(
                      tp::io_detail::load_memory_estimate(view->vertex_count, view->index_count / 3)));
  TM_TRY
  tp::TriangleSoup soup;
  soup.positions.resize(view->vertex_count);
  const auto* base = view->positions ? reinterpret_cast<const unsigned char*>(view->positions)
                                     : reinterpret_cast<const unsigned char*>(view->positions_f64);
  for (size_t i = 0; i < view->vertex_count; ++i) {
    const unsigned char* p = base + i * stride;
    for (int k = 0; k < 3; ++k) {
      double x;
      if (view->positions) {
        float f;
        std::memcpy(&f, p + k * sizeof(float), sizeof f);
        x = f;
      } else {
        std::memcpy(&x, p + k * sizeof(double), sizeof x);
      }
      soup.positions[i][k] = x;
    }
  }
  soup.triangles.resize(view->index_count / 3);
  for (size_t t = 0; t < soup.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = view->indices[3 * t + k];
      if (v >= view->vertex_count)
        return report(context, TM_ERROR_OUT_OF_RANGE, "index %zu is %u, not below vertex_count %zu", 3 * t + k, v,
                      view->vertex_count);
      soup.triangles[t][k] = v;
    }
  *out_mesh = make_mesh(soup, s);
  log_repair(context, *out_mesh);
  return TM_OK;
  TM_CATCH(context)
}

void tm_mesh_destroy(tm_mesh* mesh) noexcept {
  delete mesh;
}

tm_status tm_mesh_get_info(tm_context* context, const tm_mesh* mesh, tm_mesh_info* info) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, mesh, "mesh is NULL");
  TM_REQUIRE(context, info, "info is NULL");
  TM_REQUIRE(context, caller_end<tm_mesh_info>(info->struct_size) != 0,
             "tm_mesh_info.struct_size is below the first release's (set it to sizeof)");
  TM_TRY
  tm_mesh_info o;
  std::memset(&o, 0, sizeof o);
  o.struct_size = sizeof o;
  o.vertex_count = mesh->mesh.n_vertices();
  o.face_count = mesh->mesh.n_faces();
  o.edge_count = mesh->mesh.n_edges();
  o.component_count = mesh->topology.components;
  o.boundary_loop_count = mesh->topology.boundary_loops;
  o.genus = mesh->topology.genus;
  o.euler_characteristic = mesh->topology.euler_characteristic;
  o.surface_area = mesh->area;
  for (int k = 0; k < 3; ++k) {
    o.bbox_min[k] = mesh->box.min[k];
    o.bbox_max[k] = mesh->box.max[k];
  }
  const tp::RepairReport& r = mesh->report;
  o.input_vertex_count = r.input_vertices;
  o.input_face_count = r.input_faces;
  o.polygons_triangulated = mesh->polygons_triangulated;
  o.vertices_welded = r.vertices_welded;
  o.degenerate_faces_removed = r.degenerate_faces_removed;
  o.duplicate_faces_removed = r.duplicate_faces_removed;
  o.non_manifold_edges_split = r.non_manifold_edges_split;
  o.non_manifold_vertices_split = r.non_manifold_vertices_split;
  o.faces_flipped = r.faces_flipped;
  o.components_removed = r.components_removed;
  o.unreferenced_vertices_removed = r.unreferenced_vertices_removed;
  o.orientable = r.orientable ? 1 : 0;
  write_result(info, o);
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_mesh_get_positions(tm_context* context, const tm_mesh* mesh, double* out, size_t capacity) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, mesh, "mesh is NULL");
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  const size_t need = 3 * static_cast<size_t>(mesh->mesh.n_vertices());
  if (capacity < need) return report(context, TM_ERROR_BUFFER_TOO_SMALL, "positions need %zu doubles", need);
  for (uint32_t v = 0; v < mesh->mesh.n_vertices(); ++v)
    for (int k = 0; k < 3; ++k) out[3 * v + k] = mesh->mesh.position(tp::Vertex(v))[k];
  return TM_OK;
}

tm_status tm_mesh_get_indices(tm_context* context, const tm_mesh* mesh, uint32_t* out, size_t capacity) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, mesh, "mesh is NULL");
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  const size_t need = 3 * static_cast<size_t>(mesh->mesh.n_faces());
  if (capacity < need) return report(context, TM_ERROR_BUFFER_TOO_SMALL, "indices need %zu values", need);
  for (uint32_t f = 0; f < mesh->mesh.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) out[3 * f + k] = mesh->mesh.triangles()[f][k];
  return TM_OK;
}

tm_status tm_mesh_save(tm_context* context, const tm_mesh* mesh, const char* path, tm_mesh_format format,
                       int32_t binary) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, mesh, "mesh is NULL");
  TM_REQUIRE(context, path && *path, "path is NULL or empty");
  TM_REQUIRE(context, format >= TM_FORMAT_AUTO && format <= TM_FORMAT_ASSIMP, "unknown tm_mesh_format value");
  TM_TRY
  tp::MeshFormat f = static_cast<tp::MeshFormat>(format);
  if (f == tp::MeshFormat::kAuto) f = tp::format_from_path(path);
  if (f == tp::MeshFormat::kAuto) return report(context, TM_ERROR_UNKNOWN_FORMAT, "no mesh format for %s", path);
  tp::TriangleSoup soup;
  soup.positions.reserve(mesh->mesh.n_vertices());
  for (const tp::Vec3& p : mesh->mesh.positions()) soup.positions.push_back({p.x(), p.y(), p.z()});
  soup.triangles = mesh->mesh.triangles();
  const std::string bytes = tp::write_mesh(soup, f, binary != 0);
  tp::write_file_atomically(path, bytes.data(), bytes.size());
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_mesh_geodesic_distance(tm_context* context, const tm_mesh* mesh, const uint32_t* sources,
                                    size_t source_count, tm_geodesic_method method, double* out,
                                    size_t capacity) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, mesh, "mesh is NULL");
  TM_REQUIRE(context, sources && source_count > 0, "at least one source vertex is required");
  TM_REQUIRE(context, method >= TM_GEODESIC_DIJKSTRA && method <= TM_GEODESIC_FAST_MARCHING,
             "unknown tm_geodesic_method");
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  const uint32_t n = mesh->mesh.n_vertices();
  if (capacity < n) return report(context, TM_ERROR_BUFFER_TOO_SMALL, "distances need %u doubles", n);
  TM_TRY
  std::vector<tp::Vertex> src;
  src.reserve(source_count);
  for (size_t i = 0; i < source_count; ++i) {
    if (sources[i] >= n) return report(context, TM_ERROR_OUT_OF_RANGE, "source %zu is not a vertex", i);
    src.emplace_back(sources[i]);
  }
  const std::vector<double> d = method == TM_GEODESIC_DIJKSTRA ? tp::dijkstra_distances(mesh->mesh, src)
                                : method == TM_GEODESIC_HEAT   ? tp::heat_method_distances(mesh->mesh, src)
                                                               : tp::fast_marching_distances(mesh->mesh, src);
  std::copy(d.begin(), d.end(), out);
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_mesh_farthest_pair(tm_context* context, const tm_mesh* mesh, uint32_t out_vertices[2],
                                double* out_distance) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, mesh, "mesh is NULL");
  TM_REQUIRE(context, out_vertices && out_distance, "output pointer is NULL");
  TM_TRY
  const std::vector<tp::FarthestPair> pairs = tp::farthest_pairs(mesh->mesh);
  if (pairs.empty()) return report(context, TM_ERROR_INVALID_MESH, "the mesh has no vertices");
  // The component of largest extent stands for the mesh.
  const auto best =
      std::max_element(pairs.begin(), pairs.end(),
                       [](const tp::FarthestPair& a, const tp::FarthestPair& b) { return a.distance < b.distance; });
  out_vertices[0] = best->a.idx;
  out_vertices[1] = best->b.idx;
  *out_distance = best->distance;
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_mesh_integral_geodesic(tm_context* context, const tm_mesh* mesh, const uint32_t* vertices, size_t count,
                                    tm_geodesic_method method, double* out) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, mesh, "mesh is NULL");
  TM_REQUIRE(context, (vertices && out) || count == 0, "vertices or out is NULL");
  TM_REQUIRE(context, method >= TM_GEODESIC_DIJKSTRA && method <= TM_GEODESIC_FAST_MARCHING,
             "unknown tm_geodesic_method");
  TM_TRY
  for (size_t i = 0; i < count; ++i)
    if (vertices[i] >= mesh->mesh.n_vertices())
      return report(context, TM_ERROR_OUT_OF_RANGE, "vertex %zu is out of range", i);
  tp::IntegralGeodesicOptions o;
  o.solver = to_solver(method);
  tp::IntegralGeodesicSolver solver(mesh->mesh, o);
  for (size_t i = 0; i < count; ++i) out[i] = solver.evaluate(tp::Vertex(vertices[i]));
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_mesh_surface_centre(tm_context* context, const tm_mesh* mesh, tm_geodesic_method method, int32_t exact,
                                 tm_centre_result* result) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, mesh, "mesh is NULL");
  TM_REQUIRE(context, result, "result is NULL");
  TM_REQUIRE(context, caller_end<tm_centre_result>(result->struct_size) != 0,
             "tm_centre_result.struct_size is below the first release's (set it to sizeof)");
  TM_REQUIRE(context, method >= TM_GEODESIC_DIJKSTRA && method <= TM_GEODESIC_FAST_MARCHING,
             "unknown tm_geodesic_method");
  TM_TRY
  tp::SurfaceCentreOptions o;
  o.integral.solver = to_solver(method);
  const tp::SurfaceCentre c =
      exact ? tp::exact_surface_centre(mesh->mesh, o) : tp::hierarchical_surface_centre(mesh->mesh, o);
  tm_centre_result r;
  std::memset(&r, 0, sizeof r);
  r.struct_size = sizeof r;
  r.vertex = c.centre.idx;
  r.integral_geodesic = c.integral_geodesic;
  r.evaluations = c.evaluations;
  write_result(result, r);
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_creature_options_init(tm_creature_options* options, size_t struct_size) noexcept {
  TM_TRY
  return write_defaults(options, struct_size, creature_defaults(), "tm_creature_options");
  TM_CATCH(nullptr)
}

const char* tm_creature_class_name(tm_creature_class creature) noexcept {
  if (creature < 0 || creature >= tp::kCreatureClassCount) return nullptr;
  return tp::creature_class_name(static_cast<tp::CreatureClass>(creature));
}

tm_status tm_mesh_create_creature(tm_context* context, const tm_creature_options* creature,
                                  const tm_mesh_options* options, tm_mesh** out_mesh) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, out_mesh, "out_mesh is NULL");
  *out_mesh = nullptr;
  tm_creature_options c = creature_defaults();
  TM_REQUIRE(context, read_options(creature, c),
             "tm_creature_options.struct_size is below the first release's (use tm_creature_options_init)");
  TM_REQUIRE(context, c.creature >= 0 && c.creature < tp::kCreatureClassCount, "unknown tm_creature_class");
  MeshSettings s;
  tm_status st;
  if (!to_settings(context, options, s, st)) return st;
  TM_TRY
  tp::CreatureOptions o;
  o.creature = static_cast<tp::CreatureClass>(c.creature);
  o.limb_length_scale = c.limb_length_scale;
  o.pose_amplitude = c.pose_amplitude;
  o.seed = c.seed;
  o.resolution = c.resolution;
  o.noise = c.noise;
  *out_mesh = make_mesh(tp::make_creature(o), s);
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_describe_options_init(tm_describe_options* options, size_t struct_size) noexcept {
  TM_TRY
  return write_defaults(options, struct_size, describe_defaults(), "tm_describe_options");
  TM_CATCH(nullptr)
}

tm_status tm_heat_describe_options_init(tm_heat_describe_options* options, size_t struct_size) noexcept {
  TM_TRY
  return write_defaults(options, struct_size, heat_describe_defaults(), "tm_heat_describe_options");
  TM_CATCH(nullptr)
}

tm_status tm_distance_options_init(tm_distance_options* options, size_t struct_size) noexcept {
  TM_TRY
  return write_defaults(options, struct_size, distance_defaults(), "tm_distance_options");
  TM_CATCH(nullptr)
}

#define TM_LINK_INIT(T, defaults)                                \
  tm_status T##_init(T* options, size_t struct_size) noexcept {  \
    TM_TRY                                                       \
    return write_defaults(options, struct_size, defaults(), #T); \
    TM_CATCH(nullptr)                                            \
  }
TM_LINK_INIT(tm_bdla_describe_options, bdla_describe_defaults)
TM_LINK_INIT(tm_d2_describe_options, d2_describe_defaults)
TM_LINK_INIT(tm_mlsd_describe_options, mlsd_describe_defaults)
TM_LINK_INIT(tm_strings_describe_options, strings_describe_defaults)
TM_LINK_INIT(tm_mrg_describe_options, mrg_describe_defaults)
TM_LINK_INIT(tm_heat_distance_options, heat_distance_defaults)
TM_LINK_INIT(tm_fused_distance_options, fused_distance_defaults)
TM_LINK_INIT(tm_mlsd_distance_options, mlsd_distance_defaults)
TM_LINK_INIT(tm_strings_distance_options, strings_distance_defaults)
TM_LINK_INIT(tm_mrg_distance_options, mrg_distance_defaults)
#undef TM_LINK_INIT

namespace {

// The C options as the library's, every kind's checked (a bad field is refused even when the
// signatures compared are of another kind, so a mistake cannot wait for the first such pair). The
// shared fields are checked first, replaced by a link or not: a struct of garbage is refused
// before its next pointer is followed. Then each link's fields replace the shared ones of the
// same meaning, checked by the kind's own check.
bool to_distance_unguarded(const tm_context* ctx, const tm_distance_options* options, tp::DistanceOptions& out,
                           tm_status& st) {
  tm_distance_options o = distance_defaults();
  if (!read_options(options, o)) {
    st = report(ctx, TM_ERROR_INVALID_ARGUMENT,
                "tm_distance_options.struct_size is below the first release's (use tm_distance_options_init)");
    return false;
  }
  out.bdla.w_geodesic = o.w_geodesic;
  out.bdla.w_curvature = o.w_curvature;
  out.bdla.w_area = o.w_area;
  out.bdla.w_distance = o.w_distance;
  out.mlsd.w_t = o.mlsd_w_t;
  out.mlsd.w_s = o.mlsd_w_s;
  out.strings.alpha = o.strings_alpha;
  out.reeb.weight = o.mrg_weight;
  out.fused.strings_weight = o.fused_strings_weight;
  out.fused.heat_exponent = o.fused_heat_exponent;
  out.heat.spectrum_weight = o.heat_spectrum_weight;
  if (!check_link(
          ctx, "tm_distance_options", [&] { tp::check_distance_options(out); }, st))
    return false;
  OptionLinks links;
  if (!read_links(ctx, Chain::kDistance, o.next, links, nullptr, st)) return false;
  if (links.has(TM_OPTIONS_MLSD_DISTANCE)) {
    out.mlsd.w_t = links.mlsd_distance.w_t;
    out.mlsd.w_s = links.mlsd_distance.w_s;
    if (!check_link(
            ctx, "tm_mlsd_distance_options", [&] { tp::check_mlsd_distance_options(out.mlsd); }, st))
      return false;
  }
  if (links.has(TM_OPTIONS_STRINGS_DISTANCE)) {
    out.strings.alpha = links.strings_distance.alpha;
    if (!check_link(
            ctx, "tm_strings_distance_options", [&] { tp::check_string_distance_options(out.strings); }, st))
      return false;
  }
  if (links.has(TM_OPTIONS_MRG_DISTANCE)) {
    out.reeb.weight = links.mrg_distance.weight;
    if (!check_link(
            ctx, "tm_mrg_distance_options", [&] { tp::check_reeb_distance_options(out.reeb); }, st))
      return false;
  }
  if (links.has(TM_OPTIONS_FUSED_DISTANCE)) {
    out.fused.strings_weight = links.fused_distance.strings_weight;
    out.fused.heat_exponent = links.fused_distance.heat_exponent;
    if (!check_link(
            ctx, "tm_fused_distance_options", [&] { tp::check_fused_distance_options(out.fused); }, st))
      return false;
  }
  if (links.has(TM_OPTIONS_HEAT_DISTANCE)) {
    out.heat.spectrum_weight = links.heat_distance.spectrum_weight;
    if (!check_link(
            ctx, "tm_heat_distance_options", [&] { tp::check_heat_distance_options(out.heat); }, st))
      return false;
  }
  return true;
}

// to_distance_unguarded for the entry points that call it before their TM_TRY: nothing escapes.
bool to_distance(const tm_context* ctx, const tm_distance_options* options, tp::DistanceOptions& out, tm_status& st) {
  try {
    return to_distance_unguarded(ctx, options, out, st);
  } catch (const std::bad_alloc&) {
    st = report(ctx, TM_ERROR_OUT_OF_MEMORY, "out of memory");
  } catch (const std::exception& e) {
    st = report(ctx, TM_ERROR_INTERNAL, "internal error: %s", e.what());
  } catch (...) {
    st = report(ctx, TM_ERROR_INTERNAL, "internal error: unknown exception");
  }
  return false;
}

// The shared struct's fields of one kind as that kind's link, for the kinds without a link: one
// check and one conversion serve both.
tm_bdla_describe_options shared_bdla(const tm_describe_options& o) {
  tm_bdla_describe_options l = bdla_describe_defaults();
  l.seed_count = o.seed_count;
  l.normal_angle_threshold_deg = o.normal_angle_threshold_deg;
  return l;
}

tm_d2_describe_options shared_d2(const tm_describe_options& o) {
  tm_d2_describe_options l = d2_describe_defaults();
  l.sample_pairs = o.d2_sample_pairs;
  l.bins = o.d2_bins;
  l.seed = o.d2_seed;
  return l;
}

tm_strings_describe_options shared_strings(const tm_describe_options& o) {
  tm_strings_describe_options l = strings_describe_defaults();
  l.sdf_rays = o.strings_sdf_rays;
  l.exact_integral = o.strings_exact_integral;
  l.cone_angle_deg = o.strings_cone_angle_deg;
  l.base_vertices = o.strings_base_vertices;
  return l;
}

tm_mrg_describe_options shared_mrg(const tm_describe_options& o) {
  tm_mrg_describe_options l = mrg_describe_defaults();
  l.resolution = o.mrg_resolution;
  l.base_vertices = o.mrg_base_vertices;
  return l;
}

tm_heat_describe_options shared_heat(const tm_describe_options& o) {
  tm_heat_describe_options l = heat_describe_defaults();
  l.eigenpairs = o.heat_eigenpairs;
  l.spectrum = o.heat_spectrum;
  return l;
}

#define TM_LINK_REQUIRE(cond, ...)                              \
  do {                                                          \
    if (!(cond)) {                                              \
      st = report(ctx, TM_ERROR_INVALID_ARGUMENT, __VA_ARGS__); \
      return false;                                             \
    }                                                           \
  } while (0)

// A check function of the library on one kind's fields, its message as it is: the prefix it was
// given names the fields as the caller knows them ("d2_", "tm_d2_describe_options.").
bool check_fields(const tm_context* ctx, const std::function<void()>& check, tm_status& st) {
  try {
    check();
  } catch (const tp::Error& e) {
    st = report(ctx, TM_ERROR_INVALID_ARGUMENT, "%s", e.what());
    return false;
  }
  return true;
}

// One kind's C fields into its C++ options (which keep their other members): one conversion for
// the check and for describe.
void to_bdla(const tm_bdla_describe_options& b, tp::BdlaOptions& t) {
  t.seed_count = b.seed_count;
  t.normal_angle_threshold_deg = b.normal_angle_threshold_deg;
  t.min_final_fraction = b.min_final_fraction;
}

void to_d2(const tm_d2_describe_options& x, tp::D2Options& t) {
  t.sample_pairs = x.sample_pairs;
  t.bins = x.bins;
  t.seed = x.seed;
}

void to_mlsd(const tm_mlsd_describe_options& m, tp::MlsdFeatureOptions& t) {
  t.min_branch_fraction = m.min_branch_fraction;
  t.centre_samples = m.centre_samples;
  t.lsd.noise_filter = m.noise_filter != 0;
}

void to_mrg(const tm_mrg_describe_options& x, tp::MrgFeatureOptions& t) {
  t.graph.resolution = x.resolution;
  t.integral.base_vertices = x.base_vertices;
}

// The checks of one kind's parameters, for its shared fields (p: their prefix, "strings_") and for
// its link's ("tm_strings_describe_options."), so both give the same messages but for the names.
// BDLA's, D2's, MLSD's and MRG's bounds are the library's (check_bdla_options, ...): only what the
// C types can hold and the C++ ones cannot (an int flag, an enum value) is checked here.
bool check_bdla(const tm_context* ctx, const tm_bdla_describe_options& b, const char* p, tm_status& st) {
  tp::BdlaOptions t = tp::default_describe_topology();
  to_bdla(b, t);
  if (!check_fields(
          ctx, [&] { tp::check_bdla_options(t, p); }, st))
    return false;
  TM_LINK_REQUIRE(b.distances == TM_GEODESIC_DIJKSTRA || b.distances == TM_GEODESIC_HEAT ||
                      b.distances == TM_GEODESIC_FAST_MARCHING,
                  "%sdistances must be TM_GEODESIC_DIJKSTRA, TM_GEODESIC_HEAT or TM_GEODESIC_FAST_MARCHING", p);
  return true;
}

bool check_d2(const tm_context* ctx, const tm_d2_describe_options& x, const char* p, tm_status& st) {
  tp::D2Options t;
  to_d2(x, t);
  return check_fields(
      ctx, [&] { tp::check_d2_options(t, p); }, st);
}

bool check_mlsd(const tm_context* ctx, const tm_mlsd_describe_options& m, const char* p, tm_status& st) {
  tp::MlsdFeatureOptions t;
  to_mlsd(m, t);
  if (!check_fields(
          ctx, [&] { tp::check_mlsd_feature_options(t, p); }, st))
    return false;
  TM_LINK_REQUIRE(m.noise_filter == 0 || m.noise_filter == 1, "%snoise_filter must be 0 or 1", p);
  return true;
}

bool check_strings(const tm_context* ctx, const tm_strings_describe_options& x, const char* p, tm_status& st) {
  // The bounds of check_topological_string_options and check_shape_diameter_options, named by the
  // C fields (the SDF's fields are sdf.rays and sdf.cone_angle_deg there).
  TM_LINK_REQUIRE(x.sdf_rays >= 1 && x.sdf_rays <= tp::kMaxSdfRays, "%ssdf_rays must be in [1, %u]", p,
                  tp::kMaxSdfRays);
  TM_LINK_REQUIRE(x.exact_integral == 0 || x.exact_integral == 1, "%sexact_integral must be 0 or 1", p);
  TM_LINK_REQUIRE(x.cone_angle_deg > 0 && x.cone_angle_deg < 180, "%scone_angle_deg must be in (0, 180)", p);
  TM_LINK_REQUIRE(x.base_vertices >= 1 && x.base_vertices <= tp::kMaxStringsBaseVertices,
                  "%sbase_vertices must be in [1, %u]", p, tp::kMaxStringsBaseVertices);
  return true;
}

bool check_mrg(const tm_context* ctx, const tm_mrg_describe_options& x, const char* p, tm_status& st) {
  tp::MrgFeatureOptions t;
  to_mrg(x, t);
  return check_fields(
      ctx, [&] { tp::check_mrg_feature_options(t, p); }, st);
}

// The shared fields of every kind, checked before the chain is read (so a struct of garbage is
// refused before its next is followed), whatever links replace them; the heat fields only when no
// heat link replaces them (0.4.0's rule), in to_describe_kinds.
bool check_shared_describe(const tm_context* ctx, const tm_describe_options& o, tm_status& st) {
  return check_strings(ctx, shared_strings(o), "strings_", st) && check_mrg(ctx, shared_mrg(o), "mrg_", st) &&
         check_d2(ctx, shared_d2(o), "d2_", st) && check_bdla(ctx, shared_bdla(o), "", st);
}

// Each kind's describe parameters set in d: from its link when one is chained (and checked), else
// from the shared fields (checked by check_shared_describe). A link is checked whatever the kind
// described, as the shared fields always were.
bool to_describe_kinds(const tm_context* ctx, const tm_describe_options& o, const OptionLinks& links,
                       tp::DescribeOptions& d, tm_status& st) {
  {
    const bool linked = links.has(TM_OPTIONS_BDLA_DESCRIBE);
    const tm_bdla_describe_options b = linked ? links.bdla_describe : shared_bdla(o);
    if (linked && !check_bdla(ctx, b, "tm_bdla_describe_options.", st)) return false;
    to_bdla(b, d.topology);
    d.features.distances = to_solver(b.distances);
  }
  {
    const bool linked = links.has(TM_OPTIONS_D2_DESCRIBE);
    const tm_d2_describe_options x = linked ? links.d2_describe : shared_d2(o);
    if (linked && !check_d2(ctx, x, "tm_d2_describe_options.", st)) return false;
    to_d2(x, d.d2);
  }
  if (links.has(TM_OPTIONS_MLSD_DESCRIBE)) {  // the shared struct has no MLSD fields
    const tm_mlsd_describe_options& m = links.mlsd_describe;
    if (!check_mlsd(ctx, m, "tm_mlsd_describe_options.", st)) return false;
    to_mlsd(m, d.mlsd);
  }
  {
    const bool linked = links.has(TM_OPTIONS_STRINGS_DESCRIBE);
    const tm_strings_describe_options x = linked ? links.strings_describe : shared_strings(o);
    if (linked && !check_strings(ctx, x, "tm_strings_describe_options.", st)) return false;
    d.strings.sdf.rays = x.sdf_rays;
    d.strings.exact_integral_geodesic = x.exact_integral != 0;
    d.strings.sdf.cone_angle_deg = x.cone_angle_deg;
    d.strings.base_vertices = x.base_vertices;
    d.strings.tip_radius_factor = x.tip_radius_factor;
    d.strings.node_spacing_factor = x.node_spacing_factor;
    if (linked && !check_link(
                      ctx, "tm_strings_describe_options", [&] { tp::check_topological_string_options(d.strings); }, st))
      return false;
  }
  {
    const bool linked = links.has(TM_OPTIONS_MRG_DESCRIBE);
    const tm_mrg_describe_options x = linked ? links.mrg_describe : shared_mrg(o);
    if (linked && !check_mrg(ctx, x, "tm_mrg_describe_options.", st)) return false;
    to_mrg(x, d.mrg);
  }
  {
    const bool linked = links.has(TM_OPTIONS_HEAT_DESCRIBE);
    const tm_heat_describe_options h = linked ? links.heat_describe : shared_heat(o);
    d.heat.eigenpairs = h.eigenpairs;
    d.heat.times = h.times;
    d.heat.min_time = h.min_time;
    d.heat.max_time = h.max_time;
    d.heat.quantiles = h.quantiles;
    d.heat.spectrum = h.spectrum;
    if (linked) {  // the heat kernel's own check names the link's fields
      if (!check_link(
              ctx, "tm_heat_describe_options", [&] { tp::check_heat_kernel_options(d.heat); }, st))
        return false;
    } else {
      TM_LINK_REQUIRE(h.eigenpairs >= 1 && h.eigenpairs <= tp::kMaxHeatEigenpairs,
                      "heat_eigenpairs must be in [1, 1000]");
      TM_LINK_REQUIRE(h.spectrum < h.eigenpairs, "heat_spectrum must be below heat_eigenpairs");
    }
  }
  return true;
}
#undef TM_LINK_REQUIRE

}  // namespace

tm_status tm_signature_compute(tm_context* context, const tm_mesh* mesh, const tm_describe_options* options,
                               tm_signature** out_signature) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, out_signature, "out_signature is NULL");
  *out_signature = nullptr;
  TM_REQUIRE(context, mesh, "mesh is NULL");
  tm_describe_options o = describe_defaults();
  TM_REQUIRE(context, read_options(options, o),
             "tm_describe_options.struct_size is below the first release's (use tm_describe_options_init)");
  TM_REQUIRE(context, o.kind >= 0 && tp::find_kind(static_cast<tp::SignatureKind>(o.kind)),
             "unknown tm_signature_kind (TM_SIGNATURE_BDLA, TM_SIGNATURE_D2, TM_SIGNATURE_MLSD, "
             "TM_SIGNATURE_STRINGS, TM_SIGNATURE_MRG, TM_SIGNATURE_FUSED or TM_SIGNATURE_HEAT)");
  TM_TRY
  OptionLinks links;
  tp::DescribeOptions d;
  d.kind = static_cast<tp::SignatureKind>(o.kind);
  tm_status st = TM_OK;
  if (!check_shared_describe(context, o, st)) return st;
  if (!read_links(context, Chain::kDescribe, o.next, links, nullptr, st)) return st;
  if (!to_describe_kinds(context, o, links, d, st)) return st;
  // The shared heat fields' other parameters are the kernel's defaults: checked where they are used.
  if (d.kind == tp::SignatureKind::kHeat || d.kind == tp::SignatureKind::kFused) tp::check_heat_kernel_options(d.heat);
  d.max_vertices = o.max_vertices;
  d.max_faces = o.max_faces;
  d.max_memory_bytes = o.max_memory_bytes;
  TM_REQUIRE(context, o.proxy_vertices == 0 || o.proxy_vertices >= 4, "proxy_vertices must be 0 or at least 4");
  d.proxy_vertices = o.proxy_vertices;
  if (o.progress) {
    const tm_progress_fn fn = o.progress;
    void* user = o.progress_user_data;
    d.progress = [fn, user](double fraction, const char* stage) { return fn(user, fraction, stage) == 0; };
  }
  tp::BdlaResult regions;
  auto sig = std::make_unique<tm_signature_s>();
  sig->signature = tp::describe_mesh(mesh->mesh, d, &regions);
  sig->region_of_vertex = std::move(regions.region_of_vertex);
  *out_signature = sig.release();
  return TM_OK;
  TM_CATCH(context)
}

void tm_signature_destroy(tm_signature* signature) noexcept {
  delete signature;
}

tm_status tm_signature_distance(tm_context* context, const tm_signature* a, const tm_signature* b,
                                const tm_distance_options* options, double* out_distance) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, a && b, "signature is NULL");
  TM_REQUIRE(context, out_distance, "out_distance is NULL");
  tp::DistanceOptions d;
  tm_status st;
  if (!to_distance(context, options, d, st)) return st;
  TM_TRY
  *out_distance = tp::signature_distance(a->signature, b->signature, d);
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_signature_match(tm_context* context, const tm_signature* a, const tm_signature* b,
                             const tm_distance_options* options, tm_flow* out, size_t capacity, size_t* out_count,
                             double* out_distance) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, a && b, "signature is NULL");
  TM_REQUIRE(context, out_count, "out_count is NULL");
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  tp::DistanceOptions d;
  tm_status st;
  if (!to_distance(context, options, d, st)) return st;
  TM_TRY
  const tp::SignatureMatch m = tp::signature_match(a->signature, b->signature, d);
  *out_count = m.flow.size();
  if (out_distance) *out_distance = m.distance;
  if (!out) return TM_OK;
  if (capacity < m.flow.size())
    return report(context, TM_ERROR_BUFFER_TOO_SMALL, "the flow has %zu entries", m.flow.size());
  for (size_t i = 0; i < m.flow.size(); ++i) out[i] = {m.flow[i].from, m.flow[i].to, m.flow[i].mass, m.cost[i]};
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_signature_feature_count(tm_context* context, const tm_signature* signature, size_t* out_count) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, signature && out_count, "NULL argument");
  TM_TRY
  const tp::Signature& s = signature->signature;
  const auto read = tp::kind_entry(s.kind()).read_features;
  *out_count = read ? read(s).size() : 0;
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_signature_get_kind(tm_context* context, const tm_signature* signature,
                                tm_signature_kind* out_kind) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, signature && out_kind, "NULL argument");
  *out_kind = static_cast<tm_signature_kind>(signature->signature.kind());
  return TM_OK;
}

tm_status tm_signature_get_features(tm_context* context, const tm_signature* signature, tm_feature* out,
                                    size_t capacity) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, signature, "signature is NULL");
  TM_TRY
  const tp::Signature& s = signature->signature;
  const auto read = tp::kind_entry(s.kind()).read_features;
  const std::vector<tp::FeatureRecord> f = read ? read(s) : std::vector<tp::FeatureRecord>{};
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  if (capacity < f.size())
    return report(context, TM_ERROR_BUFFER_TOO_SMALL, "the signature has %zu features", f.size());
  for (size_t i = 0; i < f.size(); ++i) {
    tm_feature& o = out[i];
    o.kind = f[i].kind == tp::FeatureKind::kRing ? TM_FEATURE_RING : TM_FEATURE_POINT;
    o.vertex = f[i].vertex;
    o.region = f[i].region;
    for (int k = 0; k < 3; ++k) o.position[k] = f[i].position[k];
    o.weight = f[i].weight;
    o.geodesic_sum = f[i].geodesic_sum;
  }
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_signature_get_vertex_regions(tm_context* context, const tm_signature* signature, uint32_t* out,
                                          size_t capacity) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, signature, "signature is NULL");
  const auto& r = signature->region_of_vertex;
  TM_REQUIRE(context, !r.empty(),
             "this signature has no vertex regions (it was loaded, or it is not a BDLA signature)");
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  if (capacity < r.size()) return report(context, TM_ERROR_BUFFER_TOO_SMALL, "regions need %zu values", r.size());
  std::copy(r.begin(), r.end(), out);
  return TM_OK;
}

tm_status tm_signature_vertex_region_count(tm_context* context, const tm_signature* signature,
                                           size_t* out_count) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, signature && out_count, "NULL argument");
  *out_count = signature->region_of_vertex.size();
  return TM_OK;
}

tm_status tm_signature_serialize(tm_context* context, const tm_signature* signature, void* out, size_t capacity,
                                 size_t* out_size) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, signature && out_size, "NULL argument");
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  TM_TRY
  // The size from the counts: a size query or a short buffer encodes nothing.
  const size_t need = tp::serialized_signature_size(signature->signature);
  *out_size = need;
  if (!out) return TM_OK;
  if (capacity < need) return report(context, TM_ERROR_BUFFER_TOO_SMALL, "the signature needs %zu bytes", need);
  const std::string bytes = tp::serialize_signature(signature->signature);
  if (bytes.size() != need)
    return report(context, TM_ERROR_INTERNAL, "the signature took %zu bytes, not the %zu computed", bytes.size(), need);
  std::memcpy(out, bytes.data(), bytes.size());
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_signature_deserialize(tm_context* context, const void* data, size_t size,
                                   tm_signature** out_signature) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, out_signature, "out_signature is NULL");
  *out_signature = nullptr;
  TM_REQUIRE(context, data || size == 0, "data is NULL");
  TM_TRY
  auto sig = std::make_unique<tm_signature_s>();
  sig->signature = tp::deserialize_signature(static_cast<const uint8_t*>(data), size);
  *out_signature = sig.release();
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_signature_save(tm_context* context, const tm_signature* signature, const char* path) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, signature, "signature is NULL");
  TM_REQUIRE(context, path && *path, "path is NULL or empty");
  TM_TRY
  const std::string bytes = tp::serialize_signature(signature->signature);
  tp::write_file_atomically(path, bytes.data(), bytes.size());
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_signature_load(tm_context* context, const char* path, tm_signature** out_signature) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, out_signature, "out_signature is NULL");
  *out_signature = nullptr;
  TM_REQUIRE(context, path && *path, "path is NULL or empty");
  TM_TRY
  const std::vector<uint8_t> bytes = tp::read_whole_file(path, 1u << 26);
  auto sig = std::make_unique<tm_signature_s>();
  try {
    sig->signature = tp::deserialize_signature(bytes.data(), bytes.size());
  } catch (const tp::Error& e) {
    throw tp::Error(e.code(), std::string(path) + ": " + e.what());
  }
  *out_signature = sig.release();
  return TM_OK;
  TM_CATCH(context)
}

// ---------------------------------------------------------------------------------------------
// Metric index

struct tm_index_s {
  explicit tm_index_s(tp::SignatureIndex&& i) : index(std::move(i)) {}
  tp::SignatureIndex index;
  tm_progress_fn progress = nullptr;
  void* progress_user_data = nullptr;
};

namespace {

void fill_stats(const tp::IndexQueryStats& s, tm_index_query_stats* out) {
  if (!out) return;
  tm_index_query_stats o;
  std::memset(&o, 0, sizeof o);
  o.struct_size = sizeof o;
  o.entries = s.entries;
  o.exact_evaluations = s.exact_evaluations;
  o.lower_bounds = s.lower_bounds;
  o.nodes_visited = s.nodes_visited;
  o.refined = s.refined;
  write_result(out, o);
}

tm_status copy_hits(tm_context* ctx, const std::vector<tp::IndexHit>& hits, tm_index_hit* out, size_t capacity,
                    size_t* out_count) {
  *out_count = hits.size();
  if (!out && capacity == 0) return TM_OK;
  if (capacity < hits.size())
    return report(ctx, TM_ERROR_BUFFER_TOO_SMALL, "%zu hits do not fit a buffer of %zu", hits.size(), capacity);
  for (size_t i = 0; i < hits.size(); ++i) out[i] = {hits[i].id, hits[i].distance};
  return TM_OK;
}

// tm_index_knn's and tm_index_query_mesh's answer to a size query or a short buffer: min(k, size),
// known without describing or searching. Returns false when the call has to run.
bool knn_count_only(tm_context* ctx, const tm_index_s& index, size_t k, const tm_index_hit* out, size_t capacity,
                    size_t* out_count, tm_index_query_stats* stats, tm_status& st) {
  const size_t count = std::min(k, index.index.size());
  if (out && capacity >= count) return false;
  *out_count = count;
  if (stats) fill_stats(tp::IndexQueryStats{}, stats);
  st = out ? report(ctx, TM_ERROR_BUFFER_TOO_SMALL, "%zu hits do not fit a buffer of %zu", count, capacity) : TM_OK;
  return true;
}

bool check_stats(tm_context* ctx, tm_index_query_stats* stats, tm_status& st) {
  if (stats && caller_end<tm_index_query_stats>(stats->struct_size) == 0) {
    st = report(ctx, TM_ERROR_INVALID_ARGUMENT, "tm_index_query_stats.struct_size is below the first release's");
    return false;
  }
  return true;
}

}  // namespace

tm_status tm_batch_options_init(tm_batch_options* options, size_t struct_size) noexcept {
  TM_TRY
  return write_defaults(options, struct_size, batch_defaults(), "tm_batch_options");
  TM_CATCH(nullptr)
}

tm_status tm_signature_compute_batch(tm_context* context, const tm_mesh* const* meshes, size_t count,
                                     const tm_describe_options* describe, const tm_batch_options* batch,
                                     tm_signature** out_signatures) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, count == 0 || (meshes && out_signatures), "meshes or out_signatures is NULL");
  tm_batch_options b = batch_defaults();
  TM_REQUIRE(context, read_options(batch, b),
             "tm_batch_options.struct_size is below the first release's (use tm_batch_options_init)");
  TM_REQUIRE(context, b.num_threads <= 256, "num_threads must be at most 256");
  for (size_t i = 0; i < count; ++i) out_signatures[i] = nullptr;
  for (size_t i = 0; i < count; ++i) TM_REQUIRE(context, meshes[i], "mesh %zu is NULL", i);
  // The describe options without their own progress callback (workers must not call into the host).
  tm_describe_options d = describe_defaults();
  TM_REQUIRE(context, read_options(describe, d),
             "tm_describe_options.struct_size is below the first release's (use tm_describe_options_init)");
  d.progress = nullptr;
  d.progress_user_data = nullptr;
  TM_TRY
  std::atomic<size_t> next{0}, done{0};
  std::atomic<bool> stop{false};
  std::mutex first_mutex;
  tm_status first_status = TM_OK;
  size_t first_at = 0;
  std::string first_message;
  // Every thread, this one included, holds each mesh's log lines back; this thread passes them to
  // the host in mesh order as the meshes before them are finished (no host callback on a worker).
  const bool holds = context->options.log_callback != nullptr;
  std::vector<std::vector<HeldLog>> held(holds ? count : 0);
  std::unique_ptr<std::atomic<bool>[]> finished(holds ? new std::atomic<bool>[count] : nullptr);
  for (size_t i = 0; holds && i < count; ++i) finished[i].store(false, std::memory_order_relaxed);
  size_t replayed = 0;
  auto replay = [&](bool all) {  // on the calling thread only; `all` once every worker is joined
    for (; holds && replayed < count && (all || finished[replayed].load(std::memory_order_acquire)); ++replayed) {
      for (const HeldLog& line : held[replayed]) context->log(line.level, line.message.c_str());
      std::vector<HeldLog>().swap(held[replayed]);
    }
  };
  auto work_one = [&](size_t i) {
    tm_signature* sig = nullptr;
    if (holds) t_held_log = &held[i];
    const tm_status st = tm_signature_compute(context, meshes[i], &d, &sig);
    t_held_log = nullptr;
    if (st != TM_OK) {
      std::lock_guard<std::mutex> lock(first_mutex);
      if (first_status == TM_OK || i < first_at) {
        first_status = st;
        first_at = i;
        first_message = tm_context_last_error(context);
      }
      stop = true;
    }
    out_signatures[i] = sig;
    if (holds) finished[i].store(true, std::memory_order_release);
    ++done;
  };
  auto worker = [&] {
    for (size_t i; !stop && (i = next++) < count;) work_one(i);
  };
  const uint32_t threads = std::max<uint32_t>(1, b.num_threads);
  std::vector<std::thread> pool;
  try {
    for (uint32_t t = 1; t < threads && t < count; ++t) pool.emplace_back(worker);
  } catch (...) {
    stop = true;
    for (auto& th : pool) th.join();
    replay(true);
    throw;
  }
  bool cancelled = false;
  for (size_t i; !stop && (i = next++) < count;) {
    work_one(i);
    replay(false);
    if (b.progress && b.progress(b.progress_user_data, static_cast<double>(done.load()) / count, "describe") != 0) {
      cancelled = true;
      stop = true;
    }
  }
  for (auto& th : pool) th.join();
  replay(true);
  if (!cancelled && first_status == TM_OK && b.progress && count &&
      b.progress(b.progress_user_data, 1.0, "describe") != 0)
    cancelled = true;
  if (cancelled || first_status != TM_OK) {
    for (size_t i = 0; i < count; ++i) {
      tm_signature_destroy(out_signatures[i]);
      out_signatures[i] = nullptr;
    }
    if (cancelled && first_status == TM_OK) return report(context, TM_ERROR_CANCELLED, "batch description cancelled");
    return report(context, first_status, "mesh %zu: %s", first_at, first_message.c_str());
  }
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_index_options_init(tm_index_options* options, size_t struct_size) noexcept {
  TM_TRY
  return write_defaults(options, struct_size, index_defaults(), "tm_index_options");
  TM_CATCH(nullptr)
}

tm_status tm_index_create(tm_context* context, const tm_index_options* options, tm_index** out_index) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, out_index, "out_index is NULL");
  *out_index = nullptr;
  tm_index_options o = index_defaults();
  TM_REQUIRE(context, read_options(options, o),
             "tm_index_options.struct_size is below the first release's (use tm_index_options_init)");
  // A caller of the 0.2 layout made BDLA indexes (the only kind then).
  if (options && caller_end<tm_index_options>(options->struct_size) < TM_FIELD_END(tm_index_options, kind))
    o.kind = TM_SIGNATURE_BDLA;
  {
    std::string why;
    TM_REQUIRE(context, tp::index_kind_supported(static_cast<tp::SignatureKind>(o.kind), &why), "%s", why.c_str());
  }
  tp::IndexOptions io;
  tm_status st;
  tp::DistanceOptions distance;
  if (!to_distance(context, o.distance, distance, st)) return st;
  io.kind = static_cast<tp::SignatureKind>(o.kind);
  io.distance = distance;
  TM_REQUIRE(context, o.leaf_size >= 1 && o.leaf_size <= 4096, "leaf_size must be in [1, 4096]");
  TM_REQUIRE(context, o.num_threads <= 256, "num_threads must be at most 256");
  if (o.refine_factor == 0) o.refine_factor = tp::IndexOptions{}.refine_factor;
  TM_REQUIRE(context, o.refine_factor <= 1000, "refine_factor must be in [1, 1000] (0: the default, 10)");
  io.refine_factor = o.refine_factor;
  io.leaf_size = o.leaf_size;
  io.num_threads = o.num_threads;
  io.seed = o.seed;
  TM_TRY
  auto index = std::make_unique<tm_index_s>(tp::SignatureIndex(io));
  index->progress = o.progress;
  index->progress_user_data = o.progress_user_data;
  *out_index = index.release();
  return TM_OK;
  TM_CATCH(context)
}

void tm_index_destroy(tm_index* index) noexcept {
  delete index;
}

tm_status tm_index_add(tm_context* context, tm_index* index, uint64_t id, const tm_signature* signature) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, index && signature, "index or signature is NULL");
  TM_TRY
  index->index.add(id, signature->signature);
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_index_add_batch(tm_context* context, tm_index* index, const uint64_t* ids,
                             const tm_signature* const* signatures, size_t count) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, index, "index is NULL");
  TM_REQUIRE(context, count == 0 || (ids && signatures), "ids or signatures is NULL");
  TM_TRY
  std::vector<uint64_t> id_list(ids, ids + count);
  std::vector<const tp::Signature*> list(count);
  for (size_t i = 0; i < count; ++i) {
    if (!signatures[i]) return report(context, TM_ERROR_INVALID_ARGUMENT, "signature %zu is NULL", i);
    list[i] = &signatures[i]->signature;
  }
  const tm_progress_fn fn = index->progress;
  void* const user = index->progress_user_data;
  tp::SignatureIndex::Progress progress;
  if (fn) {
    progress = [fn, user](size_t done, size_t total) {
      const double f = total ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
      return fn(user, f, "index build") == 0;
    };
  }
  if (!index->index.add_batch(id_list, list, progress))
    return report(context, TM_ERROR_CANCELLED, "index build cancelled by the progress callback");
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_index_remove(tm_context* context, tm_index* index, uint64_t id) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, index, "index is NULL");
  TM_TRY
  if (!index->index.remove(id))
    return report(context, TM_ERROR_OUT_OF_RANGE, "id %llu is not in the index", static_cast<unsigned long long>(id));
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_index_rebuild(tm_context* context, tm_index* index) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, index, "index is NULL");
  TM_TRY
  index->index.rebuild();
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_index_size(tm_context* context, const tm_index* index, size_t* out_size) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, index && out_size, "index or out_size is NULL");
  TM_TRY
  *out_size = index->index.size();
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_index_get_info(tm_context* context, const tm_index* index, tm_index_info* info) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, index && info, "index or info is NULL");
  TM_REQUIRE(context, caller_end<tm_index_info>(info->struct_size) != 0,
             "tm_index_info.struct_size is below the first release's (set it to sizeof)");
  TM_TRY
  const tp::IndexMemory m = index->index.memory();
  const tp::IndexOptions& o = index->index.options();
  tm_index_info out;
  std::memset(&out, 0, sizeof out);
  out.struct_size = sizeof out;
  out.entries = m.entries;
  out.tree_depth = index->index.tree_depth();
  out.signature_bytes = m.signature_bytes;
  out.index_bytes = m.index_bytes;
  out.leaf_size = o.leaf_size;
  out.uses_flann = index->index.uses_flann() ? 1 : 0;
  out.kind = static_cast<tm_signature_kind>(o.kind);
  out.exact = index->index.exact() ? 1 : 0;
  out.refine_factor = index->index.exact() ? 0 : o.refine_factor;
  write_result(info, out);
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_index_get_distance_options(tm_context* context, const tm_index* index, tm_distance_options* out) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, index && out, "index or out is NULL");
  TM_REQUIRE(context, caller_end<tm_distance_options>(out->struct_size) != 0,
             "tm_distance_options.struct_size is below the first release's (use tm_distance_options_init)");
  TM_TRY
  const tp::DistanceOptions& x = index->index.options().distance;
  // The caller's chain, refused as an input chain would be, before anything is written.
  OptionLinks links;
  ChainLinks chain;
  const bool has_next = caller_end<tm_distance_options>(out->struct_size) >= TM_FIELD_END(tm_distance_options, next);
  const void* next = has_next ? out->next : nullptr;
  tm_status st = TM_OK;
  if (!read_links(context, Chain::kDistance, next, links, &chain, st)) return st;
  tm_distance_options d = distance_defaults();
  d.w_geodesic = x.bdla.w_geodesic;
  d.w_curvature = x.bdla.w_curvature;
  d.w_area = x.bdla.w_area;
  d.w_distance = x.bdla.w_distance;
  d.mlsd_w_t = x.mlsd.w_t;
  d.mlsd_w_s = x.mlsd.w_s;
  d.strings_alpha = x.strings.alpha;
  d.mrg_weight = x.reeb.weight;
  d.fused_strings_weight = x.fused.strings_weight;
  d.fused_heat_exponent = x.fused.heat_exponent;
  d.heat_spectrum_weight = x.heat.spectrum_weight;
  d.next = next;
  links.heat_distance.spectrum_weight = x.heat.spectrum_weight;
  links.fused_distance.strings_weight = x.fused.strings_weight;
  links.fused_distance.heat_exponent = x.fused.heat_exponent;
  links.mlsd_distance.w_t = x.mlsd.w_t;
  links.mlsd_distance.w_s = x.mlsd.w_s;
  links.strings_distance.alpha = x.strings.alpha;
  links.mrg_distance.weight = x.reeb.weight;
  write_result(out, d);
  // The header types next as const (it is read everywhere else); here the caller's links are its
  // own writable structs, as the header says.
  for (int i = 0; i < chain.count; ++i) chain.type[i]->write(const_cast<void*>(chain.link[i]), links);
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_index_verify(tm_context* context, const tm_index* index) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, index, "index is NULL");
  TM_TRY
  index->index.verify();
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_index_contains(tm_context* context, const tm_index* index, uint64_t id, int32_t* out_contains) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, index && out_contains, "index or out_contains is NULL");
  TM_TRY
  *out_contains = index->index.contains(id) ? 1 : 0;
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_index_ids(tm_context* context, const tm_index* index, uint64_t* out, size_t capacity,
                       size_t* out_count) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, index && out_count, "index or out_count is NULL");
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  TM_TRY
  const std::vector<uint64_t> ids = index->index.ids();
  *out_count = ids.size();
  if (!out) return TM_OK;
  if (capacity < ids.size()) return report(context, TM_ERROR_BUFFER_TOO_SMALL, "the id buffer is too small");
  std::copy(ids.begin(), ids.end(), out);
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_index_set_label(tm_context* context, tm_index* index, uint64_t id, const char* label) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, index && label, "index or label is NULL");
  TM_TRY
  index->index.set_label(id, label);
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_index_get_label(tm_context* context, const tm_index* index, uint64_t id, char* out, size_t capacity,
                             size_t* out_size) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, index && out_size, "index or out_size is NULL");
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  TM_TRY
  const std::string label = index->index.label(id);
  *out_size = label.size() + 1;
  if (!out) return TM_OK;
  if (capacity < label.size() + 1) return report(context, TM_ERROR_BUFFER_TOO_SMALL, "the label buffer is too small");
  std::memcpy(out, label.c_str(), label.size() + 1);
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_index_knn(tm_context* context, const tm_index* index, const tm_signature* query, size_t k,
                       tm_index_hit* out, size_t capacity, size_t* out_count, tm_index_query_stats* stats) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, index && query && out_count, "index, query or out_count is NULL");
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  tm_status st;
  if (!check_stats(context, stats, st)) return st;
  TM_TRY
  if (knn_count_only(context, *index, k, out, capacity, out_count, stats, st)) return st;
  tp::IndexQueryStats s;
  const auto hits = index->index.knn(query->signature, k, &s);
  fill_stats(s, stats);
  return copy_hits(context, hits, out, capacity, out_count);
  TM_CATCH(context)
}

tm_status tm_index_range(tm_context* context, const tm_index* index, const tm_signature* query, double radius,
                         tm_index_hit* out, size_t capacity, size_t* out_count, tm_index_query_stats* stats) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, index && query && out_count, "index, query or out_count is NULL");
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  TM_REQUIRE(context, radius >= 0 && std::isfinite(radius), "radius must be finite and non-negative");
  tm_status st;
  if (!check_stats(context, stats, st)) return st;
  TM_TRY
  tp::IndexQueryStats s;
  const auto hits = index->index.range(query->signature, radius, &s);
  fill_stats(s, stats);
  return copy_hits(context, hits, out, capacity, out_count);
  TM_CATCH(context)
}

tm_status tm_index_query_mesh(tm_context* context, const tm_index* index, const tm_mesh* mesh,
                              const tm_describe_options* describe, size_t k, tm_index_hit* out, size_t capacity,
                              size_t* out_count, tm_index_query_stats* stats) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, index && mesh && out_count, "index, mesh or out_count is NULL");
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  tm_status st0;
  if (!check_stats(context, stats, st0)) return st0;
  TM_TRY
  // Answered as tm_index_knn's, before describing the mesh.
  if (knn_count_only(context, *index, k, out, capacity, out_count, stats, st0)) return st0;
  TM_CATCH(context)
  tm_signature* sig = nullptr;
  // Without describe options, the index's kind with its defaults.
  tm_describe_options d = describe_defaults();
  d.kind = static_cast<tm_signature_kind>(index->index.kind());
  const tm_status st = tm_signature_compute(context, mesh, describe ? describe : &d, &sig);
  if (st != TM_OK) return st;
  const tm_status r = tm_index_knn(context, index, sig, k, out, capacity, out_count, stats);
  tm_signature_destroy(sig);
  return r;
}

tm_status tm_index_serialize(tm_context* context, const tm_index* index, void* out, size_t capacity,
                             size_t* out_size) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, index && out_size, "index or out_size is NULL");
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  TM_TRY
  // The size from the counts: a size query or a short buffer encodes nothing.
  const size_t need = tp::serialized_index_size(index->index);
  *out_size = need;
  if (!out) return TM_OK;
  if (capacity < need) return report(context, TM_ERROR_BUFFER_TOO_SMALL, "the index needs %zu bytes", need);
  const std::string bytes = tp::serialize_index(index->index);
  // A writer on another thread may have changed the index since the size was taken.
  *out_size = bytes.size();
  if (capacity < bytes.size())
    return report(context, TM_ERROR_BUFFER_TOO_SMALL, "the index needs %zu bytes", bytes.size());
  std::memcpy(out, bytes.data(), bytes.size());
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_index_deserialize(tm_context* context, const void* data, size_t size, tm_index** out_index) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, out_index, "out_index is NULL");
  *out_index = nullptr;
  TM_REQUIRE(context, data || size == 0, "data is NULL");
  TM_TRY
  auto index = std::make_unique<tm_index_s>(tp::deserialize_index(static_cast<const uint8_t*>(data), size));
  *out_index = index.release();
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_index_save(tm_context* context, const tm_index* index, const char* path) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, index, "index is NULL");
  TM_REQUIRE(context, path && *path, "path is NULL or empty");
  TM_TRY
  tp::save_index_file(index->index, path);
  return TM_OK;
  TM_CATCH(context)
}

tm_status tm_index_load(tm_context* context, const char* path, tm_index** out_index) noexcept {
  if (!context) return TM_ERROR_INVALID_ARGUMENT;
  context->clear_error();
  TM_REQUIRE(context, out_index, "out_index is NULL");
  *out_index = nullptr;
  TM_REQUIRE(context, path && *path, "path is NULL or empty");
  TM_TRY
  *out_index = std::make_unique<tm_index_s>(tp::load_index_file(path)).release();
  return TM_OK;
  TM_CATCH(context)
}

}  // extern "C"
