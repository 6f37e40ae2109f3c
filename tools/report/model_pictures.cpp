#include "report/model_pictures.h"

#include <cstring>
#include <map>
#include <string>

#include "core/error.h"

namespace topomatch {
namespace {

void check(tm_context* context, tm_status status, const char* what) {
  if (status != TM_OK) fail(static_cast<ErrorCode>(status), std::string(what) + ": " + tm_context_last_error(context));
}

std::vector<tm_feature> features_of(tm_context* context, const tm_signature* s) {
  size_t n = 0;
  check(context, tm_signature_feature_count(context, s, &n), "tm_signature_feature_count");
  std::vector<tm_feature> f(n);
  if (n) check(context, tm_signature_get_features(context, s, f.data(), n), "tm_signature_get_features");
  return f;
}

bool has_correspondence(const tm_signature* s, tm_context* context) {
  tm_signature_kind kind = 0;
  check(context, tm_signature_get_kind(context, s, &kind), "tm_signature_get_kind");
  tm_signature_kind_info info;
  std::memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  return tm_signature_kind_get_info(kind, &info) == TM_OK && info.has_correspondence;
}

}  // namespace

ThumbnailOptions region_thumbnail_options() {
  ThumbnailOptions o;
  o.raster.width = o.raster.height = 80;
  o.raster.supersample = 3;
  return o;
}

RasterMesh MeshArrays::raster() const {
  RasterMesh m;
  m.positions = positions.data();
  m.vertex_count = positions.size() / 3;
  m.indices = indices.data();
  m.index_count = indices.size();
  return m;
}

MeshArrays mesh_arrays(tm_context* context, const tm_mesh* mesh) {
  tm_mesh_info info;
  std::memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  check(context, tm_mesh_get_info(context, mesh, &info), "tm_mesh_get_info");
  MeshArrays a;
  a.positions.resize(3 * info.vertex_count);
  a.indices.resize(3 * info.face_count);
  check(context, tm_mesh_get_positions(context, mesh, a.positions.data(), a.positions.size()), "tm_mesh_get_positions");
  check(context, tm_mesh_get_indices(context, mesh, a.indices.data(), a.indices.size()), "tm_mesh_get_indices");
  return a;
}

std::vector<uint32_t> signature_vertex_regions(tm_context* context, const tm_signature* signature) {
  size_t n = 0;
  check(context, tm_signature_vertex_region_count(context, signature, &n), "tm_signature_vertex_region_count");
  std::vector<uint32_t> r(n);
  if (n)
    check(context, tm_signature_get_vertex_regions(context, signature, r.data(), n), "tm_signature_get_vertex_regions");
  return r;
}

bool pair_signature_regions(tm_context* context, const tm_signature* a, const tm_signature* b,
                            const tm_distance_options* options, RegionPairing& out) {
  out = RegionPairing{};
  if (!has_correspondence(a, context)) return false;
  size_t na = 0, nb = 0;
  check(context, tm_signature_vertex_region_count(context, a, &na), "tm_signature_vertex_region_count");
  check(context, tm_signature_vertex_region_count(context, b, &nb), "tm_signature_vertex_region_count");
  if (na == 0 || nb == 0) return false;
  size_t count = 0;
  double distance = 0;
  check(context, tm_signature_match(context, a, b, options, nullptr, 0, &count, &distance), "tm_signature_match");
  std::vector<tm_flow> flow(count);
  check(context, tm_signature_match(context, a, b, options, flow.data(), flow.size(), &count, &distance),
        "tm_signature_match");
  flow.resize(count);
  const std::vector<tm_feature> fa = features_of(context, a), fb = features_of(context, b);
  std::vector<RegionLink> links;
  for (const tm_flow& f : flow)
    if (f.from < fa.size() && f.to < fb.size()) links.push_back({fa[f.from].region, fb[f.to].region, f.mass});
  out = pair_regions(links);
  return !out.a_region.empty();
}

std::vector<RegionPictures> region_pictures(tm_context* context, const std::vector<std::pair<size_t, size_t>>& pairs,
                                            const std::vector<const tm_signature*>& signatures,
                                            const std::function<bool(size_t model, MeshArrays& out)>& load,
                                            const tm_distance_options* options, const ThumbnailOptions& thumbnail) {
  std::vector<RegionPictures> out(pairs.size());
  std::vector<RegionPairing> pairing(pairs.size());
  std::map<size_t, std::vector<std::pair<size_t, bool>>> sides;  // model -> (pair, is the pair's a)
  for (size_t p = 0; p < pairs.size(); ++p) {
    const auto [a, b] = pairs[p];
    if (a >= signatures.size() || b >= signatures.size() || !signatures[a] || !signatures[b]) continue;
    if (!pair_signature_regions(context, signatures[a], signatures[b], options, pairing[p])) continue;
    sides[a].push_back({p, true});
    sides[b].push_back({p, false});
  }
  for (const auto& [model, uses] : sides) {
    MeshArrays mesh;
    if (!load(model, mesh)) continue;
    const std::vector<uint32_t> regions = signature_vertex_regions(context, signatures[model]);
    if (regions.size() != mesh.positions.size() / 3) continue;  // not the mesh that was described
    for (const auto& [p, is_a] : uses) {
      const std::vector<uint32_t> ids = is_a ? pairing[p].shared_ids_a(regions.data(), regions.size())
                                             : pairing[p].shared_ids_b(regions.data(), regions.size());
      (is_a ? out[p].a_png : out[p].b_png) = render_region_thumbnail(mesh.raster(), ids.data(), thumbnail);
    }
  }
  for (RegionPictures& r : out)  // a pair is shown with both of its pictures or not at all
    if (r.a_png.empty() || r.b_png.empty()) r = RegionPictures{};
  return out;
}

}  // namespace topomatch
