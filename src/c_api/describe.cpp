// Describe: the describe options (the shared fields and the links that replace them, checked and
// turned into the library's), tm_signature_compute and the batch on several threads.
#include "c_api/api.h"

#include "kinds/describe.h"
#include "kinds/kind_table.h"

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

using namespace topomatch::capi;

namespace topomatch::capi {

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

}  // namespace topomatch::capi

namespace {

tm_batch_options batch_defaults() {
  tm_batch_options o;
  std::memset(&o, 0, sizeof o);
  o.struct_size = sizeof o;
  return o;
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
  if (links.has(TM_OPTIONS_TREESHA_DESCRIBE)) {  // the shared struct has no TreeSha fields
    const tm_treesha_describe_options& x = links.treesha_describe;
    d.treesha.eigenpairs = x.eigenpairs;
    d.treesha.times = x.times;
    d.treesha.min_time_factor = x.min_time_factor;
    d.treesha.max_time_factor = x.max_time_factor;
    d.treesha.persistence = x.persistence;
    if (!check_link(
            ctx, "tm_treesha_describe_options", [&] { tp::check_tree_sha_options(d.treesha); }, st))
      return false;
  }
  return true;
}
#undef TM_LINK_REQUIRE

}  // namespace

extern "C" {

tm_status tm_describe_options_init(tm_describe_options* options, size_t struct_size) noexcept {
  TM_API_BEGIN(nullptr)
  return write_defaults(options, struct_size, describe_defaults(), "tm_describe_options");
  TM_API_END(nullptr)
}

tm_status tm_signature_compute(tm_context* context, const tm_mesh* mesh, const tm_describe_options* options,
                               tm_signature** out_signature) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, out_signature, "out_signature is NULL");
  *out_signature = nullptr;
  TM_REQUIRE(context, mesh, "mesh is NULL");
  tm_describe_options o = describe_defaults();
  TM_REQUIRE(context, read_options(options, o),
             "tm_describe_options.struct_size is below the first release's (use tm_describe_options_init)");
  TM_REQUIRE(context, o.kind >= 0 && tp::find_kind(static_cast<tp::SignatureKind>(o.kind)),
             "unknown tm_signature_kind (TM_SIGNATURE_BDLA, TM_SIGNATURE_D2, TM_SIGNATURE_MLSD, "
             "TM_SIGNATURE_STRINGS, TM_SIGNATURE_MRG, TM_SIGNATURE_FUSED, TM_SIGNATURE_HEAT or "
             "TM_SIGNATURE_TREESHA)");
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
  TM_API_END(context)
}

tm_status tm_batch_options_init(tm_batch_options* options, size_t struct_size) noexcept {
  TM_API_BEGIN(nullptr)
  return write_defaults(options, struct_size, batch_defaults(), "tm_batch_options");
  TM_API_END(nullptr)
}

tm_status tm_signature_compute_batch(tm_context* context, const tm_mesh* const* meshes, size_t count,
                                     const tm_describe_options* describe, const tm_batch_options* batch,
                                     tm_signature** out_signatures) noexcept {
  TM_API_BEGIN(context)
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
    if (holds) hold_log(&held[i]);
    const tm_status st = tm_signature_compute(context, meshes[i], &d, &sig);
    hold_log(nullptr);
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
  TM_API_END(context)
}

}  // extern "C"
