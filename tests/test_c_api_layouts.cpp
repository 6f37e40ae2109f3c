// Every released layout of every struct the C ABI reads or writes, as hosts built against the old
// headers pass them: struct_size is that header's sizeof, and the bytes after its last field (its
// tail padding, and whatever follows in the host's memory) are not the library's to read or write.
// The sizes are literals from the headers of git history (x86-64), not the current sizeof.
#include "topomatch.h"

#include <gtest/gtest.h>
#include "support/c_describe.h"

#include <cstddef>
#include <cstring>
#include <string>
#include <vector>

namespace {

constexpr unsigned char kCanary = 0xab;

struct Context {
  tm_context* ctx = nullptr;
  Context() { EXPECT_EQ(tm_context_create(nullptr, &ctx), TM_OK); }
  ~Context() { tm_context_destroy(ctx); }
};

// One released layout: the end of its last field and the sizeof its header gave.
struct Layout {
  size_t end;
  size_t size;
};

const std::vector<Layout> kDescribeLayouts = {{24, 24},   {80, 80},   {100, 104}, {108, 112},
                                              {116, 120}, {128, 128}, {132, 136}};  // 0.5.0: proxy_vertices
const std::vector<Layout> kDistanceLayouts = {{40, 40}, {56, 56}, {64, 64}, {72, 72},
                                              {80, 80}, {88, 88}, {96, 96}, {104, 104}};  // 0.5.0: next
const std::vector<Layout> kMeshOptionsLayouts = {{56, 56}, {64, 64}};

// A struct as an old host holds it: inited with the old size, then the bytes from the layout's end
// filled with `tail` (garbage or zeros in its padding and beyond).
template <class T>
struct OldStruct {
  alignas(T) unsigned char buf[sizeof(T) + 64];
  T* get() { return reinterpret_cast<T*>(buf); }
};

template <class T>
void init_old(OldStruct<T>& s, tm_status (*init)(T*, size_t), const Layout& l, unsigned char tail) {
  std::memset(s.buf, kCanary, sizeof s.buf);
  ASSERT_EQ(init(s.get(), l.size), TM_OK) << l.size;
  ASSERT_EQ(s.get()->struct_size, l.size);
  for (size_t i = l.end; i < sizeof s.buf; ++i) ASSERT_EQ(s.buf[i], kCanary) << "init wrote byte " << i;
  std::memset(s.buf + l.end, tail, sizeof s.buf - l.end);
}

tm_mesh* hand(tm_context* ctx) {
  tm_creature_options co;
  EXPECT_EQ(tm_creature_options_init(&co, sizeof co), TM_OK);
  co.creature = TM_CREATURE_HAND;
  co.resolution = 40;
  tm_mesh* mesh = nullptr;
  EXPECT_EQ(tm_mesh_create_creature(ctx, &co, nullptr, &mesh), TM_OK) << tm_context_last_error(ctx);
  return mesh;
}

std::vector<unsigned char> bytes_of(tm_context* ctx, const tm_signature* s) {
  size_t n = 0;
  EXPECT_EQ(tm_signature_serialize(ctx, s, nullptr, 0, &n), TM_OK);
  std::vector<unsigned char> b(n);
  EXPECT_EQ(tm_signature_serialize(ctx, s, b.data(), n, &n), TM_OK);
  return b;
}

}  // namespace

// The layouts the library holds are the header's: the newest ends at the last field.
TEST(CApiLayouts, newest_layouts_end_at_the_headers_last_field) {
  EXPECT_EQ(kDescribeLayouts.back().end, offsetof(tm_describe_options, proxy_vertices) + sizeof(uint32_t));
  EXPECT_EQ(kDescribeLayouts.back().size, sizeof(tm_describe_options));
  EXPECT_EQ(kDistanceLayouts.back().end, sizeof(tm_distance_options));
  EXPECT_EQ(kDistanceLayouts.back().end, offsetof(tm_distance_options, next) + sizeof(void*));
  EXPECT_EQ(kMeshOptionsLayouts.back().end, sizeof(tm_mesh_options));
}

// Issue 20: the 112-byte tm_describe_options (the layout ending at mrg_base_vertices, whose tail
// padding is where heat_eigenpairs now sits) with its padding zeroed describes BDLA like the
// defaults; read as the current struct it would be heat_eigenpairs = 0, refused.
TEST(CApiLayouts, describe_options_of_112_bytes_with_a_zeroed_tail_describe_bdla) {
  Context c;
  tm_mesh* mesh = hand(c.ctx);
  ASSERT_NE(mesh, nullptr);
  OldStruct<tm_describe_options> old;
  init_old(old, tm_describe_options_init, {108, 112}, 0);
  old.get()->kind = TM_SIGNATURE_BDLA;  // the host names its kind (the default is heat since 0.3.0)
  tm_signature *a = nullptr, *b = nullptr;
  ASSERT_EQ(tm_signature_compute(c.ctx, mesh, old.get(), &a), TM_OK) << tm_context_last_error(c.ctx);
  ASSERT_EQ(tm_signature_compute(c.ctx, mesh, topomatch::testing::bdla_describe(), &b), TM_OK);
  EXPECT_EQ(bytes_of(c.ctx, a), bytes_of(c.ctx, b));
  tm_signature_destroy(a);
  tm_signature_destroy(b);

  // The same bytes as a current struct: heat_eigenpairs = 0 is refused, so the test bites.
  tm_describe_options current;
  std::memcpy(&current, old.buf, sizeof current);
  current.struct_size = sizeof current;
  tm_signature* g = nullptr;
  EXPECT_EQ(tm_signature_compute(c.ctx, mesh, &current, &g), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tm_context_last_error(c.ctx)).find("heat_eigenpairs"), std::string::npos);
  tm_mesh_destroy(mesh);
}

// Every past describe layout with garbage after it: the signature is the one of the defaults for
// the fields it lacks (the heat kind, whose options came last, shows it for every layout).
TEST(CApiLayouts, every_past_describe_layout_reads_only_its_fields) {
  Context c;
  tm_mesh* mesh = hand(c.ctx);
  ASSERT_NE(mesh, nullptr);
  tm_describe_options full;
  ASSERT_EQ(tm_describe_options_init(&full, sizeof full), TM_OK);
  full.kind = TM_SIGNATURE_HEAT;
  tm_signature* want = nullptr;
  ASSERT_EQ(tm_signature_compute(c.ctx, mesh, &full, &want), TM_OK) << tm_context_last_error(c.ctx);
  for (const Layout& l : kDescribeLayouts) {
    for (unsigned char tail : {static_cast<unsigned char>(0), kCanary}) {
      SCOPED_TRACE(std::to_string(l.size) + " bytes, tail " + std::to_string(tail));
      OldStruct<tm_describe_options> old;
      init_old(old, tm_describe_options_init, l, tail);
      old.get()->kind = TM_SIGNATURE_HEAT;
      tm_signature* got = nullptr;
      ASSERT_EQ(tm_signature_compute(c.ctx, mesh, old.get(), &got), TM_OK) << tm_context_last_error(c.ctx);
      EXPECT_EQ(bytes_of(c.ctx, got), bytes_of(c.ctx, want));
      tm_signature_destroy(got);
    }
  }
  // A field of the caller's layout is read: the 120-byte layout's heat_spectrum.
  OldStruct<tm_describe_options> old;
  init_old(old, tm_describe_options_init, {116, 120}, kCanary);
  old.get()->kind = TM_SIGNATURE_HEAT;
  old.get()->heat_spectrum = 0;
  tm_signature* no_spectrum = nullptr;
  ASSERT_EQ(tm_signature_compute(c.ctx, mesh, old.get(), &no_spectrum), TM_OK);
  EXPECT_NE(bytes_of(c.ctx, no_spectrum), bytes_of(c.ctx, want));
  tm_signature_destroy(no_spectrum);
  tm_signature_destroy(want);
  tm_mesh_destroy(mesh);
}

// Every past distance layout with garbage after it (0xab.. is a negative double: refused if read).
TEST(CApiLayouts, every_past_distance_layout_reads_only_its_fields) {
  Context c;
  tm_mesh* mesh = hand(c.ctx);
  ASSERT_NE(mesh, nullptr);
  tm_signature* s[2] = {nullptr, nullptr};
  tm_describe_options d;
  ASSERT_EQ(tm_describe_options_init(&d, sizeof d), TM_OK);
  d.kind = TM_SIGNATURE_HEAT;
  ASSERT_EQ(tm_signature_compute(c.ctx, mesh, &d, &s[0]), TM_OK);
  d.heat_eigenpairs = 40;
  ASSERT_EQ(tm_signature_compute(c.ctx, mesh, &d, &s[1]), TM_OK);
  double want = -1;
  ASSERT_EQ(tm_signature_distance(c.ctx, s[0], s[1], nullptr, &want), TM_OK);
  EXPECT_GT(want, 0.0);
  for (const Layout& l : kDistanceLayouts) {
    SCOPED_TRACE(l.size);
    OldStruct<tm_distance_options> old;
    init_old(old, tm_distance_options_init, l, kCanary);
    double got = -2;
    ASSERT_EQ(tm_signature_distance(c.ctx, s[0], s[1], old.get(), &got), TM_OK) << tm_context_last_error(c.ctx);
    EXPECT_EQ(got, want);
  }
  for (tm_signature* x : s) tm_signature_destroy(x);
  tm_mesh_destroy(mesh);
}

// Below the first release's size: refused with a message naming the struct, for reads and writes.
TEST(CApiLayouts, sizes_below_the_first_release_are_refused) {
  Context c;
  tm_mesh* mesh = hand(c.ctx);
  ASSERT_NE(mesh, nullptr);
  tm_describe_options d;
  ASSERT_EQ(tm_describe_options_init(&d, sizeof d), TM_OK);
  d.struct_size = 23;
  tm_signature* sig = nullptr;
  EXPECT_EQ(tm_signature_compute(c.ctx, mesh, &d, &sig), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tm_context_last_error(c.ctx)).find("tm_describe_options.struct_size"), std::string::npos);
  EXPECT_EQ(tm_describe_options_init(&d, 23), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tm_context_last_error(nullptr)).find("below the first release's 24"), std::string::npos);

  tm_centre_result r;
  std::memset(&r, 0, sizeof r);
  r.struct_size = 19;
  EXPECT_EQ(tm_mesh_surface_centre(c.ctx, mesh, TM_GEODESIC_DIJKSTRA, 0, &r), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tm_context_last_error(c.ctx)).find("tm_centre_result.struct_size"), std::string::npos);
  tm_mesh_info info;
  std::memset(&info, 0, sizeof info);
  info.struct_size = 167;
  EXPECT_EQ(tm_mesh_get_info(c.ctx, mesh, &info), TM_ERROR_INVALID_ARGUMENT);
  tm_mesh_options mo;
  ASSERT_EQ(tm_mesh_options_init(&mo, sizeof mo), TM_OK);
  mo.struct_size = 55;
  tm_mesh* m2 = nullptr;
  EXPECT_EQ(tm_mesh_create_creature(c.ctx, nullptr, &mo, &m2), TM_ERROR_INVALID_ARGUMENT);
  tm_mesh_destroy(mesh);
}

// Results are written only up to the caller's layout: the centre result of 0.1's 24 bytes ends at
// 20 (its tail padding is the caller's), and a larger future struct keeps the bytes past ours.
TEST(CApiLayouts, results_are_written_only_up_to_the_callers_layout) {
  Context c;
  tm_mesh* mesh = hand(c.ctx);
  ASSERT_NE(mesh, nullptr);
  tm_centre_result want;
  std::memset(&want, 0, sizeof want);
  want.struct_size = sizeof want;
  ASSERT_EQ(tm_mesh_surface_centre(c.ctx, mesh, TM_GEODESIC_DIJKSTRA, 0, &want), TM_OK);
  EXPECT_GT(want.evaluations, 0u);
  for (size_t size : {size_t{20}, size_t{24}, sizeof(tm_centre_result) + 32}) {
    SCOPED_TRACE(size);
    OldStruct<tm_centre_result> r;
    std::memset(r.buf, kCanary, sizeof r.buf);
    r.get()->struct_size = static_cast<uint32_t>(size);
    ASSERT_EQ(tm_mesh_surface_centre(c.ctx, mesh, TM_GEODESIC_DIJKSTRA, 0, r.get()), TM_OK);
    EXPECT_EQ(r.get()->struct_size, std::min(size, sizeof(tm_centre_result)));
    EXPECT_EQ(r.get()->vertex, want.vertex);
    EXPECT_EQ(r.get()->integral_geodesic, want.integral_geodesic);
    EXPECT_EQ(r.get()->evaluations, want.evaluations);
    for (size_t i = 20; i < sizeof r.buf; ++i) ASSERT_EQ(r.buf[i], kCanary) << "byte " << i;
  }

  OldStruct<tm_mesh_info> info;
  std::memset(info.buf, kCanary, sizeof info.buf);
  info.get()->struct_size = 168 + 40;
  ASSERT_EQ(tm_mesh_get_info(c.ctx, mesh, info.get()), TM_OK);
  EXPECT_EQ(info.get()->struct_size, 168u);
  EXPECT_EQ(info.get()->genus, 0);
  for (size_t i = 168; i < sizeof info.buf; ++i) ASSERT_EQ(info.buf[i], kCanary) << "byte " << i;

  // The index's distance options into every past distance layout.
  tm_index* index = nullptr;
  ASSERT_EQ(tm_index_create(c.ctx, nullptr, &index), TM_OK);
  tm_distance_options defaults;
  ASSERT_EQ(tm_distance_options_init(&defaults, sizeof defaults), TM_OK);
  for (const Layout& l : kDistanceLayouts) {
    SCOPED_TRACE(l.size);
    OldStruct<tm_distance_options> d;
    std::memset(d.buf, kCanary, sizeof d.buf);
    d.get()->struct_size = static_cast<uint32_t>(l.size);
    // A layout with next must say where its links are (none here); an older one's bytes there are not read.
    if (l.end >= offsetof(tm_distance_options, next) + sizeof(void*)) d.get()->next = nullptr;
    ASSERT_EQ(tm_index_get_distance_options(c.ctx, index, d.get()), TM_OK) << tm_context_last_error(c.ctx);
    EXPECT_EQ(d.get()->struct_size, l.size);
    EXPECT_EQ(std::memcmp(d.buf + 8, reinterpret_cast<const unsigned char*>(&defaults) + 8, l.end - 8), 0);
    for (size_t i = l.end; i < sizeof d.buf; ++i) ASSERT_EQ(d.buf[i], kCanary) << "byte " << i;
  }
  OldStruct<tm_index_info> ii;
  std::memset(ii.buf, kCanary, sizeof ii.buf);
  ii.get()->struct_size = 48;
  ASSERT_EQ(tm_index_get_info(c.ctx, index, ii.get()), TM_OK);
  EXPECT_EQ(ii.get()->entries, 0u);
  for (size_t i = 48; i < sizeof ii.buf; ++i) ASSERT_EQ(ii.buf[i], kCanary) << "byte " << i;
  ii.get()->struct_size = 47;
  EXPECT_EQ(tm_index_get_info(c.ctx, index, ii.get()), TM_ERROR_INVALID_ARGUMENT);
  tm_index_destroy(index);
  tm_mesh_destroy(mesh);
}

// Every init at every past layout: the defaults of that layout's fields, nothing after its end.
TEST(CApiLayouts, every_init_at_every_past_layout_writes_that_layouts_fields) {
  tm_describe_options full_d;
  std::memset(&full_d, 0, sizeof full_d);
  ASSERT_EQ(tm_describe_options_init(&full_d, sizeof full_d), TM_OK);
  for (const Layout& l : kDescribeLayouts) {
    OldStruct<tm_describe_options> s;
    init_old(s, tm_describe_options_init, l, kCanary);
    EXPECT_EQ(std::memcmp(s.buf + 4, reinterpret_cast<const unsigned char*>(&full_d) + 4, l.end - 4), 0) << l.size;
  }
  tm_distance_options full_t;
  std::memset(&full_t, 0, sizeof full_t);
  ASSERT_EQ(tm_distance_options_init(&full_t, sizeof full_t), TM_OK);
  for (const Layout& l : kDistanceLayouts) {
    OldStruct<tm_distance_options> s;
    init_old(s, tm_distance_options_init, l, kCanary);
    EXPECT_EQ(std::memcmp(s.buf + 8, reinterpret_cast<const unsigned char*>(&full_t) + 8, l.end - 8), 0) << l.size;
  }
  tm_mesh_options full_m;
  std::memset(&full_m, 0, sizeof full_m);
  ASSERT_EQ(tm_mesh_options_init(&full_m, sizeof full_m), TM_OK);
  for (const Layout& l : kMeshOptionsLayouts) {
    OldStruct<tm_mesh_options> s;
    init_old(s, tm_mesh_options_init, l, kCanary);
    EXPECT_EQ(std::memcmp(s.buf + 4, reinterpret_cast<const unsigned char*>(&full_m) + 4, l.end - 4), 0) << l.size;
  }
  // One-layout structs, at their only size.
  OldStruct<tm_context_options> co;
  init_old(co, tm_context_options_init, {24, 24}, kCanary);
  OldStruct<tm_mesh_view> mv;
  init_old(mv, tm_mesh_view_init, {56, 56}, kCanary);
  OldStruct<tm_creature_options> cr;
  init_old(cr, tm_creature_options_init, {48, 48}, kCanary);
  OldStruct<tm_batch_options> ba;
  init_old(ba, tm_batch_options_init, {24, 24}, kCanary);
  OldStruct<tm_index_options> io;
  init_old(io, tm_index_options_init, {48, 48}, kCanary);
}

// The links of 0.4.0 and 0.5.0 (chained from the describe and distance options) and 0.5.0's
// tm_capabilities_info: each link has one released layout, written by its init only up to it.
TEST(CApiLayouts, every_link_has_its_released_layout) {
  EXPECT_EQ(sizeof(tm_options_link), 16u);
  EXPECT_EQ(offsetof(tm_options_link, next), 8u);
  EXPECT_EQ(sizeof(tm_heat_describe_options), 48u);
  EXPECT_EQ(sizeof(tm_bdla_describe_options), 40u);
  EXPECT_EQ(sizeof(tm_d2_describe_options), 32u);
  EXPECT_EQ(sizeof(tm_mlsd_describe_options), 32u);
  EXPECT_EQ(sizeof(tm_strings_describe_options), 56u);
  EXPECT_EQ(sizeof(tm_mrg_describe_options), 24u);
  EXPECT_EQ(sizeof(tm_heat_distance_options), 24u);
  EXPECT_EQ(sizeof(tm_fused_distance_options), 32u);
  EXPECT_EQ(sizeof(tm_mlsd_distance_options), 32u);
  EXPECT_EQ(sizeof(tm_strings_distance_options), 24u);
  EXPECT_EQ(sizeof(tm_mrg_distance_options), 24u);
  EXPECT_EQ(sizeof(tm_capabilities_info), 56u);
  EXPECT_EQ(offsetof(tm_capabilities_info, options_types), 48u);
  OldStruct<tm_heat_describe_options> hd;
  init_old(hd, tm_heat_describe_options_init, {48, 48}, kCanary);
  OldStruct<tm_bdla_describe_options> bd;
  init_old(bd, tm_bdla_describe_options_init, {40, 40}, kCanary);
  OldStruct<tm_d2_describe_options> dd;
  init_old(dd, tm_d2_describe_options_init, {32, 32}, kCanary);
  OldStruct<tm_mlsd_describe_options> md;
  init_old(md, tm_mlsd_describe_options_init, {32, 32}, kCanary);
  OldStruct<tm_strings_describe_options> sd;
  init_old(sd, tm_strings_describe_options_init, {56, 56}, kCanary);
  OldStruct<tm_mrg_describe_options> rd;
  init_old(rd, tm_mrg_describe_options_init, {24, 24}, kCanary);
  OldStruct<tm_heat_distance_options> hx;
  init_old(hx, tm_heat_distance_options_init, {24, 24}, kCanary);
  OldStruct<tm_fused_distance_options> fx;
  init_old(fx, tm_fused_distance_options_init, {32, 32}, kCanary);
  OldStruct<tm_mlsd_distance_options> mx;
  init_old(mx, tm_mlsd_distance_options_init, {32, 32}, kCanary);
  OldStruct<tm_strings_distance_options> sx;
  init_old(sx, tm_strings_distance_options_init, {24, 24}, kCanary);
  OldStruct<tm_mrg_distance_options> rx;
  init_old(rx, tm_mrg_distance_options_init, {24, 24}, kCanary);
  // A newer (larger) link keeps the bytes past the library's struct; struct_size says how many it knows.
  OldStruct<tm_mlsd_distance_options> big;
  std::memset(big.buf, kCanary, sizeof big.buf);
  ASSERT_EQ(tm_mlsd_distance_options_init(big.get(), sizeof big.buf), TM_OK);
  EXPECT_EQ(big.get()->struct_size, sizeof(tm_mlsd_distance_options));
  for (size_t i = sizeof(tm_mlsd_distance_options); i < sizeof big.buf; ++i) ASSERT_EQ(big.buf[i], kCanary) << i;
}

namespace {

// 0.5.0's index structs: tm_index_options gains refine_factor after the 4 bytes of padding 0.3.0
// and 0.4.0 left (never read, so an old host's garbage there changes nothing); tm_index_info gains
// exact and refine_factor, tm_index_query_stats refined.
TEST(CApiLayouts, index_structs_of_every_release) {
  EXPECT_EQ(sizeof(tm_index_options), 64u);
  EXPECT_EQ(offsetof(tm_index_options, refine_factor), 56u);
  EXPECT_EQ(sizeof(tm_index_info), 64u);
  EXPECT_EQ(offsetof(tm_index_info, exact), 56u);
  EXPECT_EQ(sizeof(tm_index_query_stats), 48u);
  Context c;
  for (const Layout& l : {Layout{48, 48}, Layout{52, 56}, Layout{60, 64}}) {
    SCOPED_TRACE(l.size);
    OldStruct<tm_index_options> io;
    init_old(io, tm_index_options_init, l, kCanary);  // the bytes past the layout: 0xab
    if (l.end >= 52) io.get()->kind = TM_SIGNATURE_FUSED;
    tm_index* index = nullptr;
    ASSERT_EQ(tm_index_create(c.ctx, io.get(), &index), TM_OK) << tm_context_last_error(c.ctx);
    tm_index_info info;
    info.struct_size = sizeof info;
    ASSERT_EQ(tm_index_get_info(c.ctx, index, &info), TM_OK);
    EXPECT_EQ(info.kind, l.end >= 52 ? TM_SIGNATURE_FUSED : TM_SIGNATURE_BDLA);  // 0.2.0's layout: BDLA
    EXPECT_EQ(info.exact, l.end >= 52 ? 0 : 1);
    EXPECT_EQ(info.refine_factor, l.end >= 52 ? 10u : 0u);  // the default, whatever an old host's padding held
    tm_index_destroy(index);
  }
  tm_index_options o;
  ASSERT_EQ(tm_index_options_init(&o, sizeof o), TM_OK);
  EXPECT_EQ(o.refine_factor, 10u);
  o.kind = TM_SIGNATURE_FUSED;
  o.refine_factor = 3;
  tm_index* index = nullptr;
  ASSERT_EQ(tm_index_create(c.ctx, &o, &index), TM_OK);
  tm_index_info info;
  info.struct_size = sizeof info;
  ASSERT_EQ(tm_index_get_info(c.ctx, index, &info), TM_OK);
  EXPECT_EQ(info.refine_factor, 3u);
  tm_index_destroy(index);
  o.refine_factor = 1001;
  EXPECT_EQ(tm_index_create(c.ctx, &o, &index), TM_ERROR_INVALID_ARGUMENT);
  EXPECT_NE(std::string(tm_context_last_error(c.ctx)).find("refine_factor"), std::string::npos);
  // 0.4.0's tm_index_info (56 bytes): nothing past its kind is written.
  OldStruct<tm_index_info> ii;
  std::memset(ii.buf, kCanary, sizeof ii.buf);
  ii.get()->struct_size = 56;
  o.refine_factor = 0;  // 0: the default
  ASSERT_EQ(tm_index_create(c.ctx, &o, &index), TM_OK);
  ASSERT_EQ(tm_index_get_info(c.ctx, index, ii.get()), TM_OK);
  EXPECT_EQ(ii.get()->kind, TM_SIGNATURE_FUSED);
  for (size_t i = 52; i < sizeof ii.buf; ++i) ASSERT_EQ(ii.buf[i], kCanary) << "byte " << i;
  tm_index_destroy(index);
}

}  // namespace
