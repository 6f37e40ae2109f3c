// kReeb (Hilaga et al. 2001): the multiresolution Reeb graph of the integral geodesic, compared by
// coarse-to-fine topology matching, 1 - SIM (not a metric).
#include "core/error.h"
#include "kinds/kind_table.h"
#include "kinds/signature_io.h"
#include "match/reeb_distance.h"
#include "signature/mrg_features.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace topomatch {
namespace {

// The sampled integral geodesic keeps one float field per base vertex until the cells are known.
// Measured: `topomatch describe --method mrg` of a 27.8k-vertex SHREC mesh peaks at 32.8 MB
// resident against 20.0 MB for D2 (the process and the mesh), within this 1152 B per vertex.
uint64_t mrg_memory(const SurfaceMesh& mesh, const DescribeOptions& options) {
  return static_cast<uint64_t>(mesh.n_vertices()) *
         (kDescribeBytesPerVertex + 4ull * static_cast<uint64_t>(options.mrg.integral.base_vertices));
}

// The finest level's area shares become multiples of 2^-32 that sum to exactly 1 (the rounding
// residual goes to the largest node), so the rebuilt levels' shares are exact binary fractions and
// the saved f64 reproduces them bit for bit; mu extents and positions become floats. The coarser
// levels are then rebuilt from the rounded finest level, as the loader does.
void mrg_quantize(Signature& signature) {
  MrgSignature& s = signature.as<MrgSignature>();
  if (s.reeb.levels.empty()) return;
  std::vector<ReebFinestNode> finest = reeb_finest_nodes(s.reeb);
  constexpr double kUnit = 4294967296.0;  // 2^32
  int64_t sum = 0;
  size_t largest = 0;
  std::vector<int64_t> q(finest.size());
  for (size_t i = 0; i < finest.size(); ++i) {
    q[i] = std::llround(std::min(1.0, std::max(0.0, finest[i].area)) * kUnit);
    sum += q[i];
    if (q[i] > q[largest]) largest = i;
  }
  q[largest] = std::max<int64_t>(0, q[largest] + (static_cast<int64_t>(kUnit) - sum));
  for (size_t i = 0; i < finest.size(); ++i) {
    ReebFinestNode& n = finest[i];
    n.area = static_cast<double>(q[i]) / kUnit;
    n.mu_min = to_float_precision(n.mu_min);
    n.mu_max = to_float_precision(n.mu_max);
    for (double& x : n.position) x = to_float_precision(x);
  }
  const std::vector<std::pair<uint32_t, uint32_t>> edges = s.reeb.levels.back().edges;
  s.reeb = reeb_graph_from_finest(s.reeb.resolution, std::move(finest), edges);
}

Signature mrg_describe(const SurfaceMesh& mesh, const DescribeContext& context) {
  return describe_in_one_stage(context, "mrg", mrg_quantize, [&](std::function<void()> check) {
    MrgFeatureOptions mrg = context.options.mrg;
    mrg.integral.check = std::move(check);
    return mrg_signature(mesh, mrg);
  });
}

void mrg_check_distance(const DistanceOptions& options) {
  check_reeb_distance_options(options.reeb);
}

double mrg_distance(const Signature& sa, const Signature& sb, const DistanceOptions& options, EmdSolver*) {
  const MrgSignature &a = sa.as<MrgSignature>(), &b = sb.as<MrgSignature>();
  return reeb_distance(a.reeb, b.reeb, options.reeb);
}

// One flow entry per matched pair of finest-level nodes of the a-led matching, largest masses
// first (signature_distance.h).
SignatureMatch mrg_match(const Signature& sa, const Signature& sb, const DistanceOptions& options) {
  const MrgSignature &a = sa.as<MrgSignature>(), &b = sb.as<MrgSignature>();
  const ReebDistanceOptions& reeb = options.reeb;
  const ReebMatch m = reeb_match(a.reeb, b.reeb, reeb);
  SignatureMatch match;
  match.distance = m.distance;
  const uint32_t finest = a.reeb.resolution;
  const double levels = static_cast<double>(finest + 1);
  for (const ReebNodePair& p : m.pairs) {
    if (p.level != finest) continue;
    const ReebNode& x = a.reeb.levels[finest].nodes[p.a];
    const ReebNode& y = b.reeb.levels[finest].nodes[p.b];
    match.flow.push_back({p.a, p.b, p.similarity / levels});
    match.cost.push_back(reeb.weight * std::abs(x.area - y.area) + (1 - reeb.weight) * std::abs(x.length - y.length));
  }
  std::vector<size_t> order(match.flow.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t i, size_t j) {
    const EmdFlow &x = match.flow[i], &y = match.flow[j];
    return x.mass != y.mass ? x.mass > y.mass : x.from < y.from;
  });
  SignatureMatch sorted;
  sorted.distance = match.distance;
  for (size_t i : order) {
    sorted.flow.push_back(match.flow[i]);
    sorted.cost.push_back(match.cost[i]);
  }
  return sorted;
}

void check_reeb(const ReebGraph& g) {
  if (g.levels.empty() || g.levels.size() != g.resolution + 1 || g.levels.back().nodes.empty())
    fail(ErrorCode::kInvalidArgument, "MRG signature has no graph");
  const ReebLevel& finest = g.levels.back();
  if (finest.nodes.size() > kMaxSignatureFeatures || finest.edges.size() > kMaxReebEdges)
    fail(ErrorCode::kLimitExceeded, "MRG signature has more than " + std::to_string(kMaxSignatureFeatures) + " nodes");
}

size_t mrg_saved_size(const Signature& signature) {
  const MrgSignature& s = signature.as<MrgSignature>();
  check_reeb(s.reeb);
  const ReebLevel& finest = s.reeb.levels.back();
  return framed_signature_size(4 + finest.nodes.size() * kSignatureReebNodeBytes + 8 * finest.edges.size());
}

std::string mrg_save(const Signature& signature) {
  const MrgSignature& s = signature.as<MrgSignature>();
  const ReebGraph& g = s.reeb;
  check_reeb(g);
  const ReebLevel& finest = g.levels.back();
  ByteWriter w;
  write_signature_header(w, SignatureKind::kReeb, {1, g.resolution, static_cast<uint32_t>(finest.nodes.size())});
  w.u32(static_cast<uint32_t>(finest.edges.size()));
  for (const ReebNode& n : finest.nodes) {
    w.u32(n.interval);
    w.f64(n.area);
    w.f32(static_cast<float>(n.mu_min));
    w.f32(static_cast<float>(n.mu_max));
    for (double x : n.position) w.f32(static_cast<float>(x));
  }
  for (const auto& e : finest.edges) {
    w.u32(e.first);
    w.u32(e.second);
  }
  return finish_signature(w);
}

Signature mrg_load(ByteReader& r, const uint8_t* data, const SavedHeader& header) {
  const uint32_t resolution = header.bands, n = header.count;
  if (resolution < 1 || resolution > kMaxReebResolution)
    fail(ErrorCode::kMalformed, "signature byte 12: MRG resolution " + std::to_string(resolution) + " outside [1, " +
                                    std::to_string(kMaxReebResolution) + "]");
  if (n == 0) fail(ErrorCode::kMalformed, "signature byte 16: no nodes");
  if (n > kMaxSignatureFeatures)
    fail(ErrorCode::kLimitExceeded, "signature byte 16: declares " + std::to_string(n) + " nodes");
  r.need(4);
  const uint32_t edge_count = peek_u32(data, kSignatureHeaderBytes);
  if (edge_count > kMaxReebEdges)
    fail(ErrorCode::kLimitExceeded, "signature byte 24: declares " + std::to_string(edge_count) + " edges");
  check_signature_body(r, data,
                       4 + static_cast<uint64_t>(n) * kSignatureReebNodeBytes + static_cast<uint64_t>(edge_count) * 8);
  r.u32();
  std::vector<ReebFinestNode> nodes(n);
  for (ReebFinestNode& node : nodes) {
    node.interval = r.u32();
    node.area = r.f64();
    node.mu_min = r.f32();
    node.mu_max = r.f32();
    for (double& x : node.position) x = r.f32();
  }
  // Only the canonical form is accepted (nodes by interval, then by decreasing area; edges as
  // increasing pairs i < j), the one save writes, so what loads re-serialises byte for byte.
  for (uint32_t i = 1; i < n; ++i)
    if (nodes[i].interval < nodes[i - 1].interval ||
        (nodes[i].interval == nodes[i - 1].interval && nodes[i].area > nodes[i - 1].area))
      fail(ErrorCode::kMalformed, "MRG signature node " + std::to_string(i) + " is out of order");
  std::vector<std::pair<uint32_t, uint32_t>> edges(edge_count);
  for (size_t i = 0; i < edges.size(); ++i) {
    edges[i].first = r.u32();
    edges[i].second = r.u32();
    if (edges[i].first >= edges[i].second || (i > 0 && !(edges[i - 1] < edges[i])))
      fail(ErrorCode::kMalformed, "MRG signature edge " + std::to_string(i) + " is out of order");
  }
  MrgSignature s;
  s.reeb = reeb_graph_from_finest(resolution, std::move(nodes), edges);  // kMalformed on an inconsistent graph
  return Signature(std::move(s));
}

// The finest level's nodes.
std::vector<FeatureRecord> mrg_read_features(const Signature& signature) {
  const ReebGraph& g = signature.as<MrgSignature>().reeb;
  std::vector<FeatureRecord> out;
  if (g.levels.empty()) return out;
  for (const ReebNode& node : g.levels.back().nodes)
    out.push_back(
        {FeatureKind::kPoint, UINT32_MAX, node.interval, node.position, node.area, 0.5 * (node.mu_min + node.mu_max)});
  return out;
}

}  // namespace

extern const KindEntry kMrgKind{SignatureKind::kReeb,
                                "mrg",
                                "MRG",
                                /*metric=*/false,
                                /*features=*/true,
                                /*correspondence=*/true,
                                /*format_version=*/1,
                                /*versions_read=*/1u << 1,
                                IndexStorage::kNone,
                                mrg_memory,
                                mrg_describe,
                                mrg_check_distance,
                                mrg_distance,
                                mrg_match,
                                mrg_quantize,
                                mrg_save,
                                mrg_saved_size,
                                mrg_load,
                                /*filter_kind=*/SignatureKind{0},
                                /*filter_part=*/nullptr,
                                mrg_read_features,
                                /*map_vertices=*/nullptr};

}  // namespace topomatch
