// The C ABI as a host sees it: statuses, options, versioning, validation, per-thread errors.
#include "topomatch.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace {

const char kTetraOff[] = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";

struct Context {
  tm_context* ctx = nullptr;
  Context() { EXPECT_EQ(tm_context_create(nullptr, &ctx), TM_OK); }
  ~Context() { tm_context_destroy(ctx); }
};

tm_mesh_info info_of(tm_context* ctx, const tm_mesh* m) {
  tm_mesh_info info;
  std::memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  EXPECT_EQ(tm_mesh_get_info(ctx, m, &info), TM_OK);
  return info;
}

TEST(CApi, status_strings_name_every_status) {
  EXPECT_STREQ(tm_status_string(TM_OK), "TM_OK");
  EXPECT_STREQ(tm_status_string(TM_ERROR_TRUNCATED), "TM_ERROR_TRUNCATED");
  EXPECT_STREQ(tm_status_string(TM_ERROR_INTERNAL), "TM_ERROR_INTERNAL");
  EXPECT_STREQ(tm_status_string(9999), "TM_UNKNOWN");
  for (tm_status s = 0; s <= TM_ERROR_INTERNAL; ++s) EXPECT_STRNE(tm_status_string(s), "TM_UNKNOWN") << s;
}

TEST(CApi, version_matches_header) {
  EXPECT_EQ(tm_version(), static_cast<uint32_t>(TOPOMATCH_VERSION));
  char expected[32];
  std::snprintf(expected, sizeof expected, "%d.%d.%d", TOPOMATCH_VERSION_MAJOR, TOPOMATCH_VERSION_MINOR,
                TOPOMATCH_VERSION_PATCH);
  EXPECT_STREQ(tm_version_string(), expected);
  EXPECT_EQ(TOPOMATCH_VERSION, 600);  // 0.6.0: the TreeSha kind and its links
}

TEST(CApi, capabilities_describe_the_kinds_of_this_build) {
  tm_capabilities_info c;
  std::memset(&c, 0, sizeof c);
  c.struct_size = sizeof c;
  ASSERT_EQ(tm_capabilities(&c), TM_OK) << tm_context_last_error(nullptr);
  EXPECT_EQ(c.struct_size, sizeof c);
  EXPECT_EQ(c.version, tm_version());
  uint64_t all = 0;
  for (int k = TM_SIGNATURE_BDLA; k <= TM_SIGNATURE_TREESHA; ++k) all |= uint64_t{1} << k;
  EXPECT_EQ(c.signature_kinds, all);
  EXPECT_EQ(c.metric_kinds, (uint64_t{1} << TM_SIGNATURE_BDLA) | (uint64_t{1} << TM_SIGNATURE_D2) |
                                (uint64_t{1} << TM_SIGNATURE_HEAT) | (uint64_t{1} << TM_SIGNATURE_TREESHA));
  EXPECT_TRUE(c.indexable_kinds & (uint64_t{1} << TM_SIGNATURE_BDLA));
  // The index needs a metric, or a kind it filters by one (fused, served by filter-and-refine).
  EXPECT_EQ(c.indexable_kinds & ~c.metric_kinds, uint64_t{1} << TM_SIGNATURE_FUSED);
  EXPECT_EQ(c.signature_format_version, 3u);
  EXPECT_GE(c.index_format_version, 1u);
  EXPECT_TRUE(c.with_flann == 0 || c.with_flann == 1);
  EXPECT_TRUE(c.with_assimp == 0 || c.with_assimp == 1);

  const char* names[] = {"", "bdla", "d2", "mlsd", "strings", "mrg", "fused", "heat", "treesha"};
  for (int k = TM_SIGNATURE_BDLA; k <= TM_SIGNATURE_TREESHA; ++k) {
    tm_signature_kind_info i;
    std::memset(&i, 0, sizeof i);
    i.struct_size = sizeof i;
    ASSERT_EQ(tm_signature_kind_get_info(k, &i), TM_OK) << k;
    EXPECT_EQ(i.kind, k);
    EXPECT_STREQ(i.name, names[k]);
    EXPECT_EQ(i.is_metric != 0, ((c.metric_kinds >> k) & 1) != 0) << k;
    EXPECT_EQ(i.indexable != 0, ((c.indexable_kinds >> k) & 1) != 0) << k;
    EXPECT_TRUE(i.format_versions_read & (1u << i.format_version)) << k;  // it reads what it writes
    EXPECT_TRUE(i.format_versions_read & (1u << 1)) << k;                 // every kind reads version 1
  }
  tm_signature_kind_info heat;
  heat.struct_size = sizeof heat;
  ASSERT_EQ(tm_signature_kind_get_info(TM_SIGNATURE_HEAT, &heat), TM_OK);
  EXPECT_EQ(heat.format_version, 3u);
  EXPECT_EQ(heat.format_versions_read, (1u << 1) | (1u << 3));
  EXPECT_EQ(heat.has_features, 0);
  EXPECT_EQ(heat.has_correspondence, 0);

  // Unknown kinds, NULL and small structs: refused with a message on the context-less slot.
  EXPECT_EQ(tm_signature_kind_get_info(0, &heat), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tm_context_last_error(nullptr)).find("tm_signature_kind"), std::string::npos);
  EXPECT_EQ(tm_signature_kind_get_info(TM_SIGNATURE_TREESHA + 1, &heat), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(tm_capabilities(nullptr), TM_ERROR_INVALID_ARGUMENT);
  c.struct_size = 47;
  EXPECT_EQ(tm_capabilities(&c), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tm_context_last_error(nullptr)).find("struct_size"), std::string::npos);
  // A larger (future) struct: nothing past ours is written.
  alignas(tm_capabilities_info) unsigned char big[sizeof(tm_capabilities_info) + 16];
  std::memset(big, 0xab, sizeof big);
  reinterpret_cast<tm_capabilities_info*>(big)->struct_size = sizeof big;
  ASSERT_EQ(tm_capabilities(reinterpret_cast<tm_capabilities_info*>(big)), TM_OK);
  EXPECT_EQ(reinterpret_cast<tm_capabilities_info*>(big)->struct_size, sizeof(tm_capabilities_info));
  for (size_t i = sizeof(tm_capabilities_info); i < sizeof big; ++i) ASSERT_EQ(big[i], 0xab) << i;
}

TEST(CApi, options_init_sets_struct_size_and_defaults) {
  tm_mesh_options o;
  std::memset(&o, 0xab, sizeof o);
  tm_mesh_options_init(&o, sizeof o);
  EXPECT_EQ(o.struct_size, sizeof o);
  EXPECT_EQ(o.weld_vertices, 1);
  EXPECT_EQ(o.keep_largest_component, 0);
  EXPECT_DOUBLE_EQ(o.weld_tolerance, 1e-7);
  tm_context_options c;
  tm_context_options_init(&c, sizeof c);
  EXPECT_EQ(c.struct_size, sizeof c);
  EXPECT_EQ(c.log_callback, nullptr);
}

TEST(CApi, load_memory_gives_repaired_mesh_and_info) {
  Context c;
  tm_mesh* m = nullptr;
  ASSERT_EQ(tm_mesh_load_memory(c.ctx, kTetraOff, sizeof kTetraOff - 1, TM_FORMAT_AUTO, nullptr, &m), TM_OK)
      << tm_context_last_error(c.ctx);
  const tm_mesh_info info = info_of(c.ctx, m);
  EXPECT_EQ(info.vertex_count, 4u);
  EXPECT_EQ(info.face_count, 4u);
  EXPECT_EQ(info.edge_count, 6u);
  EXPECT_EQ(info.component_count, 1u);
  EXPECT_EQ(info.boundary_loop_count, 0u);
  EXPECT_EQ(info.genus, 0);
  EXPECT_EQ(info.euler_characteristic, 2);
  EXPECT_NEAR(info.surface_area, 1.5 + std::sqrt(3.0) / 2, 1e-12);
  EXPECT_EQ(info.bbox_max[2], 1.0);
  EXPECT_EQ(info.orientable, 1);
  std::vector<double> pos(12);
  std::vector<uint32_t> idx(12);
  EXPECT_EQ(tm_mesh_get_positions(c.ctx, m, pos.data(), 11), TM_ERROR_BUFFER_TOO_SMALL);
  EXPECT_EQ(tm_mesh_get_positions(c.ctx, m, pos.data(), pos.size()), TM_OK);
  EXPECT_EQ(tm_mesh_get_indices(c.ctx, m, idx.data(), idx.size()), TM_OK);
  EXPECT_EQ(pos[3], 1.0);
  for (uint32_t i : idx) EXPECT_LT(i, 4u);
  tm_mesh_destroy(m);
}

TEST(CApi, create_from_strided_float_view_welds_and_reports) {
  // Interleaved position + normal + uv, 8 floats per vertex, a quad as two triangles with the
  // shared edge duplicated as in an engine's flat-shaded buffer.
  struct V {
    float p[3], n[3], uv[2];
  };
  std::vector<V> verts = {{{0, 0, 0}, {0, 0, 1}, {0, 0}}, {{1, 0, 0}, {0, 0, 1}, {1, 0}},
                          {{1, 1, 0}, {0, 0, 1}, {1, 1}}, {{0, 0, 0}, {0, 0, 1}, {0, 0}},
                          {{1, 1, 0}, {0, 0, 1}, {1, 1}}, {{0, 1, 0}, {0, 0, 1}, {0, 1}}};
  const uint32_t idx[6] = {0, 1, 2, 3, 4, 5};
  tm_mesh_view view;
  tm_mesh_view_init(&view, sizeof view);
  view.positions = verts[0].p;
  view.vertex_count = verts.size();
  view.vertex_stride = sizeof(V);
  view.indices = idx;
  view.index_count = 6;
  Context c;
  tm_mesh* m = nullptr;
  ASSERT_EQ(tm_mesh_create(c.ctx, &view, nullptr, &m), TM_OK) << tm_context_last_error(c.ctx);
  const tm_mesh_info info = info_of(c.ctx, m);
  EXPECT_EQ(info.vertex_count, 4u);
  EXPECT_EQ(info.vertices_welded, 2u);
  EXPECT_EQ(info.boundary_loop_count, 1u);
  EXPECT_NEAR(info.surface_area, 1.0, 1e-12);
  tm_mesh_destroy(m);
}

TEST(CApi, create_validates_the_view) {
  Context c;
  const double p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const uint32_t idx[3] = {0, 1, 3};
  tm_mesh_view view;
  tm_mesh_view_init(&view, sizeof view);
  view.positions_f64 = p;
  view.vertex_count = 3;
  view.indices = idx;
  view.index_count = 3;
  tm_mesh* m = reinterpret_cast<tm_mesh*>(0x1);
  EXPECT_EQ(tm_mesh_create(c.ctx, &view, nullptr, &m), TM_ERROR_OUT_OF_RANGE);
  EXPECT_EQ(m, nullptr);
  EXPECT_NE(std::string(tm_context_last_error(c.ctx)).find("index 2"), std::string::npos);
  view.index_count = 2;
  EXPECT_EQ(tm_mesh_create(c.ctx, &view, nullptr, &m), TM_ERROR_INVALID_ARGUMENT);
  view.index_count = 3;
  view.vertex_stride = 8;
  EXPECT_EQ(tm_mesh_create(c.ctx, &view, nullptr, &m), TM_ERROR_INVALID_ARGUMENT);
  view.vertex_stride = 0;
  view.positions = reinterpret_cast<const float*>(p);
  EXPECT_EQ(tm_mesh_create(c.ctx, &view, nullptr, &m), TM_ERROR_INVALID_ARGUMENT);  // both set
  view.positions = nullptr;
  const double nan_p[9] = {0, 0, 0, 1, 0, 0, 0, NAN, 0};
  const uint32_t ok_idx[3] = {0, 1, 2};
  view.positions_f64 = nan_p;
  view.indices = ok_idx;
  EXPECT_EQ(tm_mesh_create(c.ctx, &view, nullptr, &m), TM_ERROR_NON_FINITE);
  view.struct_size = 4;
  EXPECT_EQ(tm_mesh_create(c.ctx, &view, nullptr, &m), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(tm_mesh_create(c.ctx, nullptr, nullptr, &m), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(tm_mesh_create(nullptr, &view, nullptr, &m), TM_ERROR_INVALID_ARGUMENT);
}

TEST(CApi, null_arguments_are_rejected_not_dereferenced) {
  Context c;
  tm_mesh* m = nullptr;
  EXPECT_EQ(tm_mesh_load(c.ctx, nullptr, nullptr, &m), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(tm_mesh_load(c.ctx, "x.off", nullptr, nullptr), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(tm_mesh_load_memory(c.ctx, nullptr, 10, TM_FORMAT_OFF, nullptr, &m), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(tm_mesh_load_memory(c.ctx, kTetraOff, 10, 77, nullptr, &m), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(tm_mesh_get_info(c.ctx, nullptr, nullptr), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(tm_context_create(nullptr, nullptr), TM_ERROR_INVALID_ARGUMENT);
  tm_mesh_destroy(nullptr);
  tm_context_destroy(nullptr);
}

TEST(CApi, bad_options_are_rejected) {
  Context c;
  tm_mesh_options o;
  tm_mesh_options_init(&o, sizeof o);
  tm_mesh* m = nullptr;
  o.struct_size = 8;
  EXPECT_EQ(tm_mesh_load_memory(c.ctx, kTetraOff, sizeof kTetraOff - 1, TM_FORMAT_OFF, &o, &m),
            TM_ERROR_INVALID_ARGUMENT);
  tm_mesh_options_init(&o, sizeof o);
  o.weld_tolerance = -1;
  EXPECT_EQ(tm_mesh_load_memory(c.ctx, kTetraOff, sizeof kTetraOff - 1, TM_FORMAT_OFF, &o, &m),
            TM_ERROR_INVALID_ARGUMENT);
  tm_mesh_options_init(&o, sizeof o);
  o.max_vertices = 3;
  EXPECT_EQ(tm_mesh_load_memory(c.ctx, kTetraOff, sizeof kTetraOff - 1, TM_FORMAT_OFF, &o, &m),
            TM_ERROR_LIMIT_EXCEEDED);
  EXPECT_EQ(m, nullptr);
}

TEST(CApi, larger_future_options_struct_is_accepted) {
  // A host compiled against a later header passes a bigger struct; the library reads what it knows.
  struct Future {
    tm_mesh_options v1;
    double future_field;
  } f;
  tm_mesh_options_init(&f.v1, sizeof f.v1);
  f.v1.struct_size = sizeof f;
  f.future_field = 42;
  Context c;
  tm_mesh* m = nullptr;
  EXPECT_EQ(tm_mesh_load_memory(c.ctx, kTetraOff, sizeof kTetraOff - 1, TM_FORMAT_OFF, &f.v1, &m), TM_OK);
  tm_mesh_destroy(m);
}

TEST(CApi, load_reports_missing_file_as_io_error) {
  Context c;
  tm_mesh* m = nullptr;
  EXPECT_EQ(tm_mesh_load(c.ctx, "/nonexistent/dir/model.off", nullptr, &m), TM_ERROR_IO);
  EXPECT_NE(std::string(tm_context_last_error(c.ctx)).find("/nonexistent/dir/model.off"), std::string::npos);
}

TEST(CApi, load_from_path_equals_load_from_memory) {
  const std::string path = ::testing::TempDir() + "/capi_tetra.off";
  FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  std::fwrite(kTetraOff, 1, sizeof kTetraOff - 1, f);
  std::fclose(f);
  Context c;
  tm_mesh *a = nullptr, *b = nullptr;
  ASSERT_EQ(tm_mesh_load(c.ctx, path.c_str(), nullptr, &a), TM_OK) << tm_context_last_error(c.ctx);
  ASSERT_EQ(tm_mesh_load_memory(c.ctx, kTetraOff, sizeof kTetraOff - 1, TM_FORMAT_OFF, nullptr, &b), TM_OK);
  EXPECT_EQ(info_of(c.ctx, a).surface_area, info_of(c.ctx, b).surface_area);
  tm_mesh_destroy(a);
  tm_mesh_destroy(b);
  std::remove(path.c_str());
}

TEST(CApi, last_error_is_per_thread_and_cleared_on_success) {
  Context c;
  tm_mesh* m = nullptr;
  EXPECT_EQ(tm_mesh_load_memory(c.ctx, "OFF\n", 4, TM_FORMAT_OFF, nullptr, &m), TM_ERROR_TRUNCATED);
  const std::string mine = tm_context_last_error(c.ctx);
  EXPECT_FALSE(mine.empty());
  std::string other_before, other_after;
  std::thread t([&] {
    other_before = tm_context_last_error(c.ctx);
    tm_mesh* x = nullptr;
    tm_mesh_load_memory(c.ctx, "garbage", 7, TM_FORMAT_PLY, nullptr, &x);
    other_after = tm_context_last_error(c.ctx);
  });
  t.join();
  EXPECT_EQ(other_before, "");
  EXPECT_NE(other_after, "");
  EXPECT_EQ(std::string(tm_context_last_error(c.ctx)), mine);
  ASSERT_EQ(tm_mesh_load_memory(c.ctx, kTetraOff, sizeof kTetraOff - 1, TM_FORMAT_OFF, nullptr, &m), TM_OK);
  EXPECT_STREQ(tm_context_last_error(c.ctx), "");
  tm_mesh_destroy(m);
}

TEST(CApi, log_callback_receives_errors_and_repairs) {
  struct Log {
    std::vector<std::pair<int, std::string>> lines;
  } log;
  tm_context_options o;
  tm_context_options_init(&o, sizeof o);
  o.log_level = TM_LOG_INFO;
  o.log_user_data = &log;
  o.log_callback = [](void* user, int32_t level, const char* msg) {
    static_cast<Log*>(user)->lines.emplace_back(level, msg);
  };
  tm_context* ctx = nullptr;
  ASSERT_EQ(tm_context_create(&o, &ctx), TM_OK);
  tm_mesh* m = nullptr;
  EXPECT_NE(tm_mesh_load_memory(ctx, "OFF\n", 4, TM_FORMAT_OFF, nullptr, &m), TM_OK);
  ASSERT_EQ(log.lines.size(), 1u);
  EXPECT_EQ(log.lines[0].first, TM_LOG_ERROR);
  const char dup[] = "OFF\n4 5 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n3 1 2 3\n";
  ASSERT_EQ(tm_mesh_load_memory(ctx, dup, sizeof dup - 1, TM_FORMAT_OFF, nullptr, &m), TM_OK);
  ASSERT_EQ(log.lines.size(), 2u);
  EXPECT_EQ(log.lines[1].first, TM_LOG_INFO);
  EXPECT_NE(log.lines[1].second.find("1 duplicate"), std::string::npos) << log.lines[1].second;
  tm_mesh_destroy(m);
  tm_context_destroy(ctx);
}

TEST(CApi, one_mesh_is_read_by_many_threads) {
  Context c;
  tm_mesh* m = nullptr;
  ASSERT_EQ(tm_mesh_load_memory(c.ctx, kTetraOff, sizeof kTetraOff - 1, TM_FORMAT_OFF, nullptr, &m), TM_OK);
  std::atomic<int> ok{0};
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i)
    threads.emplace_back([&] {
      for (int k = 0; k < 200; ++k) {
        tm_mesh_info info;
        info.struct_size = sizeof info;
        if (tm_mesh_get_info(c.ctx, m, &info) == TM_OK && info.face_count == 4) ++ok;
      }
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(ok.load(), 800);
  tm_mesh_destroy(m);
}

}  // namespace

namespace {

TEST(CApi, geodesic_entry_points_agree_with_their_bounds) {
  Context c;
  tm_creature_options o;
  tm_creature_options_init(&o, sizeof o);
  o.creature = TM_CREATURE_SNAKE;
  o.resolution = 40;
  tm_mesh* m = nullptr;
  ASSERT_EQ(tm_mesh_create_creature(c.ctx, &o, nullptr, &m), TM_OK) << tm_context_last_error(c.ctx);
  const tm_mesh_info info = info_of(c.ctx, m);
  std::vector<double> pos(3 * info.vertex_count);
  tm_mesh_get_positions(c.ctx, m, pos.data(), pos.size());
  uint32_t pair[2];
  double diameter = 0;
  ASSERT_EQ(tm_mesh_farthest_pair(c.ctx, m, pair, &diameter), TM_OK);
  EXPECT_GT(diameter, 0.0);
  std::vector<double> dj(info.vertex_count), fm(info.vertex_count), heat(info.vertex_count);
  ASSERT_EQ(tm_mesh_geodesic_distance(c.ctx, m, pair, 1, TM_GEODESIC_DIJKSTRA, dj.data(), dj.size()), TM_OK);
  ASSERT_EQ(tm_mesh_geodesic_distance(c.ctx, m, pair, 1, TM_GEODESIC_FAST_MARCHING, fm.data(), fm.size()), TM_OK);
  ASSERT_EQ(tm_mesh_geodesic_distance(c.ctx, m, pair, 1, TM_GEODESIC_HEAT, heat.data(), heat.size()), TM_OK);
  EXPECT_NEAR(dj[pair[1]], diameter, 1e-9 * diameter);
  for (size_t v = 0; v < info.vertex_count; ++v) {
    const double e =
        std::sqrt(std::pow(pos[3 * v] - pos[3 * pair[0]], 2) + std::pow(pos[3 * v + 1] - pos[3 * pair[0] + 1], 2) +
                  std::pow(pos[3 * v + 2] - pos[3 * pair[0] + 2], 2));
    EXPECT_GE(fm[v], e * (1 - 1e-9));
    EXPECT_LE(fm[v], dj[v] * (1 + 1e-9));
  }
  EXPECT_EQ(tm_mesh_geodesic_distance(c.ctx, m, pair, 1, 7, fm.data(), fm.size()), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(tm_mesh_geodesic_distance(c.ctx, m, pair, 1, TM_GEODESIC_DIJKSTRA, fm.data(), 3),
            TM_ERROR_BUFFER_TOO_SMALL);
  const uint32_t bad = static_cast<uint32_t>(info.vertex_count);
  EXPECT_EQ(tm_mesh_geodesic_distance(c.ctx, m, &bad, 1, TM_GEODESIC_DIJKSTRA, fm.data(), fm.size()),
            TM_ERROR_OUT_OF_RANGE);
  tm_centre_result h, e;
  std::memset(&h, 0, sizeof h);
  std::memset(&e, 0, sizeof e);
  h.struct_size = e.struct_size = sizeof h;
  ASSERT_EQ(tm_mesh_surface_centre(c.ctx, m, TM_GEODESIC_DIJKSTRA, 0, &h), TM_OK);
  ASSERT_EQ(tm_mesh_surface_centre(c.ctx, m, TM_GEODESIC_DIJKSTRA, 1, &e), TM_OK);
  EXPECT_LE(h.integral_geodesic, 1.01 * e.integral_geodesic);
  EXPECT_LT(h.evaluations, e.evaluations);
  double g = 0;
  ASSERT_EQ(tm_mesh_integral_geodesic(c.ctx, m, &e.vertex, 1, TM_GEODESIC_DIJKSTRA, &g), TM_OK);
  EXPECT_NEAR(g, e.integral_geodesic, 1e-9 * g);
  tm_mesh_destroy(m);
}

TEST(CApi, save_writes_a_mesh_that_loads_back) {
  Context c;
  tm_mesh* m = nullptr;
  ASSERT_EQ(tm_mesh_load_memory(c.ctx, kTetraOff, sizeof kTetraOff - 1, TM_FORMAT_OFF, nullptr, &m), TM_OK);
  for (const char* ext : {".off", ".ply", ".stl", ".obj"}) {
    const std::string path = ::testing::TempDir() + "/capi_save" + ext;
    ASSERT_EQ(tm_mesh_save(c.ctx, m, path.c_str(), TM_FORMAT_AUTO, 1 - (ext[1] == 'o')), TM_OK)
        << ext << tm_context_last_error(c.ctx);
    tm_mesh* back = nullptr;
    ASSERT_EQ(tm_mesh_load(c.ctx, path.c_str(), nullptr, &back), TM_OK) << ext;
    EXPECT_EQ(info_of(c.ctx, back).face_count, 4u);
    EXPECT_NEAR(info_of(c.ctx, back).surface_area, info_of(c.ctx, m).surface_area, 1e-6);
    tm_mesh_destroy(back);
    std::remove(path.c_str());
  }
  EXPECT_EQ(tm_mesh_save(c.ctx, m, "/nonexistent-dir/x.off", TM_FORMAT_AUTO, 0), TM_ERROR_IO);
  EXPECT_EQ(tm_mesh_save(c.ctx, m, "x.unknown", TM_FORMAT_AUTO, 0), TM_ERROR_UNKNOWN_FORMAT);
  tm_mesh_destroy(m);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Sized init: tm_X_options_init(o, struct_size) writes at most struct_size bytes.

namespace sized_init {

constexpr unsigned char kCanary = 0xab;

// One init function with the first release's size of its struct (the struct up to its
// first-release last field), as a host built against that header would pass it.
template <class T>
struct Init {
  tm_status (*fn)(T*, size_t);
  size_t first_release_size;
  const char* name;
  size_t last_end = sizeof(T);  // the end of the newest layout's last field: its tail padding is not written
};

template <class T>
void check_init(const Init<T>& init) {
  SCOPED_TRACE(init.name);
  // The library's own defaults at full size, to compare with.
  T full;
  std::memset(&full, 0, sizeof full);
  ASSERT_EQ(init.fn(&full, sizeof full), TM_OK);
  EXPECT_EQ(full.struct_size, sizeof(T));

  constexpr size_t kSlack = 64;
  alignas(T) unsigned char buf[sizeof(T) + kSlack];

  // A first-release (smaller) struct: nothing is written past it, what fits are the defaults.
  std::memset(buf, kCanary, sizeof buf);
  ASSERT_EQ(init.fn(reinterpret_cast<T*>(buf), init.first_release_size), TM_OK);
  EXPECT_EQ(reinterpret_cast<T*>(buf)->struct_size, init.first_release_size);
  EXPECT_EQ(std::memcmp(buf + sizeof(uint32_t), reinterpret_cast<const unsigned char*>(&full) + sizeof(uint32_t),
                        init.first_release_size - sizeof(uint32_t)),
            0);
  for (size_t i = init.first_release_size; i < sizeof buf; ++i) ASSERT_EQ(buf[i], kCanary) << "byte " << i;

  // A struct from a later header (bigger than the library's): the bytes beyond ours are untouched.
  std::memset(buf, kCanary, sizeof buf);
  ASSERT_EQ(init.fn(reinterpret_cast<T*>(buf), sizeof buf), TM_OK);
  EXPECT_EQ(reinterpret_cast<T*>(buf)->struct_size, sizeof(T));
  EXPECT_EQ(std::memcmp(buf, &full, init.last_end), 0);
  for (size_t i = init.last_end; i < sizeof buf; ++i) ASSERT_EQ(buf[i], kCanary) << "byte " << i;

  // Below the first release's size, 0 and NULL: rejected with a message, nothing written.
  for (size_t bad : {init.first_release_size - 1, size_t{4}, size_t{0}}) {
    std::memset(buf, kCanary, sizeof buf);
    EXPECT_EQ(init.fn(reinterpret_cast<T*>(buf), bad), TM_ERROR_INVALID_ARGUMENT) << bad;
    for (size_t i = 0; i < sizeof buf; ++i) ASSERT_EQ(buf[i], kCanary) << "size " << bad << ", byte " << i;
    const std::string message = tm_context_last_error(nullptr);
    EXPECT_NE(message.find(init.name), std::string::npos) << message;
    EXPECT_NE(message.find("struct_size " + std::to_string(bad)), std::string::npos) << message;
  }
  EXPECT_EQ(init.fn(nullptr, sizeof(T)), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tm_context_last_error(nullptr)).find("NULL"), std::string::npos);
  // A successful call clears the message.
  ASSERT_EQ(init.fn(&full, sizeof full), TM_OK);
  EXPECT_STREQ(tm_context_last_error(nullptr), "");
}

TEST(CApiSizedInit, every_init_writes_at_most_struct_size_bytes) {
  check_init<tm_context_options>({tm_context_options_init, sizeof(tm_context_options), "tm_context_options"});
  check_init<tm_mesh_options>({tm_mesh_options_init, offsetof(tm_mesh_options, max_memory_bytes), "tm_mesh_options"});
  check_init<tm_mesh_view>({tm_mesh_view_init, sizeof(tm_mesh_view), "tm_mesh_view"});
  check_init<tm_creature_options>({tm_creature_options_init, sizeof(tm_creature_options), "tm_creature_options"});
  check_init<tm_describe_options>({tm_describe_options_init, offsetof(tm_describe_options, d2_sample_pairs),
                                   "tm_describe_options",
                                   offsetof(tm_describe_options, proxy_vertices) + sizeof(uint32_t)});
  check_init<tm_heat_describe_options>(
      {tm_heat_describe_options_init, sizeof(tm_heat_describe_options), "tm_heat_describe_options"});
  check_init<tm_distance_options>(
      {tm_distance_options_init, offsetof(tm_distance_options, mlsd_w_t), "tm_distance_options"});
  check_init<tm_batch_options>({tm_batch_options_init, sizeof(tm_batch_options), "tm_batch_options"});
  check_init<tm_index_options>({tm_index_options_init, offsetof(tm_index_options, kind), "tm_index_options",
                                offsetof(tm_index_options, refine_factor) + sizeof(uint32_t)});
}

TEST(CApiSizedInit, message_is_per_thread) {
  tm_mesh_options o;
  ASSERT_EQ(tm_mesh_options_init(&o, 1), TM_ERROR_INVALID_ARGUMENT);
  std::string other = "unset";
  std::thread([&] { other = tm_context_last_error(nullptr); }).join();
  EXPECT_EQ(other, "");
  EXPECT_NE(std::string(tm_context_last_error(nullptr)).find("tm_mesh_options"), std::string::npos);
}

TEST(CApiSizedInit, context_create_failures_leave_a_message) {
  tm_context_options o;
  ASSERT_EQ(tm_context_options_init(&o, sizeof o), TM_OK);
  o.struct_size = 4;
  tm_context* ctx = reinterpret_cast<tm_context*>(&o);
  EXPECT_EQ(tm_context_create(&o, &ctx), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(ctx, nullptr);
  EXPECT_NE(std::string(tm_context_last_error(nullptr)).find("tm_context_options.struct_size"), std::string::npos);
  EXPECT_EQ(tm_context_create(nullptr, nullptr), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tm_context_last_error(nullptr)).find("out_context"), std::string::npos);
}

// A host built against the first release fills and passes the first release's describe options:
// the tail it does not know (d2 parameters, limits, progress callback) is garbage in its memory
// (the canary bytes), and the library must use its defaults there, not read them.
TEST(CApiSizedInit, first_release_describe_options_describe_with_library_defaults_for_the_tail) {
  Context c;
  tm_creature_options co;
  ASSERT_EQ(tm_creature_options_init(&co, sizeof co), TM_OK);
  co.creature = TM_CREATURE_HAND;
  co.resolution = 40;
  tm_mesh* mesh = nullptr;
  ASSERT_EQ(tm_mesh_create_creature(c.ctx, &co, nullptr, &mesh), TM_OK) << tm_context_last_error(c.ctx);

  alignas(tm_describe_options) unsigned char buf[sizeof(tm_describe_options) + 16];
  std::memset(buf, sized_init::kCanary, sizeof buf);
  auto* v1 = reinterpret_cast<tm_describe_options*>(buf);
  ASSERT_EQ(tm_describe_options_init(v1, offsetof(tm_describe_options, d2_sample_pairs)), TM_OK);
  v1->kind = TM_SIGNATURE_BDLA;  // first-release fields the host sets
  v1->seed_count = 3;

  tm_describe_options full;
  ASSERT_EQ(tm_describe_options_init(&full, sizeof full), TM_OK);
  full.kind = TM_SIGNATURE_BDLA;
  full.seed_count = 3;

  tm_signature *a = nullptr, *b = nullptr;
  ASSERT_EQ(tm_signature_compute(c.ctx, mesh, v1, &a), TM_OK) << tm_context_last_error(c.ctx);
  ASSERT_EQ(tm_signature_compute(c.ctx, mesh, &full, &b), TM_OK) << tm_context_last_error(c.ctx);
  size_t na = 0, nb = 0;
  ASSERT_EQ(tm_signature_serialize(c.ctx, a, nullptr, 0, &na), TM_OK);
  ASSERT_EQ(tm_signature_serialize(c.ctx, b, nullptr, 0, &nb), TM_OK);
  std::vector<unsigned char> sa(na), sb(nb);
  ASSERT_EQ(tm_signature_serialize(c.ctx, a, sa.data(), na, &na), TM_OK);
  ASSERT_EQ(tm_signature_serialize(c.ctx, b, sb.data(), nb, &nb), TM_OK);
  EXPECT_EQ(sa, sb);

  // The same tail read as the caller's would be d2_bins = 0xabababab: rejected, so the test bites.
  tm_describe_options garbage;
  std::memcpy(&garbage, buf, sizeof garbage);
  garbage.struct_size = sizeof garbage;
  garbage.progress = nullptr;
  tm_signature* g = nullptr;
  EXPECT_EQ(tm_signature_compute(c.ctx, mesh, &garbage, &g), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(g, nullptr);

  tm_signature_destroy(a);
  tm_signature_destroy(b);
  tm_mesh_destroy(mesh);
}

// The same for the first release's distance options: its tail (the MLSD weights) must be the
// library's defaults, not the caller's garbage (0xab... is a negative double: rejected if read).
TEST(CApiSizedInit, first_release_distance_options_compare_with_library_defaults_for_the_tail) {
  Context c;
  tm_mesh* mesh[2] = {nullptr, nullptr};
  tm_signature* sig[2] = {nullptr, nullptr};
  tm_describe_options d;
  ASSERT_EQ(tm_describe_options_init(&d, sizeof d), TM_OK);
  d.kind = TM_SIGNATURE_MLSD;
  for (int i = 0; i < 2; ++i) {
    tm_creature_options co;
    ASSERT_EQ(tm_creature_options_init(&co, sizeof co), TM_OK);
    co.creature = i ? TM_CREATURE_TABLE : TM_CREATURE_HAND;
    co.resolution = 40;
    ASSERT_EQ(tm_mesh_create_creature(c.ctx, &co, nullptr, &mesh[i]), TM_OK) << tm_context_last_error(c.ctx);
    ASSERT_EQ(tm_signature_compute(c.ctx, mesh[i], &d, &sig[i]), TM_OK) << tm_context_last_error(c.ctx);
  }
  alignas(tm_distance_options) unsigned char buf[sizeof(tm_distance_options) + 16];
  std::memset(buf, sized_init::kCanary, sizeof buf);
  auto* v1 = reinterpret_cast<tm_distance_options*>(buf);
  ASSERT_EQ(tm_distance_options_init(v1, offsetof(tm_distance_options, mlsd_w_t)), TM_OK);
  double with_v1 = -1, with_defaults = -2;
  ASSERT_EQ(tm_signature_distance(c.ctx, sig[0], sig[1], v1, &with_v1), TM_OK) << tm_context_last_error(c.ctx);
  ASSERT_EQ(tm_signature_distance(c.ctx, sig[0], sig[1], nullptr, &with_defaults), TM_OK);
  EXPECT_EQ(with_v1, with_defaults);
  EXPECT_GT(with_v1, 0.0);

  tm_distance_options garbage;
  std::memcpy(&garbage, buf, sizeof garbage);
  garbage.struct_size = sizeof garbage;
  double d_garbage = 0;
  EXPECT_EQ(tm_signature_distance(c.ctx, sig[0], sig[1], &garbage, &d_garbage), TM_ERROR_INVALID_ARGUMENT);
  for (int i = 0; i < 2; ++i) {
    tm_signature_destroy(sig[i]);
    tm_mesh_destroy(mesh[i]);
  }
}

}  // namespace sized_init
