// The saved form of signatures: round trip, and every corruption rejected with a status.
#include "core/error.h"
#include "signature/signature_io.h"

#include <gtest/gtest.h>

#include <random>

namespace topomatch {
namespace {

Signature random_signature(uint32_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto unit = [&] { return static_cast<double>(rng() >> 11) / 9007199254740992.0; };
  Signature s;
  for (uint32_t i = 0; i < n; ++i) {
    BdlaFeature f;
    f.kind = (rng() & 1) ? FeatureKind::kRing : FeatureKind::kPoint;
    f.vertex = static_cast<uint32_t>(rng() % 10000);
    f.region = i;
    f.position = {unit() * 2 - 1, unit() * 2 - 1, unit() * 2 - 1};
    f.weight = 0.05 + unit();
    f.geodesic_sum = unit();
    for (int b = 0; b < kHistogramBands; ++b) {
      f.k[b] = unit();
      f.a[b] = unit() / kHistogramBands;
      f.h[b] = unit();
    }
    s.features.push_back(f);
  }
  quantize_signature(s);
  return s;
}

ErrorCode code_of(const std::string& bytes) {
  try {
    deserialize_signature(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  } catch (const Error& e) {
    return e.code();
  }
  return ErrorCode::kInternal;  // accepted
}

bool same(const Signature& a, const Signature& b) {
  if (a.kind != b.kind || a.features.size() != b.features.size()) return false;
  for (size_t i = 0; i < a.features.size(); ++i) {
    const BdlaFeature &x = a.features[i], &y = b.features[i];
    if (x.kind != y.kind || x.vertex != y.vertex || x.region != y.region || x.position != y.position ||
        x.weight != y.weight || x.geodesic_sum != y.geodesic_sum || x.k != y.k || x.a != y.a || x.h != y.h)
      return false;
  }
  return true;
}

TEST(SignatureIo, round_trip_is_exact_after_quantisation) {
  for (uint32_t n : {1u, 7u, 30u}) {
    const Signature s = random_signature(n, n);
    const std::string bytes = serialize_signature(s);
    EXPECT_EQ(bytes.size(), kSignatureHeaderBytes + n * kSignatureFeatureBytes + 4);
    const Signature back = deserialize_signature(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    EXPECT_TRUE(same(s, back));
    EXPECT_EQ(serialize_signature(back), bytes);
  }
}

TEST(SignatureIo, quantisation_is_idempotent_and_normalises_weights) {
  Signature s = random_signature(12, 3);
  double total = 0;
  for (const auto& f : s.features) total += f.weight;
  EXPECT_NEAR(total, 1.0, 1e-15);
  Signature again = s;
  quantize_signature(again);
  EXPECT_EQ(serialize_signature(again), serialize_signature(s));
}

TEST(SignatureIo, twenty_features_fit_in_four_kilobytes) {
  EXPECT_LT(serialize_signature(random_signature(20, 1)).size(), 4096u);
}

TEST(SignatureIo, every_truncation_is_rejected) {
  const std::string bytes = serialize_signature(random_signature(5, 9));
  for (size_t len = 0; len < bytes.size(); ++len) {
    const ErrorCode c = code_of(bytes.substr(0, len));
    EXPECT_NE(c, ErrorCode::kInternal) << "accepted a signature cut at " << len;
    EXPECT_TRUE(c == ErrorCode::kTruncated || c == ErrorCode::kMalformed) << len;
  }
}

TEST(SignatureIo, every_single_byte_corruption_is_rejected) {
  const std::string bytes = serialize_signature(random_signature(4, 5));
  for (size_t i = 0; i < bytes.size(); ++i)
    for (uint8_t flip : {0x01, 0x80, 0xff}) {
      std::string bad = bytes;
      bad[i] = static_cast<char>(static_cast<uint8_t>(bad[i]) ^ flip);
      EXPECT_NE(code_of(bad), ErrorCode::kInternal) << "accepted a flip at byte " << i;
    }
}

TEST(SignatureIo, header_fields_map_to_their_statuses) {
  const std::string good = serialize_signature(random_signature(3, 2));
  auto with = [&](size_t at, std::initializer_list<uint8_t> b) {
    std::string s = good;
    size_t i = at;
    for (uint8_t x : b) s[i++] = static_cast<char>(x);
    return s;
  };
  EXPECT_EQ(code_of(with(0, {'X'})), ErrorCode::kMalformed);
  EXPECT_EQ(code_of(with(4, {kSignatureFormatVersion + 1, 0})), ErrorCode::kVersionMismatch);  // newer version
  // Version 2 is the fused kind's alone (found by fuzz/fuzz_signature: a BDLA file saying 2 loaded
  // and was written back as 1).
  EXPECT_EQ(code_of(with(4, {2, 0})), ErrorCode::kMalformed);
  EXPECT_EQ(code_of(with(4, {3, 0})), ErrorCode::kMalformed);  // version 3: heat and fused only
  EXPECT_EQ(code_of(with(6, {0x01, 0x02})), ErrorCode::kVersionMismatch);  // big-endian writer
  EXPECT_EQ(code_of(with(8, {9, 0, 0, 0})), ErrorCode::kVersionMismatch);  // unknown kind
  EXPECT_EQ(code_of(with(16, {0xff, 0xff, 0xff, 0x7f})), ErrorCode::kLimitExceeded);
  EXPECT_EQ(code_of(with(16, {0x00, 0x10, 0, 0})), ErrorCode::kTruncated);  // 4096 features in 0.5 KB
  EXPECT_EQ(code_of(with(30, {0x55})), ErrorCode::kCorruptData);            // a feature byte, checksum fails
  EXPECT_EQ(code_of(good + "x"), ErrorCode::kMalformed);
  EXPECT_EQ(code_of(""), ErrorCode::kTruncated);
}

TEST(SignatureIo, random_garbage_never_crashes) {
  std::mt19937_64 rng(77);
  for (int t = 0; t < 2000; ++t) {
    std::string s(rng() % 400, '\0');
    for (char& c : s) c = static_cast<char>(rng());
    if (t % 2 == 0 && s.size() >= 4) s.replace(0, 4, "TMSG");
    EXPECT_NE(code_of(s), ErrorCode::kInternal);
  }
}

}  // namespace
}  // namespace topomatch
