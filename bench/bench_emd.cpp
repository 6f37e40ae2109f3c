// EMD timings (Google Benchmark, single thread) and the comparison with POT's network simplex.
// Problems are signature-like: n x m features at random points of R^3 with random positive masses
// (total 1) and Euclidean ground distance. The 30 x 30 set is written to a file that
// bench/pot_emd_bench.py times with POT in the same run (skipped if /usr/bin/python3 or POT is missing),
// and the per-call ratio is printed at the end; POT's C++ core is also called in-process (dlopen of
// its extension module), the comparison without any Python overhead. Times are this thread's CPU time.
//
//   build/release/bench/bench_emd --benchmark_min_time=0.5
//   (TOPOMATCH_EMD_BENCH_FILE overrides the problem file, default /tmp/topomatch_emd_bench_30x30.bin)
//
// With TOPOMATCH_EMD_SIGNATURES=DIR it also times the EMDs of real signatures: every pair of the BDLA
// signature files DIR/*.tms (`topomatch describe MESHES -o DIR`), with the default ground distance, by
// our solver and by POT's core, in the same run.
#include "core/error.h"
#include "match/emd.h"
#include "match/ground_distance.h"
#include "kinds/signature_io.h"

#include <benchmark/benchmark.h>

#include <dlfcn.h>
#include <glob.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace topomatch {
namespace {

struct Problem {
  uint32_t n = 0, m = 0;
  std::vector<double> a, b, cost;
};

constexpr int kProblemCount = 200;

std::vector<double> masses(std::mt19937_64& rng, uint32_t count) {
  std::uniform_real_distribution<double> u(0.05, 1.0);
  std::vector<double> w(count);
  double total = 0;
  for (double& x : w) total += (x = u(rng));
  for (double& x : w) x /= total;
  return w;
}

const std::vector<Problem>& problems(uint32_t size) {
  static std::map<uint32_t, std::vector<Problem>> cache;
  std::vector<Problem>& set = cache[size];
  if (set.empty()) {
    std::mt19937_64 rng(1000 + size);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < kProblemCount; ++k) {
      Problem p;
      p.n = p.m = size;
      p.a = masses(rng, size);
      p.b = masses(rng, size);
      std::vector<double> x(size * 3), y(size * 3);
      for (double& v : x) v = u(rng);
      for (double& v : y) v = u(rng);
      p.cost.resize(static_cast<size_t>(size) * size);
      for (uint32_t i = 0; i < size; ++i) {
        for (uint32_t j = 0; j < size; ++j) {
          double s = 0;
          for (int d = 0; d < 3; ++d) s += (x[i * 3 + d] - y[j * 3 + d]) * (x[i * 3 + d] - y[j * 3 + d]);
          p.cost[i * size + j] = std::sqrt(s);
        }
      }
      set.push_back(std::move(p));
    }
  }
  return set;
}

// Reused solver: the index's situation (no allocation per call).
void BM_emd_solver(benchmark::State& state) {
  const auto& set = problems(static_cast<uint32_t>(state.range(0)));
  EmdSolver solver;
  size_t k = 0;
  uint64_t pivots = 0, calls = 0;
  for (auto _ : state) {
    const Problem& p = set[k];
    const EmdResult r = solver.solve(p.a.data(), p.n, p.b.data(), p.m, p.cost.data());
    benchmark::DoNotOptimize(r.distance);
    pivots += r.iterations;
    ++calls;
    k = (k + 1) % set.size();
  }
  state.counters["pivots"] = static_cast<double>(pivots) / static_cast<double>(std::max<uint64_t>(calls, 1));
}
BENCHMARK(BM_emd_solver)->Arg(10)->Arg(30)->Arg(60)->Arg(120);

// Free function: allocates its scratch each call.
void BM_emd_free_function(benchmark::State& state) {
  const auto& set = problems(static_cast<uint32_t>(state.range(0)));
  size_t k = 0;
  for (auto _ : state) {
    const Problem& p = set[k];
    benchmark::DoNotOptimize(earth_movers_distance(p.a.data(), p.n, p.b.data(), p.m, p.cost.data()).distance);
    k = (k + 1) % set.size();
  }
}
BENCHMARK(BM_emd_free_function)->Arg(30);

void BM_emd_solver_with_flow(benchmark::State& state) {
  const auto& set = problems(static_cast<uint32_t>(state.range(0)));
  EmdSolver solver;
  EmdOptions o;
  o.compute_flow = true;
  size_t k = 0;
  for (auto _ : state) {
    const Problem& p = set[k];
    benchmark::DoNotOptimize(solver.solve(p.a.data(), p.n, p.b.data(), p.m, p.cost.data(), o).distance);
    k = (k + 1) % set.size();
  }
}
BENCHMARK(BM_emd_solver_with_flow)->Arg(30);

void write_problems(const std::string& path, const std::vector<Problem>& set) {
  std::ofstream f(path, std::ios::binary);
  const auto u32 = [&](uint32_t v) { f.write(reinterpret_cast<const char*>(&v), sizeof v); };
  const auto f64 = [&](const std::vector<double>& v) {
    f.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(double)));
  };
  u32(static_cast<uint32_t>(set.size()));
  for (const Problem& p : set) {
    u32(p.n);
    u32(p.m);
    f64(p.a);
    f64(p.b);
    f64(p.cost);
  }
}

// This thread's CPU time in seconds: on a shared machine, wall time counts the other processes too.
double thread_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Best of 5 passes of >= 0.2 s of CPU time each over the whole set, microseconds per call.
double our_us_per_call(const std::vector<Problem>& set, double* distance_sum) {
  EmdSolver solver;
  double best = 1e300;
  for (int pass = 0; pass < 5; ++pass) {
    uint64_t calls = 0;
    const double start = thread_seconds();
    double elapsed = 0;
    do {
      double sum = 0;
      for (const Problem& p : set) sum += solver.solve(p.a.data(), p.n, p.b.data(), p.m, p.cost.data()).distance;
      *distance_sum = sum;
      calls += set.size();
      elapsed = thread_seconds() - start;
    } while (elapsed < 0.2);
    best = std::min(best, elapsed / static_cast<double>(calls));
  }
  return best * 1e6;
}

// POT's network simplex called in this process, without Python in the way: its extension module
// exports the C++ function EMD_wrap(n1, n2, a, b, D, G, alpha, beta, &cost, max_iter) that ot.lp.emd_c
// wraps. The module needs libpython's symbols, so that is loaded first (RTLD_GLOBAL). Returns the
// best-of-5 CPU microseconds per call, or a negative value (with the reason printed) when unavailable.
double pot_core_us_per_call(const std::vector<Problem>& set, double* distance_sum) {
  using EmdWrap = int (*)(int, int, double*, double*, double*, double*, double*, double*, double*, int);
  const auto first_match = [](const char* pattern) {
    glob_t g{};
    std::string found;
    if (glob(pattern, 0, nullptr, &g) == 0 && g.gl_pathc > 0) found = g.gl_pathv[0];
    globfree(&g);
    return found;
  };
  const std::string python = first_match("/usr/lib/x86_64-linux-gnu/libpython3.*.so.1.0");
  const std::string module = first_match("/usr/lib/python3/dist-packages/ot/lp/emd_wrap.cpython-3*.so");
  if (python.empty() || module.empty()) {
    std::printf("  POT C++ core: skipped (libpython3.*.so.1.0 or POT's emd_wrap module not found)\n");
    return -1;
  }
  if (dlopen(python.c_str(), RTLD_NOW | RTLD_GLOBAL) == nullptr) {
    std::printf("  POT C++ core: skipped (%s)\n", dlerror());
    return -1;
  }
  void* so = dlopen(module.c_str(), RTLD_NOW);
  // The mangled name pins the signature: (int, int, double* x 7, int), POT 0.8 and later.
  const auto wrap = so != nullptr ? reinterpret_cast<EmdWrap>(dlsym(so, "_Z8EMD_wrapiiPdS_S_S_S_S_S_i")) : nullptr;
  if (wrap == nullptr) {
    std::printf("  POT C++ core: skipped (EMD_wrap with the expected signature not found in %s)\n", module.c_str());
    return -1;
  }
  std::vector<double> a, b, cost, plan, alpha, beta;
  const auto call = [&](const Problem& p) {
    a = p.a;  // EMD_wrap takes non-const pointers
    b = p.b;
    cost = p.cost;
    plan.assign(static_cast<size_t>(p.n) * p.m, 0.0);
    alpha.resize(p.n);
    beta.resize(p.m);
    double distance = 0;
    wrap(static_cast<int>(p.n), static_cast<int>(p.m), a.data(), b.data(), cost.data(), plan.data(), alpha.data(),
         beta.data(), &distance, 100000);
    return distance;
  };
  double best = 1e300;
  for (int pass = 0; pass < 5; ++pass) {
    uint64_t calls = 0;
    const double start = thread_seconds();
    double elapsed = 0;
    do {
      double sum = 0;
      for (const Problem& p : set) sum += call(p);
      *distance_sum = sum;
      calls += set.size();
      elapsed = thread_seconds() - start;
    } while (elapsed < 0.2);
    best = std::min(best, elapsed / static_cast<double>(calls));
  }
  return best * 1e6;
}

void compare_with_pot() {
  const char* env = std::getenv("TOPOMATCH_EMD_BENCH_FILE");
  const std::string path = env != nullptr ? env : "/tmp/topomatch_emd_bench_30x30.bin";
  const std::vector<Problem>& set = problems(30);
  write_problems(path, set);
  double ours_sum = 0;
  const double ours = our_us_per_call(set, &ours_sum);
  std::printf("\nEMD 30x30, %d problems (%s)\n  topomatch EmdSolver: %.3f us/call\n", kProblemCount, path.c_str(), ours);

  if (std::getenv("TOPOMATCH_EMD_BENCH_SKIP_POT") != nullptr) return;
  double core_sum = 0;
  const double core = pot_core_us_per_call(set, &core_sum);
  if (core > 0) {
    std::printf("  POT C++ core (EMD_wrap, no Python): %.3f us/call   ratio ours/POT = %.3f   (distance sums differ by %.2e)\n",
                core, ours / core, std::fabs(ours_sum - core_sum) / std::fabs(core_sum));
  }
  std::string here = __FILE__;
  const std::string script = here.substr(0, here.find_last_of('/') + 1) + "pot_emd_bench.py";
  if (access("/usr/bin/python3", X_OK) != 0 || access(script.c_str(), R_OK) != 0) {
    std::printf("  POT comparison skipped (/usr/bin/python3 or %s missing)\n", script.c_str());
    return;
  }
  const std::string command = "/usr/bin/python3 " + script + " " + path + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return;
  std::map<std::string, double> pot;
  char key[64];
  double value = 0;
  char line[512];
  while (std::fgets(line, sizeof line, pipe) != nullptr) {
    if (std::sscanf(line, "%63s %lf", key, &value) == 2) {
      pot[key] = value;
    } else {
      std::printf("  pot_emd_bench.py: %s", line);
    }
  }
  if (pclose(pipe) != 0 || pot.count("emd_c_us") == 0) {
    std::printf("  POT comparison failed (is python3-pot installed?)\n");
    return;
  }
  const double emd_c = pot["emd_c_us"], emd2 = pot["emd2_us"], overhead = pot["overhead_us"];
  std::printf("  POT ot.lp.emd_c:     %.3f us/call   ratio ours/POT = %.3f\n", emd_c, ours / emd_c);
  std::printf("  POT ot.emd2:         %.3f us/call   ratio ours/POT = %.3f\n", emd2, ours / emd2);
  std::printf("  POT emd_c on 1x1:    %.3f us/call   (Python call + wrapper overhead)\n", overhead);
  if (emd_c > overhead) {
    std::printf("  POT emd_c minus 1x1 overhead: %.3f us/call   ratio ours/that = %.3f\n", emd_c - overhead,
                ours / (emd_c - overhead));
  }
  std::printf("  distance sums: ours %.17g, POT %.17g (relative difference %.2e)\n", ours_sum, pot["distance_sum"],
              std::fabs(ours_sum - pot["distance_sum"]) / std::fabs(pot["distance_sum"]));
}

// Every pair of the BDLA signatures in dir/*.tms as an EMD problem (files of other kinds are skipped).
std::vector<Problem> signature_problems(const std::string& dir, size_t* signatures) {
  glob_t g{};
  std::vector<BdlaSignature> set;
  if (glob((dir + "/*.tms").c_str(), 0, nullptr, &g) == 0) {
    for (size_t k = 0; k < g.gl_pathc; ++k) {
      std::ifstream f(g.gl_pathv[k], std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
      try {
        Signature sig = deserialize_signature(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
        if (sig.kind() == SignatureKind::kBdla) set.push_back(std::move(sig.as<BdlaSignature>()));
      } catch (const Error& e) {
        std::printf("  %s: skipped (%s)\n", g.gl_pathv[k], e.what());
      }
    }
  }
  globfree(&g);
  *signatures = set.size();
  std::vector<Problem> problems;
  for (size_t x = 0; x < set.size(); ++x) {
    for (size_t y = x + 1; y < set.size(); ++y) {
      Problem p;
      p.n = static_cast<uint32_t>(set[x].features.size());
      p.m = static_cast<uint32_t>(set[y].features.size());
      for (const BdlaFeature& f : set[x].features) p.a.push_back(f.weight);
      for (const BdlaFeature& f : set[y].features) p.b.push_back(f.weight);
      p.cost = ground_distance_matrix(set[x], set[y]);
      problems.push_back(std::move(p));
    }
  }
  return problems;
}

void compare_on_signatures(const std::string& dir) {
  size_t signatures = 0;
  const std::vector<Problem> set = signature_problems(dir, &signatures);
  if (set.empty()) {
    std::printf("\nEMD on signatures: no pair of BDLA signatures in %s/*.tms\n", dir.c_str());
    return;
  }
  std::vector<size_t> arcs;
  uint64_t pivots = 0;
  EmdSolver solver;
  for (const Problem& p : set) {
    arcs.push_back(static_cast<size_t>(p.n) * p.m);
    pivots += solver.solve(p.a.data(), p.n, p.b.data(), p.m, p.cost.data()).iterations;
  }
  std::nth_element(arcs.begin(), arcs.begin() + arcs.size() / 2, arcs.end());
  double ours_sum = 0;
  const double ours = our_us_per_call(set, &ours_sum);
  std::printf("\nEMD on %zu pairs of %zu BDLA signatures (%s, median %zu arcs)\n", set.size(), signatures, dir.c_str(),
              arcs[arcs.size() / 2]);
  std::printf("  topomatch EmdSolver: %.3f us/call, %.2f pivots\n", ours,
              static_cast<double>(pivots) / static_cast<double>(set.size()));
  double core_sum = 0;
  const double core = pot_core_us_per_call(set, &core_sum);
  if (core > 0) {
    std::printf("  POT C++ core (EMD_wrap, no Python): %.3f us/call   ratio ours/POT = %.3f   (distance sums differ by %.2e)\n",
                core, ours / core, std::fabs(ours_sum - core_sum) / std::fabs(core_sum));
  }
}

}  // namespace
}  // namespace topomatch

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  topomatch::compare_with_pot();
  if (const char* dir = std::getenv("TOPOMATCH_EMD_SIGNATURES")) topomatch::compare_on_signatures(dir);
  return 0;
}
