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

Signature describe_mesh(const SurfaceMesh& mesh, const DescribeOptions& options, BdlaResult* regions_out) {
  const KindEntry& kind = describe_kind(options);
  check_describe_limits(mesh, options, kind);
  if (regions_out) *regions_out = BdlaResult{};
  return kind.describe(mesh, DescribeContext{options, regions_out});
}

}  // namespace topomatch
