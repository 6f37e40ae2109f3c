// Describe and compare times of every signature kind on the same real meshes: for each method of
// the table below, the median describe time per mesh and the median compare time per signature
// pair, on two groups of meshes of the data set: the `count` meshes closest to 5000 vertices and
// the `count` largest. Single thread, wall clock (steady_clock); the machine's load average and
// CPU are printed with the table, since other work on the machine changes the figures.
//
//   build/rel/bench/bench_methods [--data DIR] [--count K] [--repeat N] [--methods bdla,mrg,...] [--json]
//
// DIR holds labels.csv (path,class per line, paths relative to DIR) or meshes/*.off; default
// $TOPOMATCH_DATA_DIR/tosca5k. K = 4 meshes per group, each described N = 3 times (the median of
// all K x N runs is reported); every pair of a group's signatures is compared until 0.2 s have
// passed and the median of the per-pair means is reported.
#include "cli_common.h"
#include "core/error.h"
#include "io/mesh_io.h"
#include "kinds/signature_distance.h"
#include "mesh/repair.h"
#include "kinds/describe.h"
#include "kinds/signature_io.h"

#include <dirent.h>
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

// The methods compared: one row each. A new kind adds its line here.
struct Method {
  const char* name;
  SignatureKind kind;
};
const Method kMethods[] = {
    {"bdla", SignatureKind::kBdla},
    {"d2", SignatureKind::kD2},
    {"mlsd", SignatureKind::kMlsd},
    {"strings", SignatureKind::kStrings},
    {"mrg", SignatureKind::kReeb},
    {"fused", SignatureKind::kFused},
    {"heat", SignatureKind::kHeat},
};

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t h = v.size() / 2;
  return v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
}

std::vector<std::string> mesh_paths(const std::string& dir) {
  std::vector<std::string> out;
  std::ifstream labels(dir + "/labels.csv");
  if (labels) {
    std::string line;
    std::getline(labels, line);  // header
    while (std::getline(labels, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      const size_t comma = line.find(',');
      if (comma != std::string::npos && comma > 0) out.push_back(dir + "/" + line.substr(0, comma));
    }
    return out;
  }
  if (DIR* d = opendir((dir + "/meshes").c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string name = e->d_name;
      if (name.size() > 4 && name.compare(name.size() - 4, 4, ".off") == 0) out.push_back(dir + "/meshes/" + name);
    }
    closedir(d);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string first_line(const char* path, const char* key) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
    if (!key || line.compare(0, std::strlen(key), key) == 0) return line;
  return "";
}

struct Mesh {
  std::string path;
  SurfaceMesh mesh;
};

struct Group {
  const char* name;
  std::vector<const Mesh*> meshes;
};

struct Row {
  std::string method;
  double describe_ms[2] = {0, 0};
  double compare_ms[2] = {0, 0};
  double bytes = 0;
};

}  // namespace

int main(int argc, char** argv) {
  std::string data;
  if (const char* env = std::getenv("TOPOMATCH_DATA_DIR")) data = std::string(env) + "/tosca5k";
  size_t count = 4;
  int repeat = 3;
  bool json = false;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool value = i + 1 < argc;
    if (a == "--data" && value) {
      data = argv[++i];
    } else if (a == "--count" && value) {
      count = std::strtoul(argv[++i], nullptr, 10);
    } else if (a == "--repeat" && value) {
      repeat = std::atoi(argv[++i]);
    } else if (a == "--methods" && value) {
      only = std::string(",") + argv[++i] + ",";
    } else if (a == "--json") {
      json = true;
    } else {
      std::fprintf(stderr,
                   "usage: bench_methods [--data DIR] [--count K] [--repeat N] [--methods bdla,d2,...] [--json]\n");
      return a == "--help" ? 0 : 1;
    }
  }
  if (data.empty() || count == 0 || repeat < 1) {
    std::fprintf(stderr, "bench_methods: give --data DIR (or set TOPOMATCH_DATA_DIR), --count >= 1, --repeat >= 1\n");
    return 1;
  }
  const std::vector<std::string> paths = mesh_paths(data);
  if (paths.empty()) {
    std::fprintf(stderr, "bench_methods: no labels.csv or meshes/*.off under %s\n", data.c_str());
    return 1;
  }
  std::vector<Mesh> meshes;
  try {
    for (const std::string& p : paths) meshes.push_back({p, repair_mesh(read_mesh_file(p, MeshFormat::kAuto)).mesh});
  } catch (const Error& e) {
    std::fprintf(stderr, "bench_methods: %s\n", e.what());
    return 1;
  }
  // The two groups: closest to 5000 vertices, and the largest (ties by path, so runs agree).
  std::vector<const Mesh*> by_size;
  for (const Mesh& m : meshes) by_size.push_back(&m);
  auto pick = [&](auto key) {
    std::vector<const Mesh*> v = by_size;
    std::stable_sort(v.begin(), v.end(), [&](const Mesh* x, const Mesh* y) { return key(x) < key(y); });
    v.resize(std::min(count, v.size()));
    return v;
  };
  const Group groups[2] = {
      {"5k", pick([](const Mesh* m) { return std::abs(static_cast<double>(m->mesh.n_vertices()) - 5000.0); })},
      {"largest", pick([](const Mesh* m) { return -static_cast<double>(m->mesh.n_vertices()); })},
  };
  auto vertex_range = [](const Group& g) {
    uint32_t lo = UINT32_MAX, hi = 0;
    for (const Mesh* m : g.meshes) lo = std::min(lo, m->mesh.n_vertices()), hi = std::max(hi, m->mesh.n_vertices());
    return std::to_string(lo) + "-" + std::to_string(hi);
  };

  std::vector<Row> rows;
  for (const Method& method : kMethods) {
    if (!only.empty() && only.find(std::string(",") + method.name + ",") == std::string::npos) continue;
    Row row;
    row.method = method.name;
    DescribeOptions options;
    options.kind = method.kind;
    std::vector<double> bytes;
    try {
      for (int g = 0; g < 2; ++g) {
        std::vector<double> describe;
        std::vector<Signature> sigs;
        for (const Mesh* m : groups[g].meshes) {
          for (int k = 0; k < repeat; ++k) {
            const double t0 = now();
            Signature s = describe_mesh(m->mesh, options);
            describe.push_back(1e3 * (now() - t0));
            if (k == 0) {
              bytes.push_back(static_cast<double>(serialize_signature(s).size()));
              sigs.push_back(std::move(s));
            }
          }
        }
        std::vector<double> compare;
        for (size_t i = 0; i < sigs.size(); ++i)
          for (size_t j = i + 1; j < sigs.size(); ++j) {
            double sink = 0;
            size_t calls = 0;
            const double t0 = now();
            double t = t0;
            while (t - t0 < 0.2 / static_cast<double>(sigs.size() * (sigs.size() - 1) / 2) || calls < 3) {
              sink += signature_distance(sigs[i], sigs[j]);
              ++calls;
              t = now();
            }
            compare.push_back(1e3 * (t - t0) / static_cast<double>(calls));
            if (sink < 0) std::printf(" ");  // keeps the calls
          }
        row.describe_ms[g] = median(describe);
        row.compare_ms[g] = median(compare);
      }
    } catch (const Error& e) {
      std::fprintf(stderr, "bench_methods: %s: %s\n", method.name, e.what());
      return 1;
    }
    row.bytes = median(bytes);
    rows.push_back(row);
  }

  // Machine conditions.
  std::string cpu = first_line("/proc/cpuinfo", "model name");
  if (const size_t colon = cpu.find(':'); colon != std::string::npos) cpu = cpu.substr(colon + 2);
  const std::string load = first_line("/proc/loadavg", nullptr);
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  char host[256] = "";
  gethostname(host, sizeof host - 1);
  if (json) {
    using cli::json_string;
    std::printf("{\"data\": %s, \"cpu\": %s, \"cores\": %ld, \"loadavg\": %s, \"threads\": 1,\n",
                json_string(data).c_str(), json_string(cpu).c_str(), cores, json_string(load).c_str());
    std::printf(
        " \"groups\": {\"5k\": {\"meshes\": %zu, \"vertices\": \"%s\"}, \"largest\": {\"meshes\": %zu, \"vertices\": "
        "\"%s\"}},\n",
        groups[0].meshes.size(), vertex_range(groups[0]).c_str(), groups[1].meshes.size(),
        vertex_range(groups[1]).c_str());
    std::printf(" \"methods\": [");
    for (size_t i = 0; i < rows.size(); ++i) {
      const Row& r = rows[i];
      std::printf(
          "%s\n  {\"method\": %s, \"describe_ms_5k\": %.3f, \"compare_ms_5k\": %.5f, \"describe_ms_largest\": "
          "%.3f, "
          "\"compare_ms_largest\": %.5f, \"signature_bytes\": %.0f}",
          i ? "," : "", json_string(r.method).c_str(), r.describe_ms[0], r.compare_ms[0], r.describe_ms[1], r.compare_ms[1],
          r.bytes);
    }
    std::printf("\n]}\n");
    return 0;
  }
  std::printf("bench_methods on %s (%zu meshes): one thread, wall clock\n", data.c_str(), meshes.size());
  std::printf("machine: %s, %s, %ld cores online, load average %s\n", host, cpu.c_str(), cores, load.c_str());
  std::printf("groups: 5k = %zu meshes of %s vertices, largest = %zu meshes of %s vertices; describe x%d each\n\n",
              groups[0].meshes.size(), vertex_range(groups[0]).c_str(), groups[1].meshes.size(),
              vertex_range(groups[1]).c_str(), repeat);
  std::printf(
      "| method | describe ms (5k) | compare ms (5k) | describe ms (largest) | compare ms (largest) | bytes |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (const Row& r : rows)
    std::printf("| %s | %.1f | %.4f | %.1f | %.4f | %.0f |\n", r.method.c_str(), r.describe_ms[0], r.compare_ms[0],
                r.describe_ms[1], r.compare_ms[1], r.bytes);
  return 0;
}
