// The heat kernel signature kind (Sun et al. 2009): the sphere's heat kernel, which is the same
// at every point, invariance to rigid motion, scale, re-tessellation and bending, determinism
// to the byte, the distance's metric properties, the saved form and bad input.
#include "core/checksum.h"
#include "core/error.h"
#include "geometry/laplace_spectrum.h"
#include "kinds/describe.h"
#include "kinds/signature_distance.h"
#include "kinds/signature_io.h"
#include "mesh/repair.h"
#include "signature/heat_kernel.h"
#include "support/c_creature.h"
#include "support/error_code.h"
#include "support/invariance.h"
#include "support/meshes.h"
#include "support/payload_of.h"
#include "synth/articulated.h"
#include "synth/primitives.h"
#include "topomatch.h"

#include <gtest/gtest.h>
#include "support/missing.h"

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>

namespace topomatch {
namespace {

using testing::heat_of;

using testing::make_mesh;

using testing::code_of;

SurfaceMesh creature_mesh(CreatureClass c, uint64_t seed, double pose = 1.0) {
  CreatureOptions o;
  o.creature = c;
  o.seed = seed;
  o.pose_amplitude = pose;
  o.resolution = 40;
  return repair_mesh(make_creature(o)).mesh;
}

Signature creature_heat(CreatureClass c, uint64_t seed, double pose = 1.0) {
  DescribeOptions d;
  d.kind = SignatureKind::kHeat;
  return describe_mesh(creature_mesh(c, seed, pose), d);
}

// What a library of format version 1 described: the quantiles without the spectrum.
Signature without_spectrum(Signature s) {
  heat_of(s).spectrum.clear();
  return s;
}

// The saved form with a valid checksum after `edit` changed its bytes (what a forger writes).
std::string resealed(std::string bytes, const std::function<void(std::string&)>& edit) {
  bytes.resize(bytes.size() - 4);
  edit(bytes);
  const uint32_t crc = crc32c(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<char>((crc >> (8 * i)) & 0xff));
  return bytes;
}

// The distance as heat_kernel.h defines it, written out.
double by_definition(const Signature& a, const Signature& b, double weight) {
  double l1 = 0, squares = 0;
  for (size_t k = 0; k < heat_of(a).quantiles.size(); ++k)
    l1 += std::abs(heat_of(a).quantiles[k] - heat_of(b).quantiles[k]);
  for (size_t i = 0; i < heat_of(a).spectrum.size(); ++i) {
    const double d = (heat_of(a).spectrum[i] - heat_of(b).spectrum[i]) / static_cast<double>(i + 1);
    squares += d * d;
  }
  return l1 / heat_of(a).quantiles.size() + weight * std::sqrt(squares);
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
  const HeatSignature s = heat_kernel_signature(sphere, o);
  ASSERT_EQ(heat_of(s).quantiles.size(), 70u);
  for (uint32_t ti = 0; ti < 7; ++ti) {
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (uint32_t q = 0; q < 10; ++q) {
      lo = std::min(lo, heat_of(s).quantiles[ti * 10 + q]);
      hi = std::max(hi, heat_of(s).quantiles[ti * 10 + q]);
    }
    const double t = heat_of(s).times[ti];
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
  const SurfaceMesh mesh = creature_mesh(CreatureClass::kQuadruped, 2);
  const Signature a = creature_heat(CreatureClass::kQuadruped, 2);
  const Signature b = creature_heat(CreatureClass::kQuadruped, 2);
  const std::string bytes = serialize_signature(a);
  EXPECT_EQ(bytes, serialize_signature(b));
  EXPECT_EQ(bytes.size(), 24u + 4 + 7 * 8 + 70 * 4 + 20 * 8 + 4);
  EXPECT_EQ(bytes[4], 3) << "a heat signature with its spectrum is format version 3";
  // The spectrum is lambda_1 .. lambda_20 of the unit-area mesh, exactly as laplace_spectrum gives them
  // at the heat kind's tolerance.
  LaplaceSpectrumOptions so;
  so.tolerance = kHeatSpectrumTolerance;
  const LaplaceSpectrum spectrum = laplace_spectrum(mesh, so);
  ASSERT_EQ(heat_of(a).spectrum.size(), 20u);
  for (size_t i = 0; i < 20; ++i) EXPECT_EQ(heat_of(a).spectrum[i], spectrum.values[i + 1]) << i;
  const Signature back = deserialize_signature(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  EXPECT_EQ(back.kind(), SignatureKind::kHeat);
  EXPECT_EQ(heat_of(back).times, heat_of(a).times);
  EXPECT_EQ(heat_of(back).quantiles, heat_of(a).quantiles);
  EXPECT_EQ(heat_of(back).spectrum, heat_of(a).spectrum);
  EXPECT_EQ(serialize_signature(back), bytes);
  EXPECT_EQ(signature_distance(a, back), 0.0);
  // Without a spectrum (what format version 1 held), version 1 is written and reads back as it was.
  const Signature old = without_spectrum(a);
  const std::string v1 = serialize_signature(old);
  EXPECT_EQ(v1.size(), 24u + 7 * 8 + 70 * 4 + 4);
  EXPECT_EQ(v1[4], 1);
  const Signature old_back = deserialize_signature(reinterpret_cast<const uint8_t*>(v1.data()), v1.size());
  EXPECT_EQ(heat_of(old_back).quantiles, heat_of(a).quantiles);
  EXPECT_TRUE(heat_of(old_back).spectrum.empty());
  EXPECT_EQ(serialize_signature(old_back), v1);
  // Two old descriptors compare by their quantiles; an old one against a new one is refused
  // rather than compared on another scale.
  const Signature c = creature_heat(CreatureClass::kQuadruped, 3);
  EXPECT_EQ(signature_distance(old, without_spectrum(c)), by_definition(old, without_spectrum(c), 0.0));
  EXPECT_EQ(code_of([&] { signature_distance(old, c); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([&] { signature_distance(c, old); }), ErrorCode::kInvalidArgument);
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
  std::swap(heat_of(bad).times[0], heat_of(bad).times[1]);
  EXPECT_EQ(load(serialize_signature(bad)), ErrorCode::kMalformed);
  bad = s;
  heat_of(bad).times[0] = -1;
  EXPECT_EQ(load(serialize_signature(bad)), ErrorCode::kMalformed);
  bad = s;
  heat_of(bad).quantiles[5] = NAN;
  EXPECT_EQ(load(serialize_signature(bad)), ErrorCode::kMalformed);
  for (const size_t field : {size_t{12}, size_t{16}}) {
    std::string zero = bytes.substr(0, 24);
    std::memset(&zero[field], 0, 4);
    EXPECT_EQ(load(zero + std::string(4, '\0')), ErrorCode::kMalformed) << "byte " << field;
  }
  bad = s;
  heat_of(bad).quantiles.pop_back();  // not a whole number of quantiles per time
  EXPECT_EQ(code_of([&] { serialize_signature(bad); }), ErrorCode::kInvalidArgument);
  // The spectrum: descending, negative or non-finite eigenvalues are not written ...
  for (const double x : {-1.0, 1e300 * 1e300, static_cast<double>(NAN), heat_of(s).spectrum[2] * 2}) {
    bad = s;
    heat_of(bad).spectrum[1] = x;
    EXPECT_EQ(code_of([&] { serialize_signature(bad); }), ErrorCode::kInvalidArgument) << x;
  }
  bad = s;
  heat_of(bad).spectrum.assign(kMaxHeatSpectrum + 1, 1.0);
  EXPECT_EQ(code_of([&] { serialize_signature(bad); }), ErrorCode::kInvalidArgument);
  // ... nor read: the count at byte 24 (0, above the limit, more than the bytes hold) and the
  // values, each behind a valid checksum.
  const size_t values_at = 24 + 4 + 7 * 8 + 70 * 4;
  ASSERT_EQ(bytes.size(), values_at + 20 * 8 + 4);
  const auto put_u32 = [](std::string& b, size_t at, uint32_t v) {
    for (int i = 0; i < 4; ++i) b[at + i] = static_cast<char>((v >> (8 * i)) & 0xff);
  };
  const auto put_f64 = [](std::string& b, size_t at, double v) { std::memcpy(&b[at], &v, 8); };
  EXPECT_EQ(load(resealed(bytes, [&](std::string& b) { put_u32(b, 24, 0); })), ErrorCode::kMalformed);
  EXPECT_EQ(load(resealed(bytes, [&](std::string& b) { put_u32(b, 24, kMaxHeatSpectrum + 1); })),
            ErrorCode::kMalformed);
  EXPECT_EQ(load(resealed(bytes, [&](std::string& b) { put_u32(b, 24, 21); })), ErrorCode::kTruncated);
  EXPECT_EQ(load(resealed(bytes, [&](std::string& b) { put_u32(b, 24, 19); })),
            ErrorCode::kMalformed);  // 8 bytes left over
  EXPECT_EQ(load(resealed(bytes, [&](std::string& b) { put_f64(b, values_at + 8, -0.5); })), ErrorCode::kMalformed);
  EXPECT_EQ(load(resealed(bytes, [&](std::string& b) { put_f64(b, values_at, 1e9); })),
            ErrorCode::kMalformed);  // descending
  EXPECT_EQ(load(resealed(bytes, [&](std::string& b) { put_f64(b, values_at + 19 * 8, NAN); })), ErrorCode::kMalformed);
  EXPECT_EQ(load(resealed(bytes, [&](std::string& b) { put_f64(b, values_at + 19 * 8, 1e300 * 1e300); })),
            ErrorCode::kMalformed);
  // A version 1 header over a version 3 body, and the other way round: the sizes do not match.
  EXPECT_EQ(load(resealed(bytes, [](std::string& b) { b[4] = 1; })), ErrorCode::kMalformed);
  const std::string v1 = serialize_signature(without_spectrum(s));
  EXPECT_NE(load(resealed(v1, [](std::string& b) { b[4] = 3; })), static_cast<ErrorCode>(0));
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
      EXPECT_NEAR(d, by_definition(s[i], s[j], 0.008), 1e-12);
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
  // Each term alone is a metric too, and a weight scales the spectrum's.
  DistanceOptions quantiles_only, heavier;
  quantiles_only.heat.spectrum_weight = 0;
  heavier.heat.spectrum_weight = 0.1;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) {
      EXPECT_NEAR(signature_distance(s[i], s[j], quantiles_only), by_definition(s[i], s[j], 0), 1e-12);
      EXPECT_NEAR(signature_distance(s[i], s[j], heavier), by_definition(s[i], s[j], 0.1), 1e-12);
    }
}

TEST(HeatKernel, real_meshes_moved_scaled_and_retessellated_stay_closer_than_other_classes) {
  DescribeOptions d;
  d.kind = SignatureKind::kHeat;
  const auto cases = testing::invariance_cases(d);
  if (cases.empty()) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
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
  EXPECT_EQ(run([](HeatKernelOptions& o) { o.spectrum = o.eigenpairs; }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(run([](HeatKernelOptions& o) { o.spectrum = 0; }), static_cast<ErrorCode>(0));
  EXPECT_TRUE(heat_kernel_signature(sphere,
                                    [] {
                                      HeatKernelOptions o;
                                      o.spectrum = 0;
                                      return o;
                                    }())
                  .spectrum.empty());
  for (const double w : {-1e-3, static_cast<double>(NAN), 1e300 * 1e300}) {
    HeatDistanceOptions o;
    o.spectrum_weight = w;
    EXPECT_EQ(code_of([&] { check_heat_distance_options(o); }), ErrorCode::kInvalidArgument) << w;
    DistanceOptions d;
    d.heat = o;
    EXPECT_EQ(code_of([&] { check_distance_options(d); }), ErrorCode::kInvalidArgument) << w;
  }
  // A tetrahedron has 4 eigenpairs, fewer than asked: still a descriptor, its largest eigenvalue
  // repeated to fill the spectrum.
  const Signature tet(heat_kernel_signature(make_mesh(tetrahedron())));
  EXPECT_EQ(heat_of(tet).quantiles.size(), 70u);
  for (double x : heat_of(tet).quantiles) EXPECT_TRUE(std::isfinite(x));
  ASSERT_EQ(heat_of(tet).spectrum.size(), 20u);
  EXPECT_GT(heat_of(tet).spectrum[0], 0.0);
  for (size_t i = 3; i < 20; ++i) EXPECT_EQ(heat_of(tet).spectrum[i], heat_of(tet).spectrum[2]) << i;
  EXPECT_GT(signature_distance(tet, Signature(heat_kernel_signature(sphere))), 0.0);
  // Spectra of different sizes cannot be compared.
  HeatKernelOptions fewer;
  fewer.spectrum = 10;
  EXPECT_EQ(code_of([&] {
              signature_distance(Signature(heat_kernel_signature(sphere)),
                                 Signature(heat_kernel_signature(sphere, fewer)));
            }),
            ErrorCode::kInvalidArgument);
  // Different times cannot be compared.
  HeatKernelOptions other;
  other.max_time = 1.0;
  EXPECT_EQ(code_of([&] {
              signature_distance(Signature(heat_kernel_signature(sphere)),
                                 Signature(heat_kernel_signature(sphere, other)));
            }),
            ErrorCode::kInvalidArgument);
}

TEST(HeatKernel, spectrum_weight_through_the_c_abi) {
  tm_context* ctx = nullptr;
  ASSERT_EQ(tm_context_create(nullptr, &ctx), TM_OK);
  std::vector<tm_signature*> sig;
  std::vector<Signature> cpp;
  for (uint64_t seed : {1, 2}) {
    tm_creature_options co = testing::c_creature_options(TM_CREATURE_BIPED);
    co.seed = seed;
    tm_mesh* mesh = nullptr;
    ASSERT_EQ(tm_mesh_create_creature(ctx, &co, nullptr, &mesh), TM_OK) << tm_context_last_error(ctx);
    tm_describe_options o;
    ASSERT_EQ(tm_describe_options_init(&o, sizeof o), TM_OK);
    o.kind = TM_SIGNATURE_HEAT;
    tm_signature* s = nullptr;
    ASSERT_EQ(tm_signature_compute(ctx, mesh, &o, &s), TM_OK) << tm_context_last_error(ctx);
    sig.push_back(s);
    size_t size = 0;
    ASSERT_EQ(tm_signature_serialize(ctx, s, nullptr, 0, &size), TM_OK);
    std::string bytes(size, '\0');
    ASSERT_EQ(tm_signature_serialize(ctx, s, &bytes[0], size, &size), TM_OK);
    cpp.push_back(deserialize_signature(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
    tm_mesh_destroy(mesh);
  }
  tm_distance_options d;
  ASSERT_EQ(tm_distance_options_init(&d, sizeof d), TM_OK);
  EXPECT_EQ(d.heat_spectrum_weight, 0.008);
  double with = -1, without = -1, older = -1;
  ASSERT_EQ(tm_signature_distance(ctx, sig[0], sig[1], &d, &with), TM_OK) << tm_context_last_error(ctx);
  EXPECT_NEAR(with, by_definition(cpp[0], cpp[1], 0.008), 1e-12);
  d.heat_spectrum_weight = 0;
  ASSERT_EQ(tm_signature_distance(ctx, sig[0], sig[1], &d, &without), TM_OK);
  EXPECT_NEAR(without, by_definition(cpp[0], cpp[1], 0), 1e-12);
  EXPECT_GT(with, without);
  // The struct before heat_spectrum_weight gets the default weight.
  tm_distance_options v3;
  std::memset(&v3, 0xff, sizeof v3);
  ASSERT_EQ(tm_distance_options_init(&v3, offsetof(tm_distance_options, heat_spectrum_weight)), TM_OK);
  ASSERT_EQ(tm_signature_distance(ctx, sig[0], sig[1], &v3, &older), TM_OK) << tm_context_last_error(ctx);
  EXPECT_EQ(older, with);
  d.heat_spectrum_weight = -0.5;
  EXPECT_EQ(tm_signature_distance(ctx, sig[0], sig[1], &d, &older), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tm_context_last_error(ctx)).find("spectrum_weight"), std::string::npos);
  for (tm_signature* s : sig) tm_signature_destroy(s);
  tm_context_destroy(ctx);
}

TEST(HeatKernel, describe_options_through_the_c_abi) {
  tm_context* ctx = nullptr;
  ASSERT_EQ(tm_context_create(nullptr, &ctx), TM_OK);
  tm_mesh* mesh = nullptr;
  const tm_creature_options co = testing::c_creature_options(TM_CREATURE_HAND);
  ASSERT_EQ(tm_mesh_create_creature(ctx, &co, nullptr, &mesh), TM_OK) << tm_context_last_error(ctx);
  const auto saved = [&](const tm_describe_options& o, tm_status* status) {
    tm_signature* s = nullptr;
    *status = tm_signature_compute(ctx, mesh, &o, &s);
    if (*status != TM_OK) return std::string();
    size_t size = 0;
    tm_signature_serialize(ctx, s, nullptr, 0, &size);
    std::string bytes(size, '\0');
    tm_signature_serialize(ctx, s, &bytes[0], size, &size);
    tm_signature_destroy(s);
    return bytes;
  };
  tm_describe_options o;
  ASSERT_EQ(tm_describe_options_init(&o, sizeof o), TM_OK);
  EXPECT_EQ(o.heat_eigenpairs, 60u);
  EXPECT_EQ(o.heat_spectrum, 20u);
  o.kind = TM_SIGNATURE_HEAT;
  tm_status st = TM_OK;
  const std::string current = saved(o, &st);
  ASSERT_EQ(st, TM_OK) << tm_context_last_error(ctx);
  EXPECT_EQ(current[4], 3);
  // The struct before the heat fields gets their defaults: the same signature to the byte.
  tm_describe_options older;
  std::memset(&older, 0, sizeof older);
  ASSERT_EQ(tm_describe_options_init(&older, offsetof(tm_describe_options, heat_eigenpairs)), TM_OK);
  older.kind = TM_SIGNATURE_HEAT;
  EXPECT_EQ(saved(older, &st), current);
  // No spectrum: the format version 1 descriptor, the same quantiles.
  o.heat_spectrum = 0;
  const std::string v1 = saved(o, &st);
  ASSERT_EQ(st, TM_OK);
  EXPECT_EQ(v1[4], 1);
  EXPECT_EQ(v1.size(), current.size() - 4 - 20 * 8);
  EXPECT_EQ(v1.substr(24, 7 * 8 + 70 * 4), current.substr(28, 7 * 8 + 70 * 4));
  // Out of range: refused with the field's name.
  o.heat_spectrum = 60;
  saved(o, &st);
  EXPECT_EQ(st, TM_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tm_context_last_error(ctx)).find("heat_spectrum"), std::string::npos);
  o.heat_spectrum = 20;
  for (const uint32_t pairs : {0u, 1001u}) {
    o.heat_eigenpairs = pairs;
    saved(o, &st);
    EXPECT_EQ(st, TM_ERROR_INVALID_ARGUMENT) << pairs;
    EXPECT_NE(std::string(tm_context_last_error(ctx)).find("heat_eigenpairs"), std::string::npos);
  }
  tm_mesh_destroy(mesh);
  tm_context_destroy(ctx);
}

}  // namespace
}  // namespace topomatch
