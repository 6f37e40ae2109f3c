// The model distance on real signatures (thesis Sec. 5.4): described creatures of several classes
// and poses, and the real meshes when ../shared/data is there. EMD with Eq. 5.18 must be a metric
// (the index relies on it), agree with POT's exact solver, and keep transformed and
// re-tessellated copies of a model closer to it than to models of other classes.
#include "io/mesh_io.h"
#include "kinds/signature_distance.h"
#include "mesh/repair.h"
#include "kinds/describe.h"
#include "kinds/signature_io.h"
#include "support/invariance.h"
#include "support/real_signatures.h"
#include "support/shared_data.h"
#include "synth/articulated.h"

#include "support/missing.h"
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>

namespace topomatch {
namespace {

struct Described {
  std::string label;
  Signature signature;
};

const std::vector<Described>& library() {
  static const std::vector<Described> lib = [] {
    std::vector<Described> out;
    for (int c = 0; c < kCreatureClassCount; ++c)
      for (uint64_t seed = 1; seed <= 11; ++seed) {  // 66 signatures: 2,145 pairs, 287k triples
        CreatureOptions o;
        o.creature = static_cast<CreatureClass>(c);
        o.seed = 100 * seed + static_cast<uint64_t>(c);
        o.resolution = 48;
        out.push_back({creature_class_name(o.creature), describe_mesh(repair_mesh(make_creature(o)).mesh)});
      }
    return out;
  }();
  return lib;
}

// Real signatures: every third TOSCA mesh and every tenth SHREC 2007 mesh (67 models, 2,211 pairs,
// 287k ordered triples); empty without ../shared/data.
const std::vector<Described>& real_library() {
  static const std::vector<Described> lib = [] {
    std::vector<Described> out;
    for (const auto& [set, stride] : {std::pair<const char*, size_t>{"tosca5k", 3}, {"shrec07-watertight", 10}})
      for (auto& s : testing::real_signatures(set, stride)) out.push_back({s.label, std::move(s.signature)});
    return out;
  }();
  return lib;
}

void expect_metric(const std::vector<Described>& lib) {
  const size_t n = lib.size();
  std::vector<double> d(n * n);
  EmdSolver solver;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) d[i * n + j] = signature_distance(lib[i].signature, lib[j].signature, {}, &solver);
  size_t triples = 0;
  for (size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(d[i * n + i], 0.0, 1e-12);
    for (size_t j = 0; j < n; ++j) {
      EXPECT_NEAR(d[i * n + j], d[j * n + i], 1e-12 * (1 + d[i * n + j]));
      if (i != j) {
        EXPECT_GT(d[i * n + j], 0.0);
      }
      for (size_t k = 0; k < n; ++k, ++triples)
        ASSERT_LE(d[i * n + k], d[i * n + j] + d[j * n + k] + 1e-12) << i << " " << j << " " << k;
    }
  }
  EXPECT_GE(triples, 10000u);
  EXPECT_GE(n * (n - 1) / 2, 2000u);
}

TEST(SignatureMetric, distance_is_symmetric_with_identity_and_triangle_inequality) { expect_metric(library()); }

TEST(SignatureMetric, real_signatures_satisfy_the_triangle_inequality) {
  if (real_library().empty()) TM_SKIP_IF_MISSING("real data not found under $TOPOMATCH_DATA_DIR");
  expect_metric(real_library());
}

TEST(SignatureMetric, description_is_deterministic_to_the_byte) {
  CreatureOptions o;
  o.creature = CreatureClass::kOctopus;
  o.resolution = 48;
  const SurfaceMesh m = repair_mesh(make_creature(o)).mesh;
  EXPECT_EQ(serialize_signature(describe_mesh(m)), serialize_signature(describe_mesh(m)));
}

TEST(SignatureMetric, flow_matches_the_masses_and_the_distance) {
  const auto& lib = library();
  const SignatureMatch m = signature_match(lib[0].signature, lib[9].signature);
  const BdlaSignature &a = lib[0].signature.as<BdlaSignature>(), &b = lib[9].signature.as<BdlaSignature>();
  std::vector<double> out(a.features.size(), 0.0), in(b.features.size(), 0.0);
  double cost = 0;
  for (size_t i = 0; i < m.flow.size(); ++i) {
    out[m.flow[i].from] += m.flow[i].mass;
    in[m.flow[i].to] += m.flow[i].mass;
    cost += m.flow[i].mass * m.cost[i];
    if (i) {
      EXPECT_GE(m.flow[i - 1].mass, m.flow[i].mass);
    }
  }
  for (size_t i = 0; i < out.size(); ++i) EXPECT_NEAR(out[i], a.features[i].weight, 1e-12);
  for (size_t j = 0; j < in.size(); ++j) EXPECT_NEAR(in[j], b.features[j].weight, 1e-12);
  EXPECT_NEAR(cost, m.distance, 1e-12);
  EXPECT_NEAR(m.distance, signature_distance(lib[0].signature, lib[9].signature), 1e-12);
}

std::string pot_script() {
  const std::string here = __FILE__;
  return here.substr(0, here.find_last_of('/') + 1) + "oracle/pot_emd.py";
}

void expect_pot_agreement(const std::vector<Described>& lib, const std::string& name) {
  const std::string in = ::testing::TempDir() + "/" + name + ".bin", out = ::testing::TempDir() + "/" + name + ".out";
  std::vector<double> ours;
  {
    std::ofstream f(in, std::ios::binary);
    const uint32_t count = static_cast<uint32_t>(lib.size() * (lib.size() - 1) / 2);
    f.write(reinterpret_cast<const char*>(&count), 4);
    for (size_t i = 0; i < lib.size(); ++i)
      for (size_t j = i + 1; j < lib.size(); ++j) {
        const Signature &a = lib[i].signature, &b = lib[j].signature;
        const BdlaSignature &pa = a.as<BdlaSignature>(), &pb = b.as<BdlaSignature>();
        const uint32_t n = static_cast<uint32_t>(pa.features.size()), m = static_cast<uint32_t>(pb.features.size());
        f.write(reinterpret_cast<const char*>(&n), 4);
        f.write(reinterpret_cast<const char*>(&m), 4);
        for (const auto& x : pa.features) f.write(reinterpret_cast<const char*>(&x.weight), 8);
        for (const auto& x : pb.features) f.write(reinterpret_cast<const char*>(&x.weight), 8);
        const std::vector<double> cost = ground_distance_matrix(pa, pb);
        f.write(reinterpret_cast<const char*>(cost.data()), static_cast<std::streamsize>(8 * cost.size()));
        ours.push_back(signature_distance(a, b));
      }
  }
  const int rc = std::system(("/usr/bin/python3 " + pot_script() + " " + in + " " + out + " 2>/dev/null").c_str());
  if (rc != 0) TM_SKIP_IF_MISSING("POT oracle unavailable (python3-pot); exit " << rc);
  std::ifstream r(out, std::ios::binary);
  for (size_t i = 0; i < ours.size(); ++i) {
    double pot = 0;
    r.read(reinterpret_cast<char*>(&pot), 8);
    ASSERT_TRUE(r) << "oracle output too short";
    EXPECT_NEAR(ours[i], pot, 1e-9 * std::max(1e-12, std::abs(pot))) << i;
  }
}

TEST(SignatureMetric, agrees_with_pot_on_creature_signature_pairs) { expect_pot_agreement(library(), "creature_pairs"); }

TEST(SignatureMetric, agrees_with_pot_on_real_signature_pairs) {
  if (real_library().empty()) TM_SKIP_IF_MISSING("real data not found under $TOPOMATCH_DATA_DIR");
  expect_pot_agreement(real_library(), "real_pairs");
}

// Copies under rotation, translation, uniform scale, noise and a different tessellation.
std::vector<TriangleSoup> variants(const TriangleSoup& s, const TriangleSoup& resampled) {
  std::vector<TriangleSoup> v;
  TriangleSoup t = s;
  const double c = std::cos(1.1), sn = std::sin(1.1);
  for (auto& p : t.positions) p = {3.0 * (c * p[0] - sn * p[2]) + 5, 3.0 * p[1] - 2, 3.0 * (sn * p[0] + c * p[2]) + 1};
  v.push_back(t);
  TriangleSoup noisy = s;
  std::mt19937_64 rng(5);
  for (auto& p : noisy.positions)
    for (double& x : p) x += 1e-3 * (static_cast<double>(rng() % 2001) / 1000.0 - 1.0);
  v.push_back(noisy);
  v.push_back(resampled);
  return v;
}

TEST(SignatureMetric, transformed_copies_stay_closer_than_other_classes) {
  const auto& lib = library();
  for (int c = 0; c < kCreatureClassCount; ++c) {
    CreatureOptions o;
    o.creature = static_cast<CreatureClass>(c);
    o.seed = 100 + static_cast<uint64_t>(c);  // the library's first pose of the class
    o.resolution = 48;
    const TriangleSoup base = make_creature(o);
    o.resolution = 72;  // same pose, another tessellation
    const Signature original = describe_mesh(repair_mesh(base).mesh);
    double nearest_other = HUGE_VAL;
    for (const auto& d : lib)
      if (d.label != creature_class_name(o.creature))
        nearest_other = std::min(nearest_other, signature_distance(original, d.signature));
    int k = 0;
    for (const TriangleSoup& v : variants(base, make_creature(o))) {
      const double d = signature_distance(original, describe_mesh(repair_mesh(v).mesh));
      std::printf("  %-10s variant %d: %.4f, nearest other class %.4f (ratio %.2f)\n", creature_class_name(o.creature), k++, d,
                  nearest_other, d / nearest_other);
      // Measured worst: the octopus re-tessellated from resolution 48 to 72, ratio 0.58.
      EXPECT_LT(d, 0.65 * nearest_other) << creature_class_name(o.creature);
    }
  }
}

TEST(SignatureMetric, real_meshes_transformed_stay_closer_than_other_classes) {
  // One model of each of four classes; each transformed copy must be nearer its original than
  // any other class's model.
  const auto picks = topomatch::testing::tosca_models({"cat0", "dog0", "horse0", "david0"});
  if (picks.empty()) TM_SKIP_IF_MISSING("tosca5k not found under $TOPOMATCH_DATA_DIR");
  ASSERT_EQ(picks.size(), 4u);
  std::vector<Signature> originals;
  for (const auto& p : picks) originals.push_back(describe_mesh(repair_mesh(p.second).mesh));
  for (size_t i = 0; i < picks.size(); ++i) {
    double nearest_other = HUGE_VAL;
    for (size_t j = 0; j < picks.size(); ++j)
      if (j != i) nearest_other = std::min(nearest_other, signature_distance(originals[i], originals[j]));
    // Re-tessellation: every triangle split into four (midpoint subdivision).
    const TriangleSoup sub = topomatch::testing::subdivided(picks[i].second);
    for (const TriangleSoup& v : variants(picks[i].second, sub)) {
      const double d = signature_distance(originals[i], describe_mesh(repair_mesh(v).mesh));
      EXPECT_LT(d, nearest_other) << picks[i].first;
    }
  }
}

}  // namespace
}  // namespace topomatch
