// The one array-output convention of the header: out = NULL with capacity 0 is a size query
// (TM_OK and the count where the function has a count output), a short buffer is
// TM_ERROR_BUFFER_TOO_SMALL with the count and nothing written, NULL with capacity > 0 is refused.
#include "topomatch.h"

#include <gtest/gtest.h>
#include "support/c_describe.h"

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
