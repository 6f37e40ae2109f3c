// Per-kind options chained from tm_describe_options.next (0.4.0's heat link, 0.5.0's BDLA, D2,
// MLSD, strings and MRG links) and from tm_distance_options.next (0.5.0: heat, fused, MLSD,
// strings, MRG): every link's _init gives the shared struct's defaults, a link changes a signature
// or a distance exactly as the shared field of the same meaning does (byte for byte, bit for bit),
// a link's new parameters reach the describe of src/kinds as the C++ option does, a link overrides
// the shared field, every malformed chain and out-of-range value is refused with a message naming
// the link and field, and an older caller chains nothing.
#include "topomatch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "kinds/describe.h"
#include "kinds/signature_distance.h"
#include "kinds/signature_io.h"
#include "mesh/repair.h"
#include "signature/heat_kernel.h"
#include "synth/articulated.h"

namespace {

tm_mesh* creature(tm_context* ctx, uint64_t seed) {
  tm_creature_options o;
  tm_creature_options_init(&o, sizeof o);
  o.creature = TM_CREATURE_HAND;
  o.resolution = 40;
  o.seed = seed;
  tm_mesh* mesh = nullptr;
  EXPECT_EQ(tm_mesh_create_creature(ctx, &o, nullptr, &mesh), TM_OK) << tm_context_last_error(ctx);
  return mesh;
}

// The same mesh as creature(ctx, seed), as src/kinds sees it.
topomatch::SurfaceMesh creature_mesh(uint64_t seed) {
  topomatch::CreatureOptions o;
  o.creature = topomatch::CreatureClass::kHand;
  o.resolution = 40;
  o.seed = seed;
  return topomatch::repair_mesh(topomatch::make_creature(o)).mesh;
}

struct Fixture {
  tm_context* ctx = nullptr;
  tm_mesh* mesh = nullptr;
  Fixture() {
    EXPECT_EQ(tm_context_create(nullptr, &ctx), TM_OK);
    mesh = creature(ctx, 1);
  }
  ~Fixture() {
    tm_mesh_destroy(mesh);
    tm_context_destroy(ctx);
  }
  // The saved form of the mesh's signature under `describe`, or empty (status in *status).
  std::string saved(const tm_describe_options* describe, tm_status* status) const {
    tm_signature* sig = nullptr;
    *status = tm_signature_compute(ctx, mesh, describe, &sig);
    if (*status != TM_OK) return {};
    size_t size = 0;
    EXPECT_EQ(tm_signature_serialize(ctx, sig, nullptr, 0, &size), TM_OK);
    std::string bytes(size, '\0');
    EXPECT_EQ(tm_signature_serialize(ctx, sig, &bytes[0], size, &size), TM_OK);
    tm_signature_destroy(sig);
    return bytes;
  }
  std::string saved_ok(const tm_describe_options* describe) const {
    tm_status st;
    std::string b = saved(describe, &st);
    EXPECT_EQ(st, TM_OK) << tm_context_last_error(ctx);
    return b;
  }
  std::string message() const { return tm_context_last_error(ctx); }
};

uint32_t u32_at(const std::string& b, size_t at) {
  uint32_t v = 0;
  std::memcpy(&v, b.data() + at, sizeof v);
  return v;
}

tm_describe_options describe_of(tm_signature_kind kind) {
  tm_describe_options o;
  tm_describe_options_init(&o, sizeof o);
  o.kind = kind;
  return o;
}

tm_describe_options heat_describe() {
  return describe_of(TM_SIGNATURE_HEAT);
}

tm_distance_options distance_defaults() {
  tm_distance_options o;
  tm_distance_options_init(&o, sizeof o);
  return o;
}

template <class T>
T init_link(tm_status (*init)(T*, size_t)) {
  T x;
  std::memset(&x, 0xAB, sizeof x);
  EXPECT_EQ(init(&x, sizeof x), TM_OK);
  return x;
}

// The init contract every link shares: struct_size, type and next set; NULL and a size below the
// first release refused with the struct named.
template <class T>
void expect_link_init(tm_status (*init)(T*, size_t), uint32_t type, const char* name) {
  SCOPED_TRACE(name);
  const T x = init_link(init);
  EXPECT_EQ(x.struct_size, sizeof x);
  EXPECT_EQ(x.type, type);
  EXPECT_EQ(x.next, nullptr);
  T y;
  EXPECT_EQ(init(nullptr, sizeof y), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(init(&y, sizeof y - 1), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tm_context_last_error(nullptr)).find(name), std::string::npos)
      << tm_context_last_error(nullptr);
  EXPECT_NE(std::string(tm_context_last_error(nullptr)).find("struct_size"), std::string::npos);
}

// Two different hands described with one kind (describe links in `next`).
struct Pair {
  tm_context* ctx;
  tm_signature* a = nullptr;
  tm_signature* b = nullptr;
  Pair(tm_context* c, tm_signature_kind kind) : ctx(c) {
    tm_describe_options o = describe_of(kind);
    if (kind == TM_SIGNATURE_STRINGS || kind == TM_SIGNATURE_FUSED) {  // cheaper strings, same code
      o.strings_sdf_rays = 8;
      o.strings_base_vertices = 32;
    }
    tm_mesh* m1 = creature(c, 1);
    tm_mesh* m2 = creature(c, 7);
    EXPECT_EQ(tm_signature_compute(c, m1, &o, &a), TM_OK) << tm_context_last_error(c);
    EXPECT_EQ(tm_signature_compute(c, m2, &o, &b), TM_OK) << tm_context_last_error(c);
    tm_mesh_destroy(m1);
    tm_mesh_destroy(m2);
  }
  ~Pair() {
    tm_signature_destroy(a);
    tm_signature_destroy(b);
  }
  double distance(const tm_distance_options* o) const {
    double d = -1;
    EXPECT_EQ(tm_signature_distance(ctx, a, b, o, &d), TM_OK) << tm_context_last_error(ctx);
    return d;
  }
  tm_status distance_status(const tm_distance_options* o) const {
    double d = -1;
    return tm_signature_distance(ctx, a, b, o, &d);
  }
};

// ---------------------------------------------------------------------------------------------
// Defaults

TEST(CApiKindOptions, every_link_init_gives_the_shared_structs_defaults) {
  expect_link_init(tm_heat_describe_options_init, TM_OPTIONS_HEAT_DESCRIBE, "tm_heat_describe_options");
  expect_link_init(tm_bdla_describe_options_init, TM_OPTIONS_BDLA_DESCRIBE, "tm_bdla_describe_options");
  expect_link_init(tm_d2_describe_options_init, TM_OPTIONS_D2_DESCRIBE, "tm_d2_describe_options");
  expect_link_init(tm_mlsd_describe_options_init, TM_OPTIONS_MLSD_DESCRIBE, "tm_mlsd_describe_options");
  expect_link_init(tm_strings_describe_options_init, TM_OPTIONS_STRINGS_DESCRIBE, "tm_strings_describe_options");
  expect_link_init(tm_mrg_describe_options_init, TM_OPTIONS_MRG_DESCRIBE, "tm_mrg_describe_options");
  expect_link_init(tm_heat_distance_options_init, TM_OPTIONS_HEAT_DISTANCE, "tm_heat_distance_options");
  expect_link_init(tm_fused_distance_options_init, TM_OPTIONS_FUSED_DISTANCE, "tm_fused_distance_options");
  expect_link_init(tm_mlsd_distance_options_init, TM_OPTIONS_MLSD_DISTANCE, "tm_mlsd_distance_options");
  expect_link_init(tm_strings_distance_options_init, TM_OPTIONS_STRINGS_DISTANCE, "tm_strings_distance_options");
  expect_link_init(tm_mrg_distance_options_init, TM_OPTIONS_MRG_DISTANCE, "tm_mrg_distance_options");

  tm_describe_options s;
  std::memset(&s, 0xCD, sizeof s);
  ASSERT_EQ(tm_describe_options_init(&s, sizeof s), TM_OK);
  EXPECT_EQ(s.next, nullptr);
  const topomatch::DescribeOptions cpp;

  const auto bdla = init_link(tm_bdla_describe_options_init);
  EXPECT_EQ(bdla.seed_count, s.seed_count);
  EXPECT_EQ(bdla.normal_angle_threshold_deg, s.normal_angle_threshold_deg);
  EXPECT_EQ(bdla.min_final_fraction, cpp.topology.min_final_fraction);
  EXPECT_EQ(bdla.min_final_fraction, 0.3);
  EXPECT_EQ(bdla.distances, TM_GEODESIC_DIJKSTRA);

  const auto d2 = init_link(tm_d2_describe_options_init);
  EXPECT_EQ(d2.sample_pairs, s.d2_sample_pairs);
  EXPECT_EQ(d2.bins, s.d2_bins);
  EXPECT_EQ(d2.seed, s.d2_seed);

  const auto mlsd = init_link(tm_mlsd_describe_options_init);
  EXPECT_EQ(mlsd.min_branch_fraction, cpp.mlsd.min_branch_fraction);
  EXPECT_EQ(mlsd.min_branch_fraction, 0.05);
  EXPECT_EQ(mlsd.centre_samples, cpp.mlsd.centre_samples);
  EXPECT_EQ(mlsd.noise_filter, 1);

  const auto strings = init_link(tm_strings_describe_options_init);
  EXPECT_EQ(strings.sdf_rays, s.strings_sdf_rays);
  EXPECT_EQ(strings.exact_integral, s.strings_exact_integral);
  EXPECT_EQ(strings.cone_angle_deg, s.strings_cone_angle_deg);
  EXPECT_EQ(strings.base_vertices, s.strings_base_vertices);
  EXPECT_EQ(strings.tip_radius_factor, cpp.strings.tip_radius_factor);
  EXPECT_EQ(strings.node_spacing_factor, cpp.strings.node_spacing_factor);

  const auto mrg = init_link(tm_mrg_describe_options_init);
  EXPECT_EQ(mrg.resolution, s.mrg_resolution);
  EXPECT_EQ(mrg.base_vertices, s.mrg_base_vertices);

  const auto heat = init_link(tm_heat_describe_options_init);
  EXPECT_EQ(heat.eigenpairs, s.heat_eigenpairs);
  EXPECT_EQ(heat.spectrum, s.heat_spectrum);
  const topomatch::HeatKernelOptions h;
  EXPECT_EQ(heat.times, h.times);
  EXPECT_EQ(heat.min_time, h.min_time);
  EXPECT_EQ(heat.max_time, h.max_time);
  EXPECT_EQ(heat.quantiles, h.quantiles);

  const tm_distance_options t = distance_defaults();
  EXPECT_EQ(t.next, nullptr);
  EXPECT_EQ(init_link(tm_heat_distance_options_init).spectrum_weight, t.heat_spectrum_weight);
  EXPECT_EQ(init_link(tm_fused_distance_options_init).strings_weight, t.fused_strings_weight);
  EXPECT_EQ(init_link(tm_fused_distance_options_init).heat_exponent, t.fused_heat_exponent);
  EXPECT_EQ(init_link(tm_mlsd_distance_options_init).w_t, t.mlsd_w_t);
  EXPECT_EQ(init_link(tm_mlsd_distance_options_init).w_s, t.mlsd_w_s);
  EXPECT_EQ(init_link(tm_strings_distance_options_init).alpha, t.strings_alpha);
  EXPECT_EQ(init_link(tm_mrg_distance_options_init).weight, t.mrg_weight);
}

TEST(CApiKindOptions, capabilities_list_the_link_types_this_build_reads) {
  tm_capabilities_info c;
  std::memset(&c, 0, sizeof c);
  c.struct_size = sizeof c;
  ASSERT_EQ(tm_capabilities(&c), TM_OK);
  uint64_t want = 0;
  for (int t = TM_OPTIONS_HEAT_DESCRIBE; t <= TM_OPTIONS_TREESHA_DISTANCE; ++t) want |= uint64_t{1} << t;
  EXPECT_EQ(c.options_types, want);
  // 0.4.0's 48-byte struct gets no mask.
  alignas(tm_capabilities_info) unsigned char old[sizeof c];
  std::memset(old, 0xAB, sizeof old);
  const uint32_t size = 48;
  std::memcpy(old, &size, sizeof size);
  ASSERT_EQ(tm_capabilities(reinterpret_cast<tm_capabilities_info*>(old)), TM_OK);
  for (size_t i = 48; i < sizeof old; ++i) ASSERT_EQ(old[i], 0xAB) << i;
}

TEST(CApiKindOptions, default_describe_links_change_nothing) {
  Fixture f;
  const auto bdla = init_link(tm_bdla_describe_options_init);
  const auto d2 = init_link(tm_d2_describe_options_init);
  const auto mlsd = init_link(tm_mlsd_describe_options_init);
  const auto mrg = init_link(tm_mrg_describe_options_init);
  const auto heat = init_link(tm_heat_describe_options_init);
  struct Case {
    tm_signature_kind kind;
    const void* link;
  };
  for (const Case& c : {Case{TM_SIGNATURE_BDLA, &bdla}, Case{TM_SIGNATURE_D2, &d2}, Case{TM_SIGNATURE_MLSD, &mlsd},
                        Case{TM_SIGNATURE_MRG, &mrg}, Case{TM_SIGNATURE_HEAT, &heat}}) {
    SCOPED_TRACE(c.kind);
    tm_describe_options o = describe_of(c.kind);
    const std::string plain = f.saved_ok(&o);
    o.next = c.link;
    EXPECT_EQ(f.saved_ok(&o), plain);
  }
  // Strings, with the shared fields the link must carry to match them.
  tm_describe_options o = describe_of(TM_SIGNATURE_STRINGS);
  o.strings_sdf_rays = 8;
  o.strings_base_vertices = 32;
  const std::string plain = f.saved_ok(&o);
  auto strings = init_link(tm_strings_describe_options_init);
  strings.sdf_rays = 8;
  strings.base_vertices = 32;
  o = describe_of(TM_SIGNATURE_STRINGS);
  o.next = &strings;
  EXPECT_EQ(f.saved_ok(&o), plain);
}

// ---------------------------------------------------------------------------------------------
// Describe links: the same signature as the shared fields, and their new parameters

TEST(CApiKindOptions, describe_links_equal_the_shared_fields_byte_for_byte) {
  Fixture f;
  {  // BDLA
    tm_describe_options o = describe_of(TM_SIGNATURE_BDLA);
    const std::string plain = f.saved_ok(&o);
    o.seed_count = 3;
    o.normal_angle_threshold_deg = 40;
    const std::string shared = f.saved_ok(&o);
    EXPECT_NE(shared, plain);
    auto l = init_link(tm_bdla_describe_options_init);
    l.seed_count = 3;
    l.normal_angle_threshold_deg = 40;
    o = describe_of(TM_SIGNATURE_BDLA);
    o.next = &l;
    EXPECT_EQ(f.saved_ok(&o), shared);
    // The link overrides the shared fields; they are still checked (before the chain is read),
    // except the heat ones a heat link replaces (0.4.0's rule, the_heat_link_reaches_the_descriptor).
    o.seed_count = 6;
    o.normal_angle_threshold_deg = 60;
    EXPECT_EQ(f.saved_ok(&o), shared);
    o.seed_count = 0;
    tm_status st;
    f.saved(&o, &st);
    EXPECT_EQ(st, TM_ERROR_INVALID_ARGUMENT);
    EXPECT_EQ(f.message().find("seed_count must be in [2, 64]"), 0u) << f.message();
    // The fused kind's BDLA part takes it too.
    tm_describe_options fo = describe_of(TM_SIGNATURE_FUSED);
    fo.strings_sdf_rays = 8;
    fo.strings_base_vertices = 32;
    const std::string fused_plain = f.saved_ok(&fo);
    fo.next = &l;
    const std::string fused_linked = f.saved_ok(&fo);
    EXPECT_NE(fused_linked, fused_plain);
    fo.next = nullptr;
    fo.seed_count = 3;
    fo.normal_angle_threshold_deg = 40;
    EXPECT_EQ(f.saved_ok(&fo), fused_linked);
  }
  {  // D2
    tm_describe_options o = describe_of(TM_SIGNATURE_D2);
    const std::string plain = f.saved_ok(&o);
    o.d2_sample_pairs = 50000;
    o.d2_bins = 32;
    o.d2_seed = 7;
    const std::string shared = f.saved_ok(&o);
    EXPECT_NE(shared, plain);
    EXPECT_EQ(u32_at(shared, 12), 32u);  // the bins, in the saved header
    auto l = init_link(tm_d2_describe_options_init);
    l.sample_pairs = 50000;
    l.bins = 32;
    l.seed = 7;
    o = describe_of(TM_SIGNATURE_D2);
    o.next = &l;
    EXPECT_EQ(f.saved_ok(&o), shared);
    l.seed = 8;  // every field is read: another seed, another sample
    EXPECT_NE(f.saved_ok(&o), shared);
  }
  {  // strings
    tm_describe_options o = describe_of(TM_SIGNATURE_STRINGS);
    o.strings_sdf_rays = 8;
    o.strings_base_vertices = 32;
    const std::string plain = f.saved_ok(&o);
    o.strings_cone_angle_deg = 90;
    o.strings_base_vertices = 24;
    const std::string shared = f.saved_ok(&o);
    EXPECT_NE(shared, plain);
    auto l = init_link(tm_strings_describe_options_init);
    l.sdf_rays = 8;
    l.cone_angle_deg = 90;
    l.base_vertices = 24;
    o = describe_of(TM_SIGNATURE_STRINGS);
    o.next = &l;
    EXPECT_EQ(f.saved_ok(&o), shared);
  }
  {  // MRG
    tm_describe_options o = describe_of(TM_SIGNATURE_MRG);
    const std::string plain = f.saved_ok(&o);
    o.mrg_resolution = 4;
    o.mrg_base_vertices = 40;
    const std::string shared = f.saved_ok(&o);
    EXPECT_NE(shared, plain);
    auto l = init_link(tm_mrg_describe_options_init);
    l.resolution = 4;
    l.base_vertices = 40;
    o = describe_of(TM_SIGNATURE_MRG);
    o.next = &l;
    EXPECT_EQ(f.saved_ok(&o), shared);
  }
}

// The parameters only links have reach src/kinds as the C++ options do: the C signature is the
// C++ describe_mesh's, byte for byte, and differs from the default's.
TEST(CApiKindOptions, new_link_parameters_reach_the_kinds_describe) {
  Fixture f;
  const topomatch::SurfaceMesh mesh = creature_mesh(1);
  const auto expect_as_cpp = [&](const tm_describe_options& o, const topomatch::DescribeOptions& d, const char* what) {
    SCOPED_TRACE(what);
    const std::string c = f.saved_ok(&o);
    EXPECT_EQ(c, topomatch::serialize_signature(topomatch::describe_mesh(mesh, d)));
    tm_describe_options plain = o;
    plain.next = nullptr;
    EXPECT_NE(c, f.saved_ok(&plain));
  };
  {
    auto l = init_link(tm_bdla_describe_options_init);
    tm_describe_options o = describe_of(TM_SIGNATURE_BDLA);
    o.next = &l;
    topomatch::DescribeOptions d;
    d.kind = topomatch::SignatureKind::kBdla;
    l.min_final_fraction = 0.1;
    d.topology.min_final_fraction = 0.1;
    expect_as_cpp(o, d, "min_final_fraction");
    l.min_final_fraction = 0.3;
    d.topology.min_final_fraction = 0.3;
    l.distances = TM_GEODESIC_FAST_MARCHING;
    d.features.distances = topomatch::GeodesicSolver::kFastMarching;
    expect_as_cpp(o, d, "distances");
  }
  {
    auto l = init_link(tm_mlsd_describe_options_init);
    tm_describe_options o = describe_of(TM_SIGNATURE_MLSD);
    o.next = &l;
    topomatch::DescribeOptions d;
    d.kind = topomatch::SignatureKind::kMlsd;
    // The mesh itself: on the default proxy 3 and 24 centre samples happen to find one centre.
    o.proxy_vertices = d.proxy_vertices = 0;
    l.min_branch_fraction = 0;
    d.mlsd.min_branch_fraction = 0;
    expect_as_cpp(o, d, "min_branch_fraction");
    l.min_branch_fraction = 0.05;
    d.mlsd.min_branch_fraction = 0.05;
    l.centre_samples = 3;
    d.mlsd.centre_samples = 3;
    expect_as_cpp(o, d, "centre_samples");
    l.centre_samples = 24;
    d.mlsd.centre_samples = 24;
    l.noise_filter = 0;
    d.mlsd.lsd.noise_filter = false;
    l.min_branch_fraction = 0;  // the branch rule would hide what the noise rule keeps
    d.mlsd.min_branch_fraction = 0;
    const std::string c = f.saved_ok(&o);
    EXPECT_EQ(c, topomatch::serialize_signature(topomatch::describe_mesh(mesh, d)));
  }
  {
    auto l = init_link(tm_strings_describe_options_init);
    l.sdf_rays = 8;
    l.base_vertices = 32;
    tm_describe_options o = describe_of(TM_SIGNATURE_STRINGS);
    o.strings_sdf_rays = 8;
    o.strings_base_vertices = 32;
    o.next = &l;
    topomatch::DescribeOptions d;
    d.kind = topomatch::SignatureKind::kStrings;
    d.strings.sdf.rays = 8;
    d.strings.base_vertices = 32;
    l.tip_radius_factor = 1.5;
    d.strings.tip_radius_factor = 1.5;
    expect_as_cpp(o, d, "tip_radius_factor");
    l.tip_radius_factor = 3;
    d.strings.tip_radius_factor = 3;
    l.node_spacing_factor = 2;
    d.strings.node_spacing_factor = 2;
    expect_as_cpp(o, d, "node_spacing_factor");
  }
}

// ---------------------------------------------------------------------------------------------
// Distance links: the same distance as the shared fields, bit for bit

TEST(CApiKindOptions, distance_links_equal_the_shared_fields_bit_for_bit) {
  Fixture f;
  {
    Pair p(f.ctx, TM_SIGNATURE_MLSD);
    tm_distance_options shared = distance_defaults();
    shared.mlsd_w_t = 0.3;
    shared.mlsd_w_s = 0.8;
    const double want = p.distance(&shared);
    EXPECT_NE(want, p.distance(nullptr));
    auto l = init_link(tm_mlsd_distance_options_init);
    l.w_t = 0.3;
    l.w_s = 0.8;
    tm_distance_options o = distance_defaults();
    o.next = &l;
    EXPECT_EQ(p.distance(&o), want);
    // The link overrides the shared fields.
    o.mlsd_w_t = 0.9;
    o.mlsd_w_s = 0.1;
    EXPECT_EQ(p.distance(&o), want);
    // tm_signature_match: the same distance and flow.
    size_t n1 = 0, n2 = 0;
    double d1 = -1, d2 = -2;
    ASSERT_EQ(tm_signature_match(f.ctx, p.a, p.b, &shared, nullptr, 0, &n1, &d1), TM_OK);
    ASSERT_EQ(tm_signature_match(f.ctx, p.a, p.b, &o, nullptr, 0, &n2, &d2), TM_OK);
    ASSERT_EQ(n1, n2);
    EXPECT_EQ(d1, want);
    EXPECT_EQ(d2, want);
    std::vector<tm_flow> f1(n1), f2(n2);
    ASSERT_EQ(tm_signature_match(f.ctx, p.a, p.b, &shared, f1.data(), n1, &n1, &d1), TM_OK);
    ASSERT_EQ(tm_signature_match(f.ctx, p.a, p.b, &o, f2.data(), n2, &n2, &d2), TM_OK);
    for (size_t i = 0; i < n1; ++i) {
      EXPECT_EQ(f1[i].from, f2[i].from);
      EXPECT_EQ(f1[i].to, f2[i].to);
      EXPECT_EQ(f1[i].mass, f2[i].mass);
      EXPECT_EQ(f1[i].cost, f2[i].cost);
    }
  }
  {
    Pair p(f.ctx, TM_SIGNATURE_MRG);
    tm_distance_options shared = distance_defaults();
    shared.mrg_weight = 0.2;
    const double want = p.distance(&shared);
    EXPECT_NE(want, p.distance(nullptr));
    auto l = init_link(tm_mrg_distance_options_init);
    l.weight = 0.2;
    tm_distance_options o = distance_defaults();
    o.next = &l;
    EXPECT_EQ(p.distance(&o), want);
  }
  {
    Pair p(f.ctx, TM_SIGNATURE_HEAT);
    tm_distance_options shared = distance_defaults();
    shared.heat_spectrum_weight = 0.05;
    const double want = p.distance(&shared);
    EXPECT_NE(want, p.distance(nullptr));
    auto l = init_link(tm_heat_distance_options_init);
    l.spectrum_weight = 0.05;
    tm_distance_options o = distance_defaults();
    o.next = &l;
    EXPECT_EQ(p.distance(&o), want);
  }
  {
    Pair p(f.ctx, TM_SIGNATURE_STRINGS);
    tm_distance_options shared = distance_defaults();
    shared.strings_alpha = 0.9;
    const double want = p.distance(&shared);
    EXPECT_NE(want, p.distance(nullptr));
    auto l = init_link(tm_strings_distance_options_init);
    l.alpha = 0.9;
    tm_distance_options o = distance_defaults();
    o.next = &l;
    EXPECT_EQ(p.distance(&o), want);
  }
  {  // fused: its own link, and its parts' (strings, heat) links
    Pair p(f.ctx, TM_SIGNATURE_FUSED);
    const double plain = p.distance(nullptr);
    tm_distance_options shared = distance_defaults();
    shared.fused_strings_weight = 1.5;
    shared.fused_heat_exponent = 1;
    const double want = p.distance(&shared);
    EXPECT_NE(want, plain);
    auto l = init_link(tm_fused_distance_options_init);
    l.strings_weight = 1.5;
    l.heat_exponent = 1;
    tm_distance_options o = distance_defaults();
    o.next = &l;
    EXPECT_EQ(p.distance(&o), want);

    shared = distance_defaults();
    shared.strings_alpha = 0.9;
    shared.heat_spectrum_weight = 0.05;
    const double parts = p.distance(&shared);
    EXPECT_NE(parts, plain);
    auto s = init_link(tm_strings_distance_options_init);
    s.alpha = 0.9;
    auto h = init_link(tm_heat_distance_options_init);
    h.spectrum_weight = 0.05;
    s.next = &h;
    o = distance_defaults();
    o.next = &s;
    EXPECT_EQ(p.distance(&o), parts);
  }
}

TEST(CApiKindOptions, the_index_takes_distance_links_and_gives_them_back) {
  Fixture f;
  Pair p(f.ctx, TM_SIGNATURE_HEAT);
  auto l = init_link(tm_heat_distance_options_init);
  l.spectrum_weight = 0.05;
  tm_distance_options linked = distance_defaults();
  linked.next = &l;
  tm_index_options io;
  tm_index_options_init(&io, sizeof io);
  io.kind = TM_SIGNATURE_HEAT;
  io.distance = &linked;
  tm_index* index = nullptr;
  ASSERT_EQ(tm_index_create(f.ctx, &io, &index), TM_OK) << f.message();
  ASSERT_EQ(tm_index_add(f.ctx, index, 1, p.b), TM_OK) << f.message();
  tm_index_hit hit;
  size_t n = 0;
  ASSERT_EQ(tm_index_knn(f.ctx, index, p.a, 1, &hit, 1, &n, nullptr), TM_OK) << f.message();
  ASSERT_EQ(n, 1u);
  tm_distance_options shared = distance_defaults();
  shared.heat_spectrum_weight = 0.05;
  EXPECT_EQ(hit.distance, p.distance(&shared));
  EXPECT_NE(hit.distance, p.distance(nullptr));

  // Given back in the shared field and in each distance link chained from out->next, whose type
  // and next are kept.
  auto back_heat = init_link(tm_heat_distance_options_init);
  auto back_mlsd = init_link(tm_mlsd_distance_options_init);
  back_heat.spectrum_weight = -1;
  back_mlsd.w_t = -1;
  back_heat.next = &back_mlsd;
  tm_distance_options out = distance_defaults();
  out.heat_spectrum_weight = -1;
  out.next = &back_heat;
  ASSERT_EQ(tm_index_get_distance_options(f.ctx, index, &out), TM_OK) << f.message();
  EXPECT_EQ(out.heat_spectrum_weight, 0.05);
  EXPECT_EQ(out.next, &back_heat);
  EXPECT_EQ(back_heat.spectrum_weight, 0.05);
  EXPECT_EQ(back_heat.type, static_cast<uint32_t>(TM_OPTIONS_HEAT_DISTANCE));
  EXPECT_EQ(back_heat.next, &back_mlsd);
  EXPECT_EQ(back_mlsd.w_t, 0.5);
  EXPECT_EQ(back_mlsd.next, nullptr);
  // A describe link there is refused before anything is written.
  auto wrong = init_link(tm_heat_describe_options_init);
  out = distance_defaults();
  out.heat_spectrum_weight = -1;
  out.next = &wrong;
  EXPECT_EQ(tm_index_get_distance_options(f.ctx, index, &out), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(f.message().find("TM_OPTIONS_HEAT_DESCRIBE"), std::string::npos) << f.message();
  EXPECT_EQ(out.heat_spectrum_weight, -1);
  tm_index_destroy(index);

  // A bad link refuses the index.
  l.spectrum_weight = -1;
  index = nullptr;
  EXPECT_EQ(tm_index_create(f.ctx, &io, &index), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(index, nullptr);
  EXPECT_NE(f.message().find("tm_heat_distance_options: heat kernel distance: spectrum_weight"), std::string::npos)
      << f.message();
}

TEST(CApiKindOptions, a_batch_describes_with_the_links) {
  Fixture f;
  auto l = init_link(tm_bdla_describe_options_init);
  l.seed_count = 3;
  tm_describe_options o = describe_of(TM_SIGNATURE_BDLA);
  o.next = &l;
  const std::string single = f.saved_ok(&o);
  const tm_mesh* meshes[] = {f.mesh, f.mesh};
  tm_signature* out[2] = {nullptr, nullptr};
  tm_batch_options b;
  tm_batch_options_init(&b, sizeof b);
  b.num_threads = 2;
  ASSERT_EQ(tm_signature_compute_batch(f.ctx, meshes, 2, &o, &b, out), TM_OK) << f.message();
  for (tm_signature* s : out) {
    size_t size = 0;
    ASSERT_EQ(tm_signature_serialize(f.ctx, s, nullptr, 0, &size), TM_OK);
    std::string bytes(size, '\0');
    ASSERT_EQ(tm_signature_serialize(f.ctx, s, &bytes[0], size, &size), TM_OK);
    EXPECT_EQ(bytes, single);
    tm_signature_destroy(s);
  }
  l.seed_count = 1;
  EXPECT_EQ(tm_signature_compute_batch(f.ctx, meshes, 2, &o, &b, out), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(f.message().find("tm_bdla_describe_options.seed_count"), std::string::npos) << f.message();
  EXPECT_EQ(out[0], nullptr);
}

// ---------------------------------------------------------------------------------------------
// The heat describe link (0.4.0)

TEST(CApiKindOptions, the_heat_link_reaches_the_descriptor) {
  Fixture f;
  tm_describe_options o = heat_describe();
  // The shared fields are out of range: the link's replace them.
  o.heat_eigenpairs = 0;
  o.heat_spectrum = 5000;
  tm_heat_describe_options h;
  tm_heat_describe_options_init(&h, sizeof h);
  h.eigenpairs = 30;
  h.times = 4;
  h.min_time = 0.01;
  h.max_time = 1.0;
  h.quantiles = 5;
  h.spectrum = 12;
  o.next = &h;
  tm_status st;
  const std::string b = f.saved(&o, &st);
  ASSERT_EQ(st, TM_OK) << tm_context_last_error(f.ctx);
  // The saved heat form (signature_io.h): kind, quantiles, times at offsets 8, 12, 16; the spectrum
  // count at 24, then the times as doubles.
  EXPECT_EQ(u32_at(b, 8), static_cast<uint32_t>(TM_SIGNATURE_HEAT));
  EXPECT_EQ(u32_at(b, 12), 5u);
  EXPECT_EQ(u32_at(b, 16), 4u);
  EXPECT_EQ(u32_at(b, 24), 12u);
  double first = 0, last = 0;
  std::memcpy(&first, b.data() + 28, sizeof first);
  std::memcpy(&last, b.data() + 28 + 3 * sizeof(double), sizeof last);
  EXPECT_NEAR(first, 0.01, 1e-15);
  EXPECT_NEAR(last, 1.0, 1e-15);
  // The fused kind's heat part takes the link too: its bytes differ from the default's.
  o.kind = TM_SIGNATURE_FUSED;
  const std::string fused = f.saved(&o, &st);
  ASSERT_EQ(st, TM_OK) << tm_context_last_error(f.ctx);
  o.next = nullptr;
  o.heat_eigenpairs = 60;
  o.heat_spectrum = 20;
  const std::string fused_default = f.saved(&o, &st);
  ASSERT_EQ(st, TM_OK) << tm_context_last_error(f.ctx);
  EXPECT_NE(fused, fused_default);
}

// ---------------------------------------------------------------------------------------------
// Refusals

// One refused call: TM_ERROR_INVALID_ARGUMENT and every needle in the message.
void expect_refused(tm_context* ctx, const std::function<tm_status()>& call, std::vector<std::string> needles) {
  EXPECT_EQ(call(), TM_ERROR_INVALID_ARGUMENT) << needles[0];
  const std::string m = tm_context_last_error(ctx);
  for (const std::string& n : needles) EXPECT_NE(m.find(n), std::string::npos) << "'" << n << "' not in: " << m;
}

TEST(CApiKindOptions, malformed_chains_are_refused_with_a_message) {
  Fixture f;
  Pair p(f.ctx, TM_SIGNATURE_MLSD);
  tm_describe_options o = heat_describe();
  tm_distance_options t = distance_defaults();
  tm_status st;
  const auto describe = [&] {
    f.saved(&o, &st);
    return st;
  };
  const auto distance = [&] { return p.distance_status(&t); };
  auto hd = init_link(tm_heat_describe_options_init);
  auto bd = init_link(tm_bdla_describe_options_init);
  auto md = init_link(tm_mlsd_distance_options_init);
  auto hx = init_link(tm_heat_distance_options_init);

  // Unknown type, on either chain; and for any kind (the chain is read before the kind is used).
  hd.type = 99;
  o.next = &hd;
  expect_refused(f.ctx, describe, {"tm_describe_options.next", "link 1", "unknown options type 99"});
  o.kind = TM_SIGNATURE_D2;
  expect_refused(f.ctx, describe, {"unknown options type 99"});
  o.kind = TM_SIGNATURE_HEAT;
  hd.type = TM_OPTIONS_HEAT_DESCRIBE;
  md.type = 0;
  t.next = &md;
  expect_refused(f.ctx, distance, {"tm_distance_options.next", "unknown options type 0"});
  md.type = TM_OPTIONS_MLSD_DISTANCE;

  // A link of the other chain.
  t.next = &hd;
  expect_refused(f.ctx, distance,
                 {"tm_distance_options.next", "TM_OPTIONS_HEAT_DESCRIBE", "belongs to tm_describe_options.next"});
  o.next = &hx;
  expect_refused(f.ctx, describe,
                 {"tm_describe_options.next", "TM_OPTIONS_HEAT_DISTANCE", "belongs to tm_distance_options.next"});
  // ... also behind a good one.
  bd.next = &md;
  o.next = &bd;
  expect_refused(f.ctx, describe, {"link 2", "TM_OPTIONS_MLSD_DISTANCE"});
  bd.next = nullptr;

  // A type given twice.
  auto md2 = init_link(tm_mlsd_distance_options_init);
  md.next = &md2;
  t.next = &md;
  expect_refused(f.ctx, distance, {"link 2", "TM_OPTIONS_MLSD_DISTANCE given twice"});
  md.next = nullptr;
  auto bd2 = init_link(tm_bdla_describe_options_init);
  bd.next = &bd2;
  o.next = &bd;
  expect_refused(f.ctx, describe, {"TM_OPTIONS_BDLA_DESCRIBE given twice"});
  bd.next = nullptr;

  // A struct_size below the link's first release.
  md.struct_size = offsetof(tm_mlsd_distance_options, w_s);
  t.next = &md;
  expect_refused(f.ctx, distance, {"tm_mlsd_distance_options.struct_size 24", "first release's 32"});
  md.struct_size = sizeof md;
  bd.struct_size = 16;
  o.next = &bd;
  expect_refused(f.ctx, describe, {"tm_bdla_describe_options.struct_size 16"});
  bd.struct_size = sizeof bd;

  // More than 16 links: a loop of one or of two, and a chain of 17 distinct links. 16 are walked
  // (the 16th is read: its unknown type is named), the 17th is refused whatever it is.
  md.next = &md;
  t.next = &md;
  expect_refused(f.ctx, distance, {"tm_distance_options.next", "more than 16 links"});
  hd.next = &bd;
  bd.next = &hd;
  o.next = &hd;
  expect_refused(f.ctx, describe, {"tm_describe_options.next", "more than 16 links"});
  hd.next = bd.next = nullptr;
  std::vector<tm_heat_distance_options> chain(17, init_link(tm_heat_distance_options_init));
  for (size_t i = 0; i + 1 < chain.size(); ++i) chain[i].next = &chain[i + 1];
  chain[15].type = 99;
  chain[15].next = nullptr;
  t.next = &chain[0];
  expect_refused(f.ctx, distance, {"link 16", "unknown options type 99"});
  chain[15].type = TM_OPTIONS_HEAT_DISTANCE;
  chain[15].next = &chain[16];
  chain[16].type = 99;
  expect_refused(f.ctx, distance, {"more than 16 links"});
  md.next = nullptr;

  // Every entry point that reads distance options reads the chain.
  t.next = &hd;
  size_t n = 0;
  expect_refused(f.ctx, [&] { return tm_signature_match(f.ctx, p.a, p.b, &t, nullptr, 0, &n, nullptr); },
                 {"belongs to tm_describe_options.next"});
  tm_index_options io;
  tm_index_options_init(&io, sizeof io);
  io.distance = &t;
  tm_index* index = nullptr;
  expect_refused(f.ctx, [&] { return tm_index_create(f.ctx, &io, &index); }, {"belongs to tm_describe_options.next"});
  EXPECT_EQ(index, nullptr);
  o.next = &hx;
  tm_index_options_init(&io, sizeof io);
  ASSERT_EQ(tm_index_create(f.ctx, &io, &index), TM_OK);
  tm_index_hit hit;
  expect_refused(f.ctx, [&] { return tm_index_query_mesh(f.ctx, index, f.mesh, &o, 1, &hit, 1, &n, nullptr); },
                 {"belongs to tm_distance_options.next"});
  tm_index_destroy(index);
}

TEST(CApiKindOptions, out_of_range_link_values_are_refused_naming_the_field) {
  Fixture f;
  Pair p(f.ctx, TM_SIGNATURE_HEAT);
  struct DescribeCase {
    const char* needle;
    std::function<void(tm_describe_options&, std::vector<unsigned char>&)> set;
  };
  // Each case fills `link` (a buffer for the largest link) and chains it; every kind is checked
  // whatever the kind described (HEAT here).
  std::vector<unsigned char> link(64);
  const auto with = [&](auto init, auto change) {
    return [init, change](tm_describe_options& o, std::vector<unsigned char>& buf) {
      auto l = init_link(init);
      change(l);
      std::memcpy(buf.data(), &l, sizeof l);
      o.next = buf.data();
    };
  };
  const std::vector<DescribeCase> describe_cases = {
      {"tm_bdla_describe_options.seed_count", with(tm_bdla_describe_options_init, [](auto& l) { l.seed_count = 1; })},
      {"tm_bdla_describe_options.seed_count", with(tm_bdla_describe_options_init, [](auto& l) { l.seed_count = 65; })},
      {"tm_bdla_describe_options.normal_angle_threshold_deg",
       with(tm_bdla_describe_options_init, [](auto& l) { l.normal_angle_threshold_deg = 181; })},
      {"tm_bdla_describe_options.min_final_fraction",
       with(tm_bdla_describe_options_init, [](auto& l) { l.min_final_fraction = 1.5; })},
      {"tm_bdla_describe_options.distances", with(tm_bdla_describe_options_init, [](auto& l) { l.distances = 3; })},
      {"tm_d2_describe_options.sample_pairs", with(tm_d2_describe_options_init, [](auto& l) { l.sample_pairs = 0; })},
      {"tm_d2_describe_options.bins", with(tm_d2_describe_options_init, [](auto& l) { l.bins = 4097; })},
      {"tm_d2_describe_options.sample_pairs must be in [1, 10000000]",
       with(tm_d2_describe_options_init, [](auto& l) { l.sample_pairs = 10000001; })},
      {"tm_mlsd_describe_options.min_branch_fraction",
       with(tm_mlsd_describe_options_init, [](auto& l) { l.min_branch_fraction = 1; })},
      {"tm_mlsd_describe_options.centre_samples",
       with(tm_mlsd_describe_options_init, [](auto& l) { l.centre_samples = 0; })},
      {"tm_mlsd_describe_options.centre_samples must be in [1, 65536]",
       with(tm_mlsd_describe_options_init, [](auto& l) { l.centre_samples = 65537; })},
      {"tm_mlsd_describe_options.noise_filter",
       with(tm_mlsd_describe_options_init, [](auto& l) { l.noise_filter = 2; })},
      {"tm_strings_describe_options.sdf_rays", with(tm_strings_describe_options_init, [](auto& l) { l.sdf_rays = 0; })},
      {"tm_strings_describe_options.exact_integral",
       with(tm_strings_describe_options_init, [](auto& l) { l.exact_integral = -1; })},
      {"tm_strings_describe_options.cone_angle_deg",
       with(tm_strings_describe_options_init, [](auto& l) { l.cone_angle_deg = 180; })},
      {"tm_strings_describe_options.base_vertices",
       with(tm_strings_describe_options_init, [](auto& l) { l.base_vertices = 65537; })},
      {"tip_radius_factor", with(tm_strings_describe_options_init, [](auto& l) { l.tip_radius_factor = 0; })},
      {"node_spacing_factor", with(tm_strings_describe_options_init, [](auto& l) { l.node_spacing_factor = -1; })},
      {"tm_mrg_describe_options.resolution", with(tm_mrg_describe_options_init, [](auto& l) { l.resolution = 11; })},
      {"tm_mrg_describe_options.base_vertices",
       with(tm_mrg_describe_options_init, [](auto& l) { l.base_vertices = 0; })},
      {"tm_mrg_describe_options.base_vertices must be in [1, 65536]",
       with(tm_mrg_describe_options_init, [](auto& l) { l.base_vertices = 65537; })},
      {"eigenpairs", with(tm_heat_describe_options_init, [](auto& l) { l.eigenpairs = 1001; })},
      {"times must be in [1, 64]", with(tm_heat_describe_options_init, [](auto& l) { l.times = 0; })},
      {"spectrum must be below eigenpairs", with(tm_heat_describe_options_init, [](auto& l) { l.spectrum = 60; })},
      {"min_time", with(tm_heat_describe_options_init, [](auto& l) { l.min_time = 0; })},
  };
  tm_status st;
  for (const DescribeCase& c : describe_cases) {
    SCOPED_TRACE(c.needle);
    tm_describe_options o = heat_describe();
    c.set(o, link);
    f.saved(&o, &st);
    EXPECT_EQ(st, TM_ERROR_INVALID_ARGUMENT);
    EXPECT_NE(f.message().find(c.needle), std::string::npos) << f.message();
  }
  // The shared fields keep their names in the messages.
  tm_describe_options o = heat_describe();
  o.strings_sdf_rays = 0;
  f.saved(&o, &st);
  EXPECT_EQ(st, TM_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(f.message().find("strings_sdf_rays must be in [1, 1024]"), std::string::npos) << f.message();
  o = heat_describe();
  o.seed_count = 1;
  f.saved(&o, &st);
  EXPECT_NE(f.message().find("seed_count must be in [2, 64]"), std::string::npos) << f.message();
  // The library's checks name them too (check_mrg_feature_options, check_d2_options).
  o = heat_describe();
  o.mrg_base_vertices = 65537;
  f.saved(&o, &st);
  EXPECT_EQ(st, TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(f.message(), "mrg_base_vertices must be in [1, 65536]");
  o = heat_describe();
  o.d2_bins = 0;
  f.saved(&o, &st);
  EXPECT_EQ(st, TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(f.message(), "d2_bins must be in [1, 4096]");

  struct DistanceCase {
    const char* link;
    const char* field;
    std::function<void(tm_distance_options&, std::vector<unsigned char>&)> set;
  };
  const auto dwith = [&](auto init, auto change) {
    return [init, change](tm_distance_options& o, std::vector<unsigned char>& buf) {
      auto l = init_link(init);
      change(l);
      std::memcpy(buf.data(), &l, sizeof l);
      o.next = buf.data();
    };
  };
  const double nan = std::nan("");
  const std::vector<DistanceCase> distance_cases = {
      {"tm_heat_distance_options", "spectrum_weight",
       dwith(tm_heat_distance_options_init, [](auto& l) { l.spectrum_weight = -0.1; })},
      {"tm_fused_distance_options", "strings_weight",
       dwith(tm_fused_distance_options_init, [nan](auto& l) { l.strings_weight = nan; })},
      {"tm_fused_distance_options", "heat_exponent",
       dwith(tm_fused_distance_options_init, [](auto& l) { l.heat_exponent = -1; })},
      {"tm_mlsd_distance_options", "w_t", dwith(tm_mlsd_distance_options_init, [](auto& l) { l.w_t = 1.5; })},
      {"tm_mlsd_distance_options", "w_s", dwith(tm_mlsd_distance_options_init, [](auto& l) { l.w_s = -0.5; })},
      {"tm_strings_distance_options", "alpha", dwith(tm_strings_distance_options_init, [](auto& l) { l.alpha = -1; })},
      {"tm_mrg_distance_options", "weight", dwith(tm_mrg_distance_options_init, [](auto& l) { l.weight = 2; })},
  };
  for (const DistanceCase& c : distance_cases) {
    SCOPED_TRACE(c.field);
    tm_distance_options t = distance_defaults();
    c.set(t, link);
    EXPECT_EQ(p.distance_status(&t), TM_ERROR_INVALID_ARGUMENT);  // heat signatures: every link is checked
    EXPECT_NE(f.message().find(c.link), std::string::npos) << f.message();
    EXPECT_NE(f.message().find(c.field), std::string::npos) << f.message();
  }
  // A shared distance field is checked even when a link replaces it (a struct of garbage is
  // refused before its next is followed).
  auto l = init_link(tm_mlsd_distance_options_init);
  tm_distance_options t = distance_defaults();
  t.mlsd_w_t = 2;
  t.next = &l;
  EXPECT_EQ(p.distance_status(&t), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(f.message().find("w_t"), std::string::npos) << f.message();
}

// ---------------------------------------------------------------------------------------------
// Older callers

TEST(CApiKindOptions, a_caller_of_an_older_describe_layout_chains_nothing) {
  // 0.3.0's tm_describe_options ended at heat_spectrum (116 bytes, sizeof 120): whatever lies
  // where `next` is now is not read.
  Fixture f;
  tm_describe_options o = heat_describe();
  const std::string plain = f.saved_ok(&o);
  std::vector<unsigned char> old(sizeof(tm_describe_options));
  std::memcpy(old.data(), &o, sizeof o);
  std::memset(old.data() + offsetof(tm_describe_options, next), 0xFF, sizeof(void*));
  const uint32_t size = 120;
  std::memcpy(old.data(), &size, sizeof size);
  EXPECT_EQ(f.saved_ok(reinterpret_cast<const tm_describe_options*>(old.data())), plain);
}

TEST(CApiKindOptions, a_distance_struct_of_the_0_4_0_layout_chains_nothing) {
  // 0.4.0's tm_distance_options ended at heat_spectrum_weight (96 bytes): a pointer to a valid
  // link where `next` is now is not followed, and the distance is the shared fields'.
  Fixture f;
  Pair p(f.ctx, TM_SIGNATURE_HEAT);
  auto l = init_link(tm_heat_distance_options_init);
  l.spectrum_weight = 0.5;
  tm_distance_options o;
  ASSERT_EQ(tm_distance_options_init(&o, 96), TM_OK);
  EXPECT_EQ(o.struct_size, 96u);
  o.next = &l;
  EXPECT_EQ(p.distance(&o), p.distance(nullptr));
  o.struct_size = sizeof o;  // the same bytes as 0.5.0's layout: the link is read
  EXPECT_NE(p.distance(&o), p.distance(nullptr));
  tm_distance_options shared = distance_defaults();
  shared.heat_spectrum_weight = 0.5;
  EXPECT_EQ(p.distance(&o), p.distance(&shared));
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// TreeSha (0.6.0)

// Its links start from the library's defaults; a describe link changes the tree and a distance
// link the distance, each checked; an index of the kind keeps its kernel widths across a save.
TEST(CApiKindOptions, treesha_links_reach_describe_distance_and_the_saved_index) {
  expect_link_init(tm_treesha_describe_options_init, TM_OPTIONS_TREESHA_DESCRIBE, "tm_treesha_describe_options");
  expect_link_init(tm_treesha_distance_options_init, TM_OPTIONS_TREESHA_DISTANCE, "tm_treesha_distance_options");
  const auto dl = init_link(tm_treesha_describe_options_init);
  const topomatch::TreeShaOptions t;
  EXPECT_EQ(dl.eigenpairs, t.eigenpairs);
  EXPECT_EQ(dl.times, t.times);
  EXPECT_EQ(dl.min_time_factor, t.min_time_factor);
  EXPECT_EQ(dl.max_time_factor, t.max_time_factor);
  EXPECT_EQ(dl.persistence, t.persistence);
  const auto kl = init_link(tm_treesha_distance_options_init);
  const topomatch::GraphKernelOptions g;
  EXPECT_EQ(kl.sigma_degree, g.sigma_degree);
  EXPECT_EQ(kl.sigma_area, g.sigma_area);
  EXPECT_EQ(kl.sigma_edge, g.sigma_edge);

  tm_context* ctx = nullptr;
  ASSERT_EQ(tm_context_create(nullptr, &ctx), TM_OK);
  {
    const Pair p(ctx, TM_SIGNATURE_TREESHA);
    ASSERT_TRUE(p.a && p.b);
    const double d0 = p.distance(nullptr);
    tm_distance_options o = distance_defaults();
    auto wide = kl;
    wide.sigma_area = 1.0;
    o.next = &wide;
    const double d1 = p.distance(&o);
    EXPECT_GT(d0, 0.0);
    EXPECT_GE(d1, 0.0);
    EXPECT_NE(d0, d1);
    auto bad = kl;
    bad.sigma_edge = 0;
    o.next = &bad;
    EXPECT_EQ(p.distance_status(&o), TM_ERROR_INVALID_ARGUMENT);
    EXPECT_NE(std::string(tm_context_last_error(ctx)).find("tm_treesha_distance_options"), std::string::npos)
        << tm_context_last_error(ctx);

    // Four scales instead of ten: another tree; a persistence above 1 is refused.
    tm_describe_options d = describe_of(TM_SIGNATURE_TREESHA);
    auto four = dl;
    four.times = 4;
    d.next = &four;
    tm_mesh* m = creature(ctx, 1);
    tm_signature* s4 = nullptr;
    ASSERT_EQ(tm_signature_compute(ctx, m, &d, &s4), TM_OK) << tm_context_last_error(ctx);
    size_t n4 = 0, n10 = 0;
    ASSERT_EQ(tm_signature_serialize(ctx, s4, nullptr, 0, &n4), TM_OK);
    ASSERT_EQ(tm_signature_serialize(ctx, p.a, nullptr, 0, &n10), TM_OK);
    EXPECT_NE(n4, n10);
    auto high = dl;
    high.persistence = 2;
    d.next = &high;
    tm_signature* refused = nullptr;
    EXPECT_EQ(tm_signature_compute(ctx, m, &d, &refused), TM_ERROR_INVALID_ARGUMENT);
    EXPECT_EQ(refused, nullptr);
    tm_signature_destroy(s4);
    tm_mesh_destroy(m);

    // The index: exact distances with the wide kernel, kept by the saved form and read back.
    tm_index_options io;
    tm_index_options_init(&io, sizeof io);
    io.kind = TM_SIGNATURE_TREESHA;
    tm_distance_options od = distance_defaults();
    od.next = &wide;
    io.distance = &od;
    tm_index* ix = nullptr;
    ASSERT_EQ(tm_index_create(ctx, &io, &ix), TM_OK) << tm_context_last_error(ctx);
    ASSERT_EQ(tm_index_add(ctx, ix, 1, p.a), TM_OK) << tm_context_last_error(ctx);
    ASSERT_EQ(tm_index_add(ctx, ix, 2, p.b), TM_OK) << tm_context_last_error(ctx);
    size_t bytes = 0;
    ASSERT_EQ(tm_index_serialize(ctx, ix, nullptr, 0, &bytes), TM_OK);
    std::vector<unsigned char> saved(bytes);
    ASSERT_EQ(tm_index_serialize(ctx, ix, saved.data(), saved.size(), &bytes), TM_OK);
    tm_index* back = nullptr;
    ASSERT_EQ(tm_index_deserialize(ctx, saved.data(), saved.size(), &back), TM_OK) << tm_context_last_error(ctx);
    for (const tm_index* each : {static_cast<const tm_index*>(ix), static_cast<const tm_index*>(back)}) {
      tm_index_hit hits[2];
      size_t count = 0;
      ASSERT_EQ(tm_index_knn(ctx, each, p.a, 2, hits, 2, &count, nullptr), TM_OK) << tm_context_last_error(ctx);
      ASSERT_EQ(count, 2u);
      EXPECT_EQ(hits[0].id, 1u);
      EXPECT_EQ(hits[0].distance, 0.0);
      EXPECT_EQ(hits[1].id, 2u);
      EXPECT_EQ(hits[1].distance, d1);
    }
    tm_distance_options got = distance_defaults();
    auto got_link = kl;
    got.next = &got_link;
    ASSERT_EQ(tm_index_get_distance_options(ctx, back, &got), TM_OK) << tm_context_last_error(ctx);
    EXPECT_EQ(got_link.sigma_area, 1.0);
    EXPECT_EQ(got_link.sigma_degree, kl.sigma_degree);
    tm_index_destroy(back);
    tm_index_destroy(ix);
  }
  tm_context_destroy(ctx);
}
