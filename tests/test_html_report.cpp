// The HTML report and what it is made of (tools/report): CRC-32 and Adler-32 on their check
// vectors, the zlib stream and the PNG decoded back by Python's zlib (the oracle), base64, the
// pairing and palette of matched regions, and the page itself: one data: URI per thumbnail, no
// external reference, escaped text, the class borders, the atomic write.
//
// HtmlReport.writes_a_page_of_creatures_and_their_matched_regions makes a page from generated
// creatures through the C ABI, as the CLI does; with TOPOMATCH_REPORT_PAGE=FILE in the environment
// it also writes it there, for tests/report/html_screenshot.sh to open in a headless browser.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "report/deflate.h"
#include "report/html_report.h"
#include "report/model_pictures.h"
#include "report/png_writer.h"
#include "report/rasterize.h"
#include "report/region_colours.h"
#include "report/thumbnail.h"
#include "support/error_code.h"
#include "topomatch.h"

namespace topomatch {
namespace {

using testing::code_of;

std::vector<uint8_t> bytes(const std::string& s) {
  return std::vector<uint8_t>(s.begin(), s.end());
}

std::string temp_path(const std::string& name) {
  return ::testing::TempDir() + "topomatch_report_" + std::to_string(getpid()) + "_" + name;
}

void write_file(const std::string& path, const std::vector<uint8_t>& data) {
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(data.data()), std::streamsize(data.size()));
}

std::vector<uint8_t> read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), {});
}

bool have_python() {
  return std::system("python3 -c 'import zlib, struct' >/dev/null 2>&1") == 0;
}

// Runs a Python program once on several inputs (python3 PROGRAM IN1 OUT1 IN2 OUT2 ...; one start,
// since an interpreter behind a version manager's shim takes most of a second to start) and
// reads back the outputs; false with the program's stderr in message on failure.
bool run_python(const std::string& program, const std::vector<std::vector<uint8_t>>& inputs,
                std::vector<std::vector<uint8_t>>& outputs, std::string& message) {
  const std::string script = temp_path("oracle.py"), err = temp_path("err.txt");
  write_file(script, bytes(program));
  std::string cmd = "python3 " + script;
  std::vector<std::string> files;
  for (size_t i = 0; i < inputs.size(); ++i) {
    const std::string in = temp_path("in" + std::to_string(i)), out = temp_path("out" + std::to_string(i));
    write_file(in, inputs[i]);
    std::remove(out.c_str());
    cmd += " " + in + " " + out;
    files.push_back(in);
    files.push_back(out);
  }
  const int rc = std::system((cmd + " 2>" + err).c_str());
  outputs.clear();
  for (size_t i = 0; i < inputs.size(); ++i) outputs.push_back(read_file(files[2 * i + 1]));
  const std::vector<uint8_t> e = read_file(err);
  message = std::string(e.begin(), e.end());
  files.push_back(script);
  files.push_back(err);
  for (const std::string& f : files) std::remove(f.c_str());
  return rc == 0;
}

const char kInflate[] = R"(import sys, zlib
for i in range(1, len(sys.argv), 2):
    open(sys.argv[i + 1], 'wb').write(zlib.decompress(open(sys.argv[i], 'rb').read()))
)";

// A PNG reader on the standard library: every chunk's CRC, IHDR, the IDAT stream, the five filters.
// Writes width, height, channels (3 little-endian uint32) and the pixels.
const char kPngDecode[] = R"(import sys, zlib, struct
def decode(src, dst):
    data = open(src, 'rb').read()
    assert data[:8] == b'\x89PNG\r\n\x1a\n', 'signature'
    pos, idat, ihdr, types = 8, b'', None, []
    while pos < len(data):
        n, = struct.unpack('>I', data[pos:pos + 4])
        t, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        crc, = struct.unpack('>I', data[pos + 8 + n:pos + 12 + n])
        assert zlib.crc32(t + body) & 0xffffffff == crc, 'CRC of ' + t.decode()
        types.append(t.decode())
        pos += 12 + n
        if t == b'IHDR': ihdr = struct.unpack('>IIBBBBB', body)
        if t == b'IDAT': idat += body
    assert types[0] == 'IHDR' and types[-1] == 'IEND' and 'IDAT' in types, types
    w, h, depth, ctype, comp, filt, inter = ihdr
    assert depth == 8 and comp == 0 and filt == 0 and inter == 0, ihdr
    bpp = {0: 1, 4: 2, 2: 3, 6: 4}[ctype]
    raw, stride = zlib.decompress(idat), w * bpp
    assert len(raw) == h * (stride + 1), 'scanline bytes'
    out, prev = bytearray(), bytearray(stride)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 0: p = 0
            elif f == 1: p = a
            elif f == 2: p = b
            elif f == 3: p = (a + b) // 2
            elif f == 4:
                q = a + b - c
                pa, pb, pc = abs(q - a), abs(q - b), abs(q - c)
                p = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
            else: raise ValueError('filter %d' % f)
            line[i] = (line[i] + p) & 255
        out += line
        prev = line
    open(dst, 'wb').write(struct.pack('<III', w, h, bpp) + bytes(out))
for i in range(1, len(sys.argv), 2):
    decode(sys.argv[i], sys.argv[i + 1])
)";

TEST(HtmlReportPng, crc32_is_pngs_on_the_check_string) {
  const std::string check = "123456789";
  const auto* p = reinterpret_cast<const uint8_t*>(check.data());
  EXPECT_EQ(png_crc32(p, check.size()), 0xCBF43926u);  // CRC-32/ISO-HDLC's check value
  EXPECT_EQ(png_crc32(p + 4, 5, png_crc32(p, 4)), 0xCBF43926u);
  EXPECT_EQ(png_crc32(nullptr, 0), 0u);
  const uint8_t iend[] = {'I', 'E', 'N', 'D'};
  EXPECT_EQ(png_crc32(iend, 4), 0xAE426082u);  // the CRC every PNG ends with
}

TEST(HtmlReportDeflate, adler32_of_known_vectors) {
  const std::string w = "Wikipedia";
  EXPECT_EQ(adler32(reinterpret_cast<const uint8_t*>(w.data()), w.size()), 0x11E60398u);
  EXPECT_EQ(adler32(nullptr, 0), 1u);
  // A megabyte of 0xff crosses the 5552-byte blocks where the sums are reduced.
  const std::vector<uint8_t> ff(1 << 20, 0xff);
  uint64_t a = 1, b = 0;
  for (uint8_t v : ff) a = (a + v) % 65521, b = (b + a) % 65521;
  EXPECT_EQ(adler32(ff.data(), ff.size()), uint32_t(b << 16 | a));
  EXPECT_EQ(adler32(ff.data() + 1000, ff.size() - 1000, adler32(ff.data(), 1000)), uint32_t(b << 16 | a));
}

TEST(HtmlReportDeflate, zlib_streams_inflate_back_with_pythons_zlib) {
  if (!have_python()) GTEST_SKIP() << "python3 with zlib is not installed: no oracle for the zlib stream";
  std::mt19937 rng(7);
  std::vector<std::vector<uint8_t>> inputs = {{}, bytes("a"), bytes("abcabcabcabcabcabcabcabcabc")};
  std::vector<uint8_t> noise(100000);
  for (auto& v : noise) v = static_cast<uint8_t>(rng());
  inputs.push_back(noise);
  std::vector<uint8_t> runs;  // long runs and repeats farther apart than the 32 KiB window
  for (int k = 0; k < 300000; ++k)
    runs.push_back(static_cast<uint8_t>((k / 997) % 7 == 0 ? rng() % 4 : (k / 5000) & 0xff));
  inputs.push_back(runs);
  std::string text;
  for (int k = 0; k < 2000; ++k)
    text += "query " + std::to_string(k % 37) + " hit " + std::to_string(k * 7 % 101) + "\n";
  inputs.push_back(bytes(text));
  std::vector<std::vector<uint8_t>> streams, expected;
  for (const auto& input : inputs) {
    for (bool compress : {true, false}) {
      DeflateOptions o;
      o.compress = compress;
      streams.push_back(zlib_compress(input.data(), input.size(), o));
      expected.push_back(input);
      if (!compress) {
        EXPECT_GE(streams.back().size(), input.size() + 6);
      }
    }
  }
  std::vector<std::vector<uint8_t>> back;
  std::string message;
  ASSERT_TRUE(run_python(kInflate, streams, back, message)) << message;
  ASSERT_EQ(back.size(), expected.size());
  for (size_t i = 0; i < back.size(); ++i)
    EXPECT_EQ(back[i], expected[i]) << expected[i].size() << " bytes, " << (i % 2 ? "stored" : "compressed");
  // Incompressible data falls back to stored blocks: at most the stored size.
  EXPECT_LE(zlib_compress(noise.data(), noise.size()).size(), noise.size() + noise.size() / 65535 * 5 + 11);
  DeflateOptions o;
  const std::vector<uint8_t> small = zlib_compress(runs.data(), runs.size(), o);
  EXPECT_LT(small.size(), runs.size() / 8);  // the fixed codes and the matches do shrink redundant data
}

TEST(HtmlReportDeflate, refuses_null_data_and_chains_out_of_range) {
  EXPECT_EQ(code_of([] { zlib_compress(nullptr, 3); }), ErrorCode::kInvalidArgument);
  DeflateOptions o;
  o.max_chain = 0;
  const uint8_t x = 1;
  EXPECT_EQ(code_of([&] { zlib_compress(&x, 1, o); }), ErrorCode::kInvalidArgument);
}

struct Decoded {
  uint32_t w = 0, h = 0, c = 0;
  std::vector<uint8_t> pixels;
};

// The images back from the Python decoder, with their width, height and channels.
bool decode_pngs(const std::vector<std::vector<uint8_t>>& pngs, std::vector<Decoded>& out, std::string& message) {
  std::vector<std::vector<uint8_t>> raw;
  if (!run_python(kPngDecode, pngs, raw, message)) return false;
  out.clear();
  for (const auto& r : raw) {
    Decoded d;
    if (r.size() >= 12) {
      std::memcpy(&d.w, &r[0], 4), std::memcpy(&d.h, &r[4], 4), std::memcpy(&d.c, &r[8], 4);
      d.pixels.assign(r.begin() + 12, r.end());
    }
    out.push_back(d);
  }
  return true;
}

TEST(HtmlReportPng, decodes_back_to_the_same_pixels) {
  if (!have_python()) GTEST_SKIP() << "python3 with zlib is not installed: no oracle for the PNG";
  std::mt19937 rng(3);
  struct Case {
    uint32_t w, h, c;
    std::vector<uint8_t> pixels;
  };
  std::vector<Case> cases;
  for (uint32_t c : {1u, 2u, 3u, 4u}) {
    Case k{37, 23, c, {}};
    k.pixels.resize(size_t{k.w} * k.h * c);
    for (size_t i = 0; i < k.pixels.size(); ++i)  // smooth gradients plus noise: every filter gets chosen
      k.pixels[i] = static_cast<uint8_t>((i % 7) * 11 + (i / (37 * c)) * 3 + (rng() % 9));
    cases.push_back(k);
  }
  cases.push_back({1, 1, 3, {10, 20, 30}});
  // A rendered thumbnail, RGB and RGBA.
  std::vector<double> pos;
  for (int i = 0; i < 8; ++i) pos.insert(pos.end(), {double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  const std::vector<uint32_t> idx = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                                     2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
  RasterMesh cube{pos.data(), 8, idx.data(), idx.size(), nullptr};
  for (bool alpha : {false, true}) {
    RasterizeOptions ro;
    ro.alpha = alpha;
    const RasterImage im = rasterize(cube, ro);
    cases.push_back({im.width, im.height, im.channels, im.pixels});
  }
  std::vector<std::vector<uint8_t>> pngs;
  std::vector<const Case*> of;
  for (const Case& k : cases) {
    for (int variant = 0; variant < 3; ++variant) {
      PngOptions o;
      o.filter = variant != 1;
      o.deflate.compress = variant != 2;
      pngs.push_back(encode_png(k.pixels.data(), k.w, k.h, k.c, o));
      of.push_back(&k);
    }
  }
  std::vector<Decoded> decoded;
  std::string message;
  ASSERT_TRUE(decode_pngs(pngs, decoded, message)) << message;
  ASSERT_EQ(decoded.size(), pngs.size());
  for (size_t i = 0; i < decoded.size(); ++i) {
    const Case& k = *of[i];
    EXPECT_EQ(decoded[i].w, k.w);
    EXPECT_EQ(decoded[i].h, k.h);
    EXPECT_EQ(decoded[i].c, k.c);
    EXPECT_EQ(decoded[i].pixels, k.pixels) << k.w << "x" << k.h << "x" << k.c << " variant " << i % 3;
  }
  // A thumbnail compresses well: its background is flat.
  const RasterImage im = rasterize(cube, RasterizeOptions{});
  EXPECT_LT(encode_png(im.pixels.data(), im.width, im.height, 3).size(), im.pixels.size() / 5);
}

TEST(HtmlReportPng, writes_the_signature_and_ihdr_fields) {
  const std::vector<uint8_t> rgba(5 * 3 * 4, 200);
  const std::vector<uint8_t> png = encode_png(rgba.data(), 5, 3, 4);
  const uint8_t head[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I',
                          'H',  'D', 'R', 0,   0,    0,    5,    0,    0, 0, 3, 8,  6};
  ASSERT_GT(png.size(), sizeof head);
  EXPECT_TRUE(std::equal(head, head + sizeof head, png.begin()));
  const uint8_t iend[] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  EXPECT_TRUE(std::equal(iend, iend + sizeof iend, png.end() - sizeof iend));
  EXPECT_EQ(code_of([&] { encode_png(nullptr, 5, 3, 4); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([&] { encode_png(rgba.data(), 0, 3, 4); }), ErrorCode::kInvalidArgument);
  EXPECT_EQ(code_of([&] { encode_png(rgba.data(), 5, 3, 5); }), ErrorCode::kInvalidArgument);
}

TEST(HtmlReportBase64, encodes_rfc_4648_test_vectors) {
  const std::pair<const char*, const char*> vectors[] = {{"", ""},
                                                         {"f", "Zg=="},
                                                         {"fo", "Zm8="},
                                                         {"foo", "Zm9v"},
                                                         {"foob", "Zm9vYg=="},
                                                         {"fooba", "Zm9vYmE="},
                                                         {"foobar", "Zm9vYmFy"}};
  for (const auto& [in, out] : vectors)
    EXPECT_EQ(base64_encode(reinterpret_cast<const uint8_t*>(in), std::strlen(in)), out) << in;
  const uint8_t high[] = {0xfb, 0xff, 0xbf};
  EXPECT_EQ(base64_encode(high, 3), "+/+/");
  EXPECT_EQ(png_data_uri({1, 2, 3}), "data:image/png;base64,AQID");
}

TEST(HtmlReportRegions, pairs_regions_one_to_one_by_decreasing_mass) {
  // Region 5 of a sends most to 1 of b and some to 2; 6 sends to 1 (taken) and 3; 7 only to 1.
  const std::vector<RegionLink> links = {{5, 1, 0.3}, {5, 2, 0.1},  {6, 1, 0.2}, {6, 3, 0.15},
                                         {5, 1, 0.1}, {7, 1, 0.05}, {8, 4, 0.0}};
  const RegionPairing p = pair_regions(links);
  EXPECT_EQ(p.a_region, (std::vector<uint32_t>{5, 6}));
  EXPECT_EQ(p.b_region, (std::vector<uint32_t>{1, 3}));
  const uint32_t va[] = {5, 5, 6, 7, 8};
  const uint32_t vb[] = {1, 3, 2, 4};
  EXPECT_EQ(p.shared_ids_a(va, 5), (std::vector<uint32_t>{0, 0, 1, kUnmatchedRegion, kUnmatchedRegion}));
  EXPECT_EQ(p.shared_ids_b(vb, 4), (std::vector<uint32_t>{0, 1, kUnmatchedRegion, kUnmatchedRegion}));
  EXPECT_TRUE(pair_regions({}).a_region.empty());
}

TEST(HtmlReportRegions, palette_is_distinct_and_stable) {
  std::set<std::vector<uint8_t>> seen;
  for (uint32_t id = 0; id < 40; ++id) {
    uint8_t c[3], d[3];
    region_colour(id, c);
    region_colour(id, d);
    EXPECT_TRUE(std::equal(c, c + 3, d));
    seen.insert({c[0], c[1], c[2]});
  }
  EXPECT_EQ(seen.size(), 40u);
  uint8_t grey[3];
  region_colour(kUnmatchedRegion, grey);
  EXPECT_EQ(grey[0], grey[1]);
  EXPECT_EQ(grey[1], grey[2]);
  EXPECT_EQ(seen.count({grey[0], grey[1], grey[2]}), 0u);
  const uint32_t ids[] = {3, kUnmatchedRegion, 3};
  const std::vector<uint8_t> rgb = colour_by_region(ids, 3);
  ASSERT_EQ(rgb.size(), 9u);
  EXPECT_TRUE(std::equal(rgb.begin(), rgb.begin() + 3, rgb.begin() + 6));
  EXPECT_EQ(rgb[3], grey[0]);
}

size_t count(const std::string& hay, const std::string& needle) {
  size_t n = 0;
  for (size_t at = hay.find(needle); at != std::string::npos; at = hay.find(needle, at + 1)) ++n;
  return n;
}

std::vector<uint8_t> tiny_png(uint8_t shade) {
  const std::vector<uint8_t> px(4 * 4 * 3, shade);
  return encode_png(px.data(), 4, 4, 3);
}

Report sample_report() {
  Report r;
  r.title = "Results <for> \"tests\"";
  r.notes = {"kind heat & friends", "index 'lib.tmi'"};
  ReportRow row;
  row.query = {"q<1>&'x\".off", "biped", tiny_png(10)};
  ReportHit same{1, {"a.off", "biped", tiny_png(20)}, 0.0123456, {}, {}};
  ReportHit other{2, {"b.off", "octopus", tiny_png(30)}, 0.5, tiny_png(40), tiny_png(50)};
  ReportHit unknown{3, {"c.off", "", {}}, 1.25, {}, {}};  // its mesh could not be loaded
  row.hits = {same, other, unknown};
  r.rows.push_back(row);
  ReportRow second;
  second.query = {"q2.off", "", tiny_png(60)};
  second.hits = {{1, {"d.off", "hand", tiny_png(70)}, 2, {}, {}}};
  r.rows.push_back(second);
  return r;
}

TEST(HtmlReport, page_has_one_data_uri_per_thumbnail_and_no_external_reference) {
  const std::string page = html_report(sample_report());
  // Thumbnails: 2 queries, 4 hits of which 3 have a picture, and one matched-region pair.
  EXPECT_EQ(count(page, "data:image/png;base64,"), 2u + 3u + 2u);
  EXPECT_EQ(count(page, "<img "), 7u);
  EXPECT_EQ(count(page, "no picture"), 1u);
  EXPECT_EQ(page.find("http://"), std::string::npos);
  EXPECT_EQ(page.find("https://"), std::string::npos);
  EXPECT_EQ(page.find("src=\"/"), std::string::npos);
  EXPECT_EQ(page.find("<script"), std::string::npos);
  EXPECT_EQ(page.find("url("), std::string::npos);
  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  // Every image's data decodes to the PNG it was made from.
  const std::string uri = png_data_uri(tiny_png(20));
  EXPECT_NE(page.find("src=\"" + uri + "\""), std::string::npos);
}

TEST(HtmlReport, escapes_names_labels_title_and_notes) {
  EXPECT_EQ(html_escape("<a href='x'>&\"</a>"), "&lt;a href=&#39;x&#39;&gt;&amp;&quot;&lt;/a&gt;");
  const std::string page = html_report(sample_report());
  EXPECT_EQ(page.find("q<1>"), std::string::npos);
  EXPECT_NE(page.find("q&lt;1&gt;&amp;&#39;x&quot;.off"), std::string::npos);
  EXPECT_NE(page.find("<title>Results &lt;for&gt; &quot;tests&quot;</title>"), std::string::npos);
  EXPECT_NE(page.find("kind heat &amp; friends"), std::string::npos);
  EXPECT_NE(page.find("alt=\"q&lt;1&gt;&amp;&#39;x&quot;.off\""), std::string::npos);
  EXPECT_EQ(page.find("<for>"), std::string::npos);
}

TEST(HtmlReport, hits_say_whether_their_class_is_the_querys) {
  const std::string page = html_report(sample_report());
  EXPECT_EQ(count(page, "<figure class=\"hit same\">"), 1u);
  EXPECT_EQ(count(page, "<figure class=\"hit other\">"), 1u);
  EXPECT_EQ(count(page, "<figure class=\"hit\">"), 2u);  // c.off's class and q2's are unknown
  EXPECT_EQ(count(page, "same class"), 1u);
  EXPECT_EQ(count(page, "other class"), 1u);
  EXPECT_NE(page.find("distance 0.01235"), std::string::npos);  // 4 significant digits
  EXPECT_NE(page.find("class octopus"), std::string::npos);
  EXPECT_EQ(count(page, "<section class=\"row\">"), 2u);
  EXPECT_EQ(count(page, "matched regions: query | hit"), 1u);
  HtmlReportOptions o;
  o.thumbnail_pixels = 8;
  EXPECT_EQ(code_of([&] { html_report(sample_report(), o); }), ErrorCode::kInvalidArgument);
}

TEST(HtmlReport, writes_the_page_atomically) {
  const std::string path = temp_path("page.html");
  write_html_report(path, sample_report());
  const std::vector<uint8_t> written = read_file(path);
  EXPECT_EQ(std::string(written.begin(), written.end()), html_report(sample_report()));
  EXPECT_NE(access((path + ".tmp." + std::to_string(getpid())).c_str(), F_OK), 0);
  std::remove(path.c_str());
  EXPECT_EQ(code_of([] { write_html_report("/nonexistent-folder/x/page.html", Report{}); }), ErrorCode::kIo);
}

// A generated creature described by BDLA, through the C ABI as the CLI has its models.
struct CModel {
  std::string name, label;
  MeshArrays mesh;
  tm_signature* signature = nullptr;
};

CModel make_creature(tm_context* ctx, tm_creature_class creature, uint64_t seed) {
  CModel m;
  tm_creature_options co;
  tm_creature_options_init(&co, sizeof co);
  co.creature = creature;
  co.seed = seed;
  co.resolution = 48;
  tm_mesh* mesh = nullptr;
  EXPECT_EQ(tm_mesh_create_creature(ctx, &co, nullptr, &mesh), TM_OK) << tm_context_last_error(ctx);
  if (!mesh) return m;
  m.label = tm_creature_class_name(creature);
  m.name = m.label + "_" + std::to_string(seed) + ".off";
  m.mesh = mesh_arrays(ctx, mesh);
  tm_describe_options d;
  tm_describe_options_init(&d, sizeof d);
  d.kind = TM_SIGNATURE_BDLA;
  EXPECT_EQ(tm_signature_compute(ctx, mesh, &d, &m.signature), TM_OK) << tm_context_last_error(ctx);
  tm_mesh_destroy(mesh);
  return m;
}

TEST(HtmlReport, pairs_the_regions_of_a_bdla_flow_on_both_models) {
  tm_context* ctx = nullptr;
  ASSERT_EQ(tm_context_create(nullptr, &ctx), TM_OK);
  CModel a = make_creature(ctx, TM_CREATURE_BIPED, 1), b = make_creature(ctx, TM_CREATURE_QUADRUPED, 1);
  ASSERT_NE(a.signature, nullptr);
  ASSERT_NE(b.signature, nullptr);
  const std::vector<uint32_t> ra = signature_vertex_regions(ctx, a.signature);
  const std::vector<uint32_t> rb = signature_vertex_regions(ctx, b.signature);
  ASSERT_EQ(ra.size(), a.mesh.positions.size() / 3);
  ASSERT_EQ(rb.size(), b.mesh.positions.size() / 3);
  RegionPairing pairing;
  ASSERT_TRUE(pair_signature_regions(ctx, a.signature, b.signature, nullptr, pairing));
  ASSERT_FALSE(pairing.a_region.empty());
  EXPECT_EQ(pairing.a_region.size(), pairing.b_region.size());
  // Every shared id is on both models, with that pair's own regions.
  const std::vector<uint32_t> ia = pairing.shared_ids_a(ra.data(), ra.size());
  const std::vector<uint32_t> ib = pairing.shared_ids_b(rb.data(), rb.size());
  for (uint32_t id = 0; id < pairing.a_region.size(); ++id) {
    const auto in_a = std::find(ia.begin(), ia.end(), id), in_b = std::find(ib.begin(), ib.end(), id);
    ASSERT_NE(in_a, ia.end()) << id;
    ASSERT_NE(in_b, ib.end()) << id;
    EXPECT_EQ(ra[size_t(in_a - ia.begin())], pairing.a_region[id]);
    EXPECT_EQ(rb[size_t(in_b - ib.begin())], pairing.b_region[id]);
  }
  // A signature without vertex regions (saved and loaded) pairs nothing.
  size_t size = 0;
  ASSERT_EQ(tm_signature_serialize(ctx, b.signature, nullptr, 0, &size), TM_OK);
  std::vector<uint8_t> saved(size);
  ASSERT_EQ(tm_signature_serialize(ctx, b.signature, saved.data(), saved.size(), &size), TM_OK);
  tm_signature* loaded = nullptr;
  ASSERT_EQ(tm_signature_deserialize(ctx, saved.data(), saved.size(), &loaded), TM_OK);
  EXPECT_TRUE(signature_vertex_regions(ctx, loaded).empty());
  EXPECT_FALSE(pair_signature_regions(ctx, a.signature, loaded, nullptr, pairing));
  EXPECT_TRUE(pairing.a_region.empty());
  tm_signature_destroy(loaded);
  tm_signature_destroy(a.signature);
  tm_signature_destroy(b.signature);
  tm_context_destroy(ctx);
}

TEST(HtmlReport, writes_a_page_of_creatures_and_their_matched_regions) {
  tm_context* ctx = nullptr;
  ASSERT_EQ(tm_context_create(nullptr, &ctx), TM_OK);
  std::vector<CModel> models;
  models.push_back(make_creature(ctx, TM_CREATURE_BIPED, 1));
  models.push_back(make_creature(ctx, TM_CREATURE_BIPED, 2));
  models.push_back(make_creature(ctx, TM_CREATURE_QUADRUPED, 1));
  models.push_back(make_creature(ctx, TM_CREATURE_OCTOPUS, 1));
  std::vector<const tm_signature*> signatures;
  for (const CModel& m : models) {
    ASSERT_NE(m.signature, nullptr);
    signatures.push_back(m.signature);
  }

  // Two queries, each against every model, nearest first, as eval --html ranks them.
  Report report;
  report.title = "topomatch: creatures by BDLA";
  report.notes = {"Made by tests/test_html_report.cpp for tests/report/html_screenshot.sh."};
  std::vector<std::pair<size_t, size_t>> pairs;
  for (size_t q = 0; q < 2; ++q) {
    ReportRow row;
    row.query = {models[q].name, models[q].label, render_thumbnail(models[q].mesh.raster())};
    std::vector<std::pair<double, size_t>> order;
    for (size_t h = 0; h < models.size(); ++h) {
      double d = 0;
      ASSERT_EQ(tm_signature_distance(ctx, models[q].signature, models[h].signature, nullptr, &d), TM_OK);
      order.push_back({d, h});
    }
    std::sort(order.begin(), order.end());
    for (size_t r = 0; r < order.size(); ++r) {
      const CModel& hit = models[order[r].second];
      row.hits.push_back(
          {uint32_t(r + 1), {hit.name, hit.label, render_thumbnail(hit.mesh.raster())}, order[r].first, {}, {}});
      pairs.push_back({q, order[r].second});
    }
    EXPECT_EQ(row.hits[0].model.name, models[q].name);  // a model is its own nearest
    EXPECT_NEAR(row.hits[0].distance, 0.0, 1e-12);
    report.rows.push_back(row);
  }
  size_t loads = 0;
  const std::vector<RegionPictures> pictures = region_pictures(ctx, pairs, signatures, [&](size_t m, MeshArrays& out) {
    ++loads;
    out = models[m].mesh;
    return m != 3;  // the octopus's mesh "cannot be loaded": its pairs get no pictures
  });
  ASSERT_EQ(pictures.size(), pairs.size());
  EXPECT_EQ(loads, models.size());  // each model loaded once for all its pairs
  size_t shown = 0;
  for (size_t p = 0; p < pairs.size(); ++p) {
    ReportHit& hit = report.rows[p / models.size()].hits[p % models.size()];
    hit.query_regions_png = pictures[p].a_png;
    hit.hit_regions_png = pictures[p].b_png;
    EXPECT_EQ(pictures[p].a_png.empty(), pairs[p].second == 3) << p;
    EXPECT_EQ(pictures[p].b_png.empty(), pairs[p].second == 3) << p;
    shown += !pictures[p].a_png.empty();
  }
  EXPECT_EQ(shown, 6u);
  const std::string page = html_report(report);
  EXPECT_EQ(count(page, "data:image/png;base64,"), 2 + 2 * models.size() + 2 * shown);
  EXPECT_EQ(page.find("http://"), std::string::npos);
  EXPECT_EQ(page.find("https://"), std::string::npos);
  EXPECT_LT(page.size(), size_t{1} << 20);  // 22 thumbnails of 160 x 160 in well under a megabyte
  if (const char* out = std::getenv("TOPOMATCH_REPORT_PAGE")) {
    write_html_report(out, report);
    std::printf("wrote %s (%zu bytes, %zu rows)\n", out, page.size(), report.rows.size());
  }
  for (CModel& m : models) tm_signature_destroy(m.signature);
  tm_context_destroy(ctx);
}

}  // namespace
}  // namespace topomatch
