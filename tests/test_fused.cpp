// The fused kind: a mesh's BDLA features, topological strings and heat kernel descriptor in one
// signature, compared by (EMD + w x string distance) x heat distance ^ b. Each part must equal its
// own kind's signature, the distance must be exactly that, files of format version 1 (no heat
// part) must still load and compare among themselves, the saved form must reject every corruption
// (also a part of the wrong kind and a fused part nested in a fused signature), and an index of
// another kind must refuse it (a fused index is served by filter-and-refine: test_refine_index.cpp).
#include "core/checksum.h"
#include "core/error.h"
#include "index/signature_index.h"
#include "kinds/describe.h"
#include "kinds/fused_kind.h"
#include "kinds/signature_distance.h"
#include "kinds/signature_io.h"
#include "match/string_distance.h"
#include "mesh/repair.h"
#include "signature/heat_kernel.h"
#include "support/c_creature.h"
#include "support/error_code.h"
#include "support/invariance.h"
#include "synth/articulated.h"
#include "topomatch.h"

#include "support/missing.h"
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace topomatch {
namespace {

constexpr ErrorCode kNoError = static_cast<ErrorCode>(0);

using testing::code_of;

DescribeOptions of_kind(SignatureKind kind) {
  DescribeOptions d;
  d.kind = kind;
  return d;
}

SurfaceMesh creature(CreatureClass c, uint64_t seed) {
  CreatureOptions o;
  o.creature = c;
  o.seed = seed;
  o.resolution = 40;
  return repair_mesh(make_creature(o)).mesh;
}

Signature part(const Signature& fused, SignatureKind kind) {
  const FusedSignature& f = fused.as<FusedSignature>();
  return kind == SignatureKind::kBdla ? f.bdla : kind == SignatureKind::kStrings ? f.strings : f.heat;
}

// What a library of format version 2 described: the heat part (of a fused or a heat signature)
// without its spectrum.
Signature without_spectrum(Signature s) {
  FusedSignature* fused = s.find<FusedSignature>();
  (fused ? fused->heat : s).as<HeatSignature>().spectrum.clear();
  return s;
}

// What a library before format version 2 described: the fused signature without its heat part.
Signature without_heat(Signature s) {
  s.as<FusedSignature>().heat = Signature(HeatSignature{});
  return s;
}

void put_u32(std::string& bytes, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) bytes[at + i] = static_cast<char>((v >> (8 * i)) & 0xff);
}

// A fused file from arbitrary part blobs under a given format version, with a valid outer
// checksum (what a forger writes); version 3 with three parts is what the library writes.
std::string forge(const std::vector<std::string>& parts, uint16_t version = 3) {
  std::string out = serialize_signature(Signature(D2Signature{{1.0}}));
  out.resize(kSignatureHeaderBytes);
  put_u32(out, 8, static_cast<uint32_t>(SignatureKind::kFused));
  put_u32(out, 12, 0);
  out[4] = static_cast<char>(version & 0xff);
  out[5] = static_cast<char>(version >> 8);
  put_u32(out, 16, static_cast<uint32_t>(parts.size()));
  for (const std::string& p : parts) {
    std::string len(4, '\0');
    put_u32(len, 0, static_cast<uint32_t>(p.size()));
    out += len + p;
  }
  std::string crc(4, '\0');
  put_u32(crc, 0, crc32c(reinterpret_cast<const uint8_t*>(out.data()), out.size()));
  return out + crc;
}

ErrorCode load_code(const std::string& bytes) {
  return code_of([&] { deserialize_signature(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()); });
}

TEST(Fused, parts_equal_the_bdla_strings_and_heat_signatures) {
  for (const CreatureClass c : {CreatureClass::kQuadruped, CreatureClass::kBiped, CreatureClass::kHand}) {
    const SurfaceMesh m = creature(c, 3);
    BdlaResult fused_regions, bdla_regions;
    const Signature fused = describe_mesh(m, of_kind(SignatureKind::kFused), &fused_regions);
    const Signature bdla = describe_mesh(m, of_kind(SignatureKind::kBdla), &bdla_regions);
    const Signature strings = describe_mesh(m, of_kind(SignatureKind::kStrings));
    const Signature heat = describe_mesh(m, of_kind(SignatureKind::kHeat));
    ASSERT_EQ(fused.kind(), SignatureKind::kFused);
    const FusedSignature& parts = fused.as<FusedSignature>();
    ASSERT_FALSE(parts.bdla_part().features.empty());
    ASSERT_FALSE(parts.strings_part().strings.empty());
    ASSERT_FALSE(parts.heat_part().quantiles.empty());
    ASSERT_EQ(parts.heat_part().spectrum.size(), 20u);
    EXPECT_EQ(serialize_signature(part(fused, SignatureKind::kBdla)), serialize_signature(bdla));
    EXPECT_EQ(serialize_signature(part(fused, SignatureKind::kStrings)), serialize_signature(strings));
    EXPECT_EQ(serialize_signature(part(fused, SignatureKind::kHeat)), serialize_signature(heat));
    EXPECT_EQ(fused_regions.region_of_vertex, bdla_regions.region_of_vertex);
    // Deterministic to the byte, as every kind.
    EXPECT_EQ(serialize_signature(fused), serialize_signature(describe_mesh(m, of_kind(SignatureKind::kFused))));
  }
}

TEST(Fused, distance_is_the_emd_plus_the_weighted_string_distance_times_the_heat_factor) {
  std::vector<Signature> s;
  for (const CreatureClass c : {CreatureClass::kQuadruped, CreatureClass::kBiped, CreatureClass::kOctopus})
    for (uint64_t seed : {1, 2}) s.push_back(describe_mesh(creature(c, seed), of_kind(SignatureKind::kFused)));
  DistanceOptions only_bdla;
  only_bdla.fused.strings_weight = 0;
  only_bdla.fused.heat_exponent = 0;
  DistanceOptions heavier;
  heavier.fused.strings_weight = 1.5;
  heavier.fused.heat_exponent = 1.0;
  heavier.strings.alpha = 0.5;
  for (size_t i = 0; i < s.size(); ++i) {
    EXPECT_EQ(signature_distance(s[i], s[i]), 0.0);
    for (size_t j = 0; j < s.size(); ++j) {
      const Signature bi = part(s[i], SignatureKind::kBdla), bj = part(s[j], SignatureKind::kBdla);
      const Signature si = part(s[i], SignatureKind::kStrings), sj = part(s[j], SignatureKind::kStrings);
      const Signature hi = part(s[i], SignatureKind::kHeat), hj = part(s[j], SignatureKind::kHeat);
      const double d = signature_distance(s[i], s[j]);
      const double sum = signature_distance(bi, bj) + 0.4 * signature_distance(si, sj);
      EXPECT_EQ(d, sum * std::sqrt(signature_distance(hi, hj))) << i << " " << j;
      EXPECT_EQ(signature_distance(s[i], s[j], only_bdla), signature_distance(bi, bj));
      StringDistanceOptions alpha;
      alpha.alpha = 0.5;
      EXPECT_EQ(signature_distance(s[i], s[j], heavier),
                (signature_distance(bi, bj) +
                 1.5 * string_distance(si.as<StringsSignature>(), sj.as<StringsSignature>(), alpha)) *
                    signature_distance(hi, hj));
      // Two signatures of format version 1 (no heat part) compare as before it: the plain sum;
      // two of version 2 (no spectrum) with the quantiles' distance alone.
      EXPECT_EQ(signature_distance(without_heat(s[i]), without_heat(s[j])), sum);
      EXPECT_EQ(signature_distance(without_spectrum(s[i]), without_spectrum(s[j])),
                sum * std::sqrt(signature_distance(without_spectrum(hi), without_spectrum(hj))));
      DistanceOptions no_spectrum;
      no_spectrum.heat.spectrum_weight = 0;
      EXPECT_EQ(signature_distance(s[i], s[j], no_spectrum),
                signature_distance(without_spectrum(s[i]), without_spectrum(s[j])));
      EXPECT_NEAR(d, signature_distance(s[j], s[i]), 1e-12) << "symmetric up to the EMD's rounding";
      if (i != j) {
        EXPECT_GT(d, 0.0);
      }
      // The correspondence is the EMD's; its distance the fused one.
      const SignatureMatch match = signature_match(s[i], s[j]);
      EXPECT_EQ(match.distance, d);
      double emd = 0, mass = 0;
      for (size_t k = 0; k < match.flow.size(); ++k)
        emd += match.flow[k].mass * match.cost[k], mass += match.flow[k].mass;
      EXPECT_NEAR(emd, signature_distance(bi, bj), 1e-12);
      EXPECT_NEAR(mass, 1.0, 1e-9);
    }
  }
  DistanceOptions bad;
  bad.fused.strings_weight = -0.1;
  EXPECT_EQ(code_of([&] { signature_distance(s[0], s[1], bad); }), ErrorCode::kInvalidArgument);
  bad.fused.strings_weight = std::numeric_limits<double>::infinity();
  EXPECT_EQ(code_of([&] { signature_match(s[0], s[1], bad); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([&] { check_distance_options(bad); }), ErrorCode::kInvalidArgument);
  bad = DistanceOptions{};
  bad.fused.heat_exponent = -0.5;
  EXPECT_EQ(code_of([&] { signature_distance(s[0], s[1], bad); }), ErrorCode::kInvalidArgument);
  bad.fused.heat_exponent = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(code_of([&] { check_distance_options(bad); }), ErrorCode::kInvalidArgument);
  // A signature with a heat part against an older one without: refused, not compared on a
  // different scale.
  EXPECT_EQ(code_of([&] { signature_distance(s[0], without_heat(s[1])); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([&] { signature_match(without_heat(s[0]), s[1]); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([&] { signature_distance(without_spectrum(s[0]), s[1]); }), ErrorCode::kInvalidArgument);
  bad = DistanceOptions{};
  bad.heat.spectrum_weight = -1;
  EXPECT_EQ(code_of([&] { signature_distance(s[0], s[1], bad); }), ErrorCode::kInvalidArgument);
  // A fused signature is compared with fused signatures only.
  EXPECT_EQ(code_of([&] { signature_distance(s[0], part(s[1], SignatureKind::kBdla)); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([&] { signature_distance(part(s[1], SignatureKind::kStrings), s[0]); }),
            ErrorCode::kInvalidArgument);
}

TEST(Fused, saved_form_round_trips_and_rejects_corruption) {
  const Signature s = describe_mesh(creature(CreatureClass::kHand, 1), of_kind(SignatureKind::kFused));
  const std::string bytes = serialize_signature(s);
  const std::string bdla = serialize_signature(part(s, SignatureKind::kBdla));
  const std::string strings = serialize_signature(part(s, SignatureKind::kStrings));
  const std::string heat = serialize_signature(part(s, SignatureKind::kHeat));
  EXPECT_EQ(bytes.size(), kSignatureHeaderBytes + 4 + bdla.size() + 4 + strings.size() + 4 + heat.size() + 4);
  EXPECT_EQ(bytes[4], 3) << "a fused signature with a heat part and its spectrum is format version 3";
  const Signature back = deserialize_signature(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  EXPECT_EQ(back.kind(), SignatureKind::kFused);
  EXPECT_EQ(serialize_signature(back), bytes);
  EXPECT_EQ(signature_distance(back, s), 0.0);
  // The forger's helper writes exactly what the library writes.
  ASSERT_EQ(forge({bdla, strings, heat}), bytes);
  // A file of format version 1 (two parts) still loads, and is written back as it was.
  const std::string v1 = forge({bdla, strings}, 1);
  ASSERT_EQ(serialize_signature(without_heat(s)), v1);
  const Signature old = deserialize_signature(reinterpret_cast<const uint8_t*>(v1.data()), v1.size());
  EXPECT_TRUE(old.as<FusedSignature>().heat_part().quantiles.empty());
  EXPECT_EQ(serialize_signature(part(old, SignatureKind::kStrings)), strings);
  // So does one of version 2 (a heat part of version 1, without the spectrum).
  const std::string heat_v1 = serialize_signature(part(without_spectrum(s), SignatureKind::kHeat));
  ASSERT_EQ(heat_v1[4], 1);
  const std::string v2 = forge({bdla, strings, heat_v1}, 2);
  ASSERT_EQ(serialize_signature(without_spectrum(s)), v2);
  const Signature older = deserialize_signature(reinterpret_cast<const uint8_t*>(v2.data()), v2.size());
  EXPECT_EQ(older.as<FusedSignature>().heat_part().quantiles, s.as<FusedSignature>().heat_part().quantiles);
  EXPECT_TRUE(older.as<FusedSignature>().heat_part().spectrum.empty());
  EXPECT_EQ(serialize_signature(older), v2);
  // The outer version names the heat part's: a version 2 file with a spectrum, or a version 3
  // one without, would not save back to itself.
  EXPECT_EQ(load_code(forge({bdla, strings, heat}, 2)), ErrorCode::kMalformed);
  EXPECT_EQ(load_code(forge({bdla, strings, heat_v1}, 3)), ErrorCode::kMalformed);
  // A version the library does not know is refused as such.
  EXPECT_EQ(load_code(forge({bdla, strings, heat}, 4)), ErrorCode::kVersionMismatch);
  // Every flipped byte and every truncation is refused.
  for (size_t i = 0; i < bytes.size(); ++i) {
    std::string flipped = bytes;
    flipped[i] ^= 0x20;
    EXPECT_NE(load_code(flipped), kNoError) << "byte " << i;
  }
  for (size_t n = 0; n < bytes.size(); ++n) EXPECT_NE(load_code(bytes.substr(0, n)), kNoError) << "length " << n;
  EXPECT_EQ(load_code(bytes + "x"), ErrorCode::kCorruptData);
  // Valid outer checksums around bad contents: parts swapped, a part of another kind, a fused
  // part nested inside (refused before it is read), a part length past the end, bytes after the
  // parts, a wrong part count.
  EXPECT_EQ(load_code(forge({strings, bdla, heat})), ErrorCode::kMalformed);
  EXPECT_EQ(load_code(forge({bdla, bdla, heat})), ErrorCode::kMalformed);
  EXPECT_EQ(load_code(forge({bdla, heat, strings})), ErrorCode::kMalformed);
  EXPECT_EQ(load_code(forge({bdla, strings, strings})), ErrorCode::kMalformed);
  EXPECT_EQ(load_code(forge({bytes, strings, heat})), ErrorCode::kMalformed);
  EXPECT_EQ(load_code(forge({bdla, strings, bytes})), ErrorCode::kMalformed);
  EXPECT_EQ(load_code(forge({bdla, strings})), ErrorCode::kMalformed) << "version 3 needs the heat part";
  EXPECT_EQ(load_code(forge({bdla, strings}, 2)), ErrorCode::kMalformed) << "version 2 needs the heat part";
  EXPECT_EQ(load_code(forge({bdla, strings, heat}, 1)), ErrorCode::kMalformed) << "version 1 has two parts";
  {
    std::string past = forge({bdla, strings, heat});
    put_u32(past, kSignatureHeaderBytes, static_cast<uint32_t>(past.size()));
    past.resize(past.size() - 4);
    std::string crc(4, '\0');
    put_u32(crc, 0, crc32c(reinterpret_cast<const uint8_t*>(past.data()), past.size()));
    EXPECT_EQ(load_code(past + crc), ErrorCode::kMalformed);
  }
  {
    std::string extra = forge({bdla, strings, heat + "zz"});
    EXPECT_NE(load_code(extra), kNoError);  // the strings part has trailing bytes
  }
  {
    std::string count = forge({bdla, strings, heat});
    put_u32(count, 16, 4);
    count.resize(count.size() - 4);
    std::string crc(4, '\0');
    put_u32(crc, 0, crc32c(reinterpret_cast<const uint8_t*>(count.data()), count.size()));
    EXPECT_EQ(load_code(count + crc), ErrorCode::kMalformed);
  }
}

TEST(Fused, progress_rises_to_one_done_and_cancels) {
  const SurfaceMesh m = creature(CreatureClass::kBiped, 2);
  DescribeOptions d = of_kind(SignatureKind::kFused);
  std::vector<std::pair<double, std::string>> seen;
  d.progress = [&](double f, const char* stage) {
    seen.push_back({f, stage});
    return true;
  };
  describe_mesh(m, d);
  ASSERT_GE(seen.size(), 6u);
  int done = 0;
  bool strings_stage = false, heat_stage = false;
  for (size_t i = 0; i < seen.size(); ++i) {
    if (i > 0) {
      EXPECT_GE(seen[i].first, seen[i - 1].first) << seen[i].second;
    }
    done += seen[i].second == "done";
    strings_stage = strings_stage || seen[i].second == "strings";
    heat_stage = heat_stage || seen[i].second == "heat";
  }
  EXPECT_EQ(done, 1);
  EXPECT_TRUE(strings_stage);
  EXPECT_TRUE(heat_stage);
  EXPECT_EQ(seen.back().second, "done");
  EXPECT_EQ(seen.back().first, 1.0);
  // Cancelled in the strings part, after the BDLA part finished, and in the heat part.
  for (const double at : {0.3, 0.6}) {
    d.progress = [&](double f, const char*) { return f < at; };
    EXPECT_EQ(code_of([&] { describe_mesh(m, d); }), ErrorCode::kCancelled) << at;
  }
  // The limits apply to the whole description.
  DescribeOptions limited = of_kind(SignatureKind::kFused);
  limited.max_memory_bytes = describe_memory_estimate(m, limited) - 1;
  EXPECT_EQ(code_of([&] { describe_mesh(m, limited); }), ErrorCode::kLimitExceeded);
  DescribeOptions strings = of_kind(SignatureKind::kStrings);
  EXPECT_GE(describe_memory_estimate(m, limited), describe_memory_estimate(m, strings));
}

TEST(Fused, real_meshes_moved_scaled_and_retessellated_stay_closer_than_other_classes) {
  const auto cases = testing::invariance_cases(of_kind(SignatureKind::kFused));
  if (cases.empty()) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
  ASSERT_EQ(cases.size(), testing::invariance_models().size());
  for (const auto& c : cases) {
    std::printf("  %-8s %zu features, %zu strings; moved+scaled %.5f, subdivided %.5f, nearest other class %.5f\n",
                c.label.c_str(), c.original.as<FusedSignature>().bdla_part().features.size(),
                c.original.as<FusedSignature>().strings_part().strings.size(), c.moved_distance, c.subdivided_distance,
                c.nearest_other);
    // Measured with the heat factor: moved+scaled below 0.000005, subdivided 0.033 to 0.13 of the
    // nearest other class (0.24 to 0.52 before it: the BDLA part moves most under
    // re-tessellation, the heat part hardly at all, and the product keeps the smaller).
    EXPECT_LT(c.moved_distance, 0.05 * c.nearest_other);
    EXPECT_LT(c.subdivided_distance, 0.3 * c.nearest_other);
  }
}

TEST(Fused, an_index_of_another_kind_refuses_it) {
  const Signature s = describe_mesh(creature(CreatureClass::kHand, 1), of_kind(SignatureKind::kFused));
  SignatureIndex index;
  EXPECT_EQ(code_of([&] { index.add(1, s); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(index.size(), 0u);
}

TEST(Fused, kind_through_the_c_abi) {
  tm_context* ctx = nullptr;
  ASSERT_EQ(tm_context_create(nullptr, &ctx), TM_OK);
  tm_creature_options co = testing::c_creature_options(TM_CREATURE_QUADRUPED);
  std::vector<tm_signature*> sig;
  for (uint64_t seed : {1, 2}) {
    co.seed = seed;
    tm_mesh* mesh = nullptr;
    ASSERT_EQ(tm_mesh_create_creature(ctx, &co, nullptr, &mesh), TM_OK) << tm_context_last_error(ctx);
    for (tm_signature_kind kind : {TM_SIGNATURE_FUSED, TM_SIGNATURE_BDLA}) {
      tm_describe_options o;
      tm_describe_options_init(&o, sizeof o);
      o.kind = kind;
      tm_signature* s = nullptr;
      ASSERT_EQ(tm_signature_compute(ctx, mesh, &o, &s), TM_OK) << tm_context_last_error(ctx);
      sig.push_back(s);
    }
    tm_mesh_destroy(mesh);
  }
  // sig: fused 1, bdla 1, fused 2, bdla 2.
  tm_signature_kind k = 0;
  ASSERT_EQ(tm_signature_get_kind(ctx, sig[0], &k), TM_OK);
  EXPECT_EQ(k, TM_SIGNATURE_FUSED);
  size_t nf = 0, nb = 0;
  ASSERT_EQ(tm_signature_feature_count(ctx, sig[0], &nf), TM_OK);
  ASSERT_EQ(tm_signature_feature_count(ctx, sig[1], &nb), TM_OK);
  EXPECT_EQ(nf, nb) << "a fused signature's features are its BDLA features";
  tm_distance_options d;
  ASSERT_EQ(tm_distance_options_init(&d, sizeof d), TM_OK);
  EXPECT_EQ(d.fused_strings_weight, 0.4);
  EXPECT_EQ(d.fused_heat_exponent, 0.5);
  double fused = -1, bdla = -1, only_bdla = -1, with_strings = -1;
  ASSERT_EQ(tm_signature_distance(ctx, sig[0], sig[2], &d, &fused), TM_OK) << tm_context_last_error(ctx);
  ASSERT_EQ(tm_signature_distance(ctx, sig[1], sig[3], &d, &bdla), TM_OK);
  d.fused_heat_exponent = 0;
  ASSERT_EQ(tm_signature_distance(ctx, sig[0], sig[2], &d, &with_strings), TM_OK);
  EXPECT_GT(with_strings, bdla);
  EXPECT_NE(with_strings, fused);
  d.fused_strings_weight = 0;
  ASSERT_EQ(tm_signature_distance(ctx, sig[0], sig[2], &d, &only_bdla), TM_OK);
  EXPECT_EQ(only_bdla, bdla);
  // The struct before fused_heat_exponent gets the default exponent.
  tm_distance_options v2;
  std::memset(&v2, 0xff, sizeof v2);
  ASSERT_EQ(tm_distance_options_init(&v2, offsetof(tm_distance_options, fused_heat_exponent)), TM_OK);
  double with_v2 = -1;
  ASSERT_EQ(tm_signature_distance(ctx, sig[0], sig[2], &v2, &with_v2), TM_OK) << tm_context_last_error(ctx);
  EXPECT_EQ(with_v2, fused);
  d.fused_strings_weight = 0.4;
  d.fused_heat_exponent = -1;
  EXPECT_EQ(tm_signature_distance(ctx, sig[0], sig[2], &d, &with_v2), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tm_context_last_error(ctx)).find("heat_exponent"), std::string::npos);
  d.fused_heat_exponent = 0.5;
  // The first release's struct (without the fused weight) gets the default weight.
  tm_distance_options v1;
  std::memset(&v1, 0xff, sizeof v1);
  ASSERT_EQ(tm_distance_options_init(&v1, offsetof(tm_distance_options, mlsd_w_t)), TM_OK);
  double with_v1 = -1;
  ASSERT_EQ(tm_signature_distance(ctx, sig[0], sig[2], &v1, &with_v1), TM_OK) << tm_context_last_error(ctx);
  EXPECT_EQ(with_v1, fused);
  d.fused_strings_weight = -1;
  EXPECT_EQ(tm_signature_distance(ctx, sig[0], sig[2], &d, &fused), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tm_context_last_error(ctx)).find("strings_weight"), std::string::npos);
  EXPECT_EQ(tm_signature_distance(ctx, sig[0], sig[1], nullptr, &fused), TM_ERROR_INVALID_ARGUMENT);
  // The flow is the EMD's over the BDLA features.
  size_t count = 0;
  double matched = -1;
  ASSERT_EQ(tm_signature_match(ctx, sig[0], sig[2], nullptr, nullptr, 0, &count, &matched), TM_OK);
  EXPECT_GE(count, nf);
  // Through bytes and back, and into an index of another kind: refused.
  size_t size = 0;
  ASSERT_EQ(tm_signature_serialize(ctx, sig[0], nullptr, 0, &size), TM_OK);
  std::vector<uint8_t> buf(size);
  ASSERT_EQ(tm_signature_serialize(ctx, sig[0], buf.data(), buf.size(), &size), TM_OK);
  tm_signature* back = nullptr;
  ASSERT_EQ(tm_signature_deserialize(ctx, buf.data(), buf.size(), &back), TM_OK) << tm_context_last_error(ctx);
  double zero = -1;
  EXPECT_EQ(tm_signature_distance(ctx, sig[0], back, nullptr, &zero), TM_OK);
  EXPECT_EQ(zero, 0.0);
  tm_index* index = nullptr;
  ASSERT_EQ(tm_index_create(ctx, nullptr, &index), TM_OK);
  EXPECT_EQ(tm_index_add(ctx, index, 7, back), TM_ERROR_INVALID_ARGUMENT);
  tm_index_destroy(index);
  tm_signature_destroy(back);
  for (tm_signature* s : sig) tm_signature_destroy(s);
  tm_context_destroy(ctx);
}

}  // namespace
}  // namespace topomatch
