// The mesh: its options and view, load from a path or memory, create from strided engine buffers
// or a creature (make_mesh), info, read-back and save.
#include "c_api/api.h"

#include "core/file_io.h"

#include <cmath>

using namespace topomatch::capi;

static_assert(TM_FORMAT_OBJ == static_cast<int>(tp::MeshFormat::kObj) &&
                  TM_FORMAT_OFF == static_cast<int>(tp::MeshFormat::kOff) &&
                  TM_FORMAT_PLY == static_cast<int>(tp::MeshFormat::kPly) &&
                  TM_FORMAT_STL == static_cast<int>(tp::MeshFormat::kStl) &&
                  TM_FORMAT_AUTO == static_cast<int>(tp::MeshFormat::kAuto) &&
                  TM_FORMAT_ASSIMP == static_cast<int>(tp::MeshFormat::kAssimp),
              "format values");

namespace {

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

}  // namespace

namespace topomatch::capi {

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

}  // namespace topomatch::capi

extern "C" {

tm_status tm_mesh_options_init(tm_mesh_options* options, size_t struct_size) noexcept {
  TM_API_BEGIN(nullptr)
  return write_defaults(options, struct_size, mesh_defaults(), "tm_mesh_options");
  TM_API_END(nullptr)
}

tm_status tm_mesh_view_init(tm_mesh_view* view, size_t struct_size) noexcept {
  TM_API_BEGIN(nullptr)
  return write_defaults(view, struct_size, view_defaults(), "tm_mesh_view");
  TM_API_END(nullptr)
}

tm_status tm_mesh_load(tm_context* context, const char* path, const tm_mesh_options* options,
                       tm_mesh** out_mesh) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, out_mesh, "out_mesh is NULL");
  *out_mesh = nullptr;
  TM_REQUIRE(context, path && *path, "path is NULL or empty");
  MeshSettings s;
  tm_status st;
  if (!to_settings(context, options, s, st)) return st;
  const tp::TriangleSoup soup = tp::read_mesh_file(path, tp::MeshFormat::kAuto, s.limits);
  *out_mesh = make_mesh(soup, s);
  log_repair(context, *out_mesh);
  return TM_OK;
  TM_API_END(context)
}

tm_status tm_mesh_load_memory(tm_context* context, const void* data, size_t size, tm_mesh_format format,
                              const tm_mesh_options* options, tm_mesh** out_mesh) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, out_mesh, "out_mesh is NULL");
  *out_mesh = nullptr;
  TM_REQUIRE(context, data || size == 0, "data is NULL");
  TM_REQUIRE(context, format >= TM_FORMAT_AUTO && format <= TM_FORMAT_ASSIMP, "unknown tm_mesh_format value");
  MeshSettings s;
  tm_status st;
  if (!to_settings(context, options, s, st)) return st;
  const tp::TriangleSoup soup =
      tp::read_mesh(static_cast<const uint8_t*>(data), size, static_cast<tp::MeshFormat>(format), s.limits);
  *out_mesh = make_mesh(soup, s);
  log_repair(context, *out_mesh);
  return TM_OK;
  TM_API_END(context)
}

tm_status tm_mesh_create(tm_context* context, const tm_mesh_view* view_in, const tm_mesh_options* options,
                         tm_mesh** out_mesh) noexcept {
  TM_API_BEGIN(context)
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
  TM_API_END(context)
}

void tm_mesh_destroy(tm_mesh* mesh) noexcept {
  delete mesh;
}

tm_status tm_mesh_get_info(tm_context* context, const tm_mesh* mesh, tm_mesh_info* info) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, mesh, "mesh is NULL");
  TM_REQUIRE(context, info, "info is NULL");
  TM_REQUIRE(context, caller_end<tm_mesh_info>(info->struct_size) != 0,
             "tm_mesh_info.struct_size is below the first release's (set it to sizeof)");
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
  TM_API_END(context)
}

tm_status tm_mesh_get_positions(tm_context* context, const tm_mesh* mesh, double* out, size_t capacity) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, mesh, "mesh is NULL");
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  const std::vector<tp::Vec3>& p = mesh->mesh.positions();
  return copy_out(context, elements(3 * p.size(), [&](size_t i) { return p[i / 3][i % 3]; }), out, capacity, nullptr,
                  "positions need %zu doubles");
  TM_API_END(context)
}

tm_status tm_mesh_get_indices(tm_context* context, const tm_mesh* mesh, uint32_t* out, size_t capacity) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, mesh, "mesh is NULL");
  TM_REQUIRE(context, out || capacity == 0, "out is NULL");
  const auto& t = mesh->mesh.triangles();
  return copy_out(context,
                  elements(3 * static_cast<size_t>(mesh->mesh.n_faces()), [&](size_t i) { return t[i / 3][i % 3]; }),
                  out, capacity, nullptr, "indices need %zu values");
  TM_API_END(context)
}

tm_status tm_mesh_save(tm_context* context, const tm_mesh* mesh, const char* path, tm_mesh_format format,
                       int32_t binary) noexcept {
  TM_API_BEGIN(context)
  TM_REQUIRE(context, mesh, "mesh is NULL");
  TM_REQUIRE(context, path && *path, "path is NULL or empty");
  TM_REQUIRE(context, format >= TM_FORMAT_AUTO && format <= TM_FORMAT_ASSIMP, "unknown tm_mesh_format value");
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
  TM_API_END(context)
}

}  // extern "C"
