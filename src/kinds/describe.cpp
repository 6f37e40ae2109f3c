#include "kinds/describe.h"

#include "core/error.h"
#include "kinds/kind_table.h"

#include <string>

namespace topomatch {
namespace {

// Limits before any work, so a mesh beyond them costs nothing.
void check_describe_limits(const SurfaceMesh& mesh, const DescribeOptions& o, const KindEntry& kind) {
  const uint64_t nv = mesh.n_vertices(), nf = mesh.n_faces();
  if (o.max_vertices != 0 && nv > o.max_vertices)
    fail(ErrorCode::kLimitExceeded, "describe: the mesh has " + std::to_string(nv) +
                                        " vertices, over max_vertices = " + std::to_string(o.max_vertices));
  if (o.max_faces != 0 && nf > o.max_faces)
    fail(ErrorCode::kLimitExceeded,
         "describe: the mesh has " + std::to_string(nf) + " faces, over max_faces = " + std::to_string(o.max_faces));
  if (o.max_memory_bytes == 0) return;
  const uint64_t need = kind.memory_estimate(mesh, o);
  if (need > o.max_memory_bytes)
    fail(ErrorCode::kLimitExceeded, "describe: a mesh of " + std::to_string(nv) + " vertices needs about " +
                                        std::to_string(need) +
                                        " bytes, over max_memory_bytes = " + std::to_string(o.max_memory_bytes));
}

const KindEntry& describe_kind(const DescribeOptions& options) {
  const KindEntry* kind = find_kind(options.kind);
  if (!kind)
    fail(ErrorCode::kInvalidArgument,
         "describe: unknown signature kind " + std::to_string(static_cast<uint32_t>(options.kind)));
  return *kind;
}

}  // namespace

uint64_t describe_memory_estimate(const SurfaceMesh& mesh, const DescribeOptions& options) {
  return describe_kind(options).memory_estimate(mesh, options);
}

namespace {

// The proxy's vertex ids in a signature and a partition, as the original mesh's.
void to_original_vertices(const SimplifyResult& proxy, Signature& s, BdlaResult* regions) {
  const std::vector<uint32_t>& original = proxy.original_vertex;
  if (const auto map = kind_entry(s.kind()).map_vertices) map(s, original);
  if (!regions) return;
  for (uint32_t& v : regions->seeds) v = original.at(v);
  if (regions->region_of_vertex.empty()) return;
  std::vector<uint32_t> of_original(proxy.proxy_vertex.size());
  for (size_t v = 0; v < of_original.size(); ++v) of_original[v] = regions->region_of_vertex.at(proxy.proxy_vertex[v]);
  regions->region_of_vertex = std::move(of_original);
}

}  // namespace

Signature describe_mesh(const SurfaceMesh& mesh, const DescribeOptions& options, BdlaResult* regions_out) {
  const KindEntry& kind = describe_kind(options);
  check_describe_limits(mesh, options, kind);
  if (regions_out) *regions_out = BdlaResult{};
  if (options.proxy_vertices == 0 || mesh.n_vertices() <= options.proxy_vertices)
    return kind.describe(mesh, DescribeContext{options, regions_out});
  if (options.proxy_vertices < 4) fail(ErrorCode::kInvalidArgument, "describe: proxy_vertices must be 0 or at least 4");
  // The proxy takes the first fifth of the progress range, the kind's own stages the rest.
  constexpr double kProxyShare = 0.2;
  const DescribeContext outer{options, regions_out};
  outer.stage(0.0, "proxy");
  SimplifyOptions simplify;
  simplify.target_vertices = options.proxy_vertices;
  simplify.check = outer.within(0.0, kProxyShare, "proxy");
  const SimplifyResult proxy = simplify_mesh(mesh, simplify);
  DescribeOptions rest = options;
  if (options.progress)
    rest.progress = [&options](double f, const char* name) {
      return options.progress(kProxyShare + (1.0 - kProxyShare) * f, name);
    };
  Signature s = kind.describe(proxy.mesh, DescribeContext{rest, regions_out});
  to_original_vertices(proxy, s, regions_out);
  return s;
}

}  // namespace topomatch
