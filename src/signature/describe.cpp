#include "signature/describe.h"

#include "signature/signature_io.h"

namespace topomatch {

Signature describe_mesh(const SurfaceMesh& mesh, const DescribeOptions& options, BdlaResult* regions_out) {
  BdlaResult regions = bidirectional_lsd_analysis(mesh, options.topology);
  Signature s = bdla_signature(mesh, regions, options.features);
  quantize_signature(s);
  if (regions_out) *regions_out = std::move(regions);
  return s;
}

}  // namespace topomatch
