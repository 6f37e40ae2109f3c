// Mesh readers and writers: every format and encoding gives the same soup, writers round-trip,
// and malformed input fails with the pinned ErrorCode and a message naming where.
#include "core/error.h"
#include "io/mesh_io.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <tuple>
#include <vector>

namespace topomatch {
namespace {

using Positions = std::vector<std::array<double, 3>>;
using Triangles = std::vector<std::array<uint32_t, 3>>;

const uint8_t* bytes_of(const std::string& s) {
  return reinterpret_cast<const uint8_t*>(s.data());
}

TriangleSoup load(const std::string& s, MeshFormat format, const LoadLimits& limits = {}) {
  return read_mesh(bytes_of(s), s.size(), format, limits);
}

// The code and message of the Error thrown by f; fails the test if none or another type is thrown.
std::pair<ErrorCode, std::string> error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return {e.code(), e.what()};
  }
  ADD_FAILURE() << "no Error thrown";
  return {ErrorCode::kInternal, ""};
}

TriangleSoup tetra() {
  TriangleSoup s;
  s.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  s.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return s;
}

// Coordinates exactly representable in float32, so binary STL round-trips too.
TriangleSoup cube() {
  TriangleSoup s;
  for (int i = 0; i < 8; ++i) s.positions.push_back({(i & 1) * 1.5 - 0.25, (i >> 1 & 1) * 2.0, (i >> 2 & 1) * -0.125});
  s.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return s;
}

bool host_big_endian() {
  const uint16_t probe = 1;
  uint8_t first = 0;
  std::memcpy(&first, &probe, 1);
  return first == 0;
}

// Little or big endian byte strings for the binary formats.
struct Bytes {
  std::string s;
  bool big = false;
  template <class T>
  Bytes& put(T value) {
    char b[sizeof(T)];
    std::memcpy(b, &value, sizeof(T));
    if (big != host_big_endian()) std::reverse(b, b + sizeof(T));
    s.append(b, sizeof(T));
    return *this;
  }
};

// Binary STL with the given header text and the facets of `soup`; `declared` overrides the count.
std::string binary_stl(const TriangleSoup& soup, const std::string& header_text, int64_t declared = -1) {
  Bytes b;
  std::string header = header_text;
  header.resize(80, ' ');
  b.s = header;
  b.put<uint32_t>(declared >= 0 ? static_cast<uint32_t>(declared) : static_cast<uint32_t>(soup.triangles.size()));
  for (const auto& t : soup.triangles) {
    for (int k = 0; k < 3; ++k) b.put<float>(0.0f);
    for (uint32_t v : t)
      for (double c : soup.positions[v]) b.put<float>(static_cast<float>(c));
    b.put<uint16_t>(0);
  }
  return b.s;
}

// The soup STL must give for `soup`: three fresh vertices per triangle.
TriangleSoup unwelded(const TriangleSoup& soup) {
  TriangleSoup out;
  for (const auto& t : soup.triangles) {
    const uint32_t base = static_cast<uint32_t>(out.positions.size());
    for (uint32_t v : t) out.positions.push_back(soup.positions[v]);
    out.triangles.push_back({base, base + 1, base + 2});
  }
  return out;
}

void expect_same(const TriangleSoup& expected, const TriangleSoup& actual, const std::string& what) {
  EXPECT_EQ(expected.positions, actual.positions) << what;
  EXPECT_EQ(expected.triangles, actual.triangles) << what;
  EXPECT_EQ(expected.polygons_triangulated, actual.polygons_triangulated) << what;
}

struct Encoded {
  MeshFormat format;
  bool binary;
  const char* name;
};
const Encoded kEncodings[] = {{MeshFormat::kOff, false, "off"},       {MeshFormat::kPly, false, "ply ascii"},
                              {MeshFormat::kPly, true, "ply binary"}, {MeshFormat::kStl, false, "stl ascii"},
                              {MeshFormat::kStl, true, "stl binary"}, {MeshFormat::kObj, false, "obj"}};

TEST(MeshIo, writers_round_trip_in_every_format_and_encoding) {
  const TriangleSoup c = cube();
  for (const Encoded& e : kEncodings) {
    const std::string text = write_mesh(c, e.format, e.binary);
    const TriangleSoup expected = e.format == MeshFormat::kStl ? unwelded(c) : c;
    expect_same(expected, load(text, e.format), e.name);
    expect_same(expected, load(text, MeshFormat::kAuto), std::string(e.name) + " sniffed");
    EXPECT_EQ(sniff_format(bytes_of(text), text.size()), e.format) << e.name;
  }
}

TEST(MeshIo, text_writers_keep_every_bit_of_a_double) {
  TriangleSoup s = tetra();
  s.positions[1] = {0.1, 1.0 / 3.0, -2.718281828459045e-17};
  s.positions[3] = {1e300, -4.9e-324, 123456789.123456789};
  for (MeshFormat f : {MeshFormat::kOff, MeshFormat::kPly}) {
    for (bool binary : {false, true}) {
      if (f == MeshFormat::kOff && binary) continue;
      expect_same(s, load(write_mesh(s, f, binary), f), "exact");
    }
  }
  // tinyobjloader's number parser is not correctly rounded: equal to a few ulps.
  const TriangleSoup obj = load(write_mesh(s, MeshFormat::kObj), MeshFormat::kObj);
  ASSERT_EQ(obj.positions.size(), s.positions.size());
  for (size_t i = 0; i < s.positions.size(); ++i)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(obj.positions[i][k], s.positions[i][k], std::fabs(s.positions[i][k]) * 1e-14 + 1e-300);
  EXPECT_EQ(obj.triangles, s.triangles);
}

TEST(MeshIo, hand_written_files_in_every_format_load_the_same_tetrahedron) {
  const TriangleSoup t = tetra();
  const std::string off =
      "# a comment\r\nOFF\r\n\r\n# counts on their own line\r\n4 4 6\r\n0 0 0\r\n1 0 0 # trailing\r\n"
      "0 1 0\r\n0 0 1\r\n3 0 2 1\r\n3 0 1 3 255 0 0\r\n3 0 3 2\r\n3 1 2 3";
  const std::string coff =
      "COFF 4 4 0\n0 0 0 1 0 0 1\n1 0 0 0 1 0 1\n0 1 0 0 0 1 1\n0 0 1 1 1 1 1\n"
      "3 0 2 1 0.5 0.5 0.5 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const std::string noff =
      "NOFF\n4 4 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n0 0 1 0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const std::string cnoff =
      "CNOFF\n4 4 0\n0 0 0 0 0 1 9 9 9\n1 0 0 0 0 1 9 9 9\n0 1 0 0 0 1 9 9 9\n+0 0 1.0e0 0 0 1 9 9 9\n"
      "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const std::string ply_ascii =
      "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\nobj_info nothing\r\nelement vertex 4\r\n"
      "property uchar red\r\nproperty float z\r\nproperty list uchar float junk\r\nproperty double x\r\n"
      "property int y\r\nelement edge 2\r\nproperty int v1\r\nproperty list int int more\r\n"
      "element face 4\r\nproperty list uchar int vertex_indices\r\nproperty float quality\r\nend_header\r\n"
      "7 0 2 0.5 0.5 0 0\r\n7 0 0 1 0\r\n7 0 1 9 0 1\r\n7 1 0 0 0\r\n1 2 4 5\r\n1 0\r\n"
      "3 0 2 1 0.5\r\n3 0 1 3 0.5\r\n3 0 3 2 0.5\r\n3 1 2 3 0.5\r\n";
  const std::string stl_ascii =
      "solid tetra\n"
      "facet normal 0 0 -1\n outer loop\n vertex 0 0 0\n vertex 0 1 0\n vertex 1 0 0\n endloop\nendfacet\n"
      "FACET NORMAL 0 -1 0\n OUTER LOOP\n VERTEX 0 0 0\n VERTEX 1 0 0\n VERTEX 0 0 1\n ENDLOOP\nENDFACET\n"
      "endsolid tetra\nsolid second\n"
      "  facet normal -1 0 0\n    outer loop\n      vertex 0 0 0\n      vertex 0 0 1\n      vertex 0 1 0\n"
      "    endloop\n  endfacet\n"
      "  facet normal 1 1 1\n    outer loop\n      vertex 1 0 0\n      vertex 0 1 0\n      vertex 0 0 1\n"
      "    endloop\n  endfacet\n";  // no final endsolid: accepted
  const std::string obj =
      "# tetra\nmtllib missing.mtl\no tetra\nv 0 0 0\nv 1 0 0\nvt 0 0\nvn 0 0 1\n"
      "v 0 1 0 0.5 0.5 0.5\nv 0 0 1\ng part\nusemtl red\ns off\nf 1/1/1 3/1/1 2/1/1\nf 1//1 2//1 4//1\n"
      "f -4 -1 -2\nf 2/1 3/1 4/1\n";
  for (const auto& [name, text, format] :
       {std::tuple<const char*, std::string, MeshFormat>{"off", off, MeshFormat::kOff},
        {"coff", coff, MeshFormat::kOff},
        {"noff", noff, MeshFormat::kOff},
        {"cnoff", cnoff, MeshFormat::kOff},
        {"ply ascii", ply_ascii, MeshFormat::kPly},
        {"obj", obj, MeshFormat::kObj}}) {
    expect_same(t, load(text, format), name);
    expect_same(t, load(text, MeshFormat::kAuto), std::string(name) + " sniffed");
  }
  std::string noff_cr = noff, obj_crlf;
  std::replace(noff_cr.begin(), noff_cr.end(), '\n', '\r');
  for (char ch : obj) obj_crlf += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
  expect_same(t, load(noff_cr, MeshFormat::kOff), "noff with lone CR");
  expect_same(t, load(obj_crlf, MeshFormat::kObj), "obj with CRLF");
  expect_same(t, load("\xEF\xBB\xBF" + obj, MeshFormat::kAuto), "obj with byte order mark");
  expect_same(t, load("\xEF\xBB\xBF" + off, MeshFormat::kAuto), "off with byte order mark");
  expect_same(unwelded(t), load(stl_ascii, MeshFormat::kStl), "stl ascii");
  expect_same(unwelded(t), load(stl_ascii, MeshFormat::kAuto), "stl ascii sniffed");
  const std::string stl_binary = binary_stl(t, "solid but binary");
  expect_same(unwelded(t), load(stl_binary, MeshFormat::kStl), "stl binary with solid header");
  expect_same(unwelded(t), load(stl_binary, MeshFormat::kAuto), "stl binary with solid header sniffed");
}

// A binary PLY of `soup` with x/y/z of `coord_type`, the index list as `count_type`/`index_type`,
// and extra elements and list properties to read past.
std::string ply_binary(const TriangleSoup& soup, bool big, const std::string& coord_type, const std::string& count_type,
                       const std::string& index_type) {
  std::string header = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                       " 1.0\ncomment extra elements and lists\nelement material 2\nproperty list uchar short data\n"
                       "property double shine\nelement vertex " +
                       std::to_string(soup.positions.size()) + "\nproperty " + coord_type +
                       " y\nproperty list ushort uchar tags\nproperty " + coord_type + " x\nproperty uchar flags\n" +
                       "property " + coord_type + " z\nelement face " + std::to_string(soup.triangles.size()) +
                       "\nproperty uchar before\nproperty list " + count_type + " " + index_type +
                       " vertex_index\nproperty list uchar int after\nelement tail 1\nproperty float w\nend_header\n";
  Bytes b;
  b.big = big;
  b.s = header;
  auto put_as = [&](const std::string& type, double v) {
    if (type == "char" || type == "int8") b.put<int8_t>(static_cast<int8_t>(v));
    if (type == "uchar" || type == "uint8") b.put<uint8_t>(static_cast<uint8_t>(v));
    if (type == "short" || type == "int16") b.put<int16_t>(static_cast<int16_t>(v));
    if (type == "ushort" || type == "uint16") b.put<uint16_t>(static_cast<uint16_t>(v));
    if (type == "int" || type == "int32") b.put<int32_t>(static_cast<int32_t>(v));
    if (type == "uint" || type == "uint32") b.put<uint32_t>(static_cast<uint32_t>(v));
    if (type == "float" || type == "float32") b.put<float>(static_cast<float>(v));
    if (type == "double" || type == "float64") b.put<double>(v);
  };
  b.put<uint8_t>(2).put<int16_t>(-1).put<int16_t>(7).put<double>(0.5);  // material 0
  b.put<uint8_t>(0).put<double>(1.5);                                   // material 1, empty list
  for (const auto& p : soup.positions) {
    put_as(coord_type, p[1]);
    b.put<uint16_t>(3).put<uint8_t>(1).put<uint8_t>(2).put<uint8_t>(3);
    put_as(coord_type, p[0]);
    b.put<uint8_t>(9);
    put_as(coord_type, p[2]);
  }
  for (const auto& t : soup.triangles) {
    b.put<uint8_t>(1);
    put_as(count_type, 3);
    for (uint32_t v : t) put_as(index_type, v);
    b.put<uint8_t>(1).put<int32_t>(42);
  }
  b.put<float>(2.0f);
  return b.s;
}

// The same file in ascii.
std::string ply_ascii(const TriangleSoup& soup, const std::string& coord_type, const std::string& count_type,
                      const std::string& index_type) {
  std::string s = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(soup.positions.size()) + "\nproperty " +
                  coord_type + " x\nproperty list uint " + index_type + " tags\nproperty " + coord_type +
                  " y\nproperty " + coord_type + " z\nelement face " + std::to_string(soup.triangles.size()) +
                  "\nproperty list " + count_type + " " + index_type + " vertex_indices\nend_header\n";
  for (const auto& p : soup.positions)
    s += std::to_string(static_cast<int>(p[0])) + " 2 5 6 " + std::to_string(static_cast<int>(p[1])) + " " +
         std::to_string(static_cast<int>(p[2])) + "\n";
  for (const auto& t : soup.triangles)
    s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
  return s;
}

TEST(MeshIo, ply_reads_every_scalar_type_in_every_encoding) {
  const TriangleSoup t = tetra();
  const char* scalars[] = {"char", "uchar", "short", "ushort", "int",   "uint",   "float",   "double",
                           "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
  const char* integers[] = {"char", "uchar", "short", "ushort", "int", "uint", "int8", "uint32"};
  int n = 0;
  for (const char* coord : scalars) {
    for (const char* count : {"uchar", "ushort", "int", "uint"}) {
      const char* index = integers[n++ % 8];
      const std::string what = std::string(coord) + "/" + count + "/" + index;
      expect_same(t, load(ply_binary(t, false, coord, count, index), MeshFormat::kPly), "le " + what);
      expect_same(t, load(ply_binary(t, true, coord, count, index), MeshFormat::kPly), "be " + what);
      expect_same(t, load(ply_ascii(t, coord, count, index), MeshFormat::kAuto), "ascii " + what);
    }
  }
}

// The header's duplicate-name checks are hashed: 20000 properties (each compared with every
// earlier one took seconds) and 20000 elements load, or are refused for a repeated name, at once.
TEST(MeshIo, ply_header_of_twenty_thousand_properties_or_elements_is_read_in_linear_time) {
  constexpr int kMany = 20000;
  std::string props;
  for (int i = 0; i < kMany; ++i) props += "property uchar extra_" + std::to_string(i) + "\n";
  std::string row;
  for (int i = 0; i < kMany; ++i) row += " 7";
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\n";
  const std::string faces = "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string body = "0 0 0" + row + "\n1 0 0" + row + "\n0 1 0" + row + "\n3 0 1 2\n";
  const TriangleSoup s = load(head + props + faces + body, MeshFormat::kPly);
  EXPECT_EQ(s.positions.size(), 3u);
  EXPECT_EQ(s.triangles.size(), 1u);
  // The same header with one name repeated at the end.
  const auto [code, message] =
      error_of([&] { load(head + props + "property uchar extra_17\n" + faces + body, MeshFormat::kPly); });
  EXPECT_EQ(code, ErrorCode::kMalformed);
  EXPECT_NE(message.find("second property 'extra_17'"), std::string::npos) << message;
  // A property name may repeat in another element; an element name may not.
  std::string elements;
  for (int i = 0; i < kMany; ++i) elements += "element other_" + std::to_string(i) + " 0\nproperty uchar x\n";
  const std::string tail = head + faces.substr(0, faces.size() - 11);  // without end_header
  const std::string plain_body = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  EXPECT_EQ(load(tail + elements + "end_header\n" + plain_body, MeshFormat::kPly).triangles.size(), 1u);
  const auto [code2, message2] =
      error_of([&] { load(tail + elements + "element other_5 0\nend_header\n" + plain_body, MeshFormat::kPly); });
  EXPECT_EQ(code2, ErrorCode::kMalformed);
  EXPECT_NE(message2.find("second element 'other_5'"), std::string::npos) << message2;
}

TEST(MeshIo, polygons_are_fan_triangulated_and_counted) {
  const Triangles fan = {{0, 1, 2}, {0, 2, 3}, {0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {4, 3, 2}};
  const std::string off = "OFF\n5 3 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n-1 0.5 0\n4 0 1 2 3\n5 0 1 2 3 4\n3 4 3 2\n";
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 3\nproperty list uchar uint vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n-1 0.5 0\n4 0 1 2 3\n5 0 1 2 3 4\n3 4 3 2\n";
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv -1 0.5 0\nf 1 2 3 4\nf 1 2 3 4 5\nf 5 4 3\n";
  for (const auto& [text, format] :
       {std::pair<std::string, MeshFormat>{off, MeshFormat::kOff}, {ply, MeshFormat::kPly}, {obj, MeshFormat::kObj}}) {
    const TriangleSoup s = load(text, format);
    EXPECT_EQ(s.triangles, fan) << text;
    EXPECT_EQ(s.polygons_triangulated, 2u) << text;
    ASSERT_EQ(s.positions.size(), 5u);
    EXPECT_EQ(s.positions[4], (std::array<double, 3>{-1, 0.5, 0}));
  }
  const std::string stl_quad =
      "solid q\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\n"
      "endloop\nendfacet\nendsolid q\n";
  const TriangleSoup q = load(stl_quad, MeshFormat::kStl);
  EXPECT_EQ(q.positions.size(), 4u);
  EXPECT_EQ(q.triangles, (Triangles{{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(q.polygons_triangulated, 1u);
}

TEST(MeshIo, format_is_found_from_extension_and_content) {
  EXPECT_EQ(format_from_path("a/b/c.OFF"), MeshFormat::kOff);
  EXPECT_EQ(format_from_path("mesh.Obj"), MeshFormat::kObj);
  EXPECT_EQ(format_from_path("x.ply"), MeshFormat::kPly);
  EXPECT_EQ(format_from_path("/tmp/x.stl"), MeshFormat::kStl);
  EXPECT_EQ(format_from_path("x.off.gz"), MeshFormat::kAuto);
  EXPECT_EQ(format_from_path("dir.off/readme"), MeshFormat::kAuto);
  EXPECT_EQ(format_from_path("off"), MeshFormat::kAuto);
  auto sniff = [](const std::string& s) { return sniff_format(bytes_of(s), s.size()); };
  EXPECT_EQ(sniff("OFF\n"), MeshFormat::kOff);
  EXPECT_EQ(sniff("# comment\n\nSTCNOFF 1 2 3\n"), MeshFormat::kOff);
  EXPECT_EQ(sniff("ply\r\nformat ascii 1.0\r\n"), MeshFormat::kPly);
  EXPECT_EQ(sniff("solid x\n"), MeshFormat::kStl);
  EXPECT_EQ(sniff("# blender\nv 1 2 3\n"), MeshFormat::kObj);
  EXPECT_EQ(sniff("hello world\n"), MeshFormat::kAuto);
  EXPECT_EQ(sniff(""), MeshFormat::kAuto);
  EXPECT_EQ(sniff(std::string(83, '\0')), MeshFormat::kAuto);
  EXPECT_EQ(sniff(binary_stl(tetra(), "anything")), MeshFormat::kStl);
  const auto [code, message] = error_of([] { load("hello world\n", MeshFormat::kAuto); });
  EXPECT_EQ(code, ErrorCode::kUnknownFormat);
}

class TempDir {
 public:
  TempDir() {
    char pattern[] = "/tmp/topomatch_io_XXXXXX";
    const char* made = mkdtemp(pattern);
    if (made != nullptr) path_ = made;
  }
  ~TempDir() {
    for (const std::string& f : files_) std::remove(f.c_str());
    if (!path_.empty()) rmdir(path_.c_str());
  }
  std::string file(const std::string& name) {
    files_.push_back(path_ + "/" + name);
    return files_.back();
  }
  bool ok() const { return !path_.empty(); }

 private:
  std::string path_;
  std::vector<std::string> files_;
};

TEST(MeshIo, files_and_memory_give_the_same_soup) {
  TempDir dir;
  ASSERT_TRUE(dir.ok());
  const TriangleSoup c = cube();
  const char* names[] = {"c.off", "c_ascii.ply", "c_bin.PLY", "c_ascii.stl", "c_bin.stl", "c.obj"};
  for (size_t i = 0; i < 6; ++i) {
    const Encoded& e = kEncodings[i];
    const std::string path = dir.file(names[i]);
    write_mesh_file(path, c, MeshFormat::kAuto, e.binary);
    const std::string text = write_mesh(c, e.format, e.binary);
    expect_same(load(text, e.format), read_mesh_file(path, MeshFormat::kAuto), e.name);
    expect_same(load(text, e.format), read_mesh_file(path, e.format), e.name);
  }
  // No usable extension: the content decides.
  const std::string plain = dir.file("mesh.data");
  write_mesh_file(plain, c, MeshFormat::kPly, true);
  expect_same(c, read_mesh_file(plain, MeshFormat::kAuto), "sniffed file");
  // Parse errors keep their code and name the file.
  const std::string bad = dir.file("bad.off");
  {
    std::FILE* f = std::fopen(bad.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fputs("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", f);
    std::fclose(f);
  }
  const auto [code, message] = error_of([&] { read_mesh_file(bad, MeshFormat::kAuto); });
  EXPECT_EQ(code, ErrorCode::kOutOfRange);
  EXPECT_NE(message.find(bad), std::string::npos) << message;
  EXPECT_NE(message.find("line 6"), std::string::npos) << message;
}

TEST(MeshIo, unreadable_files_are_io_errors_naming_path_and_reason) {
  const std::string missing = "/nonexistent_dir_topomatch/mesh.off";
  const auto [code, message] = error_of([&] { read_mesh_file(missing, MeshFormat::kAuto); });
  EXPECT_EQ(code, ErrorCode::kIo);
  EXPECT_NE(message.find(missing), std::string::npos) << message;
  EXPECT_NE(message.find(std::strerror(ENOENT)), std::string::npos) << message;
  EXPECT_EQ(error_of([] { read_mesh_file("/tmp", MeshFormat::kOff); }).first, ErrorCode::kIo);
  EXPECT_EQ(error_of([&] { write_mesh_file(missing, tetra(), MeshFormat::kOff); }).first, ErrorCode::kIo);
  EXPECT_EQ(error_of([] { write_mesh_file("/tmp/x.unknown", tetra(), MeshFormat::kAuto); }).first,
            ErrorCode::kUnknownFormat);
}

TEST(MeshIo, writers_reject_bad_soups_and_options) {
  TriangleSoup s = tetra();
  EXPECT_EQ(error_of([&] { write_mesh(s, MeshFormat::kOff, true); }).first, ErrorCode::kInvalidArgument);
  EXPECT_EQ(error_of([&] { write_mesh(s, MeshFormat::kObj, true); }).first, ErrorCode::kInvalidArgument);
  EXPECT_EQ(error_of([&] { write_mesh(s, MeshFormat::kAuto); }).first, ErrorCode::kInvalidArgument);
  s.triangles.push_back({0, 1, 4});
  EXPECT_EQ(error_of([&] { write_mesh(s, MeshFormat::kPly); }).first, ErrorCode::kInvalidArgument);
  s = tetra();
  s.positions[2][1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error_of([&] { write_mesh(s, MeshFormat::kStl); }).first, ErrorCode::kNonFinite);
  s = tetra();
  s.positions[2][1] = 1e300;
  EXPECT_EQ(error_of([&] { write_mesh(s, MeshFormat::kStl, true); }).first, ErrorCode::kInvalidArgument);
}

TEST(MeshIo, numbers_parse_like_a_careful_reader) {
  const TriangleSoup s = load("OFF\n3 1 0\n1e-400 -0 +2.5\n.5 1E2 -3.\n0 0 0\n3 0 1 2\n", MeshFormat::kOff);
  EXPECT_EQ(s.positions[0][0], 0.0);
  EXPECT_EQ(s.positions[0][2], 2.5);
  EXPECT_EQ(s.positions[1], (std::array<double, 3>{0.5, 100.0, -3.0}));
  EXPECT_EQ(error_of([] { load("OFF\n3 1 0\n1e400 0 0\n0 1 0\n0 0 0\n3 0 1 2\n", MeshFormat::kOff); }).first,
            ErrorCode::kNonFinite);
  EXPECT_EQ(error_of([] { load("OFF\n3 1 0\n0x10 0 0\n0 1 0\n0 0 0\n3 0 1 2\n", MeshFormat::kOff); }).first,
            ErrorCode::kMalformed);
}

TEST(MeshIo, limits_are_enforced_in_every_format) {
  LoadLimits few_vertices;
  few_vertices.max_vertices = 3;
  LoadLimits few_faces;
  few_faces.max_faces = 3;
  const TriangleSoup t = tetra();
  for (const Encoded& e : kEncodings) {
    const std::string text = write_mesh(t, e.format, e.binary);
    EXPECT_EQ(error_of([&] { load(text, e.format, few_vertices); }).first, ErrorCode::kLimitExceeded) << e.name;
    EXPECT_EQ(error_of([&] { load(text, e.format, few_faces); }).first, ErrorCode::kLimitExceeded) << e.name;
    LoadLimits exact;
    exact.max_vertices = e.format == MeshFormat::kStl ? 12 : 4;
    exact.max_faces = 4;
    EXPECT_EQ(load(text, e.format, exact).triangles.size(), 4u) << e.name;
  }
  // A pentagon is three triangles: the triangle count is what max_faces bounds.
  const std::string pentagon = "OFF\n5 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n-1 0 0\n5 0 1 2 3 4\n";
  LoadLimits two;
  two.max_faces = 2;
  EXPECT_EQ(error_of([&] { load(pentagon, MeshFormat::kOff, two); }).first, ErrorCode::kLimitExceeded);
}

struct BadInput {
  const char* name;
  std::string bytes;
  MeshFormat format;
  ErrorCode code;
  std::string where;  // substring the message must hold ("line 3", "byte 96"); empty: none required
};

std::string ply_header(const std::string& encoding, const std::string& rest) {
  return "ply\nformat " + encoding + " 1.0\n" + rest + "end_header\n";
}

const char* kPlyTetraElements =
    "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 4\nproperty list uchar int vertex_indices\n";

std::vector<BadInput> bad_inputs() {
  const TriangleSoup t = tetra();
  const std::string off_ok = write_mesh(t, MeshFormat::kOff);  // "OFF", counts, 4 vertices, 4 faces
  const std::string pad(40, ' ');
  const std::string le_ok = write_mesh(t, MeshFormat::kPly, true);
  const std::string le_ok_header = le_ok.substr(0, le_ok.find("end_header\n") + 11);
  // Body of `le_ok`: 4 vertices * 24 bytes, then faces of 13 bytes (uchar + 3 int).
  const size_t le_body = le_ok_header.size();
  std::string ply_oob = le_ok;
  ply_oob[le_body + 96 + 13 + 1 + 8] = 9;  // face 1, third index
  std::string ply_nan = le_ok;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::memcpy(&ply_nan[le_body + 24 + 16], &nan, 8);  // vertex 1, z
  std::string ply_two = le_ok;
  ply_two[le_body + 96 + 26] = 2;  // face 2 claims two corners
  std::string stl_nan = binary_stl(t, "x");
  const float fnan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&stl_nan[84 + 12], &fnan, 4);
  std::string garbage;
  std::mt19937 rng(7);
  for (int i = 0; i < 300; ++i) garbage += static_cast<char>(rng() & 0xff);
  std::string garbage_text = garbage;
  std::replace(garbage_text.begin(), garbage_text.end(), '\0', 'x');
  Bytes huge_list;
  huge_list.s = ply_header("binary_little_endian",
                           "element vertex 3\nproperty uchar x\nproperty uchar y\nproperty uchar z\n"
                           "element face 1\nproperty list uint uint vertex_indices\n");
  huge_list.put<uint8_t>(0).put<uint8_t>(0).put<uint8_t>(0).put<uint8_t>(1).put<uint8_t>(0).put<uint8_t>(0);
  huge_list.put<uint8_t>(0).put<uint8_t>(1).put<uint8_t>(0).put<uint32_t>(4000000000u).put<uint32_t>(0);
  const size_t huge_list_count_at = huge_list.s.size() - 8;

  const MeshFormat OFF = MeshFormat::kOff, PLY = MeshFormat::kPly, STL = MeshFormat::kStl, OBJ = MeshFormat::kObj,
                   AUTO = MeshFormat::kAuto;
  using E = ErrorCode;
  const std::string v3 = "0 0 0\n1 0 0\n0 1 0\n";
  return {
      // OFF
      {"off_empty", "", OFF, E::kEmptyMesh, ""},
      {"off_only_comments", "# nothing\n\n   \n", OFF, E::kEmptyMesh, ""},
      {"off_bad_header", "OFX\n3 1 0\n" + v3 + "3 0 1 2\n", OFF, E::kMalformed, "line 1"},
      {"off_homogeneous_header", "4OFF\n3 1 0\n" + v3 + "3 0 1 2\n", OFF, E::kMalformed, "line 1"},
      {"off_no_counts", "OFF\n# only a comment\n", OFF, E::kTruncated, ""},
      {"off_word_counts", "OFF\nthree 1 0\n" + v3 + "3 0 1 2\n", OFF, E::kMalformed, "line 2"},
      {"off_negative_count", "OFF\n-3 1 0\n" + v3 + "3 0 1 2\n", OFF, E::kMalformed, "line 2"},
      {"off_billion_vertices", "OFF\n4000000000 1 0\n" + v3 + "3 0 1 2\n", OFF, E::kTruncated, "line 2"},
      {"off_billion_faces", "OFF 3 1000000000 0\n" + v3 + "3 0 1 2\n", OFF, E::kTruncated, "line 1"},
      {"off_count_overflows", "OFF\n99999999999999999999999 1 0\n" + v3, OFF, E::kMalformed, "line 2"},
      {"off_vertices_cut_short", "OFF\n4 1 0\n0 0 0" + pad + "\n1 0 0" + pad + "\n0 1 0" + pad + "\n", OFF,
       E::kTruncated, "line"},
      {"off_faces_cut_short", "OFF\n3 2 0\n" + v3 + "3 0 1 2" + pad + "\n", OFF, E::kTruncated, "line"},
      {"off_two_coordinates", "OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n" + pad, OFF, E::kMalformed, "line 4"},
      {"off_nan", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", OFF, E::kNonFinite, "line 4"},
      {"off_inf", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 -inf\n3 0 1 2\n", OFF, E::kNonFinite, "line 5"},
      {"off_not_a_number", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0.0.0\n3 0 1 2\n", OFF, E::kMalformed, "line 5"},
      {"off_face_two_corners", "OFF\n3 1 0\n" + v3 + "2 0 1\n" + pad, OFF, E::kMalformed, "line 6"},
      {"off_negative_index", "OFF\n3 1 0\n" + v3 + "3 0 -1 2\n", OFF, E::kOutOfRange, "line 6"},
      {"off_index_past_end", "OFF\n3 1 0\n" + v3 + "3 0 1 3\n", OFF, E::kOutOfRange, "line 6"},
      {"off_index_overflows", "OFF\n3 1 0\n" + v3 + "3 0 1 99999999999999999999999\n", OFF, E::kOutOfRange, "line 6"},
      {"off_corner_count_lies", "OFF\n3 1 0\n" + v3 + "5 0 1 2\n" + pad, OFF, E::kMalformed, "line 6"},
      {"off_no_faces", "OFF\n3 0 0\n" + v3, OFF, E::kEmptyMesh, "line 2"},
      {"off_binary_garbage", "OFF\n3 1 0\n" + garbage, OFF, E::kMalformed, "line"},
      {"off_binary_variant", "OFF BINARY\n" + garbage, OFF, E::kMalformed, "line 1"},
      // PLY
      {"ply_empty", "", PLY, E::kEmptyMesh, ""},
      {"ply_no_magic", "plx\nformat ascii 1.0\nend_header\n", PLY, E::kMalformed, "line 1"},
      {"ply_no_end_header", "ply\nformat ascii 1.0\n" + std::string(kPlyTetraElements), PLY, E::kTruncated, "line 8"},
      {"ply_unknown_encoding", ply_header("binary_middle_endian", kPlyTetraElements), PLY, E::kMalformed, "line 2"},
      {"ply_bad_version", "ply\nformat ascii 2.0\nend_header\n", PLY, E::kMalformed, "line 2"},
      {"ply_unknown_type", ply_header("ascii", "element vertex 3\nproperty float128 x\n"), PLY, E::kMalformed,
       "line 4"},
      {"ply_float_list_count", ply_header("ascii", "element face 1\nproperty list float int vertex_indices\n"), PLY,
       E::kMalformed, "line 4"},
      {"ply_float_indices",
       ply_header("ascii",
                  "element vertex 0\nproperty float x\nproperty float y\nproperty float z\n"
                  "element face 1\nproperty list uchar float vertex_indices\n"),
       PLY, E::kMalformed, "line 7"},
      {"ply_missing_z", ply_header("ascii", "element vertex 1\nproperty float x\nproperty float y\n"), PLY,
       E::kMalformed, "line 3"},
      {"ply_face_without_indices",
       ply_header("ascii",
                  "element vertex 0\nproperty float x\nproperty float y\nproperty float z\n"
                  "element face 1\nproperty int vertex_indices\n"),
       PLY, E::kMalformed, "line 7"},
      {"ply_property_before_element", ply_header("ascii", "property float x\n"), PLY, E::kMalformed, "line 3"},
      {"ply_unknown_keyword", ply_header("ascii", "elephant 3\n"), PLY, E::kMalformed, "line 3"},
      {"ply_element_count_word", ply_header("ascii", "element vertex many\n"), PLY, E::kMalformed, "line 3"},
      {"ply_no_faces",
       ply_header("ascii", "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n") + "0 0 0\n", PLY,
       E::kEmptyMesh, ""},
      {"ply_ascii_billion_vertices",
       ply_header("ascii",
                  "element vertex 1000000000\nproperty float x\nproperty float y\nproperty float z\n"
                  "element face 1\nproperty list uchar int vertex_indices\n") +
           v3 + "3 0 1 2\n",
       PLY, E::kTruncated, "line 3"},
      {"ply_binary_billion_faces",
       ply_header("binary_little_endian",
                  "element vertex 3\nproperty uchar x\nproperty uchar y\nproperty uchar z\n"
                  "element face 4000000000\nproperty list uchar int vertex_indices\n") +
           std::string(30, '\0'),
       PLY, E::kTruncated, "line 7"},
      {"ply_ascii_records_cut_short", ply_header("ascii", kPlyTetraElements) + v3 + "0 0 1\n3 0 2 1\n3 0 1 3\n" + pad,
       PLY, E::kTruncated, "line"},
      {"ply_binary_cut_short", le_ok.substr(0, le_ok.size() - 5), PLY, E::kTruncated,
       "byte " + std::to_string(le_body + 96 + 39 + 1)},
      {"ply_ascii_negative_index", ply_header("ascii", kPlyTetraElements) + v3 + "0 0 1\n3 0 2 1\n3 0 -1 3\n" + pad,
       PLY, E::kOutOfRange, "line 15"},
      {"ply_ascii_index_past_end", ply_header("ascii", kPlyTetraElements) + v3 + "0 0 1\n3 0 2 1\n3 0 4 3\n" + pad, PLY,
       E::kOutOfRange, "line 15"},
      {"ply_binary_index_past_end", ply_oob, PLY, E::kOutOfRange, "byte " + std::to_string(le_body + 96 + 13 + 9)},
      {"ply_binary_nan", ply_nan, PLY, E::kNonFinite, "byte " + std::to_string(le_body + 40)},
      {"ply_ascii_inf", ply_header("ascii", kPlyTetraElements) + "0 0 0\n1 0 0\n0 inf 0\n0 0 1\n" + pad, PLY,
       E::kNonFinite, "line 12"},
      {"ply_binary_two_corners", ply_two, PLY, E::kMalformed, "byte " + std::to_string(le_body + 96 + 26)},
      {"ply_ascii_list_count_lies", ply_header("ascii", kPlyTetraElements) + v3 + "0 0 1\n9 0 2 1\n" + pad, PLY,
       E::kMalformed, "line 14"},
      {"ply_binary_huge_list", huge_list.s, PLY, E::kTruncated, "byte " + std::to_string(huge_list_count_at + 4)},
      // STL
      {"stl_empty", "", STL, E::kEmptyMesh, ""},
      {"stl_short_binary", std::string(50, 'x'), STL, E::kTruncated, "byte 50"},
      {"stl_binary_count_lies", binary_stl(t, "x", 1000), STL, E::kTruncated, "byte 80"},
      {"stl_binary_billion_facets", binary_stl(t, "x", 4000000000ll), STL, E::kTruncated, "byte 80"},
      {"stl_solid_header_count_lies", binary_stl(t, "solid tetra", 5), STL, E::kTruncated, "byte 80"},
      {"stl_binary_zero_facets", binary_stl(TriangleSoup(), "x"), STL, E::kEmptyMesh, "byte 80"},
      {"stl_binary_nan", stl_nan, STL, E::kNonFinite, "byte 96"},
      {"stl_ascii_ends_in_facet", "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n", STL, E::kTruncated,
       "line 4"},
      {"stl_ascii_two_vertices", "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n", STL,
       E::kMalformed, "line 6"},
      {"stl_ascii_bad_keyword", "solid a\nfacet normal 0 0 1\nouter loop\nvertice 0 0 0\n", STL, E::kMalformed,
       "line 4"},
      {"stl_ascii_nan", "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 NaN 0\n", STL, E::kNonFinite, "line 4"},
      {"stl_ascii_two_coordinates", "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n", STL, E::kMalformed,
       "line 4"},
      {"stl_ascii_no_facets", "solid a\nendsolid a\n", STL, E::kEmptyMesh, ""},
      {"stl_solid_then_text_garbage", "solid " + garbage_text, STL, E::kMalformed, "line 2"},
      {"stl_solid_then_binary_garbage", "solid " + garbage, STL, E::kTruncated, "byte 80"},
      // OBJ
      {"obj_empty", "", OBJ, E::kEmptyMesh, ""},
      {"obj_no_faces", "v 0 0 0\nv 1 0 0\n", OBJ, E::kEmptyMesh, ""},
      {"obj_text_garbage", "v 0 0 0\nhello world\n", OBJ, E::kMalformed, "line 2"},
      {"obj_binary_garbage", "v 0 0 0\n" + garbage, OBJ, E::kMalformed, "line"},
      {"obj_index_zero", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", OBJ, E::kMalformed, "line 4"},
      {"obj_index_past_end", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", OBJ, E::kOutOfRange, "line 4"},
      {"obj_relative_too_far", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 -2 -1\n", OBJ, E::kOutOfRange, "line 4"},
      {"obj_index_overflows", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999\n", OBJ, E::kOutOfRange, "line 4"},
      {"obj_nan", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n", OBJ, E::kNonFinite, "line 2"},
      {"obj_inf", "v 0 0 0\nv 1 0 0\nv 0 1 1e999\nf 1 2 3\n", OBJ, E::kNonFinite, "line 3"},
      {"obj_two_corners", "v 0 0 0\nv 1 0 0\nf 1 2\n", OBJ, E::kMalformed, "line 3"},
      {"obj_two_coordinates", "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", OBJ, E::kMalformed, "line 1"},
      {"obj_bad_number", "v 0 0 0\nv 1 0 x\nv 0 1 0\nf 1 2 3\n", OBJ, E::kMalformed, "line 2"},
      {"obj_bad_corner", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2/ 3\n", OBJ, E::kMalformed, "line 4"},
      {"obj_tag_statement", "v 0 0 0\nv 1 0 0\nv 0 1 0\nt crease 2000000000/0/0\nf 1 2 3\n", OBJ, E::kMalformed,
       "line 4"},
      // Formats found by content
      {"auto_empty", "", AUTO, E::kEmptyMesh, ""},
      {"auto_unknown", "hello world\n", AUTO, E::kUnknownFormat, ""},
      {"auto_binary_garbage", garbage, AUTO, E::kUnknownFormat, ""},
      {"auto_off_billion", "OFF\n4000000000 4000000000 0\n", AUTO, E::kTruncated, "line 2"},
  };
}

TEST(MeshIo, malformed_inputs_fail_with_pinned_codes_and_locations) {
  const std::vector<BadInput> cases = bad_inputs();
  EXPECT_GE(cases.size(), 30u);
  for (const BadInput& c : cases) {
    const auto [code, message] = error_of([&] { load(c.bytes, c.format); });
    EXPECT_EQ(static_cast<int>(code), static_cast<int>(c.code)) << c.name << ": " << message;
    if (!c.where.empty()) {
      EXPECT_NE(message.find(c.where), std::string::npos) << c.name << ": " << message;
    }
    // Exact-size copies catch reads past the end under AddressSanitizer.
    std::vector<uint8_t> exact(c.bytes.begin(), c.bytes.end());
    const auto [again, unused] = error_of([&] { read_mesh(exact.data(), exact.size(), c.format); });
    EXPECT_EQ(again, code) << c.name;
  }
}

// Random bytes and mutated valid files: only Error may come out, never a crash or another type.
TEST(MeshIo, random_and_mutated_inputs_only_raise_errors) {
  std::mt19937 rng(12345);
  const TriangleSoup c = cube();
  std::vector<std::pair<std::string, MeshFormat>> seeds;
  for (const Encoded& e : kEncodings) seeds.emplace_back(write_mesh(c, e.format, e.binary), e.format);
  seeds.emplace_back(ply_binary(tetra(), true, "short", "ushort", "int"), MeshFormat::kPly);
  seeds.emplace_back(ply_ascii(tetra(), "int", "uchar", "uint"), MeshFormat::kPly);
  const char* vocabulary[] = {"OFF",
                              "ply",
                              "format",
                              "ascii",
                              "binary_little_endian",
                              "element",
                              "vertex",
                              "face",
                              "property",
                              "list",
                              "uchar",
                              "int",
                              "float",
                              "end_header",
                              "solid",
                              "facet",
                              "outer",
                              "loop",
                              "endloop",
                              "endfacet",
                              "v",
                              "f",
                              "3",
                              "-1",
                              "0",
                              "4294967295",
                              "1e308",
                              "nan",
                              "#",
                              "/",
                              "\n",
                              "\r\n",
                              "\r",
                              " ",
                              "\0",
                              "vertex_indices"};
  const MeshFormat formats[] = {MeshFormat::kAuto, MeshFormat::kObj, MeshFormat::kOff, MeshFormat::kPly,
                                MeshFormat::kStl};
  int errors = 0, loaded = 0;
  auto feed = [&](const std::string& input, MeshFormat format) {
    std::vector<uint8_t> exact(input.begin(), input.end());
    try {
      const TriangleSoup s = read_mesh(exact.data(), exact.size(), format);
      for (const auto& t : s.triangles)
        for (uint32_t v : t) ASSERT_LT(v, s.positions.size());
      for (const auto& p : s.positions)
        for (double x : p) ASSERT_TRUE(std::isfinite(x));
      ++loaded;
    } catch (const Error& e) {
      ASSERT_NE(e.code(), ErrorCode::kInternal) << e.what();
      ++errors;
    } catch (const std::exception& e) {
      FAIL() << "non-Error exception: " << e.what();
    }
  };
  for (int i = 0; i < 3000; ++i) {
    std::string s;
    const size_t n = rng() % 200;
    if (i % 2 == 0) {
      for (size_t k = 0; k < n; ++k) s += static_cast<char>(rng() & 0xff);
    } else {
      for (size_t k = 0; k < n / 4; ++k) {
        const char* w = vocabulary[rng() % (sizeof vocabulary / sizeof vocabulary[0])];
        s += w[0] == '\0' ? std::string(1, '\0') : std::string(w);
        s += ' ';
      }
    }
    feed(s, formats[i % 5]);
  }
  for (int i = 0; i < 6000; ++i) {
    const auto& [seed, format] = seeds[i % seeds.size()];
    std::string s = seed;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits && !s.empty(); ++e) {
      const size_t at = rng() % s.size();
      switch (rng() % 6) {
        case 0:
          s[at] = static_cast<char>(rng() & 0xff);
          break;
        case 1:
          s.erase(at, 1 + rng() % 8);
          break;
        case 2:
          s.insert(at, 1, static_cast<char>(rng() & 0xff));
          break;
        case 3:
          s.resize(at);
          break;
        case 4:
          s.insert(at, vocabulary[rng() % 30]);
          break;
        case 5:
          s[at] = static_cast<char>('0' + rng() % 10);
          break;
      }
    }
    feed(s, i % 3 == 0 ? MeshFormat::kAuto : format);
  }
  EXPECT_GT(errors, 1000);
  EXPECT_GT(loaded, 10);  // mutations that keep a file valid still load
}

}  // namespace
}  // namespace topomatch
