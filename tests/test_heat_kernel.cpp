// The heat kernel signature kind (Sun et al. 2009): the sphere's heat kernel, which is the same
// at every point, invariance to rigid motion, scale, re-tessellation and bending, determinism
// to the byte, the distance's metric properties, the saved form and bad input.
#include "core/error.h"
#include "match/signature_distance.h"
#include "mesh/repair.h"
#include "signature/describe.h"
#include "signature/heat_kernel.h"
#include "signature/signature_io.h"
#include "support/invariance.h"
#include "support/meshes.h"
#include "synth/articulated.h"
#include "synth/primitives.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>

namespace topomatch {
namespace {

using testing::make_mesh;

ErrorCode code_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.code();
  }
  return static_cast<ErrorCode>(0);
}

Signature creature_heat(CreatureClass c, uint64_t seed, double pose = 1.0) {
  CreatureOptions o;
  o.creature = c;
  o.seed = seed;
  o.pose_amplitude = pose;
  o.resolution = 40;
  DescribeOptions d;
  d.kind = SignatureKind::kHeat;
  return describe_mesh(repair_mesh(make_creature(o)).mesh, d);
}

TEST(HeatKernel, times_are_log_spaced_between_the_bounds) {
  const std::vector<double> t = heat_kernel_times(HeatKernelOptions{});
  ASSERT_EQ(t.size(), 7u);
  EXPECT_NEAR(t.front(), std::pow(10.0, -2.2), 1e-15);
  EXPECT_NEAR(t.back(), std::pow(10.0, 0.2), 1e-14);
  for (size_t i = 1; i < t.size(); ++i) EXPECT_NEAR(t[i] / t[i - 1], std::pow(10.0, 0.4), 1e-12);
}

TEST(HeatKernel, sphere_descriptor_is_flat_and_follows_the_spectrum) {
  // Every point of a round sphere is alike, so all quantiles at a time are equal (up to the
  // icosphere's own unevenness), and on the unit-area sphere the mean of HKS over the surface is
  // the heat trace sum_i exp(-lambda_i t) with lambda = l (l + 1) 4 pi, multiplicity 2 l + 1.
  const SurfaceMesh sphere = make_mesh(icosphere(5, 1.7));
  HeatKernelOptions o;
  o.eigenpairs = 100;  // l = 0..8 is 81 pairs; 100 reaches into l = 9 (up to 100: 19 of its 19)
  const Signature s = heat_kernel_signature(sphere, o);
  ASSERT_EQ(s.heat.size(), 70u);
  for (uint32_t ti = 0; ti < 7; ++ti) {
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (uint32_t q = 0; q < 10; ++q) {
      lo = std::min(lo, s.heat[ti * 10 + q]);
      hi = std::max(hi, s.heat[ti * 10 + q]);
    }
    const double t = s.heat_times[ti];
    double trace = 0;
    for (int l = 0, pairs = 0; pairs < 100; ++l)
      for (int m = 0; m < 2 * l + 1 && pairs < 100; ++m, ++pairs) trace += std::exp(-l * (l + 1) * 4 * M_PI * t);
    std::printf("  t %.4f: log HKS in [%.4f, %.4f], log heat trace %.4f\n", t, lo, hi, std::log(trace));
    EXPECT_LT(hi - lo, 0.02) << "t = " << t;
    // Measured within 0.003: the icosphere's eigenvalues are within about 1% of the continuous
    // ones at l <= 8, and the constant mode (log 1 = 0) dominates at the large times.
    EXPECT_NEAR(0.5 * (lo + hi), std::log(trace), 0.01) << "t = " << t;
  }
}

TEST(HeatKernel, is_deterministic_to_the_byte_and_saved_form_round_trips) {
  const Signature a = creature_heat(CreatureClass::kQuadruped, 2);
  const Signature b = creature_heat(CreatureClass::kQuadruped, 2);
  const std::string bytes = serialize_signature(a);
  EXPECT_EQ(bytes, serialize_signature(b));
  EXPECT_EQ(bytes.size(), 24u + 7 * 8 + 70 * 4 + 4);
  const Signature back = deserialize_signature(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  EXPECT_EQ(back.kind, SignatureKind::kHeat);
  EXPECT_EQ(back.heat_times, a.heat_times);
  EXPECT_EQ(back.heat, a.heat);
  EXPECT_EQ(serialize_signature(back), bytes);
  EXPECT_EQ(signature_distance(a, back), 0.0);
}

TEST(HeatKernel, saved_form_rejects_corruption) {
  const Signature s = creature_heat(CreatureClass::kHand, 3);
  const std::string bytes = serialize_signature(s);
  auto load = [](const std::string& b) {
    return code_of([&] { deserialize_signature(reinterpret_cast<const uint8_t*>(b.data()), b.size()); });
  };
  std::string flipped = bytes;
  flipped[100] ^= 0x10;
  EXPECT_EQ(load(flipped), ErrorCode::kCorruptData);
  EXPECT_EQ(load(bytes.substr(0, bytes.size() - 9)), ErrorCode::kTruncated);
  EXPECT_EQ(load(bytes + "x"), ErrorCode::kMalformed);
  // Each with a valid checksum: times out of order, a non-finite value, zero counts.
  Signature bad = s;
  std::swap(bad.heat_times[0], bad.heat_times[1]);
  EXPECT_EQ(load(serialize_signature(bad)), ErrorCode::kMalformed);
  bad = s;
  bad.heat_times[0] = -1;
  EXPECT_EQ(load(serialize_signature(bad)), ErrorCode::kMalformed);
  bad = s;
  bad.heat[5] = NAN;
  EXPECT_EQ(load(serialize_signature(bad)), ErrorCode::kMalformed);
  for (const size_t field : {size_t{12}, size_t{16}}) {
    std::string zero = bytes.substr(0, 24);
    std::memset(&zero[field], 0, 4);
    EXPECT_EQ(load(zero + std::string(4, '\0')), ErrorCode::kMalformed) << "byte " << field;
  }
  bad = s;
  bad.heat.pop_back();  // not a whole number of quantiles per time
  EXPECT_EQ(code_of([&] { serialize_signature(bad); }), ErrorCode::kInvalidArgument);
}

TEST(HeatKernel, distance_is_a_metric_and_bending_moves_it_less_than_another_class) {
  std::vector<Signature> s;
  std::vector<int> cls;
  for (int c = 0; c < kCreatureClassCount; ++c)
    for (uint64_t seed = 1; seed <= 2; ++seed) {
      s.push_back(creature_heat(static_cast<CreatureClass>(c), seed));
      cls.push_back(c);
    }
  const size_t n = s.size();
  double same = 0, other = HUGE_VAL;
  for (size_t i = 0; i < n; ++i) {
    EXPECT_EQ(signature_distance(s[i], s[i]), 0.0);
    for (size_t j = 0; j < n; ++j) {
      const double d = signature_distance(s[i], s[j]);
      EXPECT_EQ(d, signature_distance(s[j], s[i]));
      double l1 = 0;
      for (size_t k = 0; k < s[i].heat.size(); ++k) l1 += std::abs(s[i].heat[k] - s[j].heat[k]);
      EXPECT_NEAR(d, l1 / s[i].heat.size(), 1e-12);
      if (i != j) {
        EXPECT_GT(d, 0.0);
      }
      if (i != j && cls[i] == cls[j]) same = std::max(same, d);
      if (cls[i] != cls[j]) other = std::min(other, d);
      for (size_t k = 0; k < n; ++k)
        EXPECT_LE(d, signature_distance(s[i], s[k]) + signature_distance(s[k], s[j]) + 1e-12);
    }
  }
  // The two seeds of a class differ in pose (and slightly in proportions): an isometry-invariant
  // descriptor keeps every such pair closer than any two creatures of different classes.
  std::printf("  largest same-class distance %.4f, smallest other-class %.4f\n", same, other);
  EXPECT_LT(same, other);
  EXPECT_EQ(code_of([&] { signature_match(s[0], s[1]); }), ErrorCode::kInvalidArgument);
}

TEST(HeatKernel, real_meshes_moved_scaled_and_retessellated_stay_closer_than_other_classes) {
  DescribeOptions d;
  d.kind = SignatureKind::kHeat;
  const auto cases = testing::invariance_cases(d);
  if (cases.empty()) GTEST_SKIP() << "tosca5k not found under $TOPOMATCH_DATA_DIR";
  ASSERT_EQ(cases.size(), testing::invariance_models().size());
  for (const auto& c : cases) {
    std::printf("  %-8s moved+scaled %.5f, subdivided %.4f, nearest other class %.4f\n", c.label.c_str(),
                c.moved_distance, c.subdivided_distance, c.nearest_other);
    // Moved and scaled: the same operator up to rounding (the spectrum is of the unit-area mesh).
    EXPECT_LT(c.moved_distance, 1e-4);
    EXPECT_LT(c.subdivided_distance, 0.25 * c.nearest_other);
  }
}

TEST(HeatKernel, bad_options_and_meshes_give_clear_errors) {
  const SurfaceMesh sphere = make_mesh(icosphere(2, 1.0));
  const auto run = [&](const std::function<void(HeatKernelOptions&)>& change) {
    HeatKernelOptions o;
    change(o);
    return code_of([&] { heat_kernel_signature(sphere, o); });
  };
  EXPECT_EQ(run([](HeatKernelOptions& o) { o.eigenpairs = 0; }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(run([](HeatKernelOptions& o) { o.eigenpairs = kMaxHeatEigenpairs + 1; }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(run([](HeatKernelOptions& o) { o.times = 0; }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(run([](HeatKernelOptions& o) { o.quantiles = 65; }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(run([](HeatKernelOptions& o) { o.min_time = 0; }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(run([](HeatKernelOptions& o) { o.max_time = NAN; }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(run([](HeatKernelOptions& o) { o.max_time = o.min_time / 2; }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(run([](HeatKernelOptions& o) { o.times = 1; }), ErrorCode::kInvalidArgument);  // two bounds, one time
  EXPECT_EQ(run([](HeatKernelOptions& o) {
              o.times = 1;
              o.max_time = o.min_time;
            }),
            static_cast<ErrorCode>(0));
  // A tetrahedron has 4 eigenpairs, fewer than asked: still a descriptor.
  const Signature tet = heat_kernel_signature(make_mesh(tetrahedron()));
  EXPECT_EQ(tet.heat.size(), 70u);
  for (double x : tet.heat) EXPECT_TRUE(std::isfinite(x));
  // Different times cannot be compared.
  HeatKernelOptions other;
  other.max_time = 1.0;
  EXPECT_EQ(code_of([&] { signature_distance(heat_kernel_signature(sphere), heat_kernel_signature(sphere, other)); }),
            ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace topomatch
