// Describe's time against mesh size (issue 22), with the default kind of the C ABI and the CLI (heat):
// on generated creatures of about 5k, 20k, 60k and 250k vertices (make_creature's biped at
// resolutions 41, 82, 142 and 290, repaired), the median wall-clock time of describe_mesh through the
// default proxy (proxy_vertices 5000), of describe at full resolution (proxy_vertices 0), of the
// proxy build alone (simplify_mesh), and of the ShapeDNA reference a user would write with scipy
// (bench/shapedna_scipy.py: cotangent Laplacian, lumped mass, eigsh in shift-invert mode for 30
// eigenpairs) on the same mesh, written to a temporary OFF file; its time excludes Python's
// start-up and the file parse. The ratio ours / scipy is measured in the same run, so a loaded
// machine slows both sides; the goals (0.1 s at 5k, 0.3 s at 60k, 0.6 s at 250k, ratio at
// most 1/3) are printed beside the figures. Single thread on our side (the library starts none).
//
//   build/lead/bench/bench_describe [--sizes 5k,20k,60k,250k] [--runs 3] [--full-cap 20]
//                                   [--python /usr/bin/python3] [--script bench/shapedna_scipy.py]
//                                   [--k 30] [--no-full] [--no-scipy]
//
// --runs: repetitions of each measurement (medians reported); describe at full resolution runs
// once at 250k, and once only wherever its first run took more than --full-cap seconds (it is
// skipped at the larger sizes after that). The last line is the table as JSON.
#include "kinds/describe.h"
#include "mesh/repair.h"
#include "mesh/simplify.h"
#include "synth/articulated.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

using namespace topomatch;

namespace {

struct Size {
  const char* label;
  double resolution;  // make_creature's biped at this resolution has about `label` vertices
  double goal_s;      // the goal for describe at this size; 0: none stated
};
const Size kSizes[] = {{"5k", 41, 0.1}, {"20k", 82, 0}, {"60k", 142, 0.3}, {"250k", 290, 0.6}};
constexpr double kGoalRatio = 1.0 / 3;

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return -1;
  std::sort(v.begin(), v.end());
  const size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

std::string first_line(const char* path, const char* key) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
    if (!key || line.compare(0, std::strlen(key), key) == 0) return line;
  return "";
}

// The number after "key": in a flat JSON object, or -1.
double json_number(const std::string& json, const char* key) {
  const std::string k = std::string("\"") + key + "\":";
  const size_t at = json.find(k);
  if (at == std::string::npos) return -1;
  return std::strtod(json.c_str() + at + k.size(), nullptr);
}

bool write_off(const std::string& path, const SurfaceMesh& mesh) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  std::fprintf(f, "OFF\n%u %u 0\n", mesh.n_vertices(), mesh.n_faces());
  for (const Vec3& p : mesh.positions()) std::fprintf(f, "%.17g %.17g %.17g\n", p.x(), p.y(), p.z());
  for (const auto& t : mesh.triangles()) std::fprintf(f, "3 %u %u %u\n", t[0], t[1], t[2]);
  return std::fclose(f) == 0;
}

struct Scipy {
  double solve_s = -1, total_s = -1;
  std::string versions;
};

// Runs the script on the OFF file; times of -1 when it failed.
Scipy run_scipy(const std::string& python, const std::string& script, const std::string& off, int k) {
  const std::string cmd = python + " '" + script + "' '" + off + "' --k " + std::to_string(k);
  Scipy out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  std::string text;
  char buf[4096];
  while (size_t n = std::fread(buf, 1, sizeof buf, p)) text.append(buf, n);
  if (pclose(p) != 0) return out;
  out.solve_s = json_number(text, "solve_s");
  out.total_s = json_number(text, "total_s");
  const size_t np = text.find("\"numpy\""), end = text.find(", \"eigenvalues\"");
  if (np != std::string::npos && end != std::string::npos) out.versions = text.substr(np, end - np);
  return out;
}

struct Row {
  std::string label;
  uint32_t vertices = 0;
  double goal_s = 0;
  double proxy_s = -1, full_s = -1, simplify_s = -1, scipy_solve_s = -1, scipy_total_s = -1;
  int full_runs = 0;
};

std::string ms(double s) {
  if (s < 0) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", s * 1000);
  return b;
}

std::string ratio(double a, double b) {
  if (a < 0 || b <= 0) return "-";
  char r[32];
  std::snprintf(r, sizeof r, "%.3f", a / b);
  return r;
}

std::string json_value(double s) {
  if (s < 0) return "null";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", s);
  return b;
}

// The load the other work puts on the machine: the load average and the processes running now.
std::string load_line() {
  const std::string running = first_line("/proc/stat", "procs_running");
  const bool loaded = std::atoi(running.c_str() + std::strlen("procs_running")) > 1;  // this bench is one
  return "load average " + first_line("/proc/loadavg", nullptr) + ", " + running +
         (loaded ? " (loaded: other processes are running)" : "");
}

}  // namespace

int main(int argc, char** argv) {
  std::string sizes = "5k,20k,60k,250k", python = "/usr/bin/python3";
  std::string script = std::string(__FILE__).substr(0, std::string(__FILE__).rfind('/') + 1) + "shapedna_scipy.py";
  int runs = 3, k = 30;
  double full_cap = 20;
  bool full = true, scipy = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool more = i + 1 < argc;
    if (a == "--sizes" && more) {
      sizes = argv[++i];
    } else if (a == "--runs" && more) {
      runs = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--full-cap" && more) {
      full_cap = std::atof(argv[++i]);
    } else if (a == "--python" && more) {
      python = argv[++i];
    } else if (a == "--script" && more) {
      script = argv[++i];
    } else if (a == "--k" && more) {
      k = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--no-full") {
      full = false;
    } else if (a == "--no-scipy") {
      scipy = false;
    } else {
      std::fprintf(stderr,
                   "usage: %s [--sizes 5k,20k,60k,250k] [--runs N] [--full-cap S] [--python P] [--script F] "
                   "[--k K] [--no-full] [--no-scipy]\n",
                   argv[0]);
      return 2;
    }
  }
  std::vector<Size> chosen;
  for (size_t at = 0; at <= sizes.size();) {
    size_t comma = sizes.find(',', at);
    if (comma == std::string::npos) comma = sizes.size();
    const std::string s = sizes.substr(at, comma - at);
    const Size* found = nullptr;
    for (const Size& z : kSizes)
      if (s == z.label) found = &z;
    if (!found) {
      std::fprintf(stderr, "unknown size '%s' (5k, 20k, 60k, 250k)\n", s.c_str());
      return 2;
    }
    chosen.push_back(*found);
    at = comma + 1;
  }

  std::string cpu = first_line("/proc/cpuinfo", "model name");
  if (const size_t colon = cpu.find(':'); colon != std::string::npos) cpu = cpu.substr(colon + 2);
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  std::printf("machine: %s, %ld cores online; at start: %s\n", cpu.c_str(), cores, load_line().c_str());
  std::printf(
      "describe: heat, single thread; runs %d (medians); full resolution capped at %.0f s; scipy: %s %s, k %d\n", runs,
      full_cap, python.c_str(), script.c_str(), k);
  std::fflush(stdout);

  char dir_template[] = "/tmp/bench_describe.XXXXXX";
  const char* dir = scipy ? mkdtemp(dir_template) : nullptr;
  if (scipy && !dir) {
    std::fprintf(stderr, "cannot make a temporary directory; running without scipy\n");
    scipy = false;
  }

  std::vector<Row> rows;
  std::string scipy_versions;
  bool full_over_cap = false;
  for (const Size& size : chosen) {
    CreatureOptions c;
    c.resolution = size.resolution;
    const SurfaceMesh mesh = repair_mesh(make_creature(c)).mesh;
    Row row;
    row.label = size.label;
    row.vertices = mesh.n_vertices();
    row.goal_s = size.goal_s;

    DescribeOptions proxy;
    proxy.kind = SignatureKind::kHeat;  // the C ABI's and the CLI's default kind
    DescribeOptions whole = proxy;
    whole.proxy_vertices = 0;
    SimplifyOptions simplify;
    simplify.target_vertices = proxy.proxy_vertices;

    std::vector<double> t_proxy, t_full, t_simplify, t_solve, t_total;
    size_t sink = 0;
    for (int r = 0; r < runs; ++r) {
      double t0 = now();
      sink += describe_mesh(mesh, proxy).as<HeatSignature>().quantiles.size();
      t_proxy.push_back(now() - t0);
      t0 = now();
      sink += simplify_mesh(mesh, simplify).mesh.n_vertices();
      t_simplify.push_back(now() - t0);
    }
    if (full && !full_over_cap) {
      const int full_runs = std::strcmp(size.label, "250k") == 0 ? 1 : runs;
      for (int r = 0; r < full_runs; ++r) {
        const double t0 = now();
        sink += describe_mesh(mesh, whole).as<HeatSignature>().quantiles.size();
        t_full.push_back(now() - t0);
        if (t_full.back() > full_cap) {
          full_over_cap = true;
          break;
        }
      }
      row.full_runs = static_cast<int>(t_full.size());
    }
    if (scipy) {
      const std::string off = std::string(dir) + "/" + size.label + ".off";
      if (write_off(off, mesh)) {
        for (int r = 0; r < runs; ++r) {
          const Scipy s = run_scipy(python, script, off, k);
          if (s.total_s < 0) break;
          t_solve.push_back(s.solve_s);
          t_total.push_back(s.total_s);
          scipy_versions = s.versions;
        }
        std::remove(off.c_str());
      }
      if (t_total.empty()) std::fprintf(stderr, "the scipy script failed on the %s mesh\n", size.label);
    }
    row.proxy_s = median(t_proxy);
    row.full_s = median(t_full);
    row.simplify_s = median(t_simplify);
    row.scipy_solve_s = median(t_solve);
    row.scipy_total_s = median(t_total);
    rows.push_back(row);
    std::fflush(stdout);
    std::fprintf(stderr, "%s: %u vertices done (%zu)\n", size.label, row.vertices, sink);
  }
  if (dir) rmdir(dir);

  std::printf("at end: %s\n", load_line().c_str());
  if (!scipy_versions.empty()) std::printf("scipy reference: {%s}\n", scipy_versions.c_str());
  std::printf("\n%-5s %8s %10s %10s %11s %12s %12s %10s %10s %8s %7s\n", "size", "vertices", "proxy ms", "full ms",
              "simplify ms", "scipy solve", "scipy total", "proxy/sp", "full/sp", "goal ms", "goal");
  for (const Row& r : rows) {
    const bool time_ok = r.goal_s <= 0 || r.proxy_s <= r.goal_s;
    const bool ratio_ok = r.scipy_total_s <= 0 || r.proxy_s <= kGoalRatio * r.scipy_total_s;
    std::printf("%-5s %8u %10s %10s %11s %12s %12s %10s %10s %8s %7s\n", r.label.c_str(), r.vertices,
                ms(r.proxy_s).c_str(), (ms(r.full_s) + (r.full_runs == 1 && runs > 1 ? "*" : "")).c_str(),
                ms(r.simplify_s).c_str(), ms(r.scipy_solve_s).c_str(), ms(r.scipy_total_s).c_str(),
                ratio(r.proxy_s, r.scipy_total_s).c_str(), ratio(r.full_s, r.scipy_total_s).c_str(),
                r.goal_s > 0 ? ms(r.goal_s).c_str() : "-", time_ok && ratio_ok ? "met" : "missed");
  }
  std::printf(
      "(proxy: describe_mesh with proxy_vertices %u; full: proxy_vertices 0, * one run; simplify: the "
      "proxy alone; scipy: assembly + eigsh, total excludes start-up and parse; goal: proxy <= goal "
      "ms and proxy/sp <= 0.333)\n",
      kDefaultProxyVertices);

  std::printf(
      "{\"bench\": \"describe\", \"kind\": \"heat\", \"cpu\": \"%s\", \"cores\": %ld, \"runs\": %d, \"k\": %d, "
      "\"rows\": [",
      cpu.c_str(), cores, runs, k);
  for (size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    std::printf(
        "%s{\"size\": \"%s\", \"vertices\": %u, \"proxy_s\": %s, \"full_s\": %s, \"full_runs\": %d, "
        "\"simplify_s\": %s, \"scipy_solve_s\": %s, \"scipy_total_s\": %s}",
        i ? ", " : "", r.label.c_str(), r.vertices, json_value(r.proxy_s).c_str(), json_value(r.full_s).c_str(),
        r.full_runs, json_value(r.simplify_s).c_str(), json_value(r.scipy_solve_s).c_str(),
        json_value(r.scipy_total_s).c_str());
  }
  std::printf("]}\n");
  return 0;
}
