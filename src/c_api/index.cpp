// The metric index: create, add (one or a batch), remove, rebuild, info, its distance options,
// verify, ids and labels, k-NN, range and query by mesh, and its saved form.
#include "c_api/api.h"

#include "index/index_io.h"
#include "index/signature_index.h"
#include "kinds/kind_table.h"

#include <cmath>
#include <memory>

using namespace topomatch::capi;

struct tm_index_s {
  explicit tm_index_s(tp::SignatureIndex&& i) : index(std::move(i)) {}
  tp::SignatureIndex index;
  tm_progress_fn progress = nullptr;
  void* progress_user_data = nullptr;
};

namespace {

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

constexpr const char* kHitsTooSmall = "%zu hits do not fit a buffer of %zu";

tm_status copy_hits(tm_context* ctx, const std::vector<tp::IndexHit>& hits, tm_index_hit* out, size_t capacity,
                    size_t* out_count) {
  const auto hit = [&](size_t i) { return tm_index_hit{hits[i].id, hits[i].distance}; };
  return copy_out(ctx, elements(hits.size(), hit), out, capacity, out_count, kHitsTooSmall);
}

// tm_index_knn's and tm_index_query_mesh's answer to a size query or a short buffer: min(k, size),
// known without describing or searching. Returns false when the call has to run.
bool knn_count_only(tm_context* ctx, const tm_index_s& index, size_t k, const tm_index_hit* out, size_t capacity,
                    size_t* out_count, tm_index_query_stats* stats, tm_status& st) {
  const size_t count = std::min(k, index.index.size());
  if (out && capacity >= count) return false;  // the search runs, and copy_hits answers for its hits
  if (stats) fill_stats(tp::IndexQueryStats{}, stats);
  room_for(ctx, count, out, capacity, out_count, kHitsTooSmall, st);  // false: a size query or a short buffer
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

extern "C" {

tm_status tm_index_options_init(tm_index_options* options, size_t struct_size) noexcept {
  TM_API_BEGIN(nullptr)
  return write_defaults(options, struct_size, index_defaults(), "tm_index_options");
  TM_API_END(nullptr)
}

tm_status tm_index_create(tm_context* context, const tm_index_options* options, tm_index** out_index) noexcept {
  TM_API_BEGIN(context)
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
  auto index = std::make_unique<tm_index_s>(tp::SignatureIndex(io));
  index->progress = o.progress;
  index->progress_user_data = o.progress_user_data;
  *out_index = index.release();
  return TM_OK;
  TM_API_END(context)
}

void tm_index_destroy(tm_index* index) noexcept {
  delete index;
}

tm_status tm_index_add(tm_context* context, tm_index* index, uint64_t id, const tm_signature* signature) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, index && signature, "index or signature is NULL");
  index->index.add(id, signature->signature);
  return TM_OK;
  TM_API_END(context)
}

tm_status tm_index_add_batch(tm_context* context, tm_index* index, const uint64_t* ids,
                             const tm_signature* const* signatures, size_t count) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, index, "index is NULL");
  TM_REQUIRE(context, count == 0 || (ids && signatures), "ids or signatures is NULL");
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
  TM_API_END(context)
}

tm_status tm_index_remove(tm_context* context, tm_index* index, uint64_t id) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, index, "index is NULL");
  if (!index->index.remove(id))
    return report(context, TM_ERROR_OUT_OF_RANGE, "id %llu is not in the index", static_cast<unsigned long long>(id));
  return TM_OK;
  TM_API_END(context)
}

tm_status tm_index_rebuild(tm_context* context, tm_index* index) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, index, "index is NULL");
  index->index.rebuild();
  return TM_OK;
  TM_API_END(context)
}

tm_status tm_index_size(tm_context* context, const tm_index* index, size_t* out_size) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, index && out_size, "index or out_size is NULL");
  *out_size = index->index.size();
  return TM_OK;
  TM_API_END(context)
}

tm_status tm_index_get_info(tm_context* context, const tm_index* index, tm_index_info* info) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, index && info, "index or info is NULL");
  TM_REQUIRE(context, caller_end<tm_index_info>(info->struct_size) != 0,
             "tm_index_info.struct_size is below the first release's (set it to sizeof)");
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
  TM_API_END(context)
}

tm_status tm_index_get_distance_options(tm_context* context, const tm_index* index, tm_distance_options* out) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, index && out, "index or out is NULL");
  TM_REQUIRE(context, caller_end<tm_distance_options>(out->struct_size) != 0,
             "tm_distance_options.struct_size is below the first release's (use tm_distance_options_init)");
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
  links.treesha_distance.sigma_degree = x.treesha.sigma_degree;
  links.treesha_distance.sigma_area = x.treesha.sigma_area;
  links.treesha_distance.sigma_edge = x.treesha.sigma_edge;
  write_result(out, d);
  // The header types next as const (it is read everywhere else); here the caller's links are its
  // own writable structs, as the header says.
  for (int i = 0; i < chain.count; ++i) chain.type[i]->write(const_cast<void*>(chain.link[i]), links);
  return TM_OK;
  TM_API_END(context)
}

tm_status tm_index_verify(tm_context* context, const tm_index* index) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, index, "index is NULL");
  index->index.verify();
  return TM_OK;
  TM_API_END(context)
}

tm_status tm_index_contains(tm_context* context, const tm_index* index, uint64_t id, int32_t* out_contains) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, index && out_contains, "index or out_contains is NULL");
  *out_contains = index->index.contains(id) ? 1 : 0;
  return TM_OK;
  TM_API_END(context)
}

tm_status tm_index_ids(tm_context* context, const tm_index* index, uint64_t* out, size_t capacity,
                       size_t* out_count) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, index && out_count, "index or out_count is NULL");
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  const std::vector<uint64_t> ids = index->index.ids();
  return copy_out(context, ids, out, capacity, out_count, "the id buffer is too small");
  TM_API_END(context)
}

tm_status tm_index_set_label(tm_context* context, tm_index* index, uint64_t id, const char* label) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, index && label, "index or label is NULL");
  index->index.set_label(id, label);
  return TM_OK;
  TM_API_END(context)
}

tm_status tm_index_get_label(tm_context* context, const tm_index* index, uint64_t id, char* out, size_t capacity,
                             size_t* out_size) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, index && out_size, "index or out_size is NULL");
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  const std::string label = index->index.label(id);
  // The label and its terminating NUL.
  return copy_out(context, elements(label.size() + 1, [&](size_t i) { return label.c_str()[i]; }), out, capacity,
                  out_size, "the label buffer is too small");
  TM_API_END(context)
}

tm_status tm_index_knn(tm_context* context, const tm_index* index, const tm_signature* query, size_t k,
                       tm_index_hit* out, size_t capacity, size_t* out_count, tm_index_query_stats* stats) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, index && query && out_count, "index, query or out_count is NULL");
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  tm_status st;
  if (!check_stats(context, stats, st)) return st;
  if (knn_count_only(context, *index, k, out, capacity, out_count, stats, st)) return st;
  tp::IndexQueryStats s;
  const auto hits = index->index.knn(query->signature, k, &s);
  fill_stats(s, stats);
  return copy_hits(context, hits, out, capacity, out_count);
  TM_API_END(context)
}

tm_status tm_index_range(tm_context* context, const tm_index* index, const tm_signature* query, double radius,
                         tm_index_hit* out, size_t capacity, size_t* out_count, tm_index_query_stats* stats) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, index && query && out_count, "index, query or out_count is NULL");
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  TM_REQUIRE(context, radius >= 0 && std::isfinite(radius), "radius must be finite and non-negative");
  tm_status st;
  if (!check_stats(context, stats, st)) return st;
  tp::IndexQueryStats s;
  const auto hits = index->index.range(query->signature, radius, &s);
  fill_stats(s, stats);
  return copy_hits(context, hits, out, capacity, out_count);
  TM_API_END(context)
}

tm_status tm_index_query_mesh(tm_context* context, const tm_index* index, const tm_mesh* mesh,
                              const tm_describe_options* describe, size_t k, tm_index_hit* out, size_t capacity,
                              size_t* out_count, tm_index_query_stats* stats) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, index && mesh && out_count, "index, mesh or out_count is NULL");
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  tm_status st0;
  if (!check_stats(context, stats, st0)) return st0;
  // Answered as tm_index_knn's, before describing the mesh.
  if (knn_count_only(context, *index, k, out, capacity, out_count, stats, st0)) return st0;
  tm_signature* sig = nullptr;
  // Without describe options, the index's kind with its defaults.
  tm_describe_options d = describe_defaults();
  d.kind = static_cast<tm_signature_kind>(index->index.kind());
  const tm_status st = tm_signature_compute(context, mesh, describe ? describe : &d, &sig);
  if (st != TM_OK) return st;
  const tm_status r = tm_index_knn(context, index, sig, k, out, capacity, out_count, stats);
  tm_signature_destroy(sig);
  return r;
  TM_API_END(context)
}

tm_status tm_index_serialize(tm_context* context, const tm_index* index, void* out, size_t capacity,
                             size_t* out_size) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, index && out_size, "index or out_size is NULL");
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  // The size from the counts: a size query or a short buffer encodes nothing.
  const char* const too_small = "the index needs %zu bytes";
  tm_status st;
  if (!room_for(context, tp::serialized_index_size(index->index), out, capacity, out_size, too_small, st)) return st;
  const std::string bytes = tp::serialize_index(index->index);
  // A writer on another thread may have changed the index since the size was taken: copy_out checks again.
  return copy_out(context, bytes, static_cast<char*>(out), capacity, out_size, too_small);
  TM_API_END(context)
}

tm_status tm_index_deserialize(tm_context* context, const void* data, size_t size, tm_index** out_index) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, out_index, "out_index is NULL");
  *out_index = nullptr;
  TM_REQUIRE(context, data || size == 0, "data is NULL");
  auto index = std::make_unique<tm_index_s>(tp::deserialize_index(static_cast<const uint8_t*>(data), size));
  *out_index = index.release();
  return TM_OK;
  TM_API_END(context)
}

tm_status tm_index_save(tm_context* context, const tm_index* index, const char* path) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, index, "index is NULL");
  TM_REQUIRE(context, path && *path, "path is NULL or empty");
  tp::save_index_file(index->index, path);
  return TM_OK;
  TM_API_END(context)
}

tm_status tm_index_load(tm_context* context, const char* path, tm_index** out_index) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, out_index, "out_index is NULL");
  *out_index = nullptr;
  TM_REQUIRE(context, path && *path, "path is NULL or empty");
  *out_index = std::make_unique<tm_index_s>(tp::load_index_file(path)).release();
  return TM_OK;
  TM_API_END(context)
}

}  // extern "C"
