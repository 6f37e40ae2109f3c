// No hang: adversarial inputs (huge declared counts, endless comments, deep nesting, lines
// without a newline, binary garbage in ascii formats) through every loader, each under a time
// bound. Why this is not a flaky timing test: every input is at most 40 MB, every reader is one
// linear pass (the times are printed; each is milliseconds to a few hundred milliseconds even
// under ASan), and the bound is 5 s per load, more than ten times the slowest measured. A loop
// that does not terminate misses any bound; a slow machine does not come near this one. A load
// that passes the bound is reported and the process exits at once instead of hanging the suite.
#include "topomatch.h"

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace {

constexpr double kBoundSeconds = 5.0;

struct Case {
  std::string name;
  std::function<std::string()> make;  // built when used, so one input is in memory at a time
};

std::string repeat(const std::string& unit, size_t bytes) {
  std::string s;
  s.reserve(bytes + unit.size());
  while (s.size() < bytes) s += unit;
  return s;
}

std::string garbage(size_t bytes, uint32_t seed, bool with_newlines) {
  std::mt19937 rng(seed);
  std::string s(bytes, '\0');
  for (char& c : s) {
    c = static_cast<char>(rng() & 0xff);
    if (!with_newlines && (c == '\n' || c == '\r')) c = ' ';
  }
  return s;
}

constexpr size_t kMb = 1u << 20;

std::vector<Case> adversarial_inputs() {
  const std::string ply_head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  std::string bin_stl(84, '\0');
  bin_stl[80] = bin_stl[81] = bin_stl[82] = bin_stl[83] = '\xff';  // 4294967295 facets, none present
  std::vector<Case> c = {
      // Huge declared counts.
      {"off_counts_2^64-1", [=] { return std::string("OFF\n18446744073709551615 18446744073709551615 0\n0 0 0\n"); }},
      {"off_counts_just_under_bytes",
       [=] { return std::string("OFF\n4000000 1 0\n" + repeat("0 0 0\n", 4000000 * 6)); }},
      {"off_face_with_2^63_corners",
       [=] { return std::string("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n9223372036854775807 0 1 2\n"); }},
      {"ply_element_count_2^64-1",
       [=] {
         return std::string(
             "ply\nformat binary_little_endian 1.0\nelement vertex 18446744073709551615\nproperty float x\n"
             "property float y\nproperty float z\nend_header\n" +
             std::string(64, '\0'));
       }},
      {"ply_list_count_255_of_2^32",
       [=] {
         return std::string(
             "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
             "property float y\nproperty float z\nelement face 100000\n"
             "property list uint int vertex_indices\nend_header\n" +
             std::string(36, '\0') + repeat(std::string("\xff\xff\xff\xff", 4), 8 * kMb));
       }},
      {"stl_binary_4294967295_facets", [=] { return std::string(bin_stl); }},
      {"stl_binary_count_matching_garbage",
       [=] {
         return std::string([] {
           std::string s = garbage(84 + 50 * 400000, 7, true);
           const uint32_t n = 400000;
           for (int i = 0; i < 4; ++i) s[80 + i] = static_cast<char>(n >> (8 * i));
           return s;
         }());
       }},
      // Endless comments.
      {"off_comments", [=] { return std::string(repeat("# comment line that never ends the header\n", 8 * kMb)); }},
      {"obj_comments", [=] { return std::string(repeat("# comment\n", 8 * kMb)); }},
      {"ply_comments",
       [=] { return std::string("ply\nformat ascii 1.0\n" + repeat("comment more and more\n", 8 * kMb)); }},
      {"stl_blank_lines", [=] { return std::string("solid x\n" + repeat("   \t \r\n", 8 * kMb)); }},
      {"off_comment_without_newline", [=] { return std::string("OFF\n#" + std::string(8 * kMb, 'c')); }},
      // Deep nesting and long repetitions of structure.
      {"ply_100k_elements",
       [=] {
         return std::string("ply\nformat ascii 1.0\n" + repeat("element e 0\nproperty list uchar int l\n", 8 * kMb) +
                            "end_header\n");
       }},
      {"stl_solid_in_solid", [=] { return std::string(repeat("solid a\n", 8 * kMb)); }},
      {"stl_facets_without_end",
       [=] { return std::string("solid a\n" + repeat("facet normal 0 0 1\nouter loop\n", 8 * kMb)); }},
      {"obj_slash_chain",
       [=] { return std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1" + std::string(8 * kMb, '/') + " 2 3\n"); }},
      {"obj_face_of_1m_corners",
       [=] { return std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\nf" + repeat(" 1 2 3", 6 * kMb) + "\n"); }},
      {"obj_groups", [=] { return std::string("v 0 0 0\n" + repeat("g a b c d e f g h\n", 8 * kMb)); }},
      // Lines without a newline.
      {"off_one_line", [=] { return std::string("OFF 1000000 1000000 0 " + repeat("0 ", 8 * kMb)); }},
      {"obj_one_line", [=] { return std::string("v" + repeat(" 0", 8 * kMb)); }},
      {"ply_header_one_line",
       [=] { return std::string("ply format ascii 1.0 " + repeat("element vertex 1 ", 2 * kMb)); }},
      {"stl_one_line",
       [=] { return std::string("solid " + repeat("facet normal 0 0 0 outer loop vertex 0 0 0 ", 8 * kMb)); }},
      {"cr_only_line_ends", [=] { return std::string("OFF\r3 1 0\r" + repeat("0 0 0\r", 8 * kMb)); }},
      // Binary garbage in ascii formats.
      {"off_garbage", [=] { return std::string("OFF\n3 1 0\n" + garbage(8 * kMb, 1, true)); }},
      {"obj_garbage", [=] { return std::string("v 0 0 0\n" + garbage(8 * kMb, 2, true)); }},
      {"ply_ascii_garbage", [=] { return std::string(ply_head + garbage(8 * kMb, 3, true)); }},
      {"stl_ascii_garbage", [=] { return std::string("solid g\n" + garbage(8 * kMb, 4, true)); }},
      {"garbage_without_newlines", [=] { return std::string(garbage(8 * kMb, 5, false)); }},
      {"all_0xff", [=] { return std::string(std::string(8 * kMb, '\xff')); }},
      {"all_nul", [=] { return std::string(std::string(8 * kMb, '\0')); }},
  };
  return c;
}

// Runs the load on a worker thread; past the bound the process exits with a message, since a
// running thread cannot be stopped and the suite must not hang.
double timed_load(const std::string& name, const std::string& bytes, tm_mesh_format format) {
  std::mutex mutex;
  std::condition_variable done_cv;
  bool done = false;
  double seconds = 0;
  std::thread worker([&] {
    tm_context* ctx = nullptr;
    tm_context_create(nullptr, &ctx);
    tm_mesh* m = nullptr;
    const auto t0 = std::chrono::steady_clock::now();
    tm_mesh_load_memory(ctx, bytes.data(), bytes.size(), format, nullptr, &m);
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    tm_mesh_destroy(m);
    tm_context_destroy(ctx);
    std::lock_guard<std::mutex> lock(mutex);
    seconds = dt;
    done = true;
    done_cv.notify_one();
  });
  std::unique_lock<std::mutex> lock(mutex);
  if (!done_cv.wait_for(lock, std::chrono::duration<double>(kBoundSeconds), [&] { return done; })) {
    std::fprintf(stderr, "NoHang: loading %s as format %d took more than %.0f s: a hang\n", name.c_str(), format,
                 kBoundSeconds);
    std::fflush(stderr);
    std::_Exit(1);
  }
  lock.unlock();
  worker.join();
  return seconds;
}

TEST(NoHang, adversarial_inputs_load_or_fail_within_the_bound_in_every_format) {
  const std::vector<Case> cases = adversarial_inputs();
  ASSERT_GE(cases.size(), 30u);
  double slowest = 0;
  std::string slowest_name;
  size_t loads = 0;
  for (const Case& k : cases) {
    const std::string bytes = k.make();
    double worst = 0;
    for (tm_mesh_format format : {TM_FORMAT_AUTO, TM_FORMAT_OBJ, TM_FORMAT_OFF, TM_FORMAT_PLY, TM_FORMAT_STL}) {
      const double dt = timed_load(k.name, bytes, format);
      EXPECT_LT(dt, kBoundSeconds) << k.name << " as " << format;
      worst = std::max(worst, dt);
      ++loads;
    }
    if (worst > slowest) {
      slowest = worst;
      slowest_name = k.name;
    }
    std::printf("%-36s %9zu bytes  slowest format %7.1f ms\n", k.name.c_str(), bytes.size(), 1e3 * worst);
  }
  std::printf("%zu loads; slowest %s, %.1f ms (bound %.0f s)\n", loads, slowest_name.c_str(), 1e3 * slowest,
              kBoundSeconds);
}

// Every failure above is a status with a message, never a crash: checked separately so a
// status mismatch is not hidden by the timing loop.
TEST(NoHang, adversarial_inputs_fail_with_a_status_and_a_message) {
  tm_context* ctx = nullptr;
  ASSERT_EQ(tm_context_create(nullptr, &ctx), TM_OK);
  for (const Case& k : adversarial_inputs()) {
    const std::string bytes = k.make();
    tm_mesh* m = nullptr;
    const tm_status st = tm_mesh_load_memory(ctx, bytes.data(), bytes.size(), TM_FORMAT_AUTO, nullptr, &m);
    EXPECT_NE(st, TM_OK) << k.name;
    EXPECT_NE(st, TM_ERROR_INTERNAL) << k.name << ": " << tm_context_last_error(ctx);
    EXPECT_NE(st, TM_ERROR_OUT_OF_MEMORY) << k.name << ": " << tm_context_last_error(ctx);
    EXPECT_STRNE(tm_context_last_error(ctx), "") << k.name;
    EXPECT_EQ(m, nullptr) << k.name;
    tm_mesh_destroy(m);
  }
  tm_context_destroy(ctx);
}

// Axis-aligned input: the weld once swept along x only, so vertices sharing an x were compared
// pairwise (a flat 300 x 300 grid in x = 0 took 5-8 s, 450 x 450 about 30 s). No wall clock is
// asserted: the inputs are sized so that a quadratic weld takes many minutes (the STL-style grid
// puts 1.2 million vertices on one plane, 7e11 pairs), which a ctest timeout turns into a failure.
// The counts are exact.
struct FlatGrid {
  std::vector<double> positions;  // x, y, z per vertex
  std::vector<uint32_t> indices;
};

// n x n vertices in the plane `axis` = 0, unit spacing, two triangles per square; with
// `stl_style` every triangle has its own three vertices, as an STL file stores them.
FlatGrid flat_grid(uint32_t n, int axis, bool stl_style) {
  FlatGrid g;
  const auto put = [&](uint32_t i, uint32_t j) {
    double p[3] = {0, 0, 0};
    p[(axis + 1) % 3] = i;
    p[(axis + 2) % 3] = j;
    g.positions.insert(g.positions.end(), p, p + 3);
  };
  if (!stl_style)
    for (uint32_t i = 0; i < n; ++i)
      for (uint32_t j = 0; j < n; ++j) put(i, j);
  for (uint32_t i = 0; i + 1 < n; ++i)
    for (uint32_t j = 0; j + 1 < n; ++j) {
      const uint32_t a = i * n + j, b = a + 1, c = a + n, d = c + 1;
      for (uint32_t v : {a, b, d, a, d, c}) {
        if (stl_style) {
          put(v / n, v % n);
          g.indices.push_back(static_cast<uint32_t>(g.indices.size()));
        } else {
          g.indices.push_back(v);
        }
      }
    }
  return g;
}

std::string off_text(const FlatGrid& g) {
  std::string s =
      "OFF\n" + std::to_string(g.positions.size() / 3) + " " + std::to_string(g.indices.size() / 3) + " 0\n";
  for (size_t v = 0; v < g.positions.size(); v += 3)
    s += std::to_string(static_cast<int64_t>(g.positions[v])) + " " +
         std::to_string(static_cast<int64_t>(g.positions[v + 1])) + " " +
         std::to_string(static_cast<int64_t>(g.positions[v + 2])) + "\n";
  for (size_t f = 0; f < g.indices.size(); f += 3)
    s += "3 " + std::to_string(g.indices[f]) + " " + std::to_string(g.indices[f + 1]) + " " +
         std::to_string(g.indices[f + 2]) + "\n";
  return s;
}

tm_mesh_info info_of(tm_context* ctx, const tm_mesh* m) {
  tm_mesh_info info;
  std::memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  EXPECT_EQ(tm_mesh_get_info(ctx, m, &info), TM_OK);
  return info;
}

tm_status create_from(tm_context* ctx, const FlatGrid& g, tm_mesh** out) {
  tm_mesh_view view;
  tm_mesh_view_init(&view, sizeof view);
  view.positions_f64 = g.positions.data();
  view.vertex_count = g.positions.size() / 3;
  view.indices = g.indices.data();
  view.index_count = g.indices.size();
  return tm_mesh_create(ctx, &view, nullptr, out);
}

class NoHangFlatGrid : public ::testing::TestWithParam<int> {};

TEST_P(NoHangFlatGrid, grid_450_in_an_axis_plane_loads_and_welds_its_stl_copies_exactly) {
  const int axis = GetParam();
  constexpr uint32_t n = 450, squares = (n - 1) * (n - 1);
  tm_context* ctx = nullptr;
  ASSERT_EQ(tm_context_create(nullptr, &ctx), TM_OK);
  {
    const std::string text = off_text(flat_grid(n, axis, false));
    tm_mesh* m = nullptr;
    ASSERT_EQ(tm_mesh_load_memory(ctx, text.data(), text.size(), TM_FORMAT_OFF, nullptr, &m), TM_OK)
        << tm_context_last_error(ctx);
    const tm_mesh_info info = info_of(ctx, m);
    EXPECT_EQ(info.vertex_count, uint64_t{n} * n);
    EXPECT_EQ(info.face_count, 2u * squares);
    EXPECT_EQ(info.vertices_welded, 0u);
    EXPECT_EQ(info.boundary_loop_count, 1u);
    EXPECT_EQ(info.bbox_min[axis], 0.0);
    EXPECT_EQ(info.bbox_max[axis], 0.0);
    EXPECT_EQ(info.bbox_max[(axis + 1) % 3], n - 1.0);
    tm_mesh_destroy(m);
  }
  {
    const FlatGrid g = flat_grid(n, axis, true);
    tm_mesh* m = nullptr;
    ASSERT_EQ(create_from(ctx, g, &m), TM_OK) << tm_context_last_error(ctx);
    const tm_mesh_info info = info_of(ctx, m);
    EXPECT_EQ(info.input_vertex_count, 6u * squares);
    EXPECT_EQ(info.vertex_count, uint64_t{n} * n);
    EXPECT_EQ(info.vertices_welded, 6u * squares - n * n);
    EXPECT_EQ(info.face_count, 2u * squares);
    EXPECT_EQ(info.component_count, 1u);
    EXPECT_EQ(info.boundary_loop_count, 1u);
    EXPECT_EQ(info.genus, 0);
    tm_mesh_destroy(m);
  }
  tm_context_destroy(ctx);
}

INSTANTIATE_TEST_SUITE_P(Planes, NoHangFlatGrid, ::testing::Values(0, 1, 2),
                         [](const ::testing::TestParamInfo<int>& p) {
                           return std::string(1, "xyz"[p.param]) + "_is_0";
                         });

// A voxel-like box: each of the 6 sides of [0, 2]^3 cut into k x k squares, every triangle with its
// own vertices, half of the copies moved by a few 1e-9 (far below the tolerance, 1e-7 of the
// diagonal, and the 0.01 spacing), so the weld must merge both exact and near copies. A quadratic
// weld compares the ~240,000 copies on each of the planes x = 0 and x = 2 pairwise (~6e10 pairs).
TEST(NoHang, subdivided_box_with_stl_copies_welds_to_the_exact_lattice) {
  constexpr uint32_t k = 200;
  constexpr double spacing = 2.0 / k;
  FlatGrid g;
  uint32_t copy = 0;
  const auto put = [&](const double p[3]) {
    for (int c = 0; c < 3; ++c) {
      // A deterministic pattern of offsets in [-4e-9, 4e-9] on every other copy.
      const double jitter = (copy % 2) ? 1e-9 * static_cast<double>(static_cast<int>((copy * 7 + c * 3) % 9) - 4) : 0;
      g.positions.push_back(p[c] + jitter);
    }
    g.indices.push_back(copy++);
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side)
      for (uint32_t i = 0; i < k; ++i)
        for (uint32_t j = 0; j < k; ++j) {
          double q[4][3];
          for (int c = 0; c < 4; ++c) {
            q[c][axis] = 2.0 * side;
            q[c][(axis + 1) % 3] = spacing * (i + (c & 1));
            q[c][(axis + 2) % 3] = spacing * (j + (c >> 1));
          }
          // Outward on the high side, inward on the low side: repair orients the closed box.
          for (int c : {0, 1, 3, 0, 3, 2}) put(q[c]);
        }
  tm_context* ctx = nullptr;
  ASSERT_EQ(tm_context_create(nullptr, &ctx), TM_OK);
  tm_mesh* m = nullptr;
  ASSERT_EQ(create_from(ctx, g, &m), TM_OK) << tm_context_last_error(ctx);
  const tm_mesh_info info = info_of(ctx, m);
  const uint64_t lattice = 6u * k * k + 2;  // (k + 1)^3 - (k - 1)^3 surface points
  EXPECT_EQ(info.input_vertex_count, 36u * k * k);
  EXPECT_EQ(info.vertex_count, lattice);
  EXPECT_EQ(info.vertices_welded, 36u * k * k - lattice);
  EXPECT_EQ(info.face_count, 12u * k * k);
  EXPECT_EQ(info.component_count, 1u);
  EXPECT_EQ(info.boundary_loop_count, 0u);
  EXPECT_EQ(info.genus, 0);
  EXPECT_EQ(info.non_manifold_edges_split, 0u);
  EXPECT_NEAR(info.surface_area, 24.0, 1e-6);
  tm_mesh_destroy(m);
  tm_context_destroy(ctx);
}

// Heavy use from several threads sharing one context: each thread's loads, failures and last-error
// messages are its own (run under ThreadSanitizer by scripts/test.sh with the other Concurrent tests).
TEST(ConcurrentLoad, threads_sharing_a_context_load_and_fail_independently) {
  tm_context* ctx = nullptr;
  ASSERT_EQ(tm_context_create(nullptr, &ctx), TM_OK);
  const std::string good = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  constexpr int kThreads = 4, kRounds = 50;
  std::vector<int> wrong(kThreads, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kRounds; ++i) {
        tm_mesh* m = nullptr;
        if ((i + t) % 2 == 0) {
          if (tm_mesh_load_memory(ctx, good.data(), good.size(), TM_FORMAT_OFF, nullptr, &m) != TM_OK ||
              std::string(tm_context_last_error(ctx)) != "")
            ++wrong[t];
        } else {
          // A face index that names this thread, so its message tells whose failure it is.
          const std::string bad = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 " + std::to_string(100 + t) + "\n";
          if (tm_mesh_load_memory(ctx, bad.data(), bad.size(), TM_FORMAT_OFF, nullptr, &m) != TM_ERROR_OUT_OF_RANGE ||
              std::string(tm_context_last_error(ctx)).find("vertex index " + std::to_string(100 + t)) ==
                  std::string::npos)
            ++wrong[t];
        }
        tm_mesh_destroy(m);
      }
    });
  }
  for (std::thread& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(wrong[t], 0) << "thread " << t;
  tm_context_destroy(ctx);
}

}  // namespace
