// Foundation timings (Google Benchmark, single thread): load + repair of an OFF file from memory,
// one Dijkstra field, one fast-marching field, one heat-method field and its one-time setup, one integral geodesic, the
// hierarchical surface centre. Meshes are synthetic bipeds sized to about 5k, 10k, 25k and 100k
// vertices (the real counts are reported as the "vertices" counter).
//
//   build/release/bench/bench_foundation --benchmark_min_time=0.5
#include "geodesic/dijkstra.h"
#include "geodesic/fast_marching.h"
#include "geodesic/heat_method.h"
#include "geodesic/integral_geodesic.h"
#include "geodesic/surface_centre.h"
#include "io/mesh_io.h"
#include "kinds/signature_distance.h"
#include "mesh/repair.h"
#include "kinds/describe.h"
#include "synth/articulated.h"

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>

namespace topomatch {
namespace {

struct Fixture {
  TriangleSoup soup;
  SurfaceMesh mesh;
  std::string off;
};

// Synthetic biped with about `target` vertices: the vertex count grows with resolution squared.
const Fixture& fixture(int target) {
  static std::map<int, std::unique_ptr<Fixture>> cache;
  auto& slot = cache[target];
  if (!slot) {
    CreatureOptions o;
    o.creature = CreatureClass::kBiped;
    o.seed = 3;
    o.resolution = 64;
    const double n64 = static_cast<double>(make_creature(o).positions.size());
    o.resolution = std::min(kMaxCreatureResolution, 64.0 * std::sqrt(target / n64));
    slot = std::make_unique<Fixture>();
    slot->soup = make_creature(o);
    slot->mesh = repair_mesh(slot->soup).mesh;
    slot->off = write_mesh(slot->soup, MeshFormat::kOff);
  }
  return *slot;
}

void set_counters(benchmark::State& state, const Fixture& f) {
  state.counters["vertices"] = f.mesh.n_vertices();
}

void BM_load_repair_off(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const TriangleSoup s = read_mesh(reinterpret_cast<const uint8_t*>(f.off.data()), f.off.size(), MeshFormat::kOff);
    benchmark::DoNotOptimize(repair_mesh(s).mesh.n_faces());
  }
  set_counters(state, f);
}

void BM_parse_off(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const TriangleSoup s = read_mesh(reinterpret_cast<const uint8_t*>(f.off.data()), f.off.size(), MeshFormat::kOff);
    benchmark::DoNotOptimize(s.triangles.size());
  }
  set_counters(state, f);
}

void BM_repair(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(repair_mesh(f.soup).mesh.n_faces());
  set_counters(state, f);
}

void BM_dijkstra_field(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  DijkstraSolver solver(f.mesh);
  uint32_t s = 0;
  for (auto _ : state) {
    solver.run(Vertex(s));
    s = (s + 7919) % f.mesh.n_vertices();
    benchmark::DoNotOptimize(solver.distances().data());
  }
  set_counters(state, f);
}

void BM_fast_marching_field(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  FastMarchingSolver solver(f.mesh);
  uint32_t s = 0;
  for (auto _ : state) {
    solver.run(Vertex(s));
    s = (s + 7919) % f.mesh.n_vertices();
    benchmark::DoNotOptimize(solver.distances().data());
  }
  set_counters(state, f);
}

void BM_heat_setup(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    HeatMethodSolver solver(f.mesh);
    benchmark::DoNotOptimize(solver.time());
  }
  set_counters(state, f);
}

void BM_heat_field(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  HeatMethodSolver solver(f.mesh);
  std::vector<double> d;
  uint32_t s = 0;
  for (auto _ : state) {
    solver.compute({Vertex(s)}, d);
    s = (s + 7919) % f.mesh.n_vertices();
    benchmark::DoNotOptimize(d.data());
  }
  set_counters(state, f);
}

void BM_integral_geodesic_one_vertex(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  IntegralGeodesicOptions o;
  o.solver = state.range(1) ? GeodesicSolver::kHeatMethod : GeodesicSolver::kDijkstra;
  IntegralGeodesicSolver solver(f.mesh, o);
  uint32_t s = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(solver.evaluate(Vertex(s)));
    s = (s + 7919) % f.mesh.n_vertices();
  }
  set_counters(state, f);
  state.SetLabel(state.range(1) ? "heat" : "dijkstra");
}

void BM_hierarchical_centre(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  SurfaceCentreOptions o;
  o.integral.solver = state.range(1) ? GeodesicSolver::kHeatMethod : GeodesicSolver::kDijkstra;
  uint32_t evaluations = 0;
  for (auto _ : state) {
    const SurfaceCentre c = hierarchical_surface_centre(f.mesh, o);
    evaluations = c.evaluations;
    benchmark::DoNotOptimize(c.centre.idx);
  }
  set_counters(state, f);
  state.counters["evaluations"] = evaluations;
  state.SetLabel(state.range(1) ? "heat, setup included" : "dijkstra");
}

// Thesis chapter 5 extraction: BDLA + features (the goal: <= 0.2 s at 10k vertices).
void BM_describe(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  size_t features = 0;
  for (auto _ : state) {
    const Signature s = describe_mesh(f.mesh);
    features = s.as<BdlaSignature>().features.size();
    benchmark::DoNotOptimize(features);
  }
  set_counters(state, f);
  state.counters["features"] = static_cast<double>(features);
}

void BM_signature_distance(benchmark::State& state) {
  const Fixture& f = fixture(10000);
  const Signature a = describe_mesh(f.mesh);
  CreatureOptions o;
  o.creature = CreatureClass::kQuadruped;
  o.resolution = 80;
  const Signature b = describe_mesh(repair_mesh(make_creature(o)).mesh);
  EmdSolver solver;
  for (auto _ : state) benchmark::DoNotOptimize(signature_distance(a, b, {}, &solver));
  state.counters["features_a"] = static_cast<double>(a.as<BdlaSignature>().features.size());
  state.counters["features_b"] = static_cast<double>(b.as<BdlaSignature>().features.size());
}
BENCHMARK(BM_signature_distance)->Unit(benchmark::kMicrosecond);

const std::vector<int64_t> kSizes = {5000, 10000, 25000, 100000};

BENCHMARK(BM_parse_off)->ArgsProduct({kSizes})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_repair)->ArgsProduct({kSizes})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_load_repair_off)->ArgsProduct({kSizes})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_dijkstra_field)->ArgsProduct({kSizes})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_fast_marching_field)->ArgsProduct({kSizes})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_heat_setup)->ArgsProduct({kSizes})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_heat_field)->ArgsProduct({kSizes})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_integral_geodesic_one_vertex)->ArgsProduct({kSizes, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_describe)->ArgsProduct({kSizes})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_hierarchical_centre)->ArgsProduct({kSizes, {0, 1}})->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace
}  // namespace topomatch

BENCHMARK_MAIN();
