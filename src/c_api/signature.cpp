// The signature: the distance options, distance and match, the read-back of its kind, features and
// vertex regions, and its saved form (serialise, deserialise, atomic save, load).
#include "c_api/api.h"

#include "core/file_io.h"
#include "kinds/kind_table.h"
#include "kinds/signature_io.h"

#include <memory>

using namespace topomatch::capi;

namespace topomatch::capi {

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

// The C options as the library's, every kind's checked (a bad field is refused even when the
// signatures compared are of another kind, so a mistake cannot wait for the first such pair). The
// shared fields are checked first, replaced by a link or not: a struct of garbage is refused
// before its next pointer is followed. Then each link's fields replace the shared ones of the
// same meaning, checked by the kind's own check.
bool to_distance(const tm_context* ctx, const tm_distance_options* options, tp::DistanceOptions& out, tm_status& st) {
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
  if (links.has(TM_OPTIONS_TREESHA_DISTANCE)) {
    out.treesha.sigma_degree = links.treesha_distance.sigma_degree;
    out.treesha.sigma_area = links.treesha_distance.sigma_area;
    out.treesha.sigma_edge = links.treesha_distance.sigma_edge;
    if (!check_link(
            ctx, "tm_treesha_distance_options", [&] { tp::check_graph_kernel_options(out.treesha); }, st))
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

}  // namespace topomatch::capi

namespace {

tm_feature to_feature(const tp::FeatureRecord& f) {
  tm_feature o;
  o.kind = f.kind == tp::FeatureKind::kRing ? TM_FEATURE_RING : TM_FEATURE_POINT;
  o.vertex = f.vertex;
  o.region = f.region;
  for (int k = 0; k < 3; ++k) o.position[k] = f.position[k];
  o.weight = f.weight;
  o.geodesic_sum = f.geodesic_sum;
  return o;
}

}  // namespace

extern "C" {

tm_status tm_distance_options_init(tm_distance_options* options, size_t struct_size) noexcept {
  TM_API_BEGIN(nullptr)
  return write_defaults(options, struct_size, distance_defaults(), "tm_distance_options");
  TM_API_END(nullptr)
}

void tm_signature_destroy(tm_signature* signature) noexcept {
  delete signature;
}

tm_status tm_signature_distance(tm_context* context, const tm_signature* a, const tm_signature* b,
                                const tm_distance_options* options, double* out_distance) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, a && b, "signature is NULL");
  TM_REQUIRE(context, out_distance, "out_distance is NULL");
  tp::DistanceOptions d;
  tm_status st;
  if (!to_distance(context, options, d, st)) return st;
  *out_distance = tp::signature_distance(a->signature, b->signature, d);
  return TM_OK;
  TM_API_END(context)
}

tm_status tm_signature_match(tm_context* context, const tm_signature* a, const tm_signature* b,
                             const tm_distance_options* options, tm_flow* out, size_t capacity, size_t* out_count,
                             double* out_distance) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, a && b, "signature is NULL");
  TM_REQUIRE(context, out_count, "out_count is NULL");
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  tp::DistanceOptions d;
  tm_status st;
  if (!to_distance(context, options, d, st)) return st;
  const tp::SignatureMatch m = tp::signature_match(a->signature, b->signature, d);
  if (out_distance) *out_distance = m.distance;
  const auto flow = [&](size_t i) { return tm_flow{m.flow[i].from, m.flow[i].to, m.flow[i].mass, m.cost[i]}; };
  return copy_out(context, elements(m.flow.size(), flow), out, capacity, out_count, "the flow has %zu entries");
  TM_API_END(context)
}

tm_status tm_signature_feature_count(tm_context* context, const tm_signature* signature, size_t* out_count) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, signature && out_count, "NULL argument");
  const tp::Signature& s = signature->signature;
  const auto read = tp::kind_entry(s.kind()).read_features;
  *out_count = read ? read(s).size() : 0;
  return TM_OK;
  TM_API_END(context)
}

tm_status tm_signature_get_kind(tm_context* context, const tm_signature* signature,
                                tm_signature_kind* out_kind) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, signature && out_kind, "NULL argument");
  *out_kind = static_cast<tm_signature_kind>(signature->signature.kind());
  return TM_OK;
  TM_API_END(context)
}

tm_status tm_signature_get_features(tm_context* context, const tm_signature* signature, tm_feature* out,
                                    size_t capacity) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, signature, "signature is NULL");
  const tp::Signature& s = signature->signature;
  const auto read = tp::kind_entry(s.kind()).read_features;
  const std::vector<tp::FeatureRecord> f = read ? read(s) : std::vector<tp::FeatureRecord>{};
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  return copy_out(context, elements(f.size(), [&](size_t i) { return to_feature(f[i]); }), out, capacity, nullptr,
                  "the signature has %zu features");
  TM_API_END(context)
}

tm_status tm_signature_get_vertex_regions(tm_context* context, const tm_signature* signature, uint32_t* out,
                                          size_t capacity) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, signature, "signature is NULL");
  const auto& r = signature->region_of_vertex;
  TM_REQUIRE(context, !r.empty(),
             "this signature has no vertex regions (it was loaded, or it is not a BDLA signature)");
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  return copy_out(context, r, out, capacity, nullptr, "regions need %zu values");
  TM_API_END(context)
}

tm_status tm_signature_vertex_region_count(tm_context* context, const tm_signature* signature,
                                           size_t* out_count) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, signature && out_count, "NULL argument");
  *out_count = signature->region_of_vertex.size();
  return TM_OK;
  TM_API_END(context)
}

tm_status tm_signature_serialize(tm_context* context, const tm_signature* signature, void* out, size_t capacity,
                                 size_t* out_size) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, signature && out_size, "NULL argument");
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  // The size from the counts: a size query or a short buffer encodes nothing.
  const char* const too_small = "the signature needs %zu bytes";
  const size_t need = tp::serialized_signature_size(signature->signature);
  tm_status st;
  if (!room_for(context, need, out, capacity, out_size, too_small, st)) return st;
  const std::string bytes = tp::serialize_signature(signature->signature);
  if (bytes.size() != need)
    return report(context, TM_ERROR_INTERNAL, "the signature took %zu bytes, not the %zu computed", bytes.size(), need);
  return copy_out(context, bytes, static_cast<char*>(out), capacity, out_size, too_small);
  TM_API_END(context)
}

tm_status tm_signature_deserialize(tm_context* context, const void* data, size_t size,
                                   tm_signature** out_signature) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, out_signature, "out_signature is NULL");
  *out_signature = nullptr;
  TM_REQUIRE(context, data || size == 0, "data is NULL");
  auto sig = std::make_unique<tm_signature_s>();
  sig->signature = tp::deserialize_signature(static_cast<const uint8_t*>(data), size);
  *out_signature = sig.release();
  return TM_OK;
  TM_API_END(context)
}

tm_status tm_signature_save(tm_context* context, const tm_signature* signature, const char* path) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, signature, "signature is NULL");
  TM_REQUIRE(context, path && *path, "path is NULL or empty");
  const std::string bytes = tp::serialize_signature(signature->signature);
  tp::write_file_atomically(path, bytes.data(), bytes.size());
  return TM_OK;
  TM_API_END(context)
}

tm_status tm_signature_load(tm_context* context, const char* path, tm_signature** out_signature) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, out_signature, "out_signature is NULL");
  *out_signature = nullptr;
  TM_REQUIRE(context, path && *path, "path is NULL or empty");
  const std::vector<uint8_t> bytes = tp::read_whole_file(path, 1u << 26);
  auto sig = std::make_unique<tm_signature_s>();
  try {
    sig->signature = tp::deserialize_signature(bytes.data(), bytes.size());
  } catch (const tp::Error& e) {
    throw tp::Error(e.code(), std::string(path) + ": " + e.what());
  }
  *out_signature = sig.release();
  return TM_OK;
  TM_API_END(context)
}

}  // extern "C"
