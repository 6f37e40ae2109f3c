// The one array-output convention of the header: out = NULL with capacity 0 is a size query
// (TM_OK and the count where the function has a count output), a short buffer is
// TM_ERROR_BUFFER_TOO_SMALL with the count and nothing written, NULL with capacity > 0 is refused.
#include "topomatch.h"

#include <gtest/gtest.h>
#include "support/c_describe.h"

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

namespace {

struct Fixture {
  tm_context* ctx = nullptr;
  std::vector<tm_mesh*> meshes;
  std::vector<tm_signature*> sigs;
  std::vector<uint64_t> ids;
  tm_index* index = nullptr;
  Fixture() {
    EXPECT_EQ(tm_context_create(nullptr, &ctx), TM_OK);
    for (int c = 0; c < 4; ++c) {
      tm_creature_options o;
      tm_creature_options_init(&o, sizeof o);
      o.creature = c;
      o.resolution = 40;
      tm_mesh* m = nullptr;
      EXPECT_EQ(tm_mesh_create_creature(ctx, &o, nullptr, &m), TM_OK) << tm_context_last_error(ctx);
      tm_signature* s = nullptr;
      EXPECT_EQ(tm_signature_compute(ctx, m, topomatch::testing::bdla_describe(), &s), TM_OK)
          << tm_context_last_error(ctx);
      meshes.push_back(m);
      sigs.push_back(s);
      ids.push_back(10u + c);
    }
    tm_index_options io;
    tm_index_options_init(&io, sizeof io);
    io.kind = TM_SIGNATURE_BDLA;
    EXPECT_EQ(tm_index_create(ctx, &io, &index), TM_OK);
    EXPECT_EQ(tm_index_add_batch(ctx, index, ids.data(), sigs.data(), sigs.size()), TM_OK);
  }
  ~Fixture() {
    tm_index_destroy(index);
    for (tm_signature* s : sigs) tm_signature_destroy(s);
    for (tm_mesh* m : meshes) tm_mesh_destroy(m);
    tm_context_destroy(ctx);
  }
};

}  // namespace

TEST(CApiArrays, knn_size_query_is_ok_with_the_count_without_searching) {
  Fixture f;
  size_t count = 99;
  tm_index_query_stats st;
  std::memset(&st, 0xab, sizeof st);
  st.struct_size = sizeof st;
  ASSERT_EQ(tm_index_knn(f.ctx, f.index, f.sigs[0], 3, nullptr, 0, &count, &st), TM_OK) << tm_context_last_error(f.ctx);
  EXPECT_EQ(count, 3u);
  EXPECT_EQ(st.exact_evaluations, 0u);  // no search ran
  ASSERT_EQ(tm_index_knn(f.ctx, f.index, f.sigs[0], 100, nullptr, 0, &count, nullptr), TM_OK);
  EXPECT_EQ(count, f.sigs.size());
  // A short buffer: the count, nothing written.
  tm_index_hit hits[2];
  std::memset(hits, 0xab, sizeof hits);
  EXPECT_EQ(tm_index_knn(f.ctx, f.index, f.sigs[0], 3, hits, 2, &count, nullptr), TM_ERROR_BUFFER_TOO_SMALL);
  EXPECT_EQ(count, 3u);
  const unsigned char* raw = reinterpret_cast<const unsigned char*>(hits);
  for (size_t i = 0; i < sizeof hits; ++i) ASSERT_EQ(raw[i], 0xab) << i;
  EXPECT_EQ(tm_index_knn(f.ctx, f.index, f.sigs[0], 3, nullptr, 3, &count, nullptr), TM_ERROR_INVALID_ARGUMENT);
  // The size query's count is what the full call returns.
  std::vector<tm_index_hit> all(3);
  ASSERT_EQ(tm_index_knn(f.ctx, f.index, f.sigs[0], 3, all.data(), all.size(), &count, nullptr), TM_OK);
  EXPECT_EQ(count, 3u);
  EXPECT_EQ(all[0].id, f.ids[0]);
}

TEST(CApiArrays, every_count_output_answers_a_size_query) {
  Fixture f;
  size_t n = 0;
  ASSERT_EQ(tm_index_range(f.ctx, f.index, f.sigs[0], 1e9, nullptr, 0, &n, nullptr), TM_OK);
  EXPECT_EQ(n, f.sigs.size());
  ASSERT_EQ(tm_index_ids(f.ctx, f.index, nullptr, 0, &n), TM_OK);
  EXPECT_EQ(n, f.sigs.size());
  ASSERT_EQ(tm_index_set_label(f.ctx, f.index, f.ids[1], "biped"), TM_OK);
  ASSERT_EQ(tm_index_get_label(f.ctx, f.index, f.ids[1], nullptr, 0, &n), TM_OK);
  EXPECT_EQ(n, 6u);
  char small[3];
  EXPECT_EQ(tm_index_get_label(f.ctx, f.index, f.ids[1], small, sizeof small, &n), TM_ERROR_BUFFER_TOO_SMALL);
  EXPECT_EQ(n, 6u);
  double d = 0;
  ASSERT_EQ(tm_signature_match(f.ctx, f.sigs[0], f.sigs[1], nullptr, nullptr, 0, &n, &d), TM_OK);
  EXPECT_GT(n, 0u);
  size_t bytes = 0;
  ASSERT_EQ(tm_signature_serialize(f.ctx, f.sigs[0], nullptr, 0, &bytes), TM_OK);
  EXPECT_GT(bytes, 24u);
  std::vector<unsigned char> buf(bytes - 1);
  EXPECT_EQ(tm_signature_serialize(f.ctx, f.sigs[0], buf.data(), buf.size(), &n), TM_ERROR_BUFFER_TOO_SMALL);
  EXPECT_EQ(n, bytes);
  EXPECT_EQ(tm_signature_serialize(f.ctx, f.sigs[0], nullptr, 10, &n), TM_ERROR_INVALID_ARGUMENT);
  ASSERT_EQ(tm_index_serialize(f.ctx, f.index, nullptr, 0, &bytes), TM_OK);
  EXPECT_GT(bytes, 0u);
  EXPECT_EQ(tm_index_serialize(f.ctx, f.index, nullptr, 10, &n), TM_ERROR_INVALID_ARGUMENT);
}

// The functions without a count output: NULL with capacity 0 is TM_ERROR_BUFFER_TOO_SMALL naming
// the length (TM_OK for an empty result), NULL with capacity > 0 is refused.
TEST(CApiArrays, outputs_without_a_count_answer_null_and_zero_alike) {
  Fixture f;
  size_t features = 0;
  ASSERT_EQ(tm_signature_feature_count(f.ctx, f.sigs[0], &features), TM_OK);
  ASSERT_GT(features, 0u);
  EXPECT_EQ(tm_signature_get_features(f.ctx, f.sigs[0], nullptr, 0), TM_ERROR_BUFFER_TOO_SMALL);
  EXPECT_NE(std::string(tm_context_last_error(f.ctx)).find(std::to_string(features)), std::string::npos);
  EXPECT_EQ(tm_signature_get_features(f.ctx, f.sigs[0], nullptr, 1), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(tm_signature_get_vertex_regions(f.ctx, f.sigs[0], nullptr, 0), TM_ERROR_BUFFER_TOO_SMALL);
  EXPECT_EQ(tm_mesh_get_positions(f.ctx, f.meshes[0], nullptr, 0), TM_ERROR_BUFFER_TOO_SMALL);
  EXPECT_EQ(tm_mesh_get_indices(f.ctx, f.meshes[0], nullptr, 0), TM_ERROR_BUFFER_TOO_SMALL);
  const uint32_t source = 0;
  EXPECT_EQ(tm_mesh_geodesic_distance(f.ctx, f.meshes[0], &source, 1, TM_GEODESIC_DIJKSTRA, nullptr, 0),
            TM_ERROR_BUFFER_TOO_SMALL);
  EXPECT_EQ(tm_mesh_geodesic_distance(f.ctx, f.meshes[0], &source, 1, TM_GEODESIC_DIJKSTRA, nullptr, 5),
            TM_ERROR_INVALID_ARGUMENT);
  // An empty result: a D2 signature has no features.
  tm_describe_options d;
  ASSERT_EQ(tm_describe_options_init(&d, sizeof d), TM_OK);
  d.kind = TM_SIGNATURE_D2;
  d.d2_sample_pairs = 1000;
  tm_signature* d2 = nullptr;
  ASSERT_EQ(tm_signature_compute(f.ctx, f.meshes[0], &d, &d2), TM_OK);
  EXPECT_EQ(tm_signature_get_features(f.ctx, d2, nullptr, 0), TM_OK);
  tm_signature_destroy(d2);
}

namespace {

constexpr unsigned char kUntouched = 0xab;

template <class T>
std::vector<T> sentinel_buffer(size_t n) {
  std::vector<T> buf(n + 1);
  std::memset(static_cast<void*>(buf.data()), kUntouched, buf.size() * sizeof(T));
  return buf;
}

template <class T>
bool untouched(const std::vector<T>& buf, size_t from) {
  const unsigned char* raw = reinterpret_cast<const unsigned char*>(buf.data());
  for (size_t i = from * sizeof(T); i < buf.size() * sizeof(T); ++i)
    if (raw[i] != kUntouched) return false;
  return true;
}

// An output with a count: call(out, capacity, &count). (NULL, 0) is TM_OK with the count; capacity
// count - 1 is TM_ERROR_BUFFER_TOO_SMALL with the count and nothing written; exactly count is TM_OK
// and writes count elements, nothing past them.
template <class T, class Call>
void expect_count_convention(const char* what, size_t expected, Call call) {
  SCOPED_TRACE(what);
  size_t n = 12345;
  ASSERT_EQ(call(nullptr, 0, &n), TM_OK);
  EXPECT_EQ(n, expected);
  std::vector<T> buf = sentinel_buffer<T>(expected);
  if (expected > 0) {
    n = 0;
    EXPECT_EQ(call(buf.data(), expected - 1, &n), TM_ERROR_BUFFER_TOO_SMALL);
    EXPECT_EQ(n, expected);
    EXPECT_TRUE(untouched(buf, 0));
  }
  n = 0;
  ASSERT_EQ(call(buf.data(), expected, &n), TM_OK);
  EXPECT_EQ(n, expected);
  EXPECT_TRUE(untouched(buf, expected));
  if (expected > 0) {
    EXPECT_FALSE(untouched(buf, 0));
  }
  EXPECT_EQ(call(nullptr, 1, &n), TM_ERROR_INVALID_ARGUMENT);
}

// An output without a count, whose length `expected` comes from a count function: (NULL, 0) is
// TM_ERROR_BUFFER_TOO_SMALL (TM_OK when the length is 0), capacity - 1 likewise with nothing
// written, exactly the length is TM_OK.
template <class T, class Call>
void expect_countless_convention(const char* what, size_t expected, Call call) {
  SCOPED_TRACE(what);
  EXPECT_EQ(call(nullptr, 0), expected == 0 ? TM_OK : TM_ERROR_BUFFER_TOO_SMALL);
  std::vector<T> buf = sentinel_buffer<T>(expected);
  if (expected > 0) {
    EXPECT_EQ(call(buf.data(), expected - 1), TM_ERROR_BUFFER_TOO_SMALL);
    EXPECT_TRUE(untouched(buf, 0));
  }
  ASSERT_EQ(call(buf.data(), expected), TM_OK);
  EXPECT_TRUE(untouched(buf, expected));
  if (expected > 0) {
    EXPECT_FALSE(untouched(buf, 0));
  }
  EXPECT_EQ(call(nullptr, 1), TM_ERROR_INVALID_ARGUMENT);
}

}  // namespace

TEST(CApiArrays, every_output_with_a_count_answers_null_exact_and_one_short) {
  Fixture f;
  tm_context* ctx = f.ctx;
  ASSERT_EQ(tm_index_set_label(ctx, f.index, f.ids[2], "octopus"), TM_OK);
  const size_t entries = f.sigs.size();
  expect_count_convention<uint64_t>("tm_index_ids", entries, [&](uint64_t* out, size_t cap, size_t* n) {
    return tm_index_ids(ctx, f.index, out, cap, n);
  });
  expect_count_convention<char>("tm_index_get_label", 8, [&](char* out, size_t cap, size_t* n) {
    return tm_index_get_label(ctx, f.index, f.ids[2], out, cap, n);
  });
  expect_count_convention<char>("tm_index_get_label without a label", 1, [&](char* out, size_t cap, size_t* n) {
    return tm_index_get_label(ctx, f.index, f.ids[0], out, cap, n);
  });
  for (size_t k : {size_t(1), size_t(3), entries + 5}) {
    expect_count_convention<tm_index_hit>("tm_index_knn", std::min(k, entries),
                                          [&](tm_index_hit* out, size_t cap, size_t* n) {
                                            return tm_index_knn(ctx, f.index, f.sigs[1], k, out, cap, n, nullptr);
                                          });
    expect_count_convention<tm_index_hit>(
        "tm_index_query_mesh", std::min(k, entries), [&](tm_index_hit* out, size_t cap, size_t* n) {
          return tm_index_query_mesh(ctx, f.index, f.meshes[1], topomatch::testing::bdla_describe(), k, out, cap, n,
                                     nullptr);
        });
  }
  expect_count_convention<tm_index_hit>("tm_index_knn, k = 0", 0, [&](tm_index_hit* out, size_t cap, size_t* n) {
    return tm_index_knn(ctx, f.index, f.sigs[1], 0, out, cap, n, nullptr);
  });
  // range: every entry within a huge radius, and only the query itself within 0.
  expect_count_convention<tm_index_hit>("tm_index_range", entries, [&](tm_index_hit* out, size_t cap, size_t* n) {
    return tm_index_range(ctx, f.index, f.sigs[1], 1e9, out, cap, n, nullptr);
  });
  expect_count_convention<tm_index_hit>("tm_index_range, radius 0", 1, [&](tm_index_hit* out, size_t cap, size_t* n) {
    return tm_index_range(ctx, f.index, f.sigs[1], 0, out, cap, n, nullptr);
  });
  size_t flows = 0;
  double d = 0;
  ASSERT_EQ(tm_signature_match(ctx, f.sigs[0], f.sigs[1], nullptr, nullptr, 0, &flows, &d), TM_OK);
  expect_count_convention<tm_flow>("tm_signature_match", flows, [&](tm_flow* out, size_t cap, size_t* n) {
    return tm_signature_match(ctx, f.sigs[0], f.sigs[1], nullptr, out, cap, n, &d);
  });
  size_t bytes = 0;
  ASSERT_EQ(tm_signature_serialize(ctx, f.sigs[0], nullptr, 0, &bytes), TM_OK);
  expect_count_convention<unsigned char>(
      "tm_signature_serialize", bytes,
      [&](unsigned char* out, size_t cap, size_t* n) { return tm_signature_serialize(ctx, f.sigs[0], out, cap, n); });
  ASSERT_EQ(tm_index_serialize(ctx, f.index, nullptr, 0, &bytes), TM_OK);
  expect_count_convention<unsigned char>("tm_index_serialize", bytes, [&](unsigned char* out, size_t cap, size_t* n) {
    return tm_index_serialize(ctx, f.index, out, cap, n);
  });
}

TEST(CApiArrays, every_output_without_a_count_answers_null_exact_and_one_short) {
  Fixture f;
  tm_context* ctx = f.ctx;
  tm_mesh_info info;
  info.struct_size = sizeof info;
  ASSERT_EQ(tm_mesh_get_info(ctx, f.meshes[0], &info), TM_OK);
  const size_t vertices = info.vertex_count, faces = info.face_count;
  expect_countless_convention<double>("tm_mesh_get_positions", 3 * vertices, [&](double* out, size_t cap) {
    return tm_mesh_get_positions(ctx, f.meshes[0], out, cap);
  });
  expect_countless_convention<uint32_t>("tm_mesh_get_indices", 3 * faces, [&](uint32_t* out, size_t cap) {
    return tm_mesh_get_indices(ctx, f.meshes[0], out, cap);
  });
  const uint32_t source = 0;
  expect_countless_convention<double>("tm_mesh_geodesic_distance", vertices, [&](double* out, size_t cap) {
    return tm_mesh_geodesic_distance(ctx, f.meshes[0], &source, 1, TM_GEODESIC_DIJKSTRA, out, cap);
  });
  size_t features = 0;
  ASSERT_EQ(tm_signature_feature_count(ctx, f.sigs[0], &features), TM_OK);
  expect_countless_convention<tm_feature>("tm_signature_get_features", features, [&](tm_feature* out, size_t cap) {
    return tm_signature_get_features(ctx, f.sigs[0], out, cap);
  });
  size_t regions = 0;
  ASSERT_EQ(tm_signature_vertex_region_count(ctx, f.sigs[0], &regions), TM_OK);
  EXPECT_EQ(regions, vertices);  // one per vertex of the described mesh
  expect_countless_convention<uint32_t>("tm_signature_get_vertex_regions", regions, [&](uint32_t* out, size_t cap) {
    return tm_signature_get_vertex_regions(ctx, f.sigs[0], out, cap);
  });
  // Features of every other kind, through tm_signature_feature_count.
  for (tm_signature_kind kind :
       {TM_SIGNATURE_D2, TM_SIGNATURE_MLSD, TM_SIGNATURE_STRINGS, TM_SIGNATURE_MRG, TM_SIGNATURE_HEAT}) {
    tm_describe_options d;
    ASSERT_EQ(tm_describe_options_init(&d, sizeof d), TM_OK);
    d.kind = kind;
    d.d2_sample_pairs = 1000;
    tm_signature* s = nullptr;
    ASSERT_EQ(tm_signature_compute(ctx, f.meshes[0], &d, &s), TM_OK) << kind << ": " << tm_context_last_error(ctx);
    ASSERT_EQ(tm_signature_feature_count(ctx, s, &features), TM_OK);
    const std::string what = "tm_signature_get_features of kind " + std::to_string(kind);
    expect_countless_convention<tm_feature>(what.c_str(), features, [&](tm_feature* out, size_t cap) {
      return tm_signature_get_features(ctx, s, out, cap);
    });
    tm_signature_destroy(s);
  }
}

TEST(CApiArrays, a_signature_without_regions_counts_zero_and_refuses_them) {
  Fixture f;
  size_t bytes = 0;
  ASSERT_EQ(tm_signature_serialize(f.ctx, f.sigs[0], nullptr, 0, &bytes), TM_OK);
  std::vector<unsigned char> buf(bytes);
  ASSERT_EQ(tm_signature_serialize(f.ctx, f.sigs[0], buf.data(), buf.size(), &bytes), TM_OK);
  tm_signature* loaded = nullptr;
  ASSERT_EQ(tm_signature_deserialize(f.ctx, buf.data(), buf.size(), &loaded), TM_OK);
  size_t regions = 99;
  ASSERT_EQ(tm_signature_vertex_region_count(f.ctx, loaded, &regions), TM_OK);
  EXPECT_EQ(regions, 0u);
  EXPECT_EQ(tm_signature_get_vertex_regions(f.ctx, loaded, nullptr, 0), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(tm_signature_vertex_region_count(f.ctx, loaded, nullptr), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(tm_signature_vertex_region_count(f.ctx, nullptr, &regions), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(tm_signature_vertex_region_count(nullptr, loaded, &regions), TM_ERROR_INVALID_ARGUMENT);
  tm_signature_destroy(loaded);
}

// The size the serialize functions answer without encoding is the length they write, for a
// signature of every kind this build has and for indexes of every indexable kind.
TEST(CApiArrays, serialize_size_queries_equal_the_written_length_for_every_kind) {
  Fixture f;
  tm_capabilities_info caps;
  caps.struct_size = sizeof caps;
  ASSERT_EQ(tm_capabilities(&caps), TM_OK);
  for (tm_signature_kind kind = 1; kind < 64; ++kind) {
    if (!(caps.signature_kinds >> kind & 1)) continue;
    SCOPED_TRACE(kind);
    tm_describe_options d;
    ASSERT_EQ(tm_describe_options_init(&d, sizeof d), TM_OK);
    d.kind = kind;
    d.d2_sample_pairs = 1000;
    std::vector<tm_signature*> sigs;
    for (tm_mesh* m : f.meshes) {
      tm_signature* s = nullptr;
      ASSERT_EQ(tm_signature_compute(f.ctx, m, &d, &s), TM_OK) << tm_context_last_error(f.ctx);
      sigs.push_back(s);
    }
    size_t need = 0, wrote = 0;
    ASSERT_EQ(tm_signature_serialize(f.ctx, sigs[0], nullptr, 0, &need), TM_OK);
    std::vector<unsigned char> buf(need + 16);
    ASSERT_EQ(tm_signature_serialize(f.ctx, sigs[0], buf.data(), buf.size(), &wrote), TM_OK);
    EXPECT_EQ(wrote, need);
    if (caps.indexable_kinds >> kind & 1) {
      tm_index_options io;
      tm_index_options_init(&io, sizeof io);
      io.kind = kind;
      tm_index* ix = nullptr;
      ASSERT_EQ(tm_index_create(f.ctx, &io, &ix), TM_OK);
      for (size_t count : {size_t(0), size_t(1), sigs.size()}) {
        if (count > 0 && count <= sigs.size()) {
          size_t size = 0;
          ASSERT_EQ(tm_index_size(f.ctx, ix, &size), TM_OK);
          for (size_t i = size; i < count; ++i) ASSERT_EQ(tm_index_add(f.ctx, ix, 100 + i, sigs[i]), TM_OK);
        }
        ASSERT_EQ(tm_index_serialize(f.ctx, ix, nullptr, 0, &need), TM_OK);
        std::vector<unsigned char> ibuf(need + 16);
        ASSERT_EQ(tm_index_serialize(f.ctx, ix, ibuf.data(), ibuf.size(), &wrote), TM_OK);
        EXPECT_EQ(wrote, need) << count << " entries";
      }
      ASSERT_EQ(tm_index_set_label(f.ctx, ix, 101, "a label"), TM_OK);
      ASSERT_EQ(tm_index_remove(f.ctx, ix, 100), TM_OK);
      ASSERT_EQ(tm_index_serialize(f.ctx, ix, nullptr, 0, &need), TM_OK);
      std::vector<unsigned char> ibuf(need);
      ASSERT_EQ(tm_index_serialize(f.ctx, ix, ibuf.data(), ibuf.size(), &wrote), TM_OK);
      EXPECT_EQ(wrote, need) << "labelled, one removed";
      tm_index_destroy(ix);
    }
    for (tm_signature* s : sigs) tm_signature_destroy(s);
  }
}
