#include "io/obj_format.h"

#include "core/error.h"

// Doubles: the build links tinyobjloader::tinyobjloader_double, whose target defines this too.
#ifndef TINYOBJLOADER_USE_DOUBLE
#define TINYOBJLOADER_USE_DOUBLE
#endif
// Only a build without the system's library compiles the implementation in (CMakeLists.txt).
#ifdef TOPOMATCH_BUNDLED_TINYOBJLOADER
#define TINYOBJLOADER_IMPLEMENTATION
#endif
#include <tiny_obj_loader.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <istream>
#include <limits>
#include <streambuf>
#include <type_traits>
#include <vector>

static_assert(std::is_same<tinyobj::real_t, double>::value, "tinyobjloader must read doubles");

namespace topomatch {
namespace {

using io_detail::NumberStatus;

// Statements tinyobjloader ignores and that carry nothing we need ("t" and "vw" are left out on
// purpose: tinyobjloader sizes vectors from their unchecked counts).
constexpr const char* kIgnoredKeywords[] = {
    "vt",     "vn",    "vp",    "l",        "p",        "g",     "o",      "s",      "usemtl",     "mtllib",
    "cstype", "deg",   "bmat",  "step",     "curv",     "curv2", "surf",   "parm",   "trim",       "hole",
    "scrv",   "sp",    "end",   "con",      "mg",       "lod",   "usemap", "maplib", "shadow_obj", "trace_obj",
    "ctech",  "stech", "bevel", "c_interp", "d_interp", "call",  "csh"};

constexpr size_t kMaxCorners = 255;  // tinyobjloader stores a face's corner count in a byte

std::string at(size_t line) {
  return "OBJ line " + std::to_string(line);
}

// tinyobjloader separates tokens by space and tab only; so must the validation.
bool next_obj_token(std::string_view& line, std::string_view& token) {
  size_t i = 0;
  while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
  if (i == line.size()) return false;
  size_t j = i;
  while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
  token = line.substr(i, j - i);
  line.remove_prefix(j);
  return true;
}

enum class Parsed { kOk, kBad, kOutOfRange };

// One slash-separated part of a corner: a non-zero int (tinyobjloader reads it with atoi).
Parsed parse_index_part(std::string_view part, int64_t& value) {
  if (!io_detail::parse_int64(part, value)) {
    const bool digits = !part.empty() && part.find_first_not_of("+-0123456789") == std::string_view::npos &&
                        part.find_first_of("0123456789") != std::string_view::npos;
    return digits ? Parsed::kOutOfRange : Parsed::kBad;
  }
  if (value == 0) return Parsed::kBad;
  if (value < std::numeric_limits<int32_t>::min() || value > std::numeric_limits<int32_t>::max())
    return Parsed::kOutOfRange;
  return Parsed::kOk;
}

// "v", "v/t", "v//n" or "v/t/n"; the vertex part goes to `vertex`.
Parsed parse_corner(std::string_view token, int64_t& vertex) {
  std::string_view parts[3];
  size_t count = 0;
  size_t start = 0;
  for (;;) {
    const size_t slash = token.find('/', start);
    if (count == 3) return Parsed::kBad;
    parts[count++] = token.substr(start, slash == std::string_view::npos ? std::string_view::npos : slash - start);
    if (slash == std::string_view::npos) break;
    start = slash + 1;
  }
  int64_t unused = 0;
  const Parsed v = parse_index_part(parts[0], vertex);
  if (v != Parsed::kOk) return v;
  for (size_t k = 1; k < count; ++k) {
    if (k == 1 && count == 3 && parts[1].empty()) continue;  // "v//n"
    const Parsed p = parse_index_part(parts[k], unused);
    if (p != Parsed::kOk) return p;
  }
  return Parsed::kOk;
}

struct Counts {
  uint64_t vertices = 0;
  uint64_t faces = 0;
};

Counts validate(const char* text, size_t size, const LoadLimits& limits) {
  io_detail::LineReader lines(text, text + size);
  std::string_view line, token;
  Counts counts;
  int64_t max_index = 0;  // largest 1-based positive vertex reference and its line
  size_t max_index_line = 0;
  const uint64_t max_vertices = io_detail::vertex_limit(limits);
  while (lines.next(line)) {
    const size_t ln = lines.line_number();
    if (std::memchr(line.data(), '\0', line.size()) != nullptr)
      fail(ErrorCode::kMalformed, at(ln) + ": NUL byte in a text file");
    if (!next_obj_token(line, token) || token[0] == '#') continue;
    if (token == "v") {
      for (int k = 0; k < 3; ++k) {
        double value = 0.0;
        if (!next_obj_token(line, token)) fail(ErrorCode::kMalformed, at(ln) + ": expected 3 coordinates");
        const NumberStatus s = io_detail::parse_double(token, value);
        if (s == NumberStatus::kBad)
          fail(ErrorCode::kMalformed, at(ln) + ": " + io_detail::quoted(token) + " is not a number");
        if (s == NumberStatus::kNonFinite)
          fail(ErrorCode::kNonFinite, at(ln) + ": coordinate " + io_detail::quoted(token) + " is not finite");
      }
      if (++counts.vertices > max_vertices)
        fail(ErrorCode::kLimitExceeded, at(ln) + ": more than " + std::to_string(max_vertices) + " vertices");
    } else if (token == "f" || token == "l" || token == "p") {
      const bool face = token == "f";
      size_t corners = 0;
      while (next_obj_token(line, token)) {
        int64_t index = 0;
        const Parsed parsed = parse_corner(token, index);
        if (parsed == Parsed::kBad)
          fail(ErrorCode::kMalformed, at(ln) + ": " + io_detail::quoted(token) + " is not a vertex reference");
        if (parsed == Parsed::kOutOfRange)
          fail(ErrorCode::kOutOfRange, at(ln) + ": " + io_detail::quoted(token) + " is out of range");
        // Negative references count back from the vertices read so far.
        if (index < 0 && static_cast<uint64_t>(-index) > counts.vertices)
          fail(ErrorCode::kOutOfRange, at(ln) + ": relative vertex index " + std::to_string(index) + " with only " +
                                           std::to_string(counts.vertices) + " vertices before it");
        if (index > max_index) {
          max_index = index;
          max_index_line = ln;
        }
        ++corners;
      }
      if (face && corners < 3)
        fail(ErrorCode::kMalformed, at(ln) + ": face with " + std::to_string(corners) + " corners (needs 3)");
      if (!face && corners == 0) fail(ErrorCode::kMalformed, at(ln) + ": element without vertices");
      if (corners > kMaxCorners)
        fail(ErrorCode::kMalformed, at(ln) + ": face with " + std::to_string(corners) + " corners (at most " +
                                        std::to_string(kMaxCorners) + ")");
      if (face && ++counts.faces > io_detail::face_limit(limits))
        fail(ErrorCode::kLimitExceeded,
             at(ln) + ": more than " + std::to_string(io_detail::face_limit(limits)) + " faces" +
                 (io_detail::face_limit(limits) < limits.max_faces ? " (what max_memory_bytes allows)" : ""));
    } else if (std::find(std::begin(kIgnoredKeywords), std::end(kIgnoredKeywords), token) !=
               std::end(kIgnoredKeywords)) {
      continue;
    } else {
      fail(ErrorCode::kMalformed, at(ln) + ": unknown statement " + io_detail::quoted(token));
    }
  }
  if (static_cast<uint64_t>(max_index) > counts.vertices)
    fail(ErrorCode::kOutOfRange, at(max_index_line) + ": vertex index " + std::to_string(max_index) +
                                     " but the file has " + std::to_string(counts.vertices) + " vertices");
  return counts;
}

// Lets tinyobjloader read the caller's bytes without a copy; the get area is never written.
class MemoryBuffer : public std::streambuf {
 public:
  MemoryBuffer(const char* begin, const char* end) {
    char* b = const_cast<char*>(begin);
    setg(b, b, const_cast<char*>(end));
  }
};

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

}  // namespace

bool is_obj_keyword(std::string_view token) {
  return token == "v" || token == "f" ||
         std::find(std::begin(kIgnoredKeywords), std::end(kIgnoredKeywords), token) != std::end(kIgnoredKeywords);
}

TriangleSoup read_obj(const uint8_t* data, size_t size, const LoadLimits& limits) {
  const char* text = reinterpret_cast<const char*>(data);
  if (size >= 3 && std::memcmp(text, "\xEF\xBB\xBF", 3) == 0) {  // UTF-8 byte order mark
    text += 3;
    size -= 3;
  }
  const Counts counts = validate(text, size, limits);
  if (counts.faces == 0) fail(ErrorCode::kEmptyMesh, "OBJ: no faces");
  io_detail::check_limits(counts.vertices, counts.faces, limits, "OBJ");  // the memory budget, before tinyobjloader

  MemoryBuffer buffer(text, text + size);
  std::istream stream(&buffer);
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warning, error;
  bool ok = false;
  try {
    // No material reader, so "mtllib" opens nothing; triangulate=false because tinyobjloader's
    // own triangulation indexes the positions before we have checked the indices.
    ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warning, &error, &stream, nullptr, false, false);
  } catch (const std::bad_alloc&) {
    fail(ErrorCode::kOutOfMemory, "OBJ: out of memory in tinyobjloader");
  } catch (const std::exception& e) {
    fail(ErrorCode::kMalformed, std::string("OBJ: tinyobjloader: ") + e.what());
  }
  if (!ok) fail(ErrorCode::kMalformed, "OBJ: tinyobjloader: " + one_line(error));
  if (attrib.vertices.size() != 3 * counts.vertices)
    fail(ErrorCode::kInternal, "OBJ: tinyobjloader read " + std::to_string(attrib.vertices.size() / 3) +
                                   " vertices, validation counted " + std::to_string(counts.vertices));

  TriangleSoup soup;
  const size_t nv = static_cast<size_t>(counts.vertices);
  soup.positions.resize(nv);
  for (size_t i = 0; i < nv; ++i) {
    for (size_t k = 0; k < 3; ++k) {
      const double v = attrib.vertices[3 * i + k];
      // Validation saw a finite literal, but tinyobjloader's own parser may overflow (1e308).
      if (!std::isfinite(v))
        fail(ErrorCode::kNonFinite, "OBJ: vertex " + std::to_string(i + 1) + " parses to a non-finite value");
      soup.positions[i][k] = v;
    }
  }
  soup.triangles.reserve(static_cast<size_t>(counts.faces));
  std::vector<uint32_t> corners;
  for (const tinyobj::shape_t& shape : shapes) {
    const std::vector<tinyobj::index_t>& indices = shape.mesh.indices;
    size_t offset = 0;
    for (const unsigned char n : shape.mesh.num_face_vertices) {
      if (n < 3 || offset + n > indices.size())
        fail(ErrorCode::kInternal, "OBJ: inconsistent face data from tinyobjloader");
      corners.resize(n);
      for (size_t k = 0; k < n; ++k) {
        const int index = indices[offset + k].vertex_index;
        if (index < 0 || static_cast<size_t>(index) >= nv)
          fail(ErrorCode::kOutOfRange, "OBJ: face " + std::to_string(soup.triangles.size()) + " refers to vertex " +
                                           std::to_string(index + 1) + " of " + std::to_string(nv));
        corners[k] = static_cast<uint32_t>(index);
      }
      offset += n;
      if (!io_detail::add_polygon(soup, corners.data(), corners.size(), limits))
        io_detail::fail_triangle_limit(limits, "OBJ");
    }
  }
  if (soup.triangles.empty()) fail(ErrorCode::kEmptyMesh, "OBJ: no faces");
  return soup;
}

std::string write_obj(const TriangleSoup& soup) {
  io_detail::check_writable(soup, "OBJ");
  std::string out;
  out.reserve(32 + soup.positions.size() * 42 + soup.triangles.size() * 26);
  out += "# written by topomatch\n";
  io_detail::append_vertex_lines(out, soup, "v ");
  io_detail::append_face_lines(out, soup, "f ", 1);
  return out;
}

}  // namespace topomatch
