// D2 shape distribution (Osada 2001): the analytic chord-length distribution of a sphere,
// invariance to rigid motion, scale and re-tessellation on real meshes, determinism to the byte,
// the L1 distance's metric properties, the saved form and bad input.
#include "core/error.h"
#include "io/mesh_io.h"
#include "kinds/signature_distance.h"
#include "mesh/repair.h"
#include "signature/d2_distribution.h"
#include "kinds/describe.h"
#include "kinds/signature_io.h"
#include "support/error_code.h"
#include "support/invariance.h"
#include "support/mesh_variants.h"
#include "support/meshes.h"
#include "support/shared_data.h"
#include "synth/articulated.h"
#include "synth/primitives.h"
#include "topomatch.h"

#include "support/missing.h"
#include "support/option_refusal.h"
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <numeric>
#include <string>

namespace topomatch {
namespace {

using testing::make_mesh;

using testing::code_of;

Signature creature_d2(CreatureClass c, uint64_t seed) {
  CreatureOptions o;
  o.creature = c;
  o.seed = seed;
  o.resolution = 40;
  DescribeOptions d;
  d.kind = SignatureKind::kD2;
  return describe_mesh(repair_mesh(make_creature(o)).mesh, d);
}

TEST(D2Distribution, sphere_matches_the_analytic_chord_distribution) {
  // Chord lengths of a sphere of radius r have density d / (2 r^2) on [0, 2r] and mean 4r/3, so
  // x = d / mean has density 8x/9 on [0, 1.5]: bin [a, b) holds 4/9 (b^2 - a^2).
  const SurfaceMesh sphere = make_mesh(icosphere(5, 2.0));
  D2Options o;
  o.sample_pairs = 400000;
  const std::vector<double> h = d2_histogram(sphere, o);
  ASSERT_EQ(h.size(), 64u);
  EXPECT_NEAR(std::accumulate(h.begin(), h.end(), 0.0), 1.0, 1e-12);
  double worst = 0;
  const double width = 3.0 / 64;
  for (int i = 0; i < 64; ++i) {
    const double a = std::min(1.5, i * width), b = std::min(1.5, (i + 1) * width);
    const double expected = 4.0 / 9.0 * (b * b - a * a);
    worst = std::max(worst, std::abs(h[i] - expected));
  }
  std::printf("  sphere: largest bin error %.5f (bin mass up to %.4f)\n", worst,
              4.0 / 9.0 * (1.5 * 1.5 - 1.453 * 1.453));
  EXPECT_LT(worst, 0.003);  // binomial noise of 400k pairs is ~0.0005 per bin; the mesh is a polyhedron
  for (int i = 33; i < 64; ++i) EXPECT_LT(h[i], 0.002) << "bin " << i << " is beyond the diameter";
}

TEST(D2Distribution, is_deterministic_to_the_byte_and_depends_on_the_seed) {
  CreatureOptions c;
  c.creature = CreatureClass::kQuadruped;
  c.resolution = 40;
  const SurfaceMesh m = repair_mesh(make_creature(c)).mesh;
  DescribeOptions d;
  d.kind = SignatureKind::kD2;
  const Signature first = describe_mesh(m, d);
  const std::string a = serialize_signature(first), b = serialize_signature(describe_mesh(m, d));
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.size(), 24u + 64 * 8 + 4);
  d.d2.seed = 12345;
  const double diff = signature_distance(first, describe_mesh(m, d));
  EXPECT_GT(diff, 0.0);   // another sample
  EXPECT_LT(diff, 0.02);  // of the same distribution
}

TEST(D2Distribution, distance_is_l1_symmetric_with_identity_and_triangle_inequality) {
  std::vector<Signature> s;
  for (int c = 0; c < kCreatureClassCount; ++c)
    for (uint64_t seed = 1; seed <= 2; ++seed) s.push_back(creature_d2(static_cast<CreatureClass>(c), seed));
  const size_t n = s.size();
  for (size_t i = 0; i < n; ++i) {
    EXPECT_EQ(signature_distance(s[i], s[i]), 0.0);
    for (size_t j = 0; j < n; ++j) {
      const double d = signature_distance(s[i], s[j]);
      EXPECT_EQ(d, signature_distance(s[j], s[i]));
      EXPECT_GE(d, 0.0);
      EXPECT_LE(d, 2.0);
      const std::vector<double>&hi = s[i].as<D2Signature>().histogram, &hj = s[j].as<D2Signature>().histogram;
      double l1 = 0;
      for (size_t k = 0; k < hi.size(); ++k) l1 += std::abs(hi[k] - hj[k]);
      EXPECT_NEAR(d, l1, 1e-12);
      if (i != j) {
        EXPECT_GT(d, 0.0);
      }
      for (size_t k = 0; k < n; ++k)
        EXPECT_LE(d, signature_distance(s[i], s[k]) + signature_distance(s[k], s[j]) + 1e-12);
    }
  }
}

TEST(D2Distribution, real_meshes_moved_scaled_and_retessellated_stay_closer_than_other_classes) {
  DescribeOptions d;
  d.kind = SignatureKind::kD2;
  const auto cases = testing::invariance_cases(d);
  if (cases.empty()) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
  ASSERT_EQ(cases.size(), testing::invariance_models().size());
  for (const auto& c : cases) {
    std::printf("  %-8s moved+scaled %.4f, subdivided %.4f, nearest other class %.4f\n", c.label.c_str(),
                c.moved_distance, c.subdivided_distance, c.nearest_other);
    // Sampling noise of two 200k-pair histograms is about 0.02 in L1.
    EXPECT_LT(c.moved_distance, 0.04);
    EXPECT_LT(c.subdivided_distance, 0.04);
    EXPECT_LT(c.moved_distance, 0.5 * c.nearest_other);
    EXPECT_LT(c.subdivided_distance, 0.5 * c.nearest_other);
  }
}

TEST(D2Distribution, saved_form_round_trips_and_rejects_corruption) {
  const Signature s = creature_d2(CreatureClass::kHand, 3);
  const std::string bytes = serialize_signature(s);
  const Signature back = deserialize_signature(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  EXPECT_EQ(back.kind(), SignatureKind::kD2);
  EXPECT_EQ(back.as<D2Signature>().histogram, s.as<D2Signature>().histogram);
  EXPECT_EQ(back.find<BdlaSignature>(), nullptr);  // no BDLA features beside the histogram
  EXPECT_EQ(serialize_signature(back), bytes);
  auto load = [](const std::string& b) {
    return code_of([&] { deserialize_signature(reinterpret_cast<const uint8_t*>(b.data()), b.size()); });
  };
  std::string flipped = bytes;
  flipped[40] ^= 0x10;
  EXPECT_EQ(load(flipped), ErrorCode::kCorruptData);
  EXPECT_EQ(load(bytes.substr(0, bytes.size() - 9)), ErrorCode::kTruncated);
  EXPECT_EQ(load(bytes + "x"), ErrorCode::kMalformed);
  // A bin count of 0 and a histogram that does not sum to 1, each with a valid checksum.
  Signature bad = s;
  bad.as<D2Signature>().histogram[0] += 0.25;
  EXPECT_EQ(load(serialize_signature(bad)), ErrorCode::kMalformed);
  std::string zero_bins = bytes.substr(0, 24);
  zero_bins[12] = zero_bins[13] = 0;
  EXPECT_EQ(load(zero_bins + std::string(4, '\0')), ErrorCode::kMalformed);
}

TEST(D2Distribution, rejects_bad_input_and_mixed_kinds) {
  SurfaceMesh empty;
  EXPECT_EQ(code_of([&] { d2_histogram(empty); }), ErrorCode::kEmptyMesh);
  // Three collinear points: a face without area.
  const SurfaceMesh flat = SurfaceMesh::from_triangles({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)}, {{0, 1, 2}});
  EXPECT_EQ(code_of([&] { d2_histogram(flat); }), ErrorCode::kEmptyMesh);
  const SurfaceMesh sphere = make_mesh(icosphere(2));
  D2Options o;
  o.bins = 0;
  EXPECT_EQ(code_of([&] { d2_histogram(sphere, o); }), ErrorCode::kInvalidArgument);
  o = {};
  o.sample_pairs = 0;
  EXPECT_EQ(code_of([&] { d2_histogram(sphere, o); }), ErrorCode::kInvalidArgument);
  o = {};
  o.max_ratio = std::nan("");
  EXPECT_EQ(code_of([&] { d2_histogram(sphere, o); }), ErrorCode::kInvalidArgument);

  const Signature d2(d2_signature(sphere));
  const Signature bdla = describe_mesh(sphere);
  try {
    signature_distance(d2, bdla);
    FAIL() << "mixed kinds compared";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    EXPECT_STREQ(e.what(), "cannot compare a D2 signature with a BDLA signature");
  }
  o = {};
  o.bins = 32;
  EXPECT_EQ(code_of([&] { signature_distance(d2, Signature(d2_signature(sphere, o))); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([&] { signature_match(d2, d2); }), ErrorCode::kInvalidArgument);
}

using testing::CDescribe;
using testing::refusal;

// check_d2_options holds the bounds for C++ callers and for the C ABI's fields (d2_* and
// tm_d2_describe_options): at each bound both take the value just inside and refuse the one just
// outside, with the same message but for the field's name.
TEST(D2Distribution, cpp_and_c_abi_refuse_the_same_options_at_each_bound) {
  struct Case {
    uint32_t pairs;
    uint32_t bins;
    const char* refused;  // the message after the field's prefix, "" when taken
  };
  const char* pairs = "sample_pairs must be in [1, 10000000]";
  const char* bins = "bins must be in [1, 4096]";
  const std::vector<Case> cases = {
      {1, 64, ""},   {kMaxD2Pairs, 64, ""},  {0, 64, pairs},  {kMaxD2Pairs + 1, 64, pairs},
      {1000, 1, ""}, {1000, kMaxD2Bins, ""}, {1000, 0, bins}, {1000, kMaxD2Bins + 1, bins},
  };
  const SurfaceMesh sphere = make_mesh(icosphere(1));
  const CDescribe c;
  for (const Case& k : cases) {
    SCOPED_TRACE(std::to_string(k.pairs) + " pairs, " + std::to_string(k.bins) + " bins");
    const std::string refused = k.refused;
    const auto named = [&](const std::string& prefix) { return refused.empty() ? "" : prefix + refused; };
    D2Options o;
    o.sample_pairs = k.pairs;
    o.bins = k.bins;
    EXPECT_EQ(refusal([&] { check_d2_options(o); }), named("D2: "));
    if (!refused.empty()) {
      EXPECT_EQ(refusal([&] { d2_histogram(sphere, o); }), named("D2: "));
    }

    tm_d2_describe_options l;
    tm_d2_describe_options_init(&l, sizeof l);
    l.sample_pairs = k.pairs;
    l.bins = k.bins;
    tm_describe_options d;
    tm_describe_options_init(&d, sizeof d);
    d.kind = TM_SIGNATURE_D2;
    d.next = &l;
    EXPECT_EQ(c.refusal(d), named("tm_d2_describe_options."));
    d.next = nullptr;
    d.d2_sample_pairs = k.pairs;
    d.d2_bins = k.bins;
    EXPECT_EQ(c.refusal(d), named("d2_"));
  }
  // Only C++ callers can set the histogram's range.
  D2Options o;
  o.max_ratio = 0;
  EXPECT_EQ(refusal([&] { check_d2_options(o, "x."); }), "x.max_ratio must be finite and positive");
}

}  // namespace
}  // namespace topomatch
