#include "io/ply_format.h"

#include "core/error.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <unordered_set>
#include <vector>

namespace topomatch {
namespace {

using io_detail::NumberStatus;

enum class PlyType : uint8_t { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };
enum class Encoding { kAscii, kLittleEndian, kBigEndian };

struct Property {
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;
  PlyType type = PlyType::kFloat32;
  int axis = -1;  // 0, 1, 2 for x, y, z of element "vertex"
};

struct Element {
  std::string name;
  uint64_t count = 0;
  size_t line = 0;
  std::vector<Property> properties;
};

bool parse_type(std::string_view name, PlyType& type) {
  static const struct {
    const char* name;
    PlyType type;
  } kTypes[] = {{"char", PlyType::kInt8},      {"int8", PlyType::kInt8},       {"uchar", PlyType::kUint8},
                {"uint8", PlyType::kUint8},    {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
                {"ushort", PlyType::kUint16},  {"uint16", PlyType::kUint16},   {"int", PlyType::kInt32},
                {"int32", PlyType::kInt32},    {"uint", PlyType::kUint32},     {"uint32", PlyType::kUint32},
                {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
                {"float64", PlyType::kFloat64}};
  for (const auto& t : kTypes) {
    if (name == t.name) {
      type = t.type;
      return true;
    }
  }
  return false;
}

size_t type_size(PlyType t) {
  switch (t) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 1;
}

bool is_integer(PlyType t) {
  return t != PlyType::kFloat32 && t != PlyType::kFloat64;
}

bool host_is_big_endian() {
  const uint16_t probe = 1;
  uint8_t first = 0;
  std::memcpy(&first, &probe, 1);
  return first == 0;
}

template <class T>
T load(const uint8_t* p, bool swap) {
  uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, p, sizeof(T));
  if (swap) std::reverse(bytes, bytes + sizeof(T));
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return value;
}

double load_double(const uint8_t* p, PlyType t, bool swap) {
  switch (t) {
    case PlyType::kInt8:
      return load<int8_t>(p, swap);
    case PlyType::kUint8:
      return load<uint8_t>(p, swap);
    case PlyType::kInt16:
      return load<int16_t>(p, swap);
    case PlyType::kUint16:
      return load<uint16_t>(p, swap);
    case PlyType::kInt32:
      return load<int32_t>(p, swap);
    case PlyType::kUint32:
      return load<uint32_t>(p, swap);
    case PlyType::kFloat32:
      return load<float>(p, swap);
    case PlyType::kFloat64:
      return load<double>(p, swap);
  }
  return 0.0;
}

// Integer types only (the header check guarantees it for counts and indices).
int64_t load_int(const uint8_t* p, PlyType t, bool swap) {
  switch (t) {
    case PlyType::kInt8:
      return load<int8_t>(p, swap);
    case PlyType::kUint8:
      return load<uint8_t>(p, swap);
    case PlyType::kInt16:
      return load<int16_t>(p, swap);
    case PlyType::kUint16:
      return load<uint16_t>(p, swap);
    case PlyType::kInt32:
      return load<int32_t>(p, swap);
    case PlyType::kUint32:
      return load<uint32_t>(p, swap);
    case PlyType::kFloat32:
    case PlyType::kFloat64:
      break;
  }
  return 0;
}

std::string at_line(size_t line) {
  return "PLY line " + std::to_string(line);
}
std::string at_byte(size_t offset) {
  return "PLY byte " + std::to_string(offset);
}

struct Header {
  Encoding encoding = Encoding::kAscii;
  std::vector<Element> elements;
  size_t body_offset = 0;
  size_t lines = 0;  // header lines, so body line numbers continue the file's numbering
};

Header read_header(const char* text, size_t size) {
  Header h;
  size_t pos = 0;
  std::string_view line, token;
  // Header lines end with '\n' (maybe "\r\n"); the binary body starts right after end_header's.
  auto next_line = [&]() -> bool {
    if (pos >= size) return false;
    const void* nl = std::memchr(text + pos, '\n', size - pos);
    const size_t stop = nl != nullptr ? static_cast<size_t>(static_cast<const char*>(nl) - text) : size;
    line = std::string_view(text + pos, stop - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = nl != nullptr ? stop + 1 : size;
    ++h.lines;
    return true;
  };
  if (!next_line() || line != "ply") fail(ErrorCode::kMalformed, at_line(1) + ": missing 'ply' magic line");
  bool have_format = false;
  // Names seen so far: the elements', and the last element's properties' (hashed, so a header of
  // many properties is read in linear time).
  std::unordered_set<std::string> element_names, property_names;
  for (;;) {
    if (!next_line()) fail(ErrorCode::kTruncated, at_line(h.lines) + ": input ends before end_header");
    const std::string where = at_line(h.lines);
    if (!io_detail::next_token(line, token)) continue;
    if (token == "end_header") break;
    if (token == "comment" || token == "obj_info") continue;
    if (token == "format") {
      std::string_view name, version;
      if (have_format) fail(ErrorCode::kMalformed, where + ": second format line");
      if (!io_detail::next_token(line, name) || !io_detail::next_token(line, version))
        fail(ErrorCode::kMalformed, where + ": expected 'format <encoding> <version>'");
      if (name == "ascii") {
        h.encoding = Encoding::kAscii;
      } else if (name == "binary_little_endian") {
        h.encoding = Encoding::kLittleEndian;
      } else if (name == "binary_big_endian") {
        h.encoding = Encoding::kBigEndian;
      } else {
        fail(ErrorCode::kMalformed, where + ": unknown format " + io_detail::quoted(name));
      }
      if (version != "1.0" && version != "1")
        fail(ErrorCode::kMalformed, where + ": unsupported version " + io_detail::quoted(version));
      have_format = true;
    } else if (token == "element") {
      if (!have_format) fail(ErrorCode::kMalformed, where + ": element before the format line");
      Element e;
      std::string_view name, count;
      if (!io_detail::next_token(line, name) || !io_detail::next_token(line, count) ||
          !io_detail::parse_uint64(count, e.count))
        fail(ErrorCode::kMalformed, where + ": expected 'element <name> <count>'");
      e.name = std::string(name);
      e.line = h.lines;
      if (!element_names.insert(e.name).second)
        fail(ErrorCode::kMalformed, where + ": second element " + io_detail::quoted(name));
      property_names.clear();
      h.elements.push_back(std::move(e));
    } else if (token == "property") {
      if (h.elements.empty()) fail(ErrorCode::kMalformed, where + ": property before any element");
      Property p;
      std::string_view type, name;
      if (!io_detail::next_token(line, type)) fail(ErrorCode::kMalformed, where + ": property without a type");
      if (type == "list") {
        std::string_view count_type;
        p.is_list = true;
        if (!io_detail::next_token(line, count_type) || !io_detail::next_token(line, type))
          fail(ErrorCode::kMalformed, where + ": expected 'property list <count type> <item type> <name>'");
        if (!parse_type(count_type, p.count_type))
          fail(ErrorCode::kMalformed, where + ": unknown property type " + io_detail::quoted(count_type));
        if (!is_integer(p.count_type))
          fail(ErrorCode::kMalformed,
               where + ": list count type " + io_detail::quoted(count_type) + " is not an integer type");
      }
      if (!parse_type(type, p.type))
        fail(ErrorCode::kMalformed, where + ": unknown property type " + io_detail::quoted(type));
      if (!io_detail::next_token(line, name)) fail(ErrorCode::kMalformed, where + ": property without a name");
      p.name = std::string(name);
      if (!property_names.insert(p.name).second)
        fail(ErrorCode::kMalformed, where + ": second property " + io_detail::quoted(name));
      h.elements.back().properties.push_back(std::move(p));
    } else {
      fail(ErrorCode::kMalformed, where + ": unknown header keyword " + io_detail::quoted(token));
    }
  }
  if (!have_format) fail(ErrorCode::kMalformed, at_line(h.lines) + ": header has no format line");
  h.body_offset = pos;
  return h;
}

struct Roles {
  const Element* vertex = nullptr;
  const Element* face = nullptr;
  size_t index_property = 0;  // within face
};

Roles find_roles(Header& h) {
  Roles r;
  for (Element& e : h.elements) {
    if (e.name == "vertex") {
      const char* axes[3] = {"x", "y", "z"};
      for (int a = 0; a < 3; ++a) {
        auto it = std::find_if(e.properties.begin(), e.properties.end(),
                               [&](const Property& p) { return p.name == axes[a]; });
        if (it == e.properties.end())
          fail(ErrorCode::kMalformed, at_line(e.line) + ": element 'vertex' has no property '" + axes[a] + "'");
        if (it->is_list) fail(ErrorCode::kMalformed, at_line(e.line) + ": vertex property '" + axes[a] + "' is a list");
        it->axis = a;
      }
      r.vertex = &e;
    } else if (e.name == "face") {
      size_t k = 0;
      while (k < e.properties.size() && e.properties[k].name != "vertex_indices" &&
             e.properties[k].name != "vertex_index")
        ++k;
      if (k == e.properties.size())
        fail(ErrorCode::kMalformed, at_line(e.line) + ": element 'face' has no 'vertex_indices' list");
      const Property& p = e.properties[k];
      if (!p.is_list) fail(ErrorCode::kMalformed, at_line(e.line) + ": face property '" + p.name + "' is not a list");
      if (!is_integer(p.type)) fail(ErrorCode::kMalformed, at_line(e.line) + ": face indices have a non-integer type");
      r.face = &e;
      r.index_property = k;
    }
  }
  return r;
}

// The fewest bytes a record of `e` can take: one byte per ascii value plus its separator, or
// the scalar sizes and list counts in binary.
uint64_t min_record_size(const Element& e, Encoding enc) {
  uint64_t size = 0;
  for (const Property& p : e.properties)
    size += enc == Encoding::kAscii ? 2 : type_size(p.is_list ? p.count_type : p.type);
  return size;
}

[[noreturn]] void fail_index(int64_t index, uint64_t nv, const std::string& where) {
  fail(ErrorCode::kOutOfRange,
       where + ": vertex index " + std::to_string(index) + " is outside [0, " + std::to_string(nv) + ")");
}

void read_binary_body(const uint8_t* data, size_t size, const Header& h, const Roles& roles, uint64_t nv,
                      const LoadLimits& limits, TriangleSoup& soup) {
  const bool swap = (h.encoding == Encoding::kBigEndian) != host_is_big_endian();
  size_t pos = h.body_offset;
  std::vector<uint32_t> corners;
  auto need = [&](uint64_t bytes, const Element& e, uint64_t record) {
    if (bytes > size - pos)
      fail(ErrorCode::kTruncated, at_byte(pos) + ": input ends inside record " + std::to_string(record) +
                                      " of element " + io_detail::quoted(e.name));
  };
  for (const Element& e : h.elements) {
    const bool is_vertex = &e == roles.vertex;
    const bool is_face = &e == roles.face;
    const bool all_scalar =
        std::none_of(e.properties.begin(), e.properties.end(), [](const Property& p) { return p.is_list; });
    if (!is_vertex && !is_face && all_scalar) {
      const uint64_t stride = min_record_size(e, h.encoding);
      if (stride != 0 && e.count > (size - pos) / stride) need(e.count * stride, e, 0);
      pos += static_cast<size_t>(e.count * stride);
      continue;
    }
    for (uint64_t i = 0; i < e.count; ++i) {
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const Property& p = e.properties[k];
        if (!p.is_list) {
          const size_t bytes = type_size(p.type);
          need(bytes, e, i);
          if (is_vertex && p.axis >= 0) {
            const double v = load_double(data + pos, p.type, swap);
            if (!std::isfinite(v))
              fail(ErrorCode::kNonFinite,
                   at_byte(pos) + ": vertex " + std::to_string(i) + " has a non-finite coordinate");
            soup.positions[i][static_cast<size_t>(p.axis)] = v;
          }
          pos += bytes;
          continue;
        }
        const size_t count_pos = pos;
        need(type_size(p.count_type), e, i);
        const int64_t n = load_int(data + pos, p.count_type, swap);
        pos += type_size(p.count_type);
        const size_t item = type_size(p.type);
        if (n < 0) fail(ErrorCode::kMalformed, at_byte(count_pos) + ": negative list length " + std::to_string(n));
        if (is_face && k == roles.index_property && n < 3)
          fail(ErrorCode::kMalformed, at_byte(count_pos) + ": face with " + std::to_string(n) + " corners (needs 3)");
        if (static_cast<uint64_t>(n) > (size - pos) / item) need(static_cast<uint64_t>(n) * item, e, i);
        if (!(is_face && k == roles.index_property)) {
          pos += static_cast<size_t>(n) * item;
          continue;
        }
        corners.resize(static_cast<size_t>(n));
        for (int64_t c = 0; c < n; ++c) {
          const int64_t index = load_int(data + pos, p.type, swap);
          if (index < 0 || static_cast<uint64_t>(index) >= nv) fail_index(index, nv, at_byte(pos));
          corners[static_cast<size_t>(c)] = static_cast<uint32_t>(index);
          pos += item;
        }
        if (!io_detail::add_polygon(soup, corners.data(), corners.size(), limits))
          io_detail::fail_triangle_limit(limits, at_byte(count_pos));
      }
    }
  }
}

void read_ascii_body(const char* text, size_t size, const Header& h, const Roles& roles, uint64_t nv,
                     const LoadLimits& limits, TriangleSoup& soup) {
  io_detail::LineReader lines(text + h.body_offset, text + size);
  std::string_view line, token;
  std::vector<uint32_t> corners;
  for (const Element& e : h.elements) {
    const bool is_vertex = &e == roles.vertex;
    const bool is_face = &e == roles.face;
    if (e.properties.empty()) continue;  // such records hold nothing to read
    for (uint64_t i = 0; i < e.count; ++i) {
      bool found = false;
      while (!found && lines.next(line)) found = !io_detail::is_blank(line);
      auto where = [&] { return at_line(h.lines + lines.line_number()); };
      if (!found)
        fail(ErrorCode::kTruncated, where() + ": input ends after " + std::to_string(i) + " of " +
                                        std::to_string(e.count) + " records of element " + io_detail::quoted(e.name));
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const Property& p = e.properties[k];
        if (!io_detail::next_token(line, token))
          fail(ErrorCode::kMalformed, where() + ": missing value for property " + io_detail::quoted(p.name));
        if (!p.is_list) {
          double v = 0.0;
          const NumberStatus s = io_detail::parse_double(token, v);
          if (s == NumberStatus::kBad)
            fail(ErrorCode::kMalformed, where() + ": " + io_detail::quoted(token) + " is not a number");
          if (is_vertex && p.axis >= 0) {
            if (s == NumberStatus::kNonFinite)
              fail(ErrorCode::kNonFinite, where() + ": coordinate " + io_detail::quoted(token) + " is not finite");
            soup.positions[i][static_cast<size_t>(p.axis)] = v;
          }
          continue;
        }
        int64_t n = 0;
        if (!io_detail::parse_int64(token, n) || n < 0)
          fail(ErrorCode::kMalformed, where() + ": " + io_detail::quoted(token) + " is not a list length");
        const bool is_index_list = is_face && k == roles.index_property;
        if (is_index_list && n < 3)
          fail(ErrorCode::kMalformed, where() + ": face with " + std::to_string(n) + " corners (needs 3)");
        // Each value takes at least two characters, which bounds n before any resize.
        if (static_cast<uint64_t>(n) > line.size() / 2)
          fail(ErrorCode::kMalformed, where() + ": list declares " + std::to_string(n) + " values but holds fewer");
        if (is_index_list) corners.resize(static_cast<size_t>(n));
        for (int64_t c = 0; c < n; ++c) {
          if (!io_detail::next_token(line, token))
            fail(ErrorCode::kMalformed,
                 where() + ": list declares " + std::to_string(n) + " values but holds " + std::to_string(c));
          if (!is_index_list) continue;
          int64_t index = 0;
          if (!io_detail::parse_int64(token, index)) {
            const bool digits = token.find_first_not_of("+-0123456789") == std::string_view::npos;
            fail(digits ? ErrorCode::kOutOfRange : ErrorCode::kMalformed,
                 where() + ": " + io_detail::quoted(token) + (digits ? " is out of range" : " is not a vertex index"));
          }
          if (index < 0 || static_cast<uint64_t>(index) >= nv) fail_index(index, nv, where());
          corners[static_cast<size_t>(c)] = static_cast<uint32_t>(index);
        }
        if (is_index_list && !io_detail::add_polygon(soup, corners.data(), corners.size(), limits))
          io_detail::fail_triangle_limit(limits, where());
      }
    }
  }
}

template <class T>
void put_le(std::string& out, T value) {
  uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if (host_is_big_endian()) std::reverse(bytes, bytes + sizeof(T));
  out.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

}  // namespace

TriangleSoup read_ply(const uint8_t* data, size_t size, const LoadLimits& limits) {
  if (size == 0) fail(ErrorCode::kEmptyMesh, "PLY: empty input");
  const char* text = reinterpret_cast<const char*>(data);
  Header h = read_header(text, size);
  const Roles roles = find_roles(h);

  // Declared records against the bytes present, before anything is allocated.
  uint64_t rest = size - h.body_offset;
  for (const Element& e : h.elements) {
    const uint64_t min_size = min_record_size(e, h.encoding);
    if (min_size == 0) continue;
    // The last ascii line may lack its newline.
    const uint64_t slack = h.encoding == Encoding::kAscii ? 1 : 0;
    if (e.count > (rest + slack) / min_size)
      fail(ErrorCode::kTruncated, at_line(e.line) + ": element " + io_detail::quoted(e.name) + " declares " +
                                      std::to_string(e.count) + " records but only " +
                                      std::to_string(size - h.body_offset) + " bytes follow the header");
    rest = rest + slack >= e.count * min_size ? rest + slack - e.count * min_size : 0;
  }
  const uint64_t nv = roles.vertex != nullptr ? roles.vertex->count : 0;
  const uint64_t nf = roles.face != nullptr ? roles.face->count : 0;
  io_detail::check_limits(nv, nf, limits, at_line(roles.vertex != nullptr ? roles.vertex->line : 1));
  if (nf == 0) fail(ErrorCode::kEmptyMesh, "PLY: no faces");
  if (roles.vertex == nullptr) fail(ErrorCode::kMalformed, at_line(roles.face->line) + ": faces without vertices");

  TriangleSoup soup;
  soup.positions.resize(nv);
  // A face that is any use holds three indices; reserve no more than the bytes allow.
  const Property& ip = roles.face->properties[roles.index_property];
  const uint64_t min_face = h.encoding == Encoding::kAscii ? 8 : type_size(ip.count_type) + 3 * type_size(ip.type);
  soup.triangles.reserve(static_cast<size_t>(std::min<uint64_t>(nf, (size - h.body_offset) / min_face)));
  if (h.encoding == Encoding::kAscii)
    read_ascii_body(text, size, h, roles, nv, limits, soup);
  else
    read_binary_body(data, size, h, roles, nv, limits, soup);
  return soup;
}

std::string write_ply(const TriangleSoup& soup, bool binary) {
  io_detail::check_writable(soup, "PLY");
  const bool wide = soup.positions.size() > static_cast<size_t>(std::numeric_limits<int32_t>::max());
  std::string out = "ply\nformat ";
  out += binary ? "binary_little_endian" : "ascii";
  out += " 1.0\ncomment written by topomatch\nelement vertex ";
  io_detail::append_uint(out, soup.positions.size());
  out += "\nproperty double x\nproperty double y\nproperty double z\nelement face ";
  io_detail::append_uint(out, soup.triangles.size());
  out += wide ? "\nproperty list uchar uint vertex_indices\nend_header\n"
              : "\nproperty list uchar int vertex_indices\nend_header\n";
  if (binary) {
    out.reserve(out.size() + soup.positions.size() * 24 + soup.triangles.size() * 13);
    for (const auto& p : soup.positions)
      for (double c : p) put_le(out, c);
    for (const auto& t : soup.triangles) {
      out += '\3';
      for (uint32_t v : t) put_le(out, v);
    }
    return out;
  }
  out.reserve(out.size() + soup.positions.size() * 40 + soup.triangles.size() * 24);
  io_detail::append_vertex_lines(out, soup, "");
  io_detail::append_face_lines(out, soup, "3 ", 0);
  return out;
}

}  // namespace topomatch
