// kTreeSha (seed 004): the tree of the autodiffusion function's maxima across heat scales
// (signature/tree_sha.h), compared by the distance of the normalised root-to-leaves shortest-path
// graph kernel (match/graph_kernel.h), a metric. Its nodes are its features (a maximum, its time
// and its basin's area); it has no correspondence. No index store holds trees yet (the index's
// stores are weighted features under the EMD and fixed-length vectors), so the index refuses it.
//
// Saved form, format version 1 (signature_io.h's header): bands = time count T (2..64), count =
// node count N (2..2^20); T x f64 times (finite, positive, ascending), then N x 32 bytes, root
// first: parent u32 (0xffffffff for the root, else below the node's index), vertex u32
// (0xffffffff for the root only), level u16 (the root's T, each node's below its parent's), 2 zero
// bytes, basin area share f32 in [0, 1], persistence f32 (finite, >= 0), position 3 x f32. Colour
// attributes will be a format version 2 with more bytes per node.
#include "core/error.h"
#include "kinds/kind_table.h"
#include "kinds/signature_io.h"
#include "match/graph_kernel.h"
#include "signature/tree_sha.h"

#include <cmath>
#include <string>
#include <utility>

namespace topomatch {
namespace {

constexpr size_t kNodeBytes = 32;

// The kind's describe and distance options (the C ABI's tm_treesha_describe_options and
// tm_treesha_distance_options fill them).
TreeShaOptions describe_options(const DescribeOptions& options) {
  return options.treesha;
}
GraphKernelOptions kernel_options(const DistanceOptions& options) {
  return options.treesha;
}

uint64_t treesha_memory(const SurfaceMesh& mesh, const DescribeOptions& options) {
  return tree_sha_memory_estimate(mesh.n_vertices(), describe_options(options));
}

void treesha_quantize(Signature& signature) {
  for (TreeShaNode& n : signature.as<TreeShaSignature>().nodes) {
    n.area = to_float_precision(n.area);
    n.persistence = to_float_precision(n.persistence);
    for (double& x : n.position) x = to_float_precision(x);
  }
}

Signature treesha_describe(const SurfaceMesh& mesh, const DescribeContext& context) {
  const TreeShaOptions options = describe_options(context.options);
  check_tree_sha_options(options);
  context.stage(0.0, "spectrum");
  TreeShaScales scales = tree_sha_scales(mesh, options);
  context.stage(0.8, "tree");
  Signature s(tree_sha_from_scales(mesh, scales));
  context.stage(0.95, "quantize");
  treesha_quantize(s);
  context.stage(1.0, "done");
  return s;
}

void treesha_check_distance(const DistanceOptions& options) {
  check_graph_kernel_options(kernel_options(options));
}

double treesha_distance(const Signature& a, const Signature& b, const DistanceOptions& options, EmdSolver*) {
  return tree_sha_distance(a.as<TreeShaSignature>(), b.as<TreeShaSignature>(), kernel_options(options));
}

size_t treesha_saved_size(const Signature& signature) {
  const TreeShaSignature& t = signature.as<TreeShaSignature>();
  check_tree_sha_tree(t);
  return framed_signature_size(8 * t.times.size() + kNodeBytes * t.nodes.size());
}

std::string treesha_save(const Signature& signature) {
  const TreeShaSignature& t = signature.as<TreeShaSignature>();
  check_tree_sha_tree(t);
  ByteWriter w;
  w.reserve(treesha_saved_size(signature));
  write_signature_header(w, SignatureKind::kTreeSha,
                         {1, static_cast<uint32_t>(t.times.size()), static_cast<uint32_t>(t.nodes.size())});
  for (const double x : t.times) w.f64(x);
  for (const TreeShaNode& n : t.nodes) {
    w.u32(n.parent);
    w.u32(n.vertex);
    w.u16(static_cast<uint16_t>(n.level));
    w.u16(0);
    w.f32(static_cast<float>(n.area));
    w.f32(static_cast<float>(n.persistence));
    for (const double x : n.position) w.f32(static_cast<float>(x));
  }
  return finish_signature(w);
}

Signature treesha_load(ByteReader& r, const uint8_t* data, const SavedHeader& header) {
  const uint32_t times = header.bands, count = header.count;
  if (times < 2 || times > kMaxTreeShaTimes)
    fail(ErrorCode::kMalformed, "signature byte 12: TreeSha time count " + std::to_string(times) + " outside [2, " +
                                    std::to_string(kMaxTreeShaTimes) + "]");
  if (count < 2 || count > kMaxTreeShaNodes)
    fail(ErrorCode::kMalformed, "signature byte 16: TreeSha node count " + std::to_string(count) + " outside [2, " +
                                    std::to_string(kMaxTreeShaNodes) + "]");
  check_signature_body(r, data, 8 * static_cast<uint64_t>(times) + kNodeBytes * static_cast<uint64_t>(count));
  TreeShaSignature t;
  t.times.resize(times);
  for (uint32_t i = 0; i < times; ++i) {
    const size_t at = r.offset();
    t.times[i] = r.f64();
    if (!std::isfinite(t.times[i]) || !(t.times[i] > 0) || (i > 0 && !(t.times[i] > t.times[i - 1])))
      fail(ErrorCode::kMalformed,
           "signature byte " + std::to_string(at) + ": TreeSha times must be finite, positive, ascending");
  }
  t.nodes.resize(count);
  for (uint32_t i = 0; i < count; ++i) {
    const size_t at = r.offset();
    TreeShaNode& n = t.nodes[i];
    n.parent = r.u32();
    n.vertex = r.u32();
    n.level = r.u16();
    const uint16_t reserved = r.u16();
    n.area = r.f32();
    n.persistence = r.f32();
    for (double& x : n.position) x = r.f32();
    const auto bad = [&](const char* what) {
      fail(ErrorCode::kMalformed,
           "signature byte " + std::to_string(at) + ": TreeSha node " + std::to_string(i) + " " + what);
    };
    if (reserved != 0) bad("has non-zero reserved bytes");
    if (i == 0 && (n.parent != kTreeShaNone || n.vertex != kTreeShaNone || n.level != times))
      bad("is not a root (no parent, no vertex, level = the time count)");
    if (i > 0 && n.parent >= i) bad("has a parent that does not come before it");
    if (i > 0 && n.level >= t.nodes[n.parent].level) bad("is not below its parent's level");
    if (i > 0 && n.vertex == kTreeShaNone) bad("has no vertex");
    if (!(n.area >= 0 && n.area <= 1)) bad("has an area outside [0, 1]");
    if (!(n.persistence >= 0) || !std::isfinite(n.persistence)) bad("has a persistence that is not finite, >= 0");
    for (const double x : n.position)
      if (!std::isfinite(x)) bad("has a position that is not finite");
  }
  return Signature(std::move(t));
}

std::vector<FeatureRecord> treesha_read_features(const Signature& signature) {
  // One record per maximum (the root, not a point of the surface, is left out): its vertex, its
  // time index as the region, its position, its basin's share of the area and its persistence.
  const TreeShaSignature& t = signature.as<TreeShaSignature>();
  std::vector<FeatureRecord> out;
  for (size_t i = 1; i < t.nodes.size(); ++i) {
    const TreeShaNode& n = t.nodes[i];
    out.push_back({FeatureKind::kPoint, n.vertex, n.level, n.position, n.area, n.persistence});
  }
  return out;
}

void treesha_map_vertices(Signature& signature, const std::vector<uint32_t>& to) {
  for (TreeShaNode& n : signature.as<TreeShaSignature>().nodes)
    if (n.vertex != kTreeShaNone) n.vertex = to.at(n.vertex);
}

std::vector<double> treesha_distance_parameters(const DistanceOptions& options) {
  const GraphKernelOptions& k = options.treesha;
  return {k.sigma_degree, k.sigma_area, k.sigma_edge};
}

void treesha_set_distance_parameters(DistanceOptions& options, const std::vector<double>& values) {
  if (values.size() != 3)
    fail(ErrorCode::kInvalidArgument,
         "TreeSha distance: 3 parameters (sigma_degree, sigma_area, sigma_edge), not " + std::to_string(values.size()));
  GraphKernelOptions k;
  k.sigma_degree = values[0];
  k.sigma_area = values[1];
  k.sigma_edge = values[2];
  check_graph_kernel_options(k);
  options.treesha = k;
}

}  // namespace

extern const KindEntry kTreeShaKind{SignatureKind::kTreeSha,
                                    "treesha",
                                    "TreeSha",
                                    /*metric=*/true,
                                    /*features=*/true,
                                    /*correspondence=*/false,
                                    /*format_version=*/1,
                                    /*versions_read=*/1u << 1,
                                    IndexStorage::kSignatures,
                                    treesha_memory,
                                    treesha_describe,
                                    treesha_check_distance,
                                    treesha_distance,
                                    /*match=*/nullptr,
                                    treesha_quantize,
                                    treesha_save,
                                    treesha_saved_size,
                                    treesha_load,
                                    /*filter_kind=*/SignatureKind{0},
                                    /*filter_part=*/nullptr,
                                    treesha_read_features,
                                    treesha_map_vertices,
                                    treesha_distance_parameters,
                                    treesha_set_distance_parameters};

}  // namespace topomatch
