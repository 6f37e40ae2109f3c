// The metric index against a brute-force scan, on libraries made of the real signatures of
// ../shared/data plus perturbed copies of them (tests/support/signature_jitter.h), so the class
// structure of the real data is kept. For each library size: build time, exact EMD evaluations
// per 10-NN query as a fraction of N, query time against a brute-force scan of the same library
// in the same run (identical results required), memory per entry, and save + load time.
//
//   build/release/bench/bench_index --signatures DIR [--sizes 1000,10000,100000] [--queries 1000]
//                                   [--brute 20] [--k 10] [--sigma 0.01] [--threads 2] [--flann 0|1]
//                                   [--file PATH] [--keep 1] [--groups G] [--leaf L] [--method KIND]
//                                   [--refine F]
//
// DIR holds .tms files of one kind (`topomatch describe MESHES... -o DIR [--method heat]`), which is
// the index's kind; without --signatures the meshes under $TOPOMATCH_DATA_DIR are described first
// with --method (bdla, heat, d2 or fused; default bdla), a few minutes. Perturbed copies: BDLA's
// jitter_signature, the other kinds' jitter_vector_signature (tests/support/signature_jitter.h; for
// fused both, its features and its heat part). fused is served by filter-and-refine (--refine F heat candidates
// per neighbour, IndexOptions::refine_factor): its answers are not exact, so "same" counts the
// queries answered exactly and a line gives the recall against brute force.
#include "core/error.h"
#include "core/file_io.h"
#include "index/centroid_prefilter.h"
#include "index/index_io.h"
#include "index/signature_index.h"
#include "io/mesh_io.h"
#include "kinds/describe.h"
#include "kinds/signature_distance.h"
#include "kinds/signature_io.h"
#include "mesh/repair.h"
#include "support/signature_jitter.h"

#include <dirent.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace topomatch;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::vector<std::string> list(const std::string& dir, const std::string& ext) {
  std::vector<std::string> out;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string name = e->d_name;
      if (name.size() > ext.size() && name.compare(name.size() - ext.size(), ext.size(), ext) == 0)
        out.push_back(dir + "/" + name);
    }
    closedir(d);
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Signature> real_signatures(const std::string& dir, SignatureKind kind) {
  std::vector<Signature> out;
  if (!dir.empty()) {
    for (const std::string& p : list(dir, ".tms")) {
      const std::vector<uint8_t> bytes = read_whole_file(p);
      out.push_back(deserialize_signature(bytes.data(), bytes.size()));
    }
    return out;
  }
  const char* data = std::getenv("TOPOMATCH_DATA_DIR");
  if (!data) return out;
  for (const char* set : {"tosca5k", "shrec07-watertight"})
    for (const std::string& p : list(std::string(data) + "/" + set + "/meshes", ".off")) {
      const SurfaceMesh mesh = repair_mesh(read_mesh_file(p, MeshFormat::kAuto)).mesh;
      DescribeOptions options;
      options.kind = kind;
      out.push_back(describe_mesh(mesh, options));
    }
  return out;
}

std::vector<size_t> parse_sizes(const std::string& s) {
  std::vector<size_t> out;
  size_t at = 0;
  while (at < s.size()) {
    const size_t comma = s.find(',', at);
    out.push_back(std::stoul(s.substr(at, comma - at)));
    at = comma == std::string::npos ? s.size() : comma + 1;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string sig_dir, sizes_arg = "1000,10000,100000";
  size_t queries = 1000, brute = 20, k = 10;
  double sigma = 0.01;
  uint32_t threads = 2;
  bool flann = true;
  std::string file = "bench_index.tmi";
  bool keep = false;  // --keep 1: leave the saved index of the last size there  // where save/load are timed (a disk;
                      // /dev/shm for memory)
  uint32_t groups = IndexOptions{}.bands_per_group, leaf = IndexOptions{}.leaf_size;
  SignatureKind kind = SignatureKind::kBdla;
  uint32_t refine = IndexOptions{}.refine_factor;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--signatures")
      sig_dir = v;
    else if (a == "--sizes")
      sizes_arg = v;
    else if (a == "--queries")
      queries = std::stoul(v);
    else if (a == "--brute")
      brute = std::stoul(v);
    else if (a == "--k")
      k = std::stoul(v);
    else if (a == "--sigma")
      sigma = std::stod(v);
    else if (a == "--threads")
      threads = static_cast<uint32_t>(std::stoul(v));
    else if (a == "--flann")
      flann = v != "0";
    else if (a == "--file")
      file = v;
    else if (a == "--keep")
      keep = v != "0";
    else if (a == "--groups")
      groups = static_cast<uint32_t>(std::stoul(v));
    else if (a == "--leaf")
      leaf = static_cast<uint32_t>(std::stoul(v));
    else if (a == "--method" && (v == "bdla" || v == "heat" || v == "d2" || v == "fused"))
      kind = v == "bdla"   ? SignatureKind::kBdla
             : v == "heat" ? SignatureKind::kHeat
             : v == "d2"   ? SignatureKind::kD2
                           : SignatureKind::kFused;
    else if (a == "--refine")
      refine = static_cast<uint32_t>(std::stoul(v));
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  const std::vector<Signature> real = real_signatures(sig_dir, kind);
  if (real.empty()) {
    std::fprintf(stderr, "no signatures: give --signatures DIR or set TOPOMATCH_DATA_DIR\n");
    return 2;
  }
  kind = real[0].kind();
  const auto jitter = [&](const Signature& s, uint64_t seed) {
    if (kind == SignatureKind::kFused)  // its features and its heat part
      return testing::jitter_vector_signature(testing::jitter_signature(s, sigma, seed), sigma, seed ^ 0x9e3779b9u);
    return kind == SignatureKind::kBdla ? testing::jitter_signature(s, sigma, seed)
                                        : testing::jitter_vector_signature(s, sigma, seed);
  };
  std::printf("real %s signatures: %zu; perturbation sigma %.3f; k = %zu; build threads %u; prefilter %s\n",
              signature_kind_name(kind), real.size(), sigma, k, threads,
              kind != SignatureKind::kBdla                    ? "none (group-sum bounds)"
              : flann && CentroidPrefilter::flann_available() ? "FLANN kd-tree"
                                                              : "scan of 16-bit codes");
  // Held-out queries: copies with seeds no library entry uses.
  std::vector<Signature> query_set;
  for (size_t q = 0; q < queries; ++q) query_set.push_back(jitter(real[q % real.size()], 1000000007ull + q));
  std::printf("%8s %9s %8s %10s %10s %10s %8s %9s %9s %8s %8s %8s %6s\n", "N", "build_s", "depth", "evals/N",
              "index_ms", "brute_ms", "ratio", "sig_B/e", "index_B/e", "save_s", "load_s", "file_MB", "same");
  for (size_t n : parse_sizes(sizes_arg)) {
    std::vector<Signature> lib;
    lib.reserve(n);
    for (size_t i = 0; i < n; ++i) lib.push_back(i < real.size() ? real[i] : jitter(real[i % real.size()], i));
    std::vector<uint64_t> ids(n);
    std::vector<const Signature*> ptrs(n);
    for (size_t i = 0; i < n; ++i) ids[i] = i, ptrs[i] = &lib[i];
    IndexOptions o;
    o.kind = kind;
    o.num_threads = threads;
    o.use_flann = flann;
    o.bands_per_group = groups;
    o.leaf_size = leaf;
    o.refine_factor = refine;
    SignatureIndex index(o);
    double t0 = now();
    index.add_batch(ids, ptrs);
    const double build_s = now() - t0;
    double evals = 0, index_s = 0, kth = 0, first = 0, by_tree = 0, by_lb = 0;
    for (const Signature& q : query_set) {
      IndexQueryStats st;
      t0 = now();
      const auto hits = index.knn(q, k, &st);
      index_s += now() - t0;
      evals += static_cast<double>(st.exact_evaluations);
      by_tree += static_cast<double>(st.pruned_by_tree);
      by_lb += static_cast<double>(st.pruned_by_lower_bound);
      if (!hits.empty()) kth += hits.back().distance, first += hits.front().distance;
    }
    const size_t nb = std::min(brute, query_set.size());
    double brute_s = 0, index_b_s = 0;
    size_t same = 0, found = 0, wanted = 0;
    for (size_t i = 0; i < nb; ++i) {
      const Signature& q = query_set[i * (query_set.size() / nb)];
      t0 = now();
      const auto b = index.brute_force_knn(q, k);
      brute_s += now() - t0;
      t0 = now();
      const auto x = index.knn(q, k);
      index_b_s += now() - t0;
      bool eq = b.size() == x.size();
      for (size_t j = 0; eq && j < b.size(); ++j) eq = b[j].id == x[j].id && b[j].distance == x[j].distance;
      same += eq;
      for (const auto& h : x)
        found +=
            static_cast<size_t>(std::count_if(b.begin(), b.end(), [&](const IndexHit& t) { return t.id == h.id; }));
      wanted += b.size();
    }
    if (!index.exact())
      std::printf(
          "# N=%zu: filter-and-refine (%s candidates x %u): recall@%zu against brute force %.4f over %zu queries\n", n,
          signature_kind_name(index.filter()->kind()), refine, k,
          wanted ? static_cast<double>(found) / static_cast<double>(wanted) : 1.0, nb);
    // Scale of the data: the mean k-th neighbour distance against the median distance to the library.
    std::vector<double> spread;
    for (size_t i = 0; i < std::min<size_t>(n, 400); ++i)
      spread.push_back(signature_distance(query_set[i % query_set.size()], lib[(i * 7919) % n]));
    std::nth_element(spread.begin(), spread.begin() + spread.size() / 2, spread.end());
    std::printf(
        "# N=%zu: mean 1st-NN distance %.4f, mean %zu-th %.4f, median query-to-library distance %.4f; pruned per "
        "query: %.0f by the tree, %.0f by the lower bound\n",
        n, first / query_set.size(), k, kth / query_set.size(), spread[spread.size() / 2], by_tree / query_set.size(),
        by_lb / query_set.size());
    const IndexMemory mem = index.memory();
    t0 = now();
    const std::string& path = file;
    save_index_file(index, path);  // streamed: temporary file, fsync, rename
    const double save_s = now() - t0;
    t0 = now();
    SignatureIndex loaded = load_index_file(path);  // mapped, checked, parsed
    const double load_s = now() - t0;
    t0 = now();
    const std::string bytes = index.serialize();
    const double serialize_s = now() - t0;
    t0 = now();
    SignatureIndex from_memory =
        SignatureIndex::deserialize(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    const double deserialize_s = now() - t0;
    std::printf("# N=%zu: file save %.3f s + load %.3f s; in memory serialise %.3f s + deserialise %.3f s\n", n, save_s,
                load_s, serialize_s, deserialize_s);
    if (!keep) std::remove(path.c_str());
    const double index_ms = index_s / query_set.size() * 1e3;
    const double brute_ms = brute_s / nb * 1e3;
    std::printf("%8zu %9.2f %8zu %10.4f %10.3f %10.3f %8.4f %9.0f %9.1f %8.3f %8.3f %8.1f %3zu/%zu\n", n, build_s,
                index.tree_depth(), evals / query_set.size() / n, index_ms, brute_ms, (index_b_s / nb) / (brute_s / nb),
                static_cast<double>(mem.signature_bytes) / n, static_cast<double>(mem.index_bytes) / n, save_s, load_s,
                bytes.size() / 1e6, same, nb);
    std::fflush(stdout);
    if (loaded.size() != index.size()) return 1;
    if (index.exact() && same != nb) return 1;
  }
  return 0;
}
