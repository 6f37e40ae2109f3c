#include "signature/topological_strings.h"

#include "core/error.h"
#include "geodesic/dijkstra.h"
#include "geodesic/fast_marching.h"
#include "geometry/measures.h"
#include "mesh/topology.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace topomatch {
namespace {

// Vertex order by (IGD, index): a strict total order, so plateaus have one maximum.
bool above(const std::vector<double>& g, uint32_t v, uint32_t w) {
  return g[v] != g[w] ? g[v] > g[w] : v > w;
}

// The path from `tip` to the centre (see the header): steepest descent on the fast-marching
// distance d from the centre, then the Dijkstra predecessor chain from wherever it stalls.
std::vector<uint32_t> path_to_centre(const SurfaceMesh& mesh, uint32_t tip, uint32_t centre,
                                     const std::vector<double>& d, const DijkstraSolver& tree) {
  std::vector<uint32_t> path{tip};
  const auto& off = mesh.adjacency_offsets();
  const auto& adj = mesh.adjacency_targets();
  uint32_t x = tip;
  while (x != centre) {
    uint32_t best = kInvalidIndex;
    for (uint32_t k = off[x]; k < off[x + 1]; ++k) {
      const uint32_t y = adj[k];
      if (d[y] < d[x] && (best == kInvalidIndex || d[y] < d[best] || (d[y] == d[best] && y < best))) best = y;
    }
    if (best == kInvalidIndex) {
      // A vertex no neighbour of which is nearer in the fast-marching field (rare): the edge
      // path from here, which ends at the centre.
      const std::vector<Vertex> rest = tree.path_to(Vertex(x));  // centre first
      for (size_t i = rest.size() - 1; i-- > 0;) path.push_back(rest[i].idx);
      break;
    }
    path.push_back(best);
    x = best;
  }
  return path;
}

}  // namespace

void check_topological_string_options(const TopologicalStringOptions& o) {
  if (o.base_vertices == 0 || o.base_vertices > kMaxStringsBaseVertices)
    fail(ErrorCode::kInvalidArgument,
         "strings: base_vertices must be in [1, " + std::to_string(kMaxStringsBaseVertices) + "]");
  if (!(o.tip_radius_factor > 0) || !std::isfinite(o.tip_radius_factor))
    fail(ErrorCode::kInvalidArgument, "strings: tip_radius_factor must be finite and > 0");
  if (!(o.node_spacing_factor > 0) || !std::isfinite(o.node_spacing_factor))
    fail(ErrorCode::kInvalidArgument, "strings: node_spacing_factor must be finite and > 0");
  if (o.max_strings == 0) fail(ErrorCode::kInvalidArgument, "strings: max_strings must be at least 1");
  if (o.max_nodes_per_string == 0)
    fail(ErrorCode::kInvalidArgument, "strings: max_nodes_per_string must be at least 1");
  check_shape_diameter_options(o.sdf);
}

TopologicalStructure topological_structure(const SurfaceMesh& mesh, const TopologicalStringOptions& options) {
  check_topological_string_options(options);
  if (mesh.n_faces() == 0) fail(ErrorCode::kEmptyMesh, "strings: the mesh has no faces");
  const auto check = [&] {
    if (options.check) options.check();
  };
  const uint32_t n = mesh.n_vertices();
  for (const Vec3& p : mesh.positions())
    if (!p.allFinite()) fail(ErrorCode::kNonFinite, "strings: the mesh has a non-finite position");
  const std::vector<double> vertex_area = vertex_areas(mesh);

  // S: the component of largest area (ties: the lower label).
  const VertexComponents comps = vertex_components(mesh);
  std::vector<double> comp_area(comps.count, 0.0);
  for (uint32_t v = 0; v < n; ++v) comp_area[comps.label[v]] += vertex_area[v];
  uint32_t best = 0;
  for (uint32_t c = 1; c < comps.count; ++c)
    if (comp_area[c] > comp_area[best]) best = c;
  if (comps.count == 0 || !(comp_area[best] > 0) || !std::isfinite(comp_area[best]))
    fail(ErrorCode::kEmptyMesh, "strings: the mesh has no area");
  std::vector<uint32_t> members;
  for (uint32_t v = 0; v < n; ++v)
    if (comps.label[v] == best) members.push_back(v);

  TopologicalStructure out;
  out.area = comp_area[best];
  const double unit = std::sqrt(0.005 * out.area);  // Hilaga's sqrt(0.005 area(S))
  out.tip_radius = options.tip_radius_factor * unit;
  out.node_spacing = options.node_spacing_factor * unit;

  // Eq. 1.
  IntegralGeodesicOptions graph_options{GeodesicSolver::kDijkstra, {}, nullptr};
  graph_options.check = options.check;
  if (options.exact_integral_geodesic) {
    out.integral_geodesic = integral_geodesic_all(mesh, graph_options);
  } else {
    IntegralGeodesicSolver solver(mesh, graph_options);
    SampledIntegralGeodesicOptions sampled;
    sampled.base_vertices = options.base_vertices;
    sampled.check = options.check;
    out.integral_geodesic = sampled_integral_geodesic(solver, mesh, sampled).value;
  }
  const std::vector<double>& g = out.integral_geodesic;
  uint32_t centre = members[0], top = members[0];
  for (uint32_t v : members) {
    if (above(g, centre, v)) centre = v;
    if (above(g, v, top)) top = v;
  }
  out.centre = centre;

  // Tips: strict 1-ring maxima, confirmed over the geodesic ball of radius R_g.
  FastMarchingSolver marching(mesh);
  const auto& off = mesh.adjacency_offsets();
  const auto& adj = mesh.adjacency_targets();
  std::vector<uint32_t> candidates;
  for (uint32_t v : members) {
    bool is_max = true;
    for (uint32_t k = off[v]; k < off[v + 1] && is_max; ++k) is_max = above(g, v, adj[k]);
    if (is_max) candidates.push_back(v);
  }
  std::sort(candidates.begin(), candidates.end(), [&](uint32_t a, uint32_t b) { return above(g, a, b); });
  FastMarchingOptions ball;
  ball.max_distance = out.tip_radius;
  for (uint32_t v : candidates) {
    if (out.tips.size() >= options.max_strings) break;
    check();
    marching.run(Vertex(v), ball);
    bool is_tip = true;
    for (uint32_t w : marching.settled())
      if (w != v && above(g, w, v)) {
        is_tip = false;
        break;
      }
    if (is_tip && v != centre) out.tips.push_back(v);
  }
  if (out.tips.empty()) out.tips.push_back(top);  // only if the global maximum were the centre
  if (out.tips.size() == 1 && out.tips[0] == centre)
    fail(ErrorCode::kInvalidMesh, "strings: the component is too small to have a protrusion tip");

  // Paths and nodes, by the fast-marching distance from the centre.
  check();
  marching.run(Vertex(centre));
  const std::vector<double> d = marching.distances();
  DijkstraSolver tree(mesh);
  tree.run(Vertex(centre));
  ShapeDiameter sdf(mesh, options.sdf);
  std::vector<double> face_sdf(mesh.n_faces(), std::numeric_limits<double>::quiet_NaN());
  std::vector<uint8_t> face_done(mesh.n_faces(), 0);
  std::vector<uint32_t> ring;
  const auto node_value = [&](uint32_t a, uint32_t b) {
    // Fig. 5b: the one-ring faces of both ends of the node's edge, each counted once.
    ring.clear();
    for (const uint32_t v : {a, b})
      mesh.for_each_outgoing(Vertex(v), [&](Halfedge h) {
        const Face f = mesh.face(h);
        if (f.is_valid()) ring.push_back(f.idx);
      });
    std::sort(ring.begin(), ring.end());
    ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
    double sum = 0;
    uint32_t count = 0;
    for (uint32_t f : ring) {
      if (!face_done[f]) {
        const ShapeDiameterSample s = sdf.at_face(Face(f));
        face_sdf[f] = s.valid() ? s.value : std::numeric_limits<double>::quiet_NaN();
        face_done[f] = 1;
      }
      if (!std::isnan(face_sdf[f])) {
        sum += face_sdf[f];
        ++count;
      }
    }
    return count ? sum / count : std::numeric_limits<double>::quiet_NaN();
  };
  for (uint32_t tip : out.tips) {
    check();
    std::vector<uint32_t> path = path_to_centre(mesh, tip, centre, d, tree);
    // Distance still to go along the path, made non-increasing (the Dijkstra tail need not be).
    std::vector<double> level(path.size());
    for (size_t i = 0; i < path.size(); ++i) level[i] = i ? std::min(level[i - 1], d[path[i]]) : d[path[i]];
    level.back() = 0;
    std::vector<std::array<uint32_t, 2>> edges;
    std::vector<double> values;
    const double start = level[0];
    size_t e = 0;  // current path edge (path[e], path[e + 1])
    for (uint32_t k = 0; k < options.max_nodes_per_string; ++k) {
      const double target = start - k * out.node_spacing;
      if (target < 0) break;
      // The edge on which the distance to go falls to target: level[e] >= target > level[e + 1],
      // the last edge for target 0.
      while (e + 2 < path.size() && level[e + 1] >= target) ++e;
      const uint32_t a = path[e], b = path.size() > 1 ? path[e + 1] : path[e];
      edges.push_back(k == 0 ? std::array<uint32_t, 2>{tip, tip} : std::array<uint32_t, 2>{a, b});
      values.push_back(k == 0 ? node_value(tip, tip) : node_value(a, b));
    }
    // A node with no valid SDF on its faces (rays all escaped or faced the wrong way) takes the
    // value of the nearest node that has one; a string without any gets 0.
    for (size_t i = 0; i < values.size(); ++i) {
      if (!std::isnan(values[i])) continue;
      double fill = 0;
      for (size_t r = 1; r < values.size(); ++r) {
        if (i >= r && !std::isnan(values[i - r])) {
          fill = values[i - r];
          break;
        }
        if (i + r < values.size() && !std::isnan(values[i + r])) {
          fill = values[i + r];
          break;
        }
      }
      values[i] = fill;
    }
    out.paths.push_back(std::move(path));
    out.node_edges.push_back(std::move(edges));
    out.node_sdf.push_back(std::move(values));
  }
  return out;
}

StringsSignature strings_signature(const SurfaceMesh& mesh, const TopologicalStringOptions& options) {
  const TopologicalStructure t = topological_structure(mesh, options);
  const std::vector<double>& g = t.integral_geodesic;
  // G_max over S only: the other components' values are over themselves.
  const VertexComponents comps = vertex_components(mesh);
  double g_max = g[t.centre];
  for (uint32_t v = 0; v < mesh.n_vertices(); ++v)
    if (comps.label[v] == comps.label[t.centre]) g_max = std::max(g_max, g[v]);
  StringsSignature s;
  const double root_area = std::sqrt(t.area);
  for (size_t i = 0; i < t.tips.size(); ++i) {
    TopologicalString str;
    str.tip = t.tips[i];
    const Vec3& p = mesh.position(Vertex(str.tip));
    str.position = {p.x(), p.y(), p.z()};
    str.geodesic_sum = normalized_integral_geodesic(g[str.tip], g[t.centre], g_max);
    str.sdf.reserve(t.node_sdf[i].size());
    for (double x : t.node_sdf[i]) str.sdf.push_back(x / root_area);  // Eq. 2
    s.strings.push_back(std::move(str));
  }
  return s;
}

}  // namespace topomatch
