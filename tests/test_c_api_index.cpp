// The index through the C ABI: build from creature signatures, query by signature and by mesh,
// labels, removal, the saved form (file and buffer), statuses for bad calls, cancellation.
#include "topomatch.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace {

struct Library {
  tm_context* ctx = nullptr;
  std::vector<tm_mesh*> meshes;
  std::vector<tm_signature*> sigs;
  std::vector<uint64_t> ids;
  // Two poses of each of the six creature classes; id = 100 * class + pose.
  Library() {
    EXPECT_EQ(tm_context_create(nullptr, &ctx), TM_OK);
    for (int c = 0; c < 6; ++c)
      for (int pose = 0; pose < 2; ++pose) {
        tm_creature_options o;
        tm_creature_options_init(&o, sizeof o);
        o.creature = c;
        o.seed = 10 + pose;
        o.resolution = 40;
        tm_mesh* m = nullptr;
        EXPECT_EQ(tm_mesh_create_creature(ctx, &o, nullptr, &m), TM_OK) << tm_context_last_error(ctx);
        tm_signature* s = nullptr;
        EXPECT_EQ(tm_signature_compute(ctx, m, nullptr, &s), TM_OK) << tm_context_last_error(ctx);
        meshes.push_back(m);
        sigs.push_back(s);
        ids.push_back(100u * c + pose);
      }
  }
  ~Library() {
    for (tm_signature* s : sigs) tm_signature_destroy(s);
    for (tm_mesh* m : meshes) tm_mesh_destroy(m);
    tm_context_destroy(ctx);
  }
  tm_index* build(const tm_index_options* o = nullptr) {
    tm_index* ix = nullptr;
    EXPECT_EQ(tm_index_create(ctx, o, &ix), TM_OK) << tm_context_last_error(ctx);
    EXPECT_EQ(tm_index_add_batch(ctx, ix, ids.data(), sigs.data(), sigs.size()), TM_OK) << tm_context_last_error(ctx);
    return ix;
  }
};

TEST(CApiIndex, knn_returns_brute_force_distances_and_stats) {
  Library lib;
  tm_index* ix = lib.build();
  size_t n = 0;
  ASSERT_EQ(tm_index_size(lib.ctx, ix, &n), TM_OK);
  EXPECT_EQ(n, lib.sigs.size());
  tm_index_hit hits[5];
  size_t count = 0;
  tm_index_query_stats st;
  st.struct_size = sizeof(st);
  ASSERT_EQ(tm_index_knn(lib.ctx, ix, lib.sigs[3], 5, hits, 5, &count, &st), TM_OK) << tm_context_last_error(lib.ctx);
  ASSERT_EQ(count, 5u);
  EXPECT_EQ(hits[0].id, lib.ids[3]);
  EXPECT_EQ(hits[0].distance, 0.0);
  EXPECT_EQ(st.entries, lib.sigs.size());
  EXPECT_GE(st.exact_evaluations, 5u);
  EXPECT_LE(st.exact_evaluations, lib.sigs.size());
  // Each distance is tm_signature_distance's, and the list is sorted.
  for (size_t i = 0; i < count; ++i) {
    size_t at = 0;
    while (lib.ids[at] != hits[i].id) ++at;
    double d = -1;
    ASSERT_EQ(tm_signature_distance(lib.ctx, lib.sigs[3], lib.sigs[at], nullptr, &d), TM_OK);
    EXPECT_EQ(d, hits[i].distance);
    if (i) {
      EXPECT_LE(hits[i - 1].distance, hits[i].distance);
    }
  }
  // Range: the count query, then a buffer too small, then the full answer.
  const double r = hits[2].distance;
  size_t need = 0;
  ASSERT_EQ(tm_index_range(lib.ctx, ix, lib.sigs[3], r, nullptr, 0, &need, nullptr), TM_OK);
  EXPECT_GE(need, 3u);
  tm_index_hit one[1];
  EXPECT_EQ(tm_index_range(lib.ctx, ix, lib.sigs[3], r, one, 1, &count, nullptr), TM_ERROR_BUFFER_TOO_SMALL);
  std::vector<tm_index_hit> all(need);
  ASSERT_EQ(tm_index_range(lib.ctx, ix, lib.sigs[3], r, all.data(), all.size(), &count, nullptr), TM_OK);
  EXPECT_EQ(count, need);
  tm_index_destroy(ix);
}

TEST(CApiIndex, query_by_mesh_finds_the_same_model) {
  Library lib;
  tm_index* ix = lib.build();
  tm_index_hit hit;
  size_t count = 0;
  ASSERT_EQ(tm_index_query_mesh(lib.ctx, ix, lib.meshes[7], nullptr, 1, &hit, 1, &count, nullptr), TM_OK)
      << tm_context_last_error(lib.ctx);
  ASSERT_EQ(count, 1u);
  EXPECT_EQ(hit.id, lib.ids[7]);
  EXPECT_EQ(hit.distance, 0.0);
  tm_index_destroy(ix);
}

TEST(CApiIndex, labels_removal_and_saved_form) {
  Library lib;
  tm_index* ix = lib.build();
  ASSERT_EQ(tm_index_set_label(lib.ctx, ix, 300, "meshes/octopus0.off"), TM_OK);
  ASSERT_EQ(tm_index_remove(lib.ctx, ix, 501), TM_OK);
  EXPECT_EQ(tm_index_remove(lib.ctx, ix, 501), TM_ERROR_OUT_OF_RANGE);
  int32_t has = 1;
  ASSERT_EQ(tm_index_contains(lib.ctx, ix, 501, &has), TM_OK);
  EXPECT_EQ(has, 0);
  const std::string path = ::testing::TempDir() + "c_api_index.tmi";
  ASSERT_EQ(tm_index_save(lib.ctx, ix, path.c_str()), TM_OK) << tm_context_last_error(lib.ctx);
  tm_index* back = nullptr;
  ASSERT_EQ(tm_index_load(lib.ctx, path.c_str(), &back), TM_OK) << tm_context_last_error(lib.ctx);
  size_t need = 0;
  ASSERT_EQ(tm_index_get_label(lib.ctx, back, 300, nullptr, 0, &need), TM_OK);
  std::vector<char> label(need);
  ASSERT_EQ(tm_index_get_label(lib.ctx, back, 300, label.data(), label.size(), &need), TM_OK);
  EXPECT_STREQ(label.data(), "meshes/octopus0.off");
  size_t count = 0;
  ASSERT_EQ(tm_index_ids(lib.ctx, back, nullptr, 0, &count), TM_OK);
  EXPECT_EQ(count, lib.sigs.size() - 1);
  // Buffer round trip, and a byte flipped in the buffer is refused.
  size_t size = 0;
  ASSERT_EQ(tm_index_serialize(lib.ctx, back, nullptr, 0, &size), TM_OK);
  std::vector<unsigned char> bytes(size);
  ASSERT_EQ(tm_index_serialize(lib.ctx, back, bytes.data(), bytes.size(), &size), TM_OK);
  tm_index* again = nullptr;
  ASSERT_EQ(tm_index_deserialize(lib.ctx, bytes.data(), bytes.size(), &again), TM_OK);
  bytes[bytes.size() / 2] ^= 0x10;
  tm_index* broken = nullptr;
  EXPECT_EQ(tm_index_deserialize(lib.ctx, bytes.data(), bytes.size(), &broken), TM_ERROR_CORRUPT_DATA);
  EXPECT_EQ(broken, nullptr);
  EXPECT_EQ(tm_index_load(lib.ctx, (path + ".missing").c_str(), &broken), TM_ERROR_IO);
  tm_index_hit a[3], b[3];
  size_t ca = 0, cb = 0;
  ASSERT_EQ(tm_index_knn(lib.ctx, ix, lib.sigs[0], 3, a, 3, &ca, nullptr), TM_OK);
  ASSERT_EQ(tm_index_knn(lib.ctx, again, lib.sigs[0], 3, b, 3, &cb, nullptr), TM_OK);
  ASSERT_EQ(ca, cb);
  for (size_t i = 0; i < ca; ++i) EXPECT_TRUE(a[i].id == b[i].id && a[i].distance == b[i].distance);
  std::remove(path.c_str());
  tm_index_destroy(again);
  tm_index_destroy(back);
  tm_index_destroy(ix);
}

int32_t cancel_at_once(void*, double, const char*) {
  return 1;
}

TEST(CApiIndex, bad_calls_get_statuses) {
  Library lib;
  tm_index* ix = nullptr;
  tm_index_options o;
  tm_index_options_init(&o, sizeof o);
  o.leaf_size = 0;
  EXPECT_EQ(tm_index_create(lib.ctx, &o, &ix), TM_ERROR_INVALID_ARGUMENT);
  tm_index_options_init(&o, sizeof o);
  o.struct_size = 4;
  EXPECT_EQ(tm_index_create(lib.ctx, &o, &ix), TM_ERROR_INVALID_ARGUMENT);
  tm_index_options_init(&o, sizeof o);
  tm_distance_options bad_weights;
  tm_distance_options_init(&bad_weights, sizeof bad_weights);
  bad_weights.w_area = 0.7;
  o.distance = &bad_weights;
  EXPECT_EQ(tm_index_create(lib.ctx, &o, &ix), TM_ERROR_INVALID_ARGUMENT);
  // Every kind's fields are checked, not only the BDLA weights the index uses.
  tm_distance_options_init(&bad_weights, sizeof bad_weights);
  bad_weights.strings_alpha = -1;
  EXPECT_EQ(tm_index_create(lib.ctx, &o, &ix), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tm_context_last_error(lib.ctx)).find("alpha"), std::string::npos)
      << tm_context_last_error(lib.ctx);
  tm_index_options_init(&o, sizeof o);
  o.progress = cancel_at_once;
  ix = lib.build(nullptr);
  tm_index* cancelling = nullptr;
  ASSERT_EQ(tm_index_create(lib.ctx, &o, &cancelling), TM_OK);
  EXPECT_EQ(tm_index_add_batch(lib.ctx, cancelling, lib.ids.data(), lib.sigs.data(), lib.sigs.size()),
            TM_ERROR_CANCELLED);
  size_t n = 99;
  ASSERT_EQ(tm_index_size(lib.ctx, cancelling, &n), TM_OK);
  EXPECT_EQ(n, 0u);
  EXPECT_EQ(tm_index_add(lib.ctx, ix, lib.ids[0], lib.sigs[1]), TM_ERROR_INVALID_ARGUMENT);  // repeated id
  EXPECT_EQ(tm_index_add(lib.ctx, ix, 9999, nullptr), TM_ERROR_INVALID_ARGUMENT);
  size_t count = 0;
  tm_index_hit hit;
  EXPECT_EQ(tm_index_knn(lib.ctx, ix, lib.sigs[0], 3, &hit, 1, &count, nullptr), TM_ERROR_BUFFER_TOO_SMALL);
  EXPECT_EQ(tm_index_range(lib.ctx, ix, lib.sigs[0], -1.0, &hit, 1, &count, nullptr), TM_ERROR_INVALID_ARGUMENT);
  tm_index_query_stats st;
  st.struct_size = 3;
  EXPECT_EQ(tm_index_knn(lib.ctx, ix, lib.sigs[0], 1, &hit, 1, &count, &st), TM_ERROR_INVALID_ARGUMENT);
  const unsigned char junk[64] = {'T', 'M', 'I', 'X'};
  tm_index* bad = nullptr;
  EXPECT_NE(tm_index_deserialize(lib.ctx, junk, sizeof(junk), &bad), TM_OK);
  EXPECT_EQ(tm_index_deserialize(lib.ctx, junk, 3, &bad), TM_ERROR_TRUNCATED);
  tm_index_destroy(nullptr);
  tm_index_destroy(cancelling);
  tm_index_destroy(ix);
}

}  // namespace

namespace {

int32_t count_calls(void* user, double, const char*) {
  ++*static_cast<int*>(user);
  return 0;
}
int32_t cancel_second(void* user, double, const char*) {
  return ++*static_cast<int*>(user) >= 2;
}

// Three threads describe the library's meshes: byte-identical to one at a time.
TEST(CApiBatchConcurrent, threaded_batch_equals_sequential_description) {
  Library lib;
  std::vector<tm_signature*> out(lib.meshes.size(), nullptr);
  tm_batch_options b;
  tm_batch_options_init(&b, sizeof b);
  b.num_threads = 3;
  int calls = 0;
  b.progress = count_calls;
  b.progress_user_data = &calls;
  ASSERT_EQ(tm_signature_compute_batch(lib.ctx, lib.meshes.data(), lib.meshes.size(), nullptr, &b, out.data()), TM_OK)
      << tm_context_last_error(lib.ctx);
  EXPECT_GE(calls, 1);
  for (size_t i = 0; i < out.size(); ++i) {
    size_t na = 0, nb = 0;
    ASSERT_EQ(tm_signature_serialize(lib.ctx, out[i], nullptr, 0, &na), TM_OK);
    ASSERT_EQ(tm_signature_serialize(lib.ctx, lib.sigs[i], nullptr, 0, &nb), TM_OK);
    std::vector<unsigned char> a(na), c(nb);
    tm_signature_serialize(lib.ctx, out[i], a.data(), a.size(), &na);
    tm_signature_serialize(lib.ctx, lib.sigs[i], c.data(), c.size(), &nb);
    EXPECT_EQ(a, c) << "mesh " << i;
    tm_signature_destroy(out[i]);
  }
  // Cancelled after the second report: nothing is left allocated, every output is NULL.
  calls = 0;
  b.progress = cancel_second;
  b.num_threads = 2;
  EXPECT_EQ(tm_signature_compute_batch(lib.ctx, lib.meshes.data(), lib.meshes.size(), nullptr, &b, out.data()),
            TM_ERROR_CANCELLED);
  for (tm_signature* s : out) EXPECT_EQ(s, nullptr);
  std::vector<const tm_mesh*> with_null(lib.meshes.begin(), lib.meshes.end());
  with_null[4] = nullptr;
  EXPECT_EQ(tm_signature_compute_batch(lib.ctx, with_null.data(), with_null.size(), nullptr, nullptr, out.data()),
            TM_ERROR_INVALID_ARGUMENT);
}

}  // namespace

namespace {

uint32_t crc32c_bytes(const uint8_t* p, size_t n) {  // the saved form's checksum (Castagnoli)
  uint32_t crc = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    crc ^= p[i];
    for (int b = 0; b < 8; ++b) crc = (crc >> 1) ^ (0x82F63B78u & (0u - (crc & 1u)));
  }
  return ~crc;
}

TEST(CApiIndex, distance_options_and_verify_of_a_forged_library) {
  Library lib;
  tm_distance_options weights;
  ASSERT_EQ(tm_distance_options_init(&weights, sizeof weights), TM_OK);
  weights.w_geodesic = 0.25;
  weights.w_curvature = 0.25;
  weights.w_area = 0.25;
  weights.w_distance = 0.25;
  tm_index_options o;
  ASSERT_EQ(tm_index_options_init(&o, sizeof o), TM_OK);
  EXPECT_EQ(o.distance, nullptr);
  o.distance = &weights;
  o.leaf_size = 2;  // internal nodes, whose ranges a forger would alter
  tm_index* ix = lib.build(&o);
  tm_distance_options back;
  ASSERT_EQ(tm_distance_options_init(&back, sizeof back), TM_OK);
  ASSERT_EQ(tm_index_get_distance_options(lib.ctx, ix, &back), TM_OK);
  EXPECT_EQ(back.w_area, 0.25);
  EXPECT_EQ(back.w_geodesic, 0.25);
  back.struct_size = 4;
  EXPECT_EQ(tm_index_get_distance_options(lib.ctx, ix, &back), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(tm_index_verify(lib.ctx, ix), TM_OK) << tm_context_last_error(lib.ctx);
  EXPECT_EQ(tm_index_verify(lib.ctx, nullptr), TM_ERROR_INVALID_ARGUMENT);

  size_t size = 0;
  ASSERT_EQ(tm_index_serialize(lib.ctx, ix, nullptr, 0, &size), TM_OK);
  std::vector<uint8_t> bytes(size);
  ASSERT_EQ(tm_index_serialize(lib.ctx, ix, bytes.data(), bytes.size(), &size), TM_OK);
  const auto u64 = [&](size_t at) {
    uint64_t v = 0;
    for (int b = 7; b >= 0; --b) v = v << 8 | bytes[at + b];
    return v;
  };
  const auto u32 = [&](size_t at) { return static_cast<uint32_t>(u64(at) & 0xffffffffu); };
  // The layout of src/index/index_io.h: 144-byte header, (version 2: T times,) 16-byte slots,
  // 138-byte features (version 2: Q floats and S doubles an entry), then 28-byte nodes (vantage,
  // inner, outer, lo[2], hi[2]). Node 0's inner range shrunk to its low end, and the checksum
  // recomputed: a valid file that prunes wrongly.
  const bool v2 = (u32(4) & 0xffff) == 2;
  const size_t nodes_at = v2 ? 144 + 8 * u32(20) + 16 * u64(80) + u64(80) * (4 * u32(12) + 8 * u32(16))
                             : 144 + 16 * u64(80) + 138 * u64(88);
  ASSERT_GT(u64(96), 1u);
  std::memcpy(bytes.data() + nodes_at + 20, bytes.data() + nodes_at + 12, 4);
  const uint32_t crc = crc32c_bytes(bytes.data(), bytes.size() - 4);
  for (int b = 0; b < 4; ++b) bytes[bytes.size() - 4 + b] = static_cast<uint8_t>(crc >> (8 * b));
  tm_index* forged = nullptr;
  ASSERT_EQ(tm_index_deserialize(lib.ctx, bytes.data(), bytes.size(), &forged), TM_OK)
      << tm_context_last_error(lib.ctx);
  EXPECT_EQ(tm_index_verify(lib.ctx, forged), TM_ERROR_CORRUPT_DATA);
  EXPECT_NE(std::string(tm_context_last_error(lib.ctx)).find("does not match its signatures"), std::string::npos)
      << tm_context_last_error(lib.ctx);
  tm_index_destroy(forged);
  tm_index_destroy(ix);
}

}  // namespace
