// simplify_mesh's time (Google Benchmark, single thread) from real meshes of about 25k, 80k and 250k
// vertices to an 8k-vertex proxy: SHREC 2007's armadillo 284 as it is (25,494 vertices), tosca5k's
// horse0 Loop-subdivided twice (79,970) and SHREC 2007's octopus 123 Loop-subdivided twice (247,858);
// "vertices" and "proxy" are the counters. Needs TOPOMATCH_DATA_DIR (scripts/test.sh unpacks the sets).
//
//   TOPOMATCH_DATA_DIR=build/data build/release/bench/bench_simplify --benchmark_repetitions=5
#include "io/mesh_io.h"
#include "mesh/repair.h"
#include "mesh/simplify.h"
#include "support/subdivide.h"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <map>
#include <memory>
#include <string>

namespace topomatch {
namespace {

// One step of Loop's subdivision (tests/support/subdivide.h).
SurfaceMesh loop_subdivided(const SurfaceMesh& m) {
  return testing::subdivided(m, true);
}

// The mesh of about `thousands` thousand vertices, or an empty one when the data is absent.
const SurfaceMesh& fixture(int thousands) {
  static std::map<int, std::unique_ptr<SurfaceMesh>> cache;
  auto& slot = cache[thousands];
  if (!slot) {
    slot = std::make_unique<SurfaceMesh>();
    const char* dir = std::getenv("TOPOMATCH_DATA_DIR");
    if (!dir) return *slot;
    const std::string root = dir;
    const auto load = [&](const std::string& file) {
      return repair_mesh(read_mesh_file(root + "/" + file, MeshFormat::kAuto)).mesh;
    };
    try {
      if (thousands == 25) *slot = load("shrec07-watertight/meshes/284.off");
      if (thousands == 80) *slot = loop_subdivided(loop_subdivided(load("tosca5k/meshes/horse0.off")));
      if (thousands == 250) *slot = loop_subdivided(loop_subdivided(load("shrec07-watertight/meshes/123.off")));
    } catch (const std::exception&) {
      *slot = SurfaceMesh();
    }
  }
  return *slot;
}

void BM_simplify(benchmark::State& state) {
  const SurfaceMesh& mesh = fixture(static_cast<int>(state.range(0)));
  if (mesh.n_vertices() == 0) {
    state.SkipWithError("TOPOMATCH_DATA_DIR does not hold tosca5k and shrec07-watertight");
    return;
  }
  SimplifyOptions o;
  o.target_vertices = static_cast<uint32_t>(state.range(1));
  o.optimal_placement = state.range(2) != 0;
  uint32_t proxy = 0;
  for (auto _ : state) {
    const SimplifyResult r = simplify_mesh(mesh, o);
    proxy = r.mesh.n_vertices();
    benchmark::DoNotOptimize(r.mesh.n_faces());
  }
  state.counters["vertices"] = mesh.n_vertices();
  state.counters["proxy"] = proxy;
}
// (thousands of input vertices, target, optimal placement)
BENCHMARK(BM_simplify)
    ->Args({25, 8000, 1})
    ->Args({80, 8000, 1})
    ->Args({250, 8000, 1})
    ->Args({250, 8000, 0})
    ->Args({250, 5000, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace topomatch

BENCHMARK_MAIN();
