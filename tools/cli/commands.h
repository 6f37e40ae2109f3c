// The commands of the topomatch tool, one file each (tools/cli/<command>.cpp), and what more than
// one of them uses. Everything goes through the public C ABI, as any host's code would.
#pragma once

#include "topomatch.h"

#include "cli_common.h"

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace cli {

// Each takes the arguments after its name and returns the exit code (kExitOk, ...).
int cmd_info(tm_context* ctx, int argc, char** argv);             // info.cpp
int cmd_generate(tm_context* ctx, int argc, char** argv);         // generate.cpp
int cmd_describe(tm_context* ctx, int argc, char** argv);         // describe.cpp
int cmd_distance(tm_context* ctx, int argc, char** argv);         // match.cpp
int cmd_match(tm_context* ctx, int argc, char** argv);            // match.cpp
int cmd_export_features(tm_context* ctx, int argc, char** argv);  // export_features.cpp
int cmd_eval(tm_context* ctx, int argc, char** argv);             // eval.cpp
int cmd_index(tm_context* ctx, int argc, char** argv);            // index.cpp
int cmd_query(tm_context* ctx, int argc, char** argv);            // query.cpp
int cmd_demo(tm_context* ctx, int argc, char** argv);             // demo.cpp

using Clock = std::chrono::steady_clock;
inline double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

inline bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The file name without its folder and extension (describe.cpp).
std::string stem(const std::string& path);

// The median of v, 0 when it is empty (eval.cpp).
double median(std::vector<double> v);

// info's settings, which demo MESH... shares (info.cpp).
struct InfoSettings {
  tm_geodesic_method method = TM_GEODESIC_FAST_MARCHING;
  bool exact_centre = false;
  bool json = false;
  bool keep_largest = false;
};
int info_one(tm_context* ctx, const char* path, const InfoSettings& s);  // the exit code
int parse_info_args(int argc, char** argv, InfoSettings& s, std::vector<const char*>& paths);

// A signature from a .tms file, or by describing a mesh with the kind's default options; the mesh
// is handed back through mesh_out when asked for (describe.cpp).
tm_status obtain_signature(tm_context* ctx, const std::string& path, tm_signature_kind kind, tm_signature** out,
                           tm_mesh** mesh_out = nullptr);

// For index and query (index.cpp): the signature of a mesh or .tms input in the index's kind,
// whether the kind's queries are exact, the index's kind, and an entry's label.
tm_status signature_of(tm_context* ctx, const std::string& path, tm_signature_kind kind, tm_signature** out);
bool exact_kind(tm_signature_kind kind);
tm_signature_kind kind_of(tm_context* ctx, const tm_index* index);
std::string label_of(tm_context* ctx, const tm_index* index, uint64_t id);

// The heat kind's describe parameters beyond the shared --spectrum, for describe and eval.
#define TM_CLI_HEAT_USAGE                                                                             \
  "  --eigenpairs N  heat and fused: Laplacian eigenpairs in the heat kernel's sum (1..1000,\n"       \
  "              default 60)\n"                                                                       \
  "  --heat-times K, --heat-min-time T, --heat-max-time T  heat and fused: K diffusion times\n"       \
  "              log-spaced in [T_min, T_max] for the unit-area mesh (defaults 7, 10^-2.2, 10^0.2)\n" \
  "  --heat-quantiles Q  heat and fused: area-weighted quantiles per time (1..64, default 10)\n"      \
  "  --proxy N   describe a mesh of more than N vertices through a proxy of at most N (quadric\n"     \
  "              edge collapse, topology kept); default 5000; 0: the mesh itself\n"

// TM_CLI_HEAT_USAGE's options: chained from tm_describe_options.next (tm_heat_describe_options)
// when any is given.
struct HeatFlags {
  tm_heat_describe_options link;
  bool given = false;
  HeatFlags() { tm_heat_describe_options_init(&link, sizeof link); }
  // argv[i] is one of the options above with its value: 1 read (i moved past the value), 0 not one
  // of them, -1 a bad value (reported; *rc is the exit code).
  int parse(int argc, char** argv, int& i, const char* usage, int* rc) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return 0;
    bool ok;
    if (a == "--eigenpairs")
      ok = parse_u32(argv[i + 1], link.eigenpairs);
    else if (a == "--heat-times")
      ok = parse_u32(argv[i + 1], link.times);
    else if (a == "--heat-min-time")
      ok = parse_real(argv[i + 1], link.min_time);
    else if (a == "--heat-max-time")
      ok = parse_real(argv[i + 1], link.max_time);
    else if (a == "--heat-quantiles")
      ok = parse_u32(argv[i + 1], link.quantiles);
    else
      return 0;
    ++i;
    if (!ok) {
      *rc = bad_number(a, argv[i], usage);
      return -1;
    }
    given = true;
    return 1;
  }
  // After every option is read: the link (with --spectrum's value) chained when any was given.
  void chain(tm_describe_options& o) {
    if (!given) return;
    link.spectrum = o.heat_spectrum;
    o.next = &link;
  }
};

}  // namespace cli
