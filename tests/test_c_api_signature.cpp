// Signatures through the C ABI: compute, compare, match, read back, serialise, save and load.
#include "topomatch.h"

#include <gtest/gtest.h>
#include "support/c_describe.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace {

struct Fixture {
  tm_context* ctx = nullptr;
  tm_mesh* mesh[2] = {nullptr, nullptr};
  tm_signature* sig[2] = {nullptr, nullptr};
  Fixture() {
    EXPECT_EQ(tm_context_create(nullptr, &ctx), TM_OK);
    for (int i = 0; i < 2; ++i) {
      tm_creature_options o;
      tm_creature_options_init(&o, sizeof o);
      o.creature = i == 0 ? TM_CREATURE_HAND : TM_CREATURE_QUADRUPED;
      o.resolution = 48;
      EXPECT_EQ(tm_mesh_create_creature(ctx, &o, nullptr, &mesh[i]), TM_OK) << tm_context_last_error(ctx);
      EXPECT_EQ(tm_signature_compute(ctx, mesh[i], topomatch::testing::bdla_describe(), &sig[i]), TM_OK)
          << tm_context_last_error(ctx);
    }
  }
  ~Fixture() {
    for (int i = 0; i < 2; ++i) {
      tm_signature_destroy(sig[i]);
      tm_mesh_destroy(mesh[i]);
    }
    tm_context_destroy(ctx);
  }
};

TEST(CApiSignature, distance_is_symmetric_and_zero_on_itself) {
  Fixture f;
  double ab = -1, ba = -1, aa = -1;
  ASSERT_EQ(tm_signature_distance(f.ctx, f.sig[0], f.sig[1], nullptr, &ab), TM_OK);
  ASSERT_EQ(tm_signature_distance(f.ctx, f.sig[1], f.sig[0], nullptr, &ba), TM_OK);
  ASSERT_EQ(tm_signature_distance(f.ctx, f.sig[0], f.sig[0], nullptr, &aa), TM_OK);
  EXPECT_GT(ab, 0.0);
  EXPECT_NEAR(ab, ba, 1e-12);
  EXPECT_NEAR(aa, 0.0, 1e-12);
}

TEST(CApiSignature, distance_options_are_validated) {
  Fixture f;
  tm_distance_options o;
  tm_distance_options_init(&o, sizeof o);
  EXPECT_DOUBLE_EQ(o.w_geodesic + o.w_curvature + o.w_area + o.w_distance, 1.0);
  o.w_area = 0.9;  // no longer sums to 1
  double d = 0;
  EXPECT_EQ(tm_signature_distance(f.ctx, f.sig[0], f.sig[1], &o, &d), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(tm_signature_distance(f.ctx, f.sig[0], nullptr, nullptr, &d), TM_ERROR_INVALID_ARGUMENT);
}

TEST(CApiSignature, match_gives_a_flow_with_the_distance) {
  Fixture f;
  size_t n = 0;
  double d = 0, direct = 0;
  ASSERT_EQ(tm_signature_match(f.ctx, f.sig[0], f.sig[1], nullptr, nullptr, 0, &n, &d), TM_OK);
  ASSERT_GT(n, 0u);
  std::vector<tm_flow> flow(n);
  size_t small = 0;
  EXPECT_EQ(tm_signature_match(f.ctx, f.sig[0], f.sig[1], nullptr, flow.data(), n - 1, &small, &d),
            TM_ERROR_BUFFER_TOO_SMALL);
  ASSERT_EQ(tm_signature_match(f.ctx, f.sig[0], f.sig[1], nullptr, flow.data(), n, &n, &d), TM_OK);
  tm_signature_distance(f.ctx, f.sig[0], f.sig[1], nullptr, &direct);
  double cost = 0, mass = 0;
  for (const tm_flow& x : flow) cost += x.mass * x.cost, mass += x.mass;
  EXPECT_NEAR(cost, d, 1e-12);
  EXPECT_NEAR(d, direct, 1e-12);
  EXPECT_NEAR(mass, 1.0, 1e-12);
}

TEST(CApiSignature, features_and_regions_read_back) {
  Fixture f;
  size_t n = 0;
  ASSERT_EQ(tm_signature_feature_count(f.ctx, f.sig[0], &n), TM_OK);
  std::vector<tm_feature> feats(n);
  ASSERT_EQ(tm_signature_get_features(f.ctx, f.sig[0], feats.data(), n), TM_OK);
  tm_mesh_info info;
  std::memset(&info, 0, sizeof info);
  info.struct_size = sizeof info;
  tm_mesh_get_info(f.ctx, f.mesh[0], &info);
  double total = 0;
  int points = 0;
  for (const tm_feature& x : feats) {
    EXPECT_LT(x.vertex, info.vertex_count);
    EXPECT_GE(x.geodesic_sum, 0.0);
    EXPECT_LE(x.geodesic_sum, 1.0);
    total += x.weight;
    points += x.kind == TM_FEATURE_POINT;
  }
  EXPECT_NEAR(total, 1.0, 1e-9);
  EXPECT_GE(points, 5);  // five fingers at least
  std::vector<uint32_t> region(info.vertex_count);
  EXPECT_EQ(tm_signature_get_vertex_regions(f.ctx, f.sig[0], region.data(), region.size()), TM_OK);
  EXPECT_EQ(tm_signature_get_vertex_regions(f.ctx, f.sig[0], region.data(), 1), TM_ERROR_BUFFER_TOO_SMALL);
}

TEST(CApiSignature, serialise_save_and_load_give_the_same_distances) {
  Fixture f;
  size_t size = 0;
  ASSERT_EQ(tm_signature_serialize(f.ctx, f.sig[0], nullptr, 0, &size), TM_OK);
  std::vector<unsigned char> bytes(size);
  EXPECT_EQ(tm_signature_serialize(f.ctx, f.sig[0], bytes.data(), size - 1, &size), TM_ERROR_BUFFER_TOO_SMALL);
  ASSERT_EQ(tm_signature_serialize(f.ctx, f.sig[0], bytes.data(), size, &size), TM_OK);
  EXPECT_LT(size, 4096u);
  tm_signature* back = nullptr;
  ASSERT_EQ(tm_signature_deserialize(f.ctx, bytes.data(), size, &back), TM_OK);
  const std::string path = ::testing::TempDir() + "/capi_sig.tms";
  ASSERT_EQ(tm_signature_save(f.ctx, f.sig[1], path.c_str()), TM_OK);
  tm_signature* loaded = nullptr;
  ASSERT_EQ(tm_signature_load(f.ctx, path.c_str(), &loaded), TM_OK) << tm_context_last_error(f.ctx);
  double d0 = 0, d1 = 0;
  tm_signature_distance(f.ctx, f.sig[0], f.sig[1], nullptr, &d0);
  tm_signature_distance(f.ctx, back, loaded, nullptr, &d1);
  EXPECT_EQ(d0, d1);  // quantised at creation: bit-identical through the saved form
  uint32_t r = 0;
  EXPECT_EQ(tm_signature_get_vertex_regions(f.ctx, loaded, &r, 1), TM_ERROR_INVALID_ARGUMENT);
  tm_signature_destroy(back);
  tm_signature_destroy(loaded);
  // A corrupted file is rejected with a status, and a failed save leaves the old file intact.
  bytes[40] ^= 0x5a;
  tm_signature* bad = nullptr;
  EXPECT_EQ(tm_signature_deserialize(f.ctx, bytes.data(), size, &bad), TM_ERROR_CORRUPT_DATA);
  EXPECT_EQ(bad, nullptr);
  EXPECT_EQ(tm_signature_save(f.ctx, f.sig[0], "/nonexistent-dir/x.tms"), TM_ERROR_IO);
  EXPECT_EQ(tm_signature_load(f.ctx, "/nonexistent-dir/x.tms", &bad), TM_ERROR_IO);
  std::remove(path.c_str());
}

TEST(CApiSignature, describe_options_are_validated) {
  Fixture f;
  tm_describe_options o;
  tm_describe_options_init(&o, sizeof o);
  EXPECT_EQ(o.seed_count, 4u);
  tm_signature* s = nullptr;
  o.seed_count = 1;
  EXPECT_EQ(tm_signature_compute(f.ctx, f.mesh[0], &o, &s), TM_ERROR_INVALID_ARGUMENT);
  tm_describe_options_init(&o, sizeof o);
  o.kind = 99;
  EXPECT_EQ(tm_signature_compute(f.ctx, f.mesh[0], &o, &s), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(tm_signature_compute(f.ctx, nullptr, nullptr, &s), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(s, nullptr);
}

}  // namespace
