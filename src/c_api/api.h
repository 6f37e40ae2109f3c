// The C ABI's internals, shared by the files of src/c_api/ (not installed): the handles, the
// per-thread error store's entry points, the entry macros, the frozen struct layouts and the
// options readers more than one file needs. What one file alone uses stays in that file.
#pragma once

#include "topomatch.h"

#include "core/error.h"
#include "geodesic/integral_geodesic.h"
#include "geometry/measures.h"
#include "io/mesh_io.h"
#include "io/triangle_soup.h"
#include "kinds/signature_distance.h"
#include "mesh/repair.h"
#include "mesh/surface_mesh.h"
#include "mesh/topology.h"
#include "signature/signature.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace tp = topomatch;

struct tm_context_s {
  tm_context_s(const tm_context_options& o, uint64_t context_id) : options(o), id(context_id) {}
  tm_context_options options;
  const uint64_t id;  // never reused, so a new context at a freed one's address starts without a message

  void clear_error() const noexcept;
  bool logs(int32_t level) const noexcept { return options.log_callback && level <= options.log_level; }
  void log(int32_t level, const char* message) const noexcept;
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

namespace topomatch::capi {

// A log line held back on a batch's worker thread, to be passed to the host on the calling thread.
struct HeldLog {
  int32_t level;
  std::string message;
};

// Set on a thread (NULL: cleared) while it describes one mesh of a batch: the context's log lines go
// to `lines` instead of to the host, which hears them on the calling thread, in mesh order (the
// header's thread contract).
void hold_log(std::vector<HeldLog>* lines) noexcept;

void clear_no_context_error() noexcept;

// Sets the calling thread's message for ctx (NULL: its context-less one, which tm_context_last_error
// (NULL) returns for the *_init functions and tm_context_create) from a printf format, logs it, and
// returns status. Allocates nothing, so it is safe in a handler of std::bad_alloc.
__attribute__((format(printf, 3, 4))) tm_status report(const tm_context* ctx, tm_status status, const char* format,
                                                       ...) noexcept;

}  // namespace topomatch::capi

namespace topomatch::capi {

// The one epilogue: inside a catch handler, the exception being handled (rethrown and caught here, a
// Lippincott function) as its status and message. Every exception, `...` included, becomes one; the
// handlers allocate nothing (report writes into fixed buffers, e.what() is already built), so
// std::bad_alloc is reported like any other.
tm_status report_exception(const tm_context* ctx) noexcept;

// The one prologue. For a context entry point: a NULL context is TM_ERROR_INVALID_ARGUMENT with no
// message (there is nowhere to put one), else the calling thread's message for it is cleared. For
// the context-less ones (the *_init functions, tm_context_create, tm_capabilities,
// tm_signature_kind_get_info: TM_API_BEGIN(nullptr)), the thread's context-less message is cleared.
inline bool begin_call(const tm_context* ctx) noexcept {
  if (!ctx) return false;
  ctx->clear_error();
  return true;
}
inline bool begin_call(std::nullptr_t) noexcept {
  clear_no_context_error();
  return true;
}

}  // namespace topomatch::capi

// Every entry point that returns a tm_status is written the same way (embree's RTC_CATCH_BEGIN/END):
//
//   tm_status tm_x(tm_context* context, ...) noexcept {
//     TM_API_BEGIN(context)
//     TM_REQUIRE(context, ...);  // every argument, before the body
//     ...                        // the body
//     TM_API_END(context)
//   }
//
// so that no exception escapes into the host and the header's TM_NOEXCEPT holds.
#define TM_API_BEGIN(ctx)                                                    \
  if (!::topomatch::capi::begin_call(ctx)) return TM_ERROR_INVALID_ARGUMENT; \
  try {
#define TM_API_END(ctx)                              \
  }                                                  \
  catch (...) {                                      \
    return ::topomatch::capi::report_exception(ctx); \
  }

#define TM_REQUIRE(ctx, cond, ...)                                                              \
  do {                                                                                          \
    if (!(cond)) return ::topomatch::capi::report(ctx, TM_ERROR_INVALID_ARGUMENT, __VA_ARGS__); \
  } while (0)

namespace topomatch::capi {

// ---------------------------------------------------------------------------------------------
// Array outputs (include/topomatch.h, Conventions): out, capacity and, where the function has one,
// out_count. The entry point has refused out = NULL with capacity > 0 (TM_REQUIRE) before these.

// Whether a result of `length` elements is to be copied into out. Sets *out_count (when the
// function has one) to the length; true when out holds the result. Otherwise st is the answer:
// TM_OK for a size query (out = NULL), or TM_ERROR_BUFFER_TOO_SMALL for a capacity below the
// length, with the message `too_small`, a printf format given the length and the capacity (two
// size_t, in that order; it may use the first, both or neither). Without out_count, out = NULL with
// capacity 0 is a short buffer unless the result is empty.
inline bool room_for(const tm_context* ctx, size_t length, const void* out, size_t capacity, size_t* out_count,
                     const char* too_small, tm_status& st) noexcept {
  if (out_count) {
    *out_count = length;
    if (!out) {
      st = TM_OK;
      return false;
    }
  }
  if (capacity < length) {
    st = report(ctx, TM_ERROR_BUFFER_TOO_SMALL, too_small, length, capacity);
    return false;
  }
  return true;
}

// Whether source's data() is an array of Out (a std::vector<Out>, a std::string for char), copied whole.
template <class Source, class Out, class = void>
struct HoldsArrayOf : std::false_type {};
template <class Source, class Out>
struct HoldsArrayOf<Source, Out, std::void_t<decltype(std::declval<const Source&>().data())>>
    : std::is_same<std::remove_cv_t<std::remove_pointer_t<decltype(std::declval<const Source&>().data())>>, Out> {};

// An array result into the caller's buffer: room_for, then the copy. source is a sized, indexed
// sequence (a std::vector, a std::string, elements(n, at)) whose elements convert to Out.
template <class Source, class Out>
tm_status copy_out(const tm_context* ctx, const Source& source, Out* out, size_t capacity, size_t* out_count,
                   const char* too_small) {
  tm_status st = TM_OK;
  if (!room_for(ctx, source.size(), out, capacity, out_count, too_small, st)) return st;
  if constexpr (HoldsArrayOf<Source, Out>::value)
    std::copy(source.data(), source.data() + source.size(), out);  // a memmove, also at -O2 and for bytes
  else
    for (size_t i = 0; i < source.size(); ++i) out[i] = source[i];
  return TM_OK;
}

// A source for copy_out computed element by element: `count` elements, element i being at(i).
template <class At>
struct Elements {
  size_t count;
  At at;
  size_t size() const { return count; }
  auto operator[](size_t i) const { return at(i); }
};

template <class At>
Elements<At> elements(size_t count, At at) {
  return {count, at};
}

}  // namespace topomatch::capi

namespace topomatch::capi {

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
template <>
struct Layouts<tm_treesha_describe_options> {
  static constexpr size_t ends[] = {
      48,  // 0.6.0: persistence
  };
};
static_assert(Layouts<tm_treesha_describe_options>::ends[0] == TM_FIELD_END(tm_treesha_describe_options, persistence),
              "layout");
template <>
struct Layouts<tm_treesha_distance_options> {
  static constexpr size_t ends[] = {
      40,  // 0.6.0: sigma_edge
  };
};
static_assert(Layouts<tm_treesha_distance_options>::ends[0] == TM_FIELD_END(tm_treesha_distance_options, sigma_edge),
              "layout");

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
TM_CHECK_LAYOUTS(tm_treesha_describe_options);
TM_CHECK_LAYOUTS(tm_treesha_distance_options);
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
// tail padding), and one compiled against a newer (larger) header keeps the bytes past ours. Called
// inside the init's TM_API_BEGIN(nullptr), which cleared the thread's context-less message.
template <class T>
tm_status write_defaults(T* out, size_t struct_size, const T& defaults, const char* name) {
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

inline tp::GeodesicSolver to_solver(tm_geodesic_method method) {
  return method == TM_GEODESIC_DIJKSTRA ? tp::GeodesicSolver::kDijkstra
         : method == TM_GEODESIC_HEAT   ? tp::GeodesicSolver::kHeatMethod
                                        : tp::GeodesicSolver::kFastMarching;
}

// ---------------------------------------------------------------------------------------------
// Chained per-kind options (STYLE.md, "Kinds as plug-ins"): one reader for both chains, in links.cpp
// with the links' table; a new link is its struct, its defaults, its Layouts block and its row.

// Every link's defaults are those of describe (tp::DescribeOptions) or of the distance
// (tp::DistanceOptions), the same values the shared structs' defaults come from.
tm_heat_describe_options heat_describe_defaults();
tm_bdla_describe_options bdla_describe_defaults();
tm_d2_describe_options d2_describe_defaults();
tm_mlsd_describe_options mlsd_describe_defaults();
tm_strings_describe_options strings_describe_defaults();
tm_mrg_describe_options mrg_describe_defaults();
tm_heat_distance_options heat_distance_defaults();
tm_fused_distance_options fused_distance_defaults();
tm_mlsd_distance_options mlsd_distance_defaults();
tm_strings_distance_options strings_distance_defaults();
tm_mrg_distance_options mrg_distance_defaults();
tm_treesha_describe_options treesha_describe_defaults();
tm_treesha_distance_options treesha_distance_defaults();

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
  tm_treesha_describe_options treesha_describe = treesha_describe_defaults();
  tm_treesha_distance_options treesha_distance = treesha_distance_defaults();
  bool has(uint32_t type) const { return (given >> type) & 1u; }
};

enum class Chain : uint8_t { kDescribe, kDistance };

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

// The options types this build reads, a bit per type (tm_capabilities_info.options_types).
uint64_t link_type_mask();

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
                tm_status& status);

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

// The shared options of more than one object, each defined in the file of its object.
tm_describe_options describe_defaults();  // describe.cpp
tm_distance_options distance_defaults();  // signature.cpp
// The C distance options as the library's, every kind's checked (signature.cpp); false with st
// reported when they are refused.
bool to_distance(const tm_context* ctx, const tm_distance_options* options, tp::DistanceOptions& out, tm_status& st);

// mesh.cpp: the mesh options as repair options and load limits, and a repaired mesh handle.
struct MeshSettings {
  tp::RepairOptions repair;
  tp::LoadLimits limits;
};

bool to_settings(const tm_context* ctx, const tm_mesh_options* options, MeshSettings& s, tm_status& status);
tm_mesh* make_mesh(const tp::TriangleSoup& soup, const MeshSettings& s);

}  // namespace topomatch::capi
