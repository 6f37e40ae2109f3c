// The saved form of signatures: round trip, and every corruption rejected with a status.
#include "core/error.h"
#include "kinds/fused_kind.h"
#include "kinds/signature_io.h"
#include "signature/d2_distribution.h"
#include "signature/heat_kernel.h"
#include "signature/mlsd_features.h"
#include "signature/mrg_features.h"
#include "signature/topological_strings.h"

#include <gtest/gtest.h>

#include <random>

namespace topomatch {
namespace {

Signature random_signature(uint32_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto unit = [&] { return static_cast<double>(rng() >> 11) / 9007199254740992.0; };
  BdlaSignature s;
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
  Signature out(std::move(s));
  quantize_signature(out);
  return out;
}

ErrorCode code_of(const std::string& bytes) {
  try {
    deserialize_signature(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  } catch (const Error& e) {
    return e.code();
  }
  return ErrorCode::kInternal;  // accepted
}

bool same(const Signature& sa, const Signature& sb) {
  if (sa.kind() != sb.kind()) return false;
  const BdlaSignature &a = sa.as<BdlaSignature>(), &b = sb.as<BdlaSignature>();
  if (a.features.size() != b.features.size()) return false;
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
  for (const auto& f : s.as<BdlaSignature>().features) total += f.weight;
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
  EXPECT_EQ(code_of(with(4, {3, 0})), ErrorCode::kMalformed);              // version 3: heat and fused only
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

// ---- serialized_signature_size: the encoded length by arithmetic, for every kind and every format
// version the encoder writes (heat 1 and 3, fused 1, 2 and 3, the rest 1).

Signature d2_signature(size_t bins) {
  D2Signature s;
  s.histogram.assign(bins, 1.0 / static_cast<double>(bins));
  return Signature(std::move(s));
}

Signature mlsd_signature(size_t n) {
  MlsdSignature s;
  for (size_t i = 0; i < n; ++i) {
    MlsdPoint p;
    p.type = i % 2 ? MlsdPointType::kSaddle : MlsdPointType::kMaximum;
    p.vertex = static_cast<uint32_t>(i);
    p.geodesic_sum = 0.5;
    p.curvature[i % kHistogramBands] = 1;
    s.points.push_back(p);
  }
  return Signature(std::move(s));
}

std::vector<TopologicalString> some_strings(size_t m) {
  std::vector<TopologicalString> out;
  for (size_t i = 0; i < m; ++i) {
    TopologicalString t;
    t.tip = static_cast<uint32_t>(i);
    t.geodesic_sum = 0.25;
    t.sdf.assign(1 + 3 * i, 0.5);  // strings of different lengths
    out.push_back(t);
  }
  return out;
}

Signature strings_signature(size_t m) {
  return Signature(StringsSignature{some_strings(m)});
}

// A chain of 2^resolution finest nodes, one per interval, each joined to the next.
Signature reeb_signature(uint32_t resolution) {
  const uint32_t n = 1u << resolution;
  std::vector<ReebFinestNode> nodes(n);
  std::vector<std::pair<uint32_t, uint32_t>> edges;
  for (uint32_t i = 0; i < n; ++i) {
    nodes[i].interval = i;
    nodes[i].area = 1.0 / n;
    nodes[i].mu_min = static_cast<double>(i) / n;
    nodes[i].mu_max = static_cast<double>(i + 1) / n;
    if (i + 1 < n) edges.emplace_back(i, i + 1);
  }
  return Signature(MrgSignature{reeb_graph_from_finest(resolution, std::move(nodes), edges)});
}

HeatSignature heat_payload(size_t times, size_t quantiles, size_t eigenvalues) {
  HeatSignature s;
  for (size_t t = 0; t < times; ++t) s.times.push_back(0.01 * static_cast<double>(t + 1));
  s.quantiles.assign(times * quantiles, -1.5);
  for (size_t i = 0; i < eigenvalues; ++i) s.spectrum.push_back(static_cast<double>(i + 1));
  return s;
}

Signature heat_signature(size_t times, size_t quantiles, size_t eigenvalues) {
  return Signature(heat_payload(times, quantiles, eigenvalues));
}

Signature fused_signature(size_t features, size_t strings, size_t times, size_t eigenvalues) {
  FusedSignature s;
  s.bdla = random_signature(static_cast<uint32_t>(features), features + 5);
  s.strings = Signature(StringsSignature{some_strings(strings)});
  if (times) s.heat = Signature(heat_payload(times, 9, eigenvalues));
  return Signature(std::move(s));
}

// A kind number no kind has.
struct UnknownPayload {
  static constexpr SignatureKind kKind = static_cast<SignatureKind>(99);
};

uint16_t version_of(const std::string& bytes) {
  return static_cast<uint16_t>(static_cast<uint8_t>(bytes[4]) | static_cast<uint8_t>(bytes[5]) << 8);
}

// The size equals the encoding's length, and a signature the encoder refuses is refused alike.
void expect_size_is_exact(const Signature& s, uint16_t version) {
  const std::string bytes = serialize_signature(s);
  EXPECT_EQ(serialized_signature_size(s), bytes.size());
  EXPECT_EQ(version_of(bytes), version);
}

// The code of the Error f throws; kInternal if it throws none.
template <class F>
ErrorCode error_of(F f) {
  try {
    f();
  } catch (const Error& e) {
    return e.code();
  }
  return ErrorCode::kInternal;
}

TEST(SignatureIo, size_is_the_encoded_length_for_every_kind_and_version) {
  for (uint32_t n : {0u, 1u, 20u, 300u}) {
    SCOPED_TRACE(n);
    expect_size_is_exact(random_signature(n, n + 1), 1);  // BDLA (0 features: header and CRC)
  }
  for (size_t bins : {1u, 64u, 4096u}) expect_size_is_exact(d2_signature(bins), 1);
  for (size_t n : {1u, 9u}) expect_size_is_exact(mlsd_signature(n), 1);
  for (size_t m : {1u, 6u}) expect_size_is_exact(strings_signature(m), 1);
  for (uint32_t r : {1u, 4u, 6u}) expect_size_is_exact(reeb_signature(r), 1);
  expect_size_is_exact(heat_signature(1, 1, 0), 1);  // no spectrum: version 1
  expect_size_is_exact(heat_signature(7, 19, 0), 1);
  expect_size_is_exact(heat_signature(7, 19, 20), 3);  // with a spectrum: version 3
  expect_size_is_exact(heat_signature(64, 64, 999), 3);
  expect_size_is_exact(fused_signature(5, 3, 0, 0), 1);   // no heat part: version 1
  expect_size_is_exact(fused_signature(5, 3, 7, 0), 2);   // heat part of version 1: version 2
  expect_size_is_exact(fused_signature(5, 3, 7, 20), 3);  // heat part of version 3: version 3
  expect_size_is_exact(fused_signature(0, 1, 1, 0), 2);
}

TEST(SignatureIo, size_of_a_loaded_signature_is_its_file_length) {
  for (const Signature& s : {reeb_signature(5), fused_signature(4, 2, 7, 20), heat_signature(7, 19, 20)}) {
    const std::string bytes = serialize_signature(s);
    const Signature back = deserialize_signature(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    EXPECT_EQ(serialized_signature_size(back), bytes.size());
  }
}

TEST(SignatureIo, size_refuses_what_the_encoder_refuses) {
  std::vector<Signature> bad = {d2_signature(0),      d2_signature(4097),      mlsd_signature(0),
                                strings_signature(0), heat_signature(0, 0, 0), heat_signature(65, 1, 0)};
  Signature empty_string = strings_signature(2);
  empty_string.as<StringsSignature>().strings[1].sdf.clear();
  bad.push_back(empty_string);
  bad.push_back(Signature(MrgSignature{}));
  Signature descending = heat_signature(3, 3, 4);
  descending.as<HeatSignature>().spectrum[2] = 0;
  bad.push_back(descending);
  Signature spectrum_only = fused_signature(3, 2, 0, 0);
  spectrum_only.as<FusedSignature>().heat = Signature(HeatSignature{{}, {}, {1.0}});
  bad.push_back(spectrum_only);
  bad.push_back(fused_signature(3, 0, 7, 0));  // a fused signature without strings
  bad.push_back(random_signature(kMaxSignatureFeatures + 1, 3));
  bad.push_back(Signature(UnknownPayload{}));
  for (size_t i = 0; i < bad.size(); ++i) {
    SCOPED_TRACE(i);
    const ErrorCode c = error_of([&] { serialize_signature(bad[i]); });
    EXPECT_NE(c, ErrorCode::kInternal);
    EXPECT_EQ(error_of([&] { serialized_signature_size(bad[i]); }), c);
  }
}

}  // namespace
}  // namespace topomatch
