#include "signature/describe.h"

#include "core/error.h"
#include "geodesic/integral_geodesic.h"
#include "geodesic/surface_centre.h"
#include "signature/signature_io.h"

#include <algorithm>
#include <cstring>
#include <functional>
#include <memory>
#include <string>

namespace topomatch {

namespace {

// Limits before any work, so a mesh beyond them costs nothing.
void check_describe_limits(const SurfaceMesh& mesh, const DescribeOptions& o) {
  const uint64_t nv = mesh.n_vertices(), nf = mesh.n_faces();
  if (o.max_vertices != 0 && nv > o.max_vertices)
    fail(ErrorCode::kLimitExceeded, "describe: the mesh has " + std::to_string(nv) +
                                        " vertices, over max_vertices = " + std::to_string(o.max_vertices));
  if (o.max_faces != 0 && nf > o.max_faces)
    fail(ErrorCode::kLimitExceeded,
         "describe: the mesh has " + std::to_string(nf) + " faces, over max_faces = " + std::to_string(o.max_faces));
  const uint64_t need = describe_memory_estimate(mesh, o);
  if (o.max_memory_bytes != 0 && need > o.max_memory_bytes)
    fail(ErrorCode::kLimitExceeded, "describe: a mesh of " + std::to_string(nv) + " vertices needs about " +
                                        std::to_string(need) +
                                        " bytes, over max_memory_bytes = " + std::to_string(o.max_memory_bytes));
}

// One stage boundary: tells the callback, and stops if it says so.
void stage(const DescribeOptions& o, double fraction, const char* name) {
  if (o.progress && !o.progress(fraction, name))
    fail(ErrorCode::kCancelled, std::string("describe: cancelled by the progress callback before '") + name + "'");
}

// Within a stage [begin, end): called before each geodesic field (or LSD sweep) of the stage, it
// reports the stage again with a fraction that climbs towards end, and stops if told to, so a
// cancel takes effect within one field, not at the end of the stage.
std::function<void()> within(const DescribeOptions& o, double begin, double end, const char* name) {
  if (!o.progress) return nullptr;
  auto calls = std::make_shared<uint64_t>(0);
  return [&o, begin, end, name, calls] {
    const double f = begin + (end - begin) * (1.0 - 1.0 / static_cast<double>(++*calls + 1));
    if (!o.progress(f, name))
      fail(ErrorCode::kCancelled, std::string("describe: cancelled by the progress callback during '") + name + "'");
  };
}

}  // namespace

uint64_t describe_memory_estimate(const SurfaceMesh& mesh, const DescribeOptions& options) {
  // kFused: the three parts run one after the other, so the peak is the largest part's.
  if (options.kind == SignatureKind::kFused) {
    DescribeOptions part = options;
    uint64_t peak = 0;
    for (const SignatureKind kind : {SignatureKind::kBdla, SignatureKind::kStrings, SignatureKind::kHeat}) {
      part.kind = kind;
      peak = std::max(peak, describe_memory_estimate(mesh, part));
    }
    return peak;
  }
  // kReeb: the sampled integral geodesic keeps one float field per base vertex until the cells are
  // known. Measured: `topomatch describe --method mrg` of a 27.8k-vertex SHREC mesh peaks at 32.8 MB
  // resident against 20.0 MB for D2 (the process and the mesh), within this 1152 B per vertex.
  if (options.kind == SignatureKind::kReeb)
    return static_cast<uint64_t>(mesh.n_vertices()) *
           (kDescribeBytesPerVertex + 4ull * static_cast<uint64_t>(options.mrg.integral.base_vertices));
  // kHeat: the Krylov basis of the Laplace spectrum dominates (geometry/laplace_spectrum.h).
  if (options.kind == SignatureKind::kHeat) return heat_kernel_memory_estimate(mesh.n_vertices(), options.heat);
  const uint64_t seeds = options.kind == SignatureKind::kBdla ? options.topology.seed_count : 2;
  if (options.kind == SignatureKind::kStrings)
    return static_cast<uint64_t>(mesh.n_vertices()) *
           (kDescribeBytesPerVertexStrings +
            (options.strings.exact_integral_geodesic
                 ? 0
                 : static_cast<uint64_t>(options.strings.base_vertices) * kDescribeBytesPerVertexPerBase));
  return static_cast<uint64_t>(mesh.n_vertices()) * (kDescribeBytesPerVertex + seeds * kDescribeBytesPerVertexPerSeed);
}

Signature describe_mesh(const SurfaceMesh& mesh, const DescribeOptions& options, BdlaResult* regions_out) {
  check_describe_limits(mesh, options);
  // The kinds other than BDLA run as one stage, then the saved form's quantisation; check is the
  // in-stage progress check for those whose stage sweeps many fields (strings, MRG).
  const auto one_stage = [&](const char* name, const auto& compute) {
    stage(options, 0.0, name);
    Signature s = compute(within(options, 0.0, 0.95, name));
    stage(options, 0.95, "quantize");
    quantize_signature(s);
    stage(options, 1.0, "done");
    if (regions_out) *regions_out = BdlaResult{};
    return s;
  };
  switch (options.kind) {
    case SignatureKind::kHeat:
      return one_stage("heat", [&](const std::function<void()>&) { return heat_kernel_signature(mesh, options.heat); });
    case SignatureKind::kD2:
      return one_stage("d2", [&](const std::function<void()>&) { return d2_signature(mesh, options.d2); });
    case SignatureKind::kMlsd:
      return one_stage("mlsd", [&](const std::function<void()>&) { return mlsd_signature(mesh, options.mlsd); });
    case SignatureKind::kStrings:
      return one_stage("strings", [&](std::function<void()> check) {
        TopologicalStringOptions strings = options.strings;
        strings.check = std::move(check);
        return strings_signature(mesh, strings);
      });
    case SignatureKind::kReeb:
      return one_stage("mrg", [&](std::function<void()> check) {
        MrgFeatureOptions mrg = options.mrg;
        mrg.integral.check = std::move(check);
        return mrg_signature(mesh, mrg);
      });
    case SignatureKind::kFused: {
      // Each part exactly as its own kind describes it (so it equals that signature byte for byte):
      // BDLA, strings and heat in 15%, 30% and 55% of the progress range (their shares of the
      // time at 5k vertices, about 55, 110 and 210 ms); the earlier parts' "done" is not passed on.
      const auto part_progress = [&](double begin, double end, bool last) -> std::function<bool(double, const char*)> {
        if (!options.progress) return nullptr;
        return [&options, begin, end, last](double f, const char* name) {
          if (!last && std::strcmp(name, "done") == 0) return true;
          return options.progress(begin + (end - begin) * f, name);
        };
      };
      DescribeOptions part = options;
      part.max_vertices = part.max_faces = part.max_memory_bytes = 0;  // checked above, for the whole
      part.kind = SignatureKind::kBdla;
      part.progress = part_progress(0.0, 0.15, false);
      Signature s = describe_mesh(mesh, part, regions_out);
      part.kind = SignatureKind::kStrings;
      part.progress = part_progress(0.15, 0.45, false);
      s.strings = describe_mesh(mesh, part).strings;
      part.kind = SignatureKind::kHeat;
      part.progress = part_progress(0.45, 1.0, true);
      Signature heat = describe_mesh(mesh, part);
      s.heat_times = std::move(heat.heat_times);
      s.heat = std::move(heat.heat);
      s.heat_spectrum = std::move(heat.heat_spectrum);
      s.kind = SignatureKind::kFused;
      return s;
    }
    case SignatureKind::kBdla:
      break;
  }
  if (options.kind != SignatureKind::kBdla)
    fail(ErrorCode::kInvalidArgument,
         "describe: unknown signature kind " + std::to_string(static_cast<uint32_t>(options.kind)));
  // Fractions from the measured split of the time at 28k vertices, 18% topology, 52% centre,
  // 29% features (tests/test_limits.cpp, stage_times_of_a_describe, prints it).
  stage(options, 0.0, "topology");
  BdlaOptions topology = options.topology;
  topology.check = within(options, 0.0, 0.18, "topology");
  BdlaResult regions = bidirectional_lsd_analysis(mesh, topology);
  // The surface centre search is most of the feature stage, so it runs here as a stage of its
  // own, the same search bdla_signature would make, and is handed over as known_centre.
  BdlaFeatureOptions features = options.features;
  if (!features.known_centre.is_valid()) {
    stage(options, 0.18, "centre");
    IntegralGeodesicOptions integral = features.centre.integral;
    integral.check = within(options, 0.18, 0.7, "centre");
    IntegralGeodesicSolver solver(mesh, integral);
    features.known_centre = features.centre_samples > 0
                                ? sampled_surface_centre(solver, mesh, features.centre, features.centre_samples).centre
                                : hierarchical_surface_centre(solver, mesh, features.centre).centre;
  }
  stage(options, 0.7, "features");
  features.check = within(options, 0.7, 0.99, "features");
  Signature s = bdla_signature(mesh, regions, features);
  stage(options, 0.99, "quantize");
  quantize_signature(s);
  stage(options, 1.0, "done");
  if (regions_out) *regions_out = std::move(regions);
  return s;
}

}  // namespace topomatch
