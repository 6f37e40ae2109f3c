// Resource limits and cancellation: a load or a describe beyond its vertex, face or memory limit
// is refused before the work with TM_ERROR_LIMIT_EXCEEDED and a message; a 2 GB input is refused
// at once; the memory estimates cover the measured peaks; a progress callback can stop a describe
// at every stage, cleanly.
#include "topomatch.h"

#include "io/mesh_io.h"
#include "mesh/repair.h"
#include "kinds/describe.h"
#include "kinds/signature_io.h"
#include "synth/articulated.h"
#include "synth/primitives.h"

#include <gtest/gtest.h>

#include <map>

#include <fcntl.h>
#include <malloc.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

namespace tp = topomatch;

struct Context {
  tm_context* ctx = nullptr;
  Context() { EXPECT_EQ(tm_context_create(nullptr, &ctx), TM_OK); }
  ~Context() { tm_context_destroy(ctx); }
  std::string error() const { return tm_context_last_error(ctx); }
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

tm_mesh_options budget(uint64_t bytes) {
  tm_mesh_options o;
  tm_mesh_options_init(&o, sizeof o);
  o.max_memory_bytes = bytes;
  return o;
}

constexpr uint64_t kTwoGb = 2ull << 30;

// A 2 GB file whose first megabyte is real OFF text (a header declaring the counts that 2 GB of
// such lines would hold, then vertex lines) and the rest a hole: no disk is written for it.
class SparseFile {
 public:
  SparseFile(const std::string& name, const std::string& head, uint64_t size) {
    path_ = ::testing::TempDir() + "/topomatch_limits_" + std::to_string(getpid()) + "_" + name;
    const int fd = open(path_.c_str(), O_CREAT | O_TRUNC | O_RDWR, 0600);
    EXPECT_GE(fd, 0) << path_;
    EXPECT_EQ(write(fd, head.data(), head.size()), static_cast<ssize_t>(head.size()));
    EXPECT_EQ(ftruncate(fd, static_cast<off_t>(size)), 0);
    close(fd);
  }
  ~SparseFile() { std::remove(path_.c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::string off_head(uint64_t vertices, uint64_t faces) {
  std::string s = "OFF\n" + std::to_string(vertices) + " " + std::to_string(faces) + " 0\n";
  while (s.size() < (1u << 20)) s += "0.125 -3.5 2.25\n";
  return s;
}

TEST(Limits, two_gb_ascii_file_over_the_memory_budget_is_refused_at_once) {
  Context c;
  // 2 GB holds about 43M vertex lines and 86M face lines of this size.
  const SparseFile off("big.off", off_head(43000000, 86000000), kTwoGb);
  const SparseFile obj("big.obj", std::string(1 << 20, '\n').replace(0, 10, "v 0 0 0\n\n\n"), kTwoGb);
  const tm_mesh_options o = budget(1ull << 30);
  for (const std::string* path : {&off.path(), &obj.path()}) {
    tm_mesh* m = nullptr;
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(tm_mesh_load(c.ctx, path->c_str(), &o, &m), TM_ERROR_LIMIT_EXCEEDED) << *path;
    const double dt = seconds_since(t0);
    EXPECT_EQ(m, nullptr);
    EXPECT_NE(c.error().find("2147483648 bytes, over max_memory_bytes = 1073741824"), std::string::npos) << c.error();
    // Refused from the file's size, before a byte is read: well under a second even under ASan.
    EXPECT_LT(dt, 0.5) << *path;
  }
}

// The same 2 GB seen through mmap and tm_mesh_load_memory: only the header's page is touched,
// the declared counts are weighed against the budget, nothing is allocated.
TEST(Limits, two_gb_buffer_declaring_huge_counts_is_refused_from_its_header) {
  Context c;
  const SparseFile off("mapped.off", off_head(43000000, 86000000), kTwoGb);
  std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 43000000\nproperty float x\nproperty float y\n"
      "property float z\nelement face 86000000\nproperty list uchar int vertex_indices\nend_header\n";
  while (ply.size() < (1u << 20)) ply += "0.125 -3.5 2.25\n";
  const SparseFile ply_file("mapped.ply", ply, kTwoGb);
  // Binary STL whose size is exactly what its facet count declares, so it is believed.
  const uint32_t facets = static_cast<uint32_t>((kTwoGb - 84) / 50);
  std::string stl(84, 'x');
  for (int i = 0; i < 4; ++i) stl[80 + i] = static_cast<char>(facets >> (8 * i));
  const SparseFile stl_file("mapped.stl", stl, 84 + uint64_t{50} * facets);
  const tm_mesh_options o = budget(1ull << 30);
  for (const SparseFile* f : {&off, &ply_file, &stl_file}) {
    const int fd = open(f->path().c_str(), O_RDONLY);
    ASSERT_GE(fd, 0);
    struct stat st;
    ASSERT_EQ(fstat(fd, &st), 0);
    void* data = mmap(nullptr, static_cast<size_t>(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
    close(fd);
    ASSERT_NE(data, MAP_FAILED);
    tm_mesh* m = nullptr;
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(tm_mesh_load_memory(c.ctx, data, static_cast<size_t>(st.st_size), TM_FORMAT_AUTO, &o, &m),
              TM_ERROR_LIMIT_EXCEEDED)
        << f->path() << ": " << c.error();
    const double dt = seconds_since(t0);
    EXPECT_NE(c.error().find("max_memory_bytes = 1073741824"), std::string::npos) << c.error();
    EXPECT_LT(dt, 0.5) << f->path();
    munmap(data, static_cast<size_t>(st.st_size));
  }
}

std::string bytes_of(const tp::TriangleSoup& soup, tp::MeshFormat format, bool binary = false) {
  return tp::write_mesh(soup, format, binary);
}

TEST(Limits, load_budget_weighs_vertices_and_faces_in_every_format) {
  Context c;
  const tp::TriangleSoup soup = tp::icosphere(4);  // 2562 vertices, 5120 faces
  const uint64_t need = tp::io_detail::load_memory_estimate(2562, 5120);
  EXPECT_EQ(need, 2562 * tp::kLoadBytesPerVertex + 5120 * tp::kLoadBytesPerFace);
  struct Case {
    tm_mesh_format format;
    std::string bytes;
  };
  // STL stores three fresh corners per facet, so it declares 3 x 5120 vertices.
  const std::vector<Case> cases = {{TM_FORMAT_OFF, bytes_of(soup, tp::MeshFormat::kOff)},
                                   {TM_FORMAT_OBJ, bytes_of(soup, tp::MeshFormat::kObj)},
                                   {TM_FORMAT_PLY, bytes_of(soup, tp::MeshFormat::kPly)},
                                   {TM_FORMAT_PLY, bytes_of(soup, tp::MeshFormat::kPly, true)},
                                   {TM_FORMAT_STL, bytes_of(soup, tp::MeshFormat::kStl, true)},
                                   {TM_FORMAT_STL, bytes_of(soup, tp::MeshFormat::kStl)}};
  for (const Case& k : cases) {
    const uint64_t vertices = k.format == TM_FORMAT_STL ? 3 * 5120 : 2562;
    const uint64_t exact = tp::io_detail::load_memory_estimate(vertices, 5120);
    tm_mesh* m = nullptr;
    const tm_mesh_options under = budget(exact - 1);
    EXPECT_EQ(tm_mesh_load_memory(c.ctx, k.bytes.data(), k.bytes.size(), k.format, &under, &m), TM_ERROR_LIMIT_EXCEEDED)
        << k.format << " " << k.bytes.substr(0, 20);
    EXPECT_EQ(m, nullptr);
    EXPECT_NE(c.error().find("max_memory_bytes"), std::string::npos) << c.error();
    const tm_mesh_options enough = budget(exact);
    ASSERT_EQ(tm_mesh_load_memory(c.ctx, k.bytes.data(), k.bytes.size(), k.format, &enough, &m), TM_OK)
        << k.format << ": " << c.error();
    tm_mesh_destroy(m);
  }
  // The view path weighs the same estimate.
  std::vector<double> p;
  for (const auto& q : soup.positions) p.insert(p.end(), q.begin(), q.end());
  std::vector<uint32_t> t;
  for (const auto& f : soup.triangles) t.insert(t.end(), f.begin(), f.end());
  tm_mesh_view view;
  tm_mesh_view_init(&view, sizeof view);
  view.positions_f64 = p.data();
  view.vertex_count = 2562;
  view.indices = t.data();
  view.index_count = t.size();
  tm_mesh* m = nullptr;
  const tm_mesh_options under = budget(need - 1);
  EXPECT_EQ(tm_mesh_create(c.ctx, &view, &under, &m), TM_ERROR_LIMIT_EXCEEDED);
  EXPECT_NE(c.error().find("over max_memory_bytes"), std::string::npos) << c.error();
  const tm_mesh_options enough = budget(need);
  ASSERT_EQ(tm_mesh_create(c.ctx, &view, &enough, &m), TM_OK) << c.error();
  tm_mesh_destroy(m);
}

TEST(Limits, file_budget_counts_the_file_bytes_first) {
  Context c;
  const std::string off = bytes_of(tp::icosphere(3), tp::MeshFormat::kOff);
  const std::string path = ::testing::TempDir() + "/topomatch_limits_" + std::to_string(getpid()) + ".off";
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    ASSERT_EQ(std::fwrite(off.data(), 1, off.size(), f), off.size());
    std::fclose(f);
  }
  const uint64_t mesh = tp::io_detail::load_memory_estimate(642, 1280);
  tm_mesh* m = nullptr;
  // Enough for the mesh alone, not for the mesh and the file's bytes.
  const tm_mesh_options tight = budget(mesh + off.size() / 2);
  EXPECT_EQ(tm_mesh_load(c.ctx, path.c_str(), &tight, &m), TM_ERROR_LIMIT_EXCEEDED);
  EXPECT_NE(c.error().find("max_memory_bytes"), std::string::npos) << c.error();
  const tm_mesh_options enough = budget(mesh + off.size());
  EXPECT_EQ(tm_mesh_load(c.ctx, path.c_str(), &enough, &m), TM_OK) << c.error();
  tm_mesh_destroy(m);
  std::remove(path.c_str());
}

TEST(Limits, options_of_the_first_release_size_are_accepted_without_the_new_fields) {
  Context c;
  const std::string off = bytes_of(tp::tetrahedron(), tp::MeshFormat::kOff);
  tm_mesh_options o = budget(1);  // would refuse everything if it were read
  o.struct_size = offsetof(tm_mesh_options, max_memory_bytes);
  tm_mesh* m = nullptr;
  ASSERT_EQ(tm_mesh_load_memory(c.ctx, off.data(), off.size(), TM_FORMAT_OFF, &o, &m), TM_OK) << c.error();
  tm_describe_options d;
  tm_describe_options_init(&d, sizeof d);
  d.kind = TM_SIGNATURE_BDLA;  // these limits and stages are BDLA's
  d.max_vertices = 1;
  d.struct_size = offsetof(tm_describe_options, d2_sample_pairs);
  tm_signature* s = nullptr;
  EXPECT_EQ(tm_signature_compute(c.ctx, m, &d, &s), TM_OK) << c.error();
  tm_signature_destroy(s);
  o.struct_size = offsetof(tm_mesh_options, max_memory_bytes) - 1;
  tm_mesh* m2 = nullptr;
  EXPECT_EQ(tm_mesh_load_memory(c.ctx, off.data(), off.size(), TM_FORMAT_OFF, &o, &m2), TM_ERROR_INVALID_ARGUMENT);
  tm_mesh_destroy(m);
}

tm_mesh* creature(tm_context* ctx, double resolution, tm_creature_class cls = TM_CREATURE_BIPED) {
  tm_creature_options o;
  tm_creature_options_init(&o, sizeof o);
  o.creature = cls;
  o.resolution = resolution;
  tm_mesh* m = nullptr;
  EXPECT_EQ(tm_mesh_create_creature(ctx, &o, nullptr, &m), TM_OK) << tm_context_last_error(ctx);
  return m;
}

uint64_t vertices_of(tm_context* ctx, const tm_mesh* m) {
  tm_mesh_info info;
  std::memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  EXPECT_EQ(tm_mesh_get_info(ctx, m, &info), TM_OK);
  return info.vertex_count;
}

TEST(Limits, describe_refuses_a_mesh_beyond_its_limits_before_any_work) {
  Context c;
  tm_mesh* m = creature(c.ctx, 64);
  const uint64_t nv = vertices_of(c.ctx, m);
  ASSERT_GT(nv, 1000u);
  int calls = 0;
  auto count = [](void* user, double, const char*) -> int32_t {
    ++*static_cast<int*>(user);
    return 0;
  };
  struct Case {
    uint64_t tm_describe_options::*field;
    uint64_t value;
    const char* message;
  };
  const uint64_t need = nv * (tp::kDescribeBytesPerVertex + 4 * tp::kDescribeBytesPerVertexPerSeed);
  for (const Case& k : {Case{&tm_describe_options::max_vertices, nv - 1, "over max_vertices"},
                        Case{&tm_describe_options::max_faces, 2 * nv - 5, "over max_faces"},
                        Case{&tm_describe_options::max_memory_bytes, need - 1, "over max_memory_bytes"}}) {
    tm_describe_options d;
    tm_describe_options_init(&d, sizeof d);
    d.kind = TM_SIGNATURE_BDLA;  // these limits and stages are BDLA's
    d.*k.field = k.value;
    d.progress = count;
    d.progress_user_data = &calls;
    tm_signature* s = nullptr;
    EXPECT_EQ(tm_signature_compute(c.ctx, m, &d, &s), TM_ERROR_LIMIT_EXCEEDED) << k.message;
    EXPECT_EQ(s, nullptr);
    EXPECT_NE(c.error().find(k.message), std::string::npos) << c.error();
    EXPECT_EQ(calls, 0) << "refused before the first stage";
  }
  // At the limits themselves it runs.
  tm_describe_options d;
  tm_describe_options_init(&d, sizeof d);
  d.kind = TM_SIGNATURE_BDLA;  // these limits and stages are BDLA's
  d.max_vertices = nv;
  d.max_memory_bytes = need;
  tm_signature* s = nullptr;
  EXPECT_EQ(tm_signature_compute(c.ctx, m, &d, &s), TM_OK) << c.error();
  tm_signature_destroy(s);
  tm_mesh_destroy(m);
}

long long status_kb(const char* field) {
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return -1;
  char line[256];
  long long kb = -1;
  const size_t n = std::strlen(field);
  while (std::fgets(line, sizeof line, f))
    if (std::strncmp(line, field, n) == 0) kb = std::atoll(line + n);
  std::fclose(f);
  return kb;
}

// Peak resident bytes f adds, measured in a forked child so nothing else in the test process
// counts: the child first returns the heap's free pages (which it would otherwise reuse unseen),
// resets the kernel's high-water mark (clear_refs 5) and reads VmHWM after. -1 if unavailable.
template <class F>
long long peak_bytes_of(F f) {
  int pipefd[2];
  if (pipe(pipefd) != 0) return -1;
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    close(pipefd[0]);
    malloc_trim(0);
    std::FILE* clear = std::fopen("/proc/self/clear_refs", "w");
    if (!clear || std::fputs("5", clear) < 0 || std::fclose(clear) != 0) _exit(2);
    const long long before = status_kb("VmRSS:");
    f();
    const long long peak = (status_kb("VmHWM:") - before) * 1024;
    if (before < 0 || write(pipefd[1], &peak, sizeof peak) != sizeof peak) _exit(3);
    _exit(0);
  }
  close(pipefd[1]);
  long long peak = -1;
  if (read(pipefd[0], &peak, sizeof peak) != sizeof peak) peak = -1;
  close(pipefd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? peak : -1;
}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

TEST(Limits, load_memory_estimate_covers_the_measured_peak) {
  if (kSanitized) GTEST_SKIP() << "ASan's shadow memory and quarantine inflate the resident size";
  const tp::TriangleSoup soup = tp::icosphere(7);  // 163842 vertices, 327680 faces
  for (const tp::MeshFormat format : {tp::MeshFormat::kObj, tp::MeshFormat::kOff, tp::MeshFormat::kPly}) {
    const std::string bytes = tp::write_mesh(soup, format);
    const long long peak = peak_bytes_of([&] {
      const tp::TriangleSoup s = tp::read_mesh(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), format);
      const tp::RepairedMesh r = tp::repair_mesh(s);
      if (r.mesh.n_vertices() != 163842) _exit(4);
    });
    ASSERT_GT(peak, 0);
    const uint64_t estimate = tp::io_detail::load_memory_estimate(163842, 327680);
    std::printf("load + repair of %zu-byte %s: peak %lld bytes (%.0f per vertex and face), estimate %llu\n",
                bytes.size(),
                static_cast<int>(format) == 1   ? "OBJ"
                : static_cast<int>(format) == 2 ? "OFF"
                                                : "PLY",
                peak, peak / (163842.0 + 327680.0), static_cast<unsigned long long>(estimate));
    EXPECT_LE(static_cast<uint64_t>(peak), estimate);
    EXPECT_GE(static_cast<uint64_t>(peak), estimate / 4) << "the estimate is far too loose";
  }
}

TEST(Limits, describe_memory_estimate_covers_the_measured_peak) {
  if (kSanitized) GTEST_SKIP() << "ASan's shadow memory and quarantine inflate the resident size";
  tp::CreatureOptions co;
  co.resolution = 120;
  const tp::RepairedMesh r = tp::repair_mesh(tp::make_creature(co));
  for (const uint32_t seeds : {4u, 16u}) {
    tp::DescribeOptions d;
    d.topology.seed_count = seeds;
    const long long peak = peak_bytes_of([&] { tp::describe_mesh(r.mesh, d); });
    ASSERT_GT(peak, 0);
    const uint64_t estimate = tp::describe_memory_estimate(r.mesh, d);
    std::printf("describe, %u vertices, %u seeds: peak %lld bytes (%.0f per vertex), estimate %llu\n",
                r.mesh.n_vertices(), seeds, peak, peak / double(r.mesh.n_vertices()),
                static_cast<unsigned long long>(estimate));
    EXPECT_LE(static_cast<uint64_t>(peak), estimate);
    EXPECT_GE(static_cast<uint64_t>(peak), estimate / 4) << "the estimate is far too loose";
  }
  // Topological strings: the sampled integral geodesic's float field per base is most of it.
  tp::DescribeOptions d;
  d.kind = tp::SignatureKind::kStrings;
  const long long peak = peak_bytes_of([&] { tp::describe_mesh(r.mesh, d); });
  ASSERT_GT(peak, 0);
  const uint64_t estimate = tp::describe_memory_estimate(r.mesh, d);
  std::printf("describe strings, %u vertices: peak %lld bytes (%.0f per vertex), estimate %llu\n", r.mesh.n_vertices(),
              peak, peak / double(r.mesh.n_vertices()), static_cast<unsigned long long>(estimate));
  EXPECT_LE(static_cast<uint64_t>(peak), estimate);
  EXPECT_GE(static_cast<uint64_t>(peak), estimate / 4) << "the estimate is far too loose";
}

struct Recorder {
  int cancel_at = -1;  // 0-based call that returns nonzero; -1 never
  std::vector<double> fractions;
  std::vector<std::string> stages;
  static int32_t callback(void* user, double fraction, const char* stage) {
    auto* r = static_cast<Recorder*>(user);
    r->fractions.push_back(fraction);
    r->stages.push_back(stage);
    return static_cast<int>(r->fractions.size()) - 1 == r->cancel_at ? 1 : 0;
  }
};

std::string serialized(tm_context* ctx, const tm_signature* s) {
  size_t n = 0;
  EXPECT_EQ(tm_signature_serialize(ctx, s, nullptr, 0, &n), TM_OK);
  std::string out(n, '\0');
  EXPECT_EQ(tm_signature_serialize(ctx, s, out.data(), n, &n), TM_OK);
  return out;
}

TEST(Cancellation, progress_reports_every_stage_in_order_and_changes_nothing) {
  Context c;
  tm_mesh* m = creature(c.ctx, 48, TM_CREATURE_QUADRUPED);
  tm_describe_options d;
  tm_describe_options_init(&d, sizeof d);
  d.kind = TM_SIGNATURE_BDLA;  // these limits and stages are BDLA's
  tm_signature* plain = nullptr;
  ASSERT_EQ(tm_signature_compute(c.ctx, m, &d, &plain), TM_OK) << c.error();
  Recorder r;
  d.progress = Recorder::callback;
  d.progress_user_data = &r;
  tm_signature* watched = nullptr;
  ASSERT_EQ(tm_signature_compute(c.ctx, m, &d, &watched), TM_OK) << c.error();
  // Each stage is announced, then reported again before each of its geodesic fields.
  std::vector<std::string> distinct;
  for (const std::string& st : r.stages)
    if (distinct.empty() || distinct.back() != st) distinct.push_back(st);
  // The creature has more vertices than the default proxy budget, so the proxy comes first.
  EXPECT_EQ(distinct, (std::vector<std::string>{"proxy", "topology", "centre", "features", "quantize", "done"}));
  EXPECT_GT(r.fractions.size(), 20u) << "reports within the stages";
  EXPECT_EQ(r.fractions.front(), 0.0);
  EXPECT_EQ(r.fractions.back(), 1.0);
  for (size_t i = 1; i < r.fractions.size(); ++i) EXPECT_GT(r.fractions[i], r.fractions[i - 1]) << i;
  EXPECT_EQ(serialized(c.ctx, plain), serialized(c.ctx, watched));
  tm_signature_destroy(plain);
  tm_signature_destroy(watched);
  tm_mesh_destroy(m);
}

// The centre stage describe_mesh splits off gives what bdla_signature's own search gives.
TEST(Cancellation, split_centre_stage_gives_the_same_signature) {
  tp::CreatureOptions co;
  co.creature = tp::CreatureClass::kHand;
  co.resolution = 48;
  const tp::RepairedMesh r = tp::repair_mesh(tp::make_creature(co));
  for (const uint32_t samples : {24u, 0u}) {
    tp::DescribeOptions d;
    d.features.centre_samples = samples;
    d.proxy_vertices = 0;  // the mesh itself, as bdla_signature sees it
    tp::Signature whole(tp::bdla_signature(r.mesh, tp::bidirectional_lsd_analysis(r.mesh, d.topology), d.features));
    tp::quantize_signature(whole);
    EXPECT_EQ(tp::serialize_signature(tp::describe_mesh(r.mesh, d)), tp::serialize_signature(whole)) << samples;
  }
}

// Stopping at each stage gives TM_ERROR_CANCELLED, no signature, a message naming the stage, and
// a context that works for the next call. Leaks would show in the ASan + LeakSanitizer build.
TEST(Cancellation, cancel_at_every_stage_is_clean) {
  Context c;
  tm_mesh* m = creature(c.ctx, 48);
  for (tm_signature_kind kind : {TM_SIGNATURE_BDLA, TM_SIGNATURE_D2, TM_SIGNATURE_MLSD}) {
    // Where each stage starts, and for BDLA also a call in the middle of each long stage (the
    // reports made before each geodesic field), from a run that is only watched.
    Recorder all;
    {
      tm_describe_options d;
      tm_describe_options_init(&d, sizeof d);
      d.kind = TM_SIGNATURE_BDLA;  // these limits and stages are BDLA's
      d.kind = kind;
      d.progress = Recorder::callback;
      d.progress_user_data = &all;
      tm_signature* s = nullptr;
      ASSERT_EQ(tm_signature_compute(c.ctx, m, &d, &s), TM_OK) << c.error();
      tm_signature_destroy(s);
    }
    std::vector<size_t> at;
    std::vector<std::string> named;
    for (size_t i = 0; i < all.stages.size(); ++i) {
      const bool first = i == 0 || all.stages[i] != all.stages[i - 1];
      const bool last = i + 1 == all.stages.size() || all.stages[i + 1] != all.stages[i];
      if (first || (!last && i % 3 == 0)) at.push_back(i), named.push_back(all.stages[i]);
    }
    for (size_t j = 0; j < at.size(); ++j) {
      const size_t k = at[j];
      Recorder r;
      r.cancel_at = static_cast<int>(k);
      tm_describe_options d;
      tm_describe_options_init(&d, sizeof d);
      d.kind = TM_SIGNATURE_BDLA;  // these limits and stages are BDLA's
      d.kind = kind;
      d.progress = Recorder::callback;
      d.progress_user_data = &r;
      tm_signature* s = reinterpret_cast<tm_signature*>(&r);  // must be overwritten with NULL
      EXPECT_EQ(tm_signature_compute(c.ctx, m, &d, &s), TM_ERROR_CANCELLED) << kind << " at " << k;
      EXPECT_EQ(s, nullptr);
      EXPECT_EQ(r.fractions.size(), k + 1) << "no stage runs after the cancel";
      EXPECT_NE(c.error().find("cancelled"), std::string::npos) << c.error();
      EXPECT_NE(c.error().find("'" + named[j] + "'"), std::string::npos) << c.error();
    }
    tm_describe_options d;
    tm_describe_options_init(&d, sizeof d);
    d.kind = TM_SIGNATURE_BDLA;  // these limits and stages are BDLA's
    d.kind = kind;
    tm_signature* s = nullptr;
    EXPECT_EQ(tm_signature_compute(c.ctx, m, &d, &s), TM_OK) << c.error();
    EXPECT_STREQ(tm_context_last_error(c.ctx), "");
    tm_signature_destroy(s);
  }
  tm_mesh_destroy(m);
}

// Where the time goes between the stages (what the fractions passed to the callback are based on),
// and how often a long stage reports: before each of its geodesic fields, so a cancel waits for one
// field, not a stage. The times are printed, not asserted (timings flake on a loaded machine).
TEST(Cancellation, stage_times_of_a_describe) {
  Context c;
  tm_mesh* m = creature(c.ctx, 96);
  struct Clock {
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    std::vector<std::pair<std::string, double>> reports;  // stage, seconds since start
  } clock;
  tm_describe_options d;
  tm_describe_options_init(&d, sizeof d);
  d.kind = TM_SIGNATURE_BDLA;  // these limits and stages are BDLA's
  d.progress = [](void* user, double, const char* stage) -> int32_t {
    auto* k = static_cast<Clock*>(user);
    k->reports.push_back({stage, std::chrono::duration<double>(std::chrono::steady_clock::now() - k->start).count()});
    return 0;
  };
  d.progress_user_data = &clock;
  tm_signature* s = nullptr;
  ASSERT_EQ(tm_signature_compute(c.ctx, m, &d, &s), TM_OK);
  std::map<std::string, double> first, last;
  std::map<std::string, int> count;
  double longest_gap = 0;
  for (size_t i = 0; i < clock.reports.size(); ++i) {
    const auto& [stage, t] = clock.reports[i];
    if (!first.count(stage)) first[stage] = t;
    last[stage] = t;
    ++count[stage];
    if (i) longest_gap = std::max(longest_gap, t - clock.reports[i - 1].second);
  }
  const double topology = first["centre"] - first["topology"], centre = first["features"] - first["centre"],
               features = first["quantize"] - first["features"], total = first["done"] - first["topology"];
  std::printf(
      "describe of %llu vertices: topology %.1f ms (%.0f%%, %d reports), centre %.1f ms (%.0f%%, %d), features "
      "%.1f ms (%.0f%%, %d); longest wait between two reports %.1f ms (%.0f%% of %.1f ms)\n",
      static_cast<unsigned long long>(vertices_of(c.ctx, m)), 1e3 * topology, 100 * topology / total,
      count["topology"], 1e3 * centre, 100 * centre / total, count["centre"], 1e3 * features,
      100 * features / total, count["features"], 1e3 * longest_gap, 100 * longest_gap / total, 1e3 * total);
  for (const char* stage : {"topology", "centre", "features"}) EXPECT_GE(count[stage], 3) << stage;
  EXPECT_EQ(count["quantize"], 1);
  EXPECT_EQ(count["done"], 1);
  tm_signature_destroy(s);
  tm_mesh_destroy(m);
}

}  // namespace
