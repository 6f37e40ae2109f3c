// Per-kind options chained from tm_describe_options.next (0.4.0): the heat kind's link reaches the
// descriptor (its time and quantile counts show in the saved form), replaces the shared heat
// fields, and every malformed chain is refused with a message instead of being read past.
#include "topomatch.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "signature/heat_kernel.h"

namespace {

struct Fixture {
  tm_context* ctx = nullptr;
  tm_mesh* mesh = nullptr;
  Fixture() {
    EXPECT_EQ(tm_context_create(nullptr, &ctx), TM_OK);
    tm_creature_options o;
    tm_creature_options_init(&o, sizeof o);
    o.creature = TM_CREATURE_HAND;
    o.resolution = 40;
    EXPECT_EQ(tm_mesh_create_creature(ctx, &o, nullptr, &mesh), TM_OK) << tm_context_last_error(ctx);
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
};

uint32_t u32_at(const std::string& b, size_t at) {
  uint32_t v = 0;
  std::memcpy(&v, b.data() + at, sizeof v);
  return v;
}

tm_describe_options heat_describe() {
  tm_describe_options o;
  tm_describe_options_init(&o, sizeof o);
  o.kind = TM_SIGNATURE_HEAT;
  return o;
}

TEST(CApiKindOptions, heat_init_gives_the_library_defaults) {
  tm_heat_describe_options h;
  std::memset(&h, 0xAB, sizeof h);
  ASSERT_EQ(tm_heat_describe_options_init(&h, sizeof h), TM_OK);
  const topomatch::HeatKernelOptions d;
  EXPECT_EQ(h.struct_size, sizeof h);
  EXPECT_EQ(h.type, static_cast<uint32_t>(TM_OPTIONS_HEAT_DESCRIBE));
  EXPECT_EQ(h.next, nullptr);
  EXPECT_EQ(h.eigenpairs, d.eigenpairs);
  EXPECT_EQ(h.times, d.times);
  EXPECT_EQ(h.min_time, d.min_time);
  EXPECT_EQ(h.max_time, d.max_time);
  EXPECT_EQ(h.quantiles, d.quantiles);
  EXPECT_EQ(h.spectrum, d.spectrum);
  EXPECT_EQ(tm_heat_describe_options_init(nullptr, sizeof h), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_EQ(tm_heat_describe_options_init(&h, offsetof(tm_heat_describe_options, spectrum)), TM_ERROR_INVALID_ARGUMENT);
}

TEST(CApiKindOptions, a_default_heat_link_changes_nothing) {
  Fixture f;
  tm_status st;
  tm_describe_options o = heat_describe();
  const std::string plain = f.saved(&o, &st);
  ASSERT_EQ(st, TM_OK) << tm_context_last_error(f.ctx);
  tm_heat_describe_options h;
  tm_heat_describe_options_init(&h, sizeof h);
  o.next = &h;
  EXPECT_EQ(f.saved(&o, &st), plain);
  EXPECT_EQ(st, TM_OK) << tm_context_last_error(f.ctx);
}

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

TEST(CApiKindOptions, bad_links_are_refused_with_a_message) {
  Fixture f;
  tm_describe_options o = heat_describe();
  tm_heat_describe_options h, h2;
  tm_heat_describe_options_init(&h, sizeof h);
  tm_heat_describe_options_init(&h2, sizeof h2);
  tm_status st;
  const auto refused = [&](const char* needle) {
    f.saved(&o, &st);
    EXPECT_EQ(st, TM_ERROR_INVALID_ARGUMENT) << needle;
    EXPECT_NE(std::string(tm_context_last_error(f.ctx)).find(needle), std::string::npos)
        << tm_context_last_error(f.ctx);
  };
  o.next = &h;
  h.times = 0;
  refused("times must be in [1, 64]");
  tm_heat_describe_options_init(&h, sizeof h);
  h.spectrum = h.eigenpairs;
  refused("spectrum must be below eigenpairs");
  tm_heat_describe_options_init(&h, sizeof h);
  h.min_time = 0;
  refused("min_time");
  tm_heat_describe_options_init(&h, sizeof h);
  h.struct_size = 8;
  refused("tm_heat_describe_options.struct_size");
  tm_heat_describe_options_init(&h, sizeof h);
  h.type = 99;
  refused("unknown options type 99");
  tm_heat_describe_options_init(&h, sizeof h);
  h.next = &h2;
  refused("given twice");
  h.next = &h;  // a loop ends at the second visit (and any chain after 16 links, once there are more types)
  refused("given twice");
  // A bad link is refused for any kind: the chain is read before the kind is looked at.
  h.next = nullptr;
  h.type = 99;
  o.kind = TM_SIGNATURE_D2;
  refused("unknown options type");
}

TEST(CApiKindOptions, a_caller_of_an_older_layout_chains_nothing) {
  // 0.3.0's tm_describe_options ended at heat_spectrum (116 bytes, sizeof 120): whatever lies
  // where `next` is now is not read.
  Fixture f;
  tm_describe_options o = heat_describe();
  tm_status st;
  const std::string plain = f.saved(&o, &st);
  ASSERT_EQ(st, TM_OK);
  std::vector<unsigned char> old(sizeof(tm_describe_options));
  std::memcpy(old.data(), &o, sizeof o);
  std::memset(old.data() + offsetof(tm_describe_options, next), 0xFF, sizeof(void*));
  const uint32_t size = 120;
  std::memcpy(old.data(), &size, sizeof size);
  EXPECT_EQ(f.saved(reinterpret_cast<const tm_describe_options*>(old.data()), &st), plain);
  EXPECT_EQ(st, TM_OK) << tm_context_last_error(f.ctx);
}

}  // namespace
