// Multiresolution describe (DescribeOptions::proxy_vertices, tm_describe_options.proxy_vertices): a
// mesh above the budget is described through its quadric proxy (mesh/simplify.h). The proxy's
// signature stays near the full one (nearer than another pose of another class), vertex ids and
// vertex regions are the original mesh's, a mesh within the budget is described as without a
// proxy (byte for byte), and a budget below 4 is refused.
#include "core/error.h"
#include "kinds/describe.h"
#include "kinds/signature_distance.h"
#include "kinds/signature_io.h"
#include "mesh/repair.h"
#include "support/error_code.h"
#include "synth/articulated.h"
#include "topomatch.h"

#include <gtest/gtest.h>

#include <string>

namespace topomatch {
namespace {

using testing::code_of;

SurfaceMesh creature(CreatureClass c, uint64_t seed, uint32_t resolution) {
  CreatureOptions o;
  o.creature = c;
  o.seed = seed;
  o.resolution = resolution;
  return repair_mesh(make_creature(o)).mesh;
}

DescribeOptions of_kind(SignatureKind kind, uint32_t proxy) {
  DescribeOptions d;
  d.kind = kind;
  d.proxy_vertices = proxy;
  return d;
}

TEST(ProxyDescribe, the_proxys_heat_signature_stays_near_the_full_one) {
  const SurfaceMesh dense = creature(CreatureClass::kQuadruped, 3, 80);
  const SurfaceMesh other = creature(CreatureClass::kBiped, 4, 40);
  ASSERT_GT(dense.n_vertices(), 12000u);
  const Signature full = describe_mesh(dense, of_kind(SignatureKind::kHeat, 0));
  const Signature proxy = describe_mesh(dense, of_kind(SignatureKind::kHeat, 4000));
  const Signature far = describe_mesh(other, of_kind(SignatureKind::kHeat, 0));
  const double near_d = signature_distance(full, proxy), far_d = signature_distance(full, far);
  std::printf("heat: %u-vertex quadruped against its 4000-vertex proxy %.4f, against a biped %.4f\n",
              dense.n_vertices(), near_d, far_d);
  EXPECT_LT(near_d, 0.2 * far_d);
}

TEST(ProxyDescribe, vertex_ids_and_regions_are_the_original_meshs) {
  const SurfaceMesh dense = creature(CreatureClass::kHand, 5, 70);
  const uint32_t n = dense.n_vertices();
  ASSERT_GT(n, 6000u);
  for (SignatureKind kind : {SignatureKind::kBdla, SignatureKind::kStrings}) {
    SCOPED_TRACE(static_cast<int>(kind));
    BdlaResult regions;
    const Signature s = describe_mesh(dense, of_kind(kind, 3000), &regions);
    if (kind == SignatureKind::kBdla)
      for (const BdlaFeature& f : s.as<BdlaSignature>().features) EXPECT_LT(f.vertex, n);
    else
      for (const TopologicalString& t : s.as<StringsSignature>().strings) EXPECT_LT(t.tip, n);
    if (kind == SignatureKind::kBdla) {
      ASSERT_EQ(regions.region_of_vertex.size(), n);
      for (uint32_t v : regions.seeds) EXPECT_LT(v, n);
      EXPECT_FALSE(s.as<BdlaSignature>().features.empty());
    }
  }
}

TEST(ProxyDescribe, a_mesh_within_the_budget_is_described_as_without_a_proxy_and_bad_budgets_are_refused) {
  const SurfaceMesh m = creature(CreatureClass::kSnake, 6, 40);
  const std::string plain = serialize_signature(describe_mesh(m, of_kind(SignatureKind::kHeat, 0)));
  EXPECT_TRUE(serialize_signature(describe_mesh(m, of_kind(SignatureKind::kHeat, m.n_vertices()))) == plain);
  EXPECT_EQ(code_of([&] { describe_mesh(m, of_kind(SignatureKind::kHeat, 3)); }), ErrorCode::kInvalidArgument);
  // Through the C ABI: 3 refused, 0 the mesh itself.
  tm_context* ctx = nullptr;
  ASSERT_EQ(tm_context_create(nullptr, &ctx), TM_OK);
  tm_creature_options co;
  ASSERT_EQ(tm_creature_options_init(&co, sizeof co), TM_OK);
  co.creature = TM_CREATURE_SNAKE;
  tm_mesh* mesh = nullptr;
  ASSERT_EQ(tm_mesh_create_creature(ctx, &co, nullptr, &mesh), TM_OK);
  tm_describe_options d;
  ASSERT_EQ(tm_describe_options_init(&d, sizeof d), TM_OK);
  EXPECT_EQ(d.proxy_vertices, kDefaultProxyVertices);
  d.proxy_vertices = 3;
  tm_signature* s = nullptr;
  EXPECT_EQ(tm_signature_compute(ctx, mesh, &d, &s), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tm_context_last_error(ctx)).find("proxy_vertices"), std::string::npos);
  d.proxy_vertices = 500;
  ASSERT_EQ(tm_signature_compute(ctx, mesh, &d, &s), TM_OK) << tm_context_last_error(ctx);
  tm_signature_destroy(s);
  tm_mesh_destroy(mesh);
  tm_context_destroy(ctx);
}

}  // namespace
}  // namespace topomatch
