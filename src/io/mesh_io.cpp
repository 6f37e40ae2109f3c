#include "io/mesh_io.h"

#include "core/error.h"
#include "io/assimp_format.h"
#include "io/obj_format.h"
#include "io/off_format.h"
#include "io/ply_format.h"
#include "io/stl_format.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <system_error>

#include <sys/stat.h>

namespace topomatch {
namespace io_detail {

bool LineReader::next(std::string_view& line) {
  if (pos_ >= end_) return false;
  const char* p = pos_;
  while (p < end_ && *p != '\n' && *p != '\r') ++p;
  line = std::string_view(pos_, static_cast<size_t>(p - pos_));
  if (p < end_) p += (*p == '\r' && p + 1 < end_ && p[1] == '\n') ? 2 : 1;
  pos_ = p;
  ++line_;
  return true;
}

static bool is_blank_char(char c) {
  return c == ' ' || c == '\t' || c == '\f' || c == '\v' || c == '\r';
}

bool next_token(std::string_view& line, std::string_view& token) {
  size_t i = 0;
  const size_t n = line.size();
  while (i < n && is_blank_char(line[i])) ++i;
  if (i == n) {
    line = std::string_view();
    return false;
  }
  size_t j = i;
  while (j < n && !is_blank_char(line[j])) ++j;
  token = line.substr(i, j - i);
  line.remove_prefix(j);
  return true;
}

std::string_view strip_comment(std::string_view line) {
  const size_t hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

bool is_blank(std::string_view line) {
  for (char c : line)
    if (!is_blank_char(c)) return false;
  return true;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

std::string quoted(std::string_view token) {
  std::string out = "'";
  for (size_t i = 0; i < token.size() && i < 32; ++i) out += (token[i] >= 32 && token[i] < 127) ? token[i] : '?';
  if (token.size() > 32) out += "...";
  return out + "'";
}

// from_chars reports overflow and underflow alike; the decimal exponent of the leading digit
// tells them apart without calling the locale-dependent strtod.
static bool decimal_overflows(std::string_view t) {
  size_t i = 0;
  if (i < t.size() && (t[i] == '-' || t[i] == '+')) ++i;
  int64_t magnitude = 0;  // position of the first non-zero digit relative to the decimal point
  bool seen_point = false, seen_digit = false;
  int64_t zeros_after_point = 0, int_digits = 0;
  for (; i < t.size(); ++i) {
    const char c = t[i];
    if (c == '.') {
      seen_point = true;
    } else if (c >= '0' && c <= '9') {
      if (!seen_digit && c == '0') {
        if (seen_point) ++zeros_after_point;
        continue;
      }
      seen_digit = true;
      if (!seen_point && int_digits < 100000) ++int_digits;
    } else {
      break;
    }
  }
  magnitude = int_digits > 0 ? int_digits : -zeros_after_point;
  int64_t exponent = 0;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    bool negative = false;
    if (i < t.size() && (t[i] == '-' || t[i] == '+')) negative = t[i++] == '-';
    for (; i < t.size() && t[i] >= '0' && t[i] <= '9'; ++i)
      if (exponent < 100000) exponent = exponent * 10 + (t[i] - '0');
    if (negative) exponent = -exponent;
  }
  return magnitude + exponent > 0;
}

NumberStatus parse_double(std::string_view token, double& value) {
  const char* b = token.data();
  const char* e = b + token.size();
  if (b == e) return NumberStatus::kBad;
  if (*b == '+') {
    ++b;
    if (b == e || *b == '+' || *b == '-') return NumberStatus::kBad;
  }
  const std::from_chars_result r = std::from_chars(b, e, value);
  if (r.ec == std::errc::invalid_argument || r.ptr != e) return NumberStatus::kBad;
  if (r.ec == std::errc::result_out_of_range) {
    if (decimal_overflows(token)) return NumberStatus::kNonFinite;
    value = (*b == '-') ? -0.0 : 0.0;
    return NumberStatus::kOk;
  }
  return std::isfinite(value) ? NumberStatus::kOk : NumberStatus::kNonFinite;
}

bool parse_int64(std::string_view token, int64_t& value) {
  const char* b = token.data();
  const char* e = b + token.size();
  if (b != e && *b == '+') ++b;
  if (b == e) return false;
  const std::from_chars_result r = std::from_chars(b, e, value);
  return r.ec == std::errc() && r.ptr == e;
}

bool parse_uint64(std::string_view token, uint64_t& value) {
  const char* b = token.data();
  const char* e = b + token.size();
  if (b != e && *b == '+') ++b;
  if (b == e || *b == '-') return false;
  const std::from_chars_result r = std::from_chars(b, e, value);
  return r.ec == std::errc() && r.ptr == e;
}

static uint64_t budget_count(const LoadLimits& limits, uint64_t bytes_each) {
  return limits.max_memory_bytes == 0 ? std::numeric_limits<uint64_t>::max() : limits.max_memory_bytes / bytes_each;
}

uint64_t vertex_limit(const LoadLimits& limits) {
  const uint64_t index_max = std::numeric_limits<uint32_t>::max();
  return std::min({limits.max_vertices, index_max, budget_count(limits, kLoadBytesPerVertex)});
}

uint64_t face_limit(const LoadLimits& limits) {
  return std::min(limits.max_faces, budget_count(limits, kLoadBytesPerFace));
}

uint64_t load_memory_estimate(uint64_t vertices, uint64_t faces) {
  const uint64_t cap = std::numeric_limits<uint64_t>::max() / 2 / kLoadBytesPerFace;  // no overflow
  return std::min(vertices, cap) * kLoadBytesPerVertex + std::min(faces, cap) * kLoadBytesPerFace;
}

// "the limit of N", or, when the memory budget is what binds, says so.
static std::string limit_text(uint64_t limit, uint64_t count_limit, const LoadLimits& limits) {
  if (limit >= count_limit) return "the limit of " + std::to_string(limit);
  return "the " + std::to_string(limit) + " that max_memory_bytes = " + std::to_string(limits.max_memory_bytes) +
         " allows";
}

void check_limits(uint64_t vertices, uint64_t faces, const LoadLimits& limits, const std::string& where) {
  const uint64_t index_max = std::numeric_limits<uint32_t>::max();
  if (vertices > vertex_limit(limits))
    fail(ErrorCode::kLimitExceeded,
         where + ": " + std::to_string(vertices) + " vertices exceed " +
             limit_text(vertex_limit(limits), std::min(limits.max_vertices, index_max), limits));
  if (faces > face_limit(limits))
    fail(ErrorCode::kLimitExceeded, where + ": " + std::to_string(faces) + " faces exceed " +
                                        limit_text(face_limit(limits), limits.max_faces, limits));
  const uint64_t need = load_memory_estimate(vertices, faces);
  if (limits.max_memory_bytes != 0 && need > limits.max_memory_bytes)
    fail(ErrorCode::kLimitExceeded,
         where + ": " + std::to_string(vertices) + " vertices and " + std::to_string(faces) + " faces need about " +
             std::to_string(need) +
             " bytes to load and repair, over max_memory_bytes = " + std::to_string(limits.max_memory_bytes));
}

bool add_polygon(TriangleSoup& soup, const uint32_t* corners, size_t n, const LoadLimits& limits) {
  if (static_cast<uint64_t>(soup.triangles.size()) + (n - 2) > face_limit(limits)) return false;
  for (size_t i = 1; i + 1 < n; ++i) soup.triangles.push_back({corners[0], corners[i], corners[i + 1]});
  if (n > 3 && soup.polygons_triangulated < std::numeric_limits<uint32_t>::max()) ++soup.polygons_triangulated;
  return true;
}

void fail_triangle_limit(const LoadLimits& limits, const std::string& where) {
  if (face_limit(limits) < limits.max_faces)
    fail(ErrorCode::kLimitExceeded,
         where + ": more than " + std::to_string(face_limit(limits)) +
             " triangles, what max_memory_bytes = " + std::to_string(limits.max_memory_bytes) + " allows");
  fail(ErrorCode::kLimitExceeded, where + ": more than " + std::to_string(limits.max_faces) + " triangles");
}

void check_writable(const TriangleSoup& soup, const char* format_name) {
  const size_t n = soup.positions.size();
  if (n > std::numeric_limits<uint32_t>::max())
    fail(ErrorCode::kInvalidArgument, std::string(format_name) + " writer: too many vertices");
  for (size_t i = 0; i < n; ++i)
    for (double c : soup.positions[i])
      if (!std::isfinite(c))
        fail(ErrorCode::kNonFinite,
             std::string(format_name) + " writer: vertex " + std::to_string(i) + " has a non-finite coordinate");
  for (size_t t = 0; t < soup.triangles.size(); ++t)
    for (uint32_t v : soup.triangles[t])
      if (v >= n)
        fail(ErrorCode::kInvalidArgument, std::string(format_name) + " writer: triangle " + std::to_string(t) +
                                              " refers to vertex " + std::to_string(v) + " of " + std::to_string(n));
}

void append_double(std::string& out, double value) {
  char buf[64];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, value);
  out.append(buf, r.ptr);
}

void append_uint(std::string& out, uint64_t value) {
  char buf[24];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, value);
  out.append(buf, r.ptr);
}

void append_vertex_lines(std::string& out, const TriangleSoup& soup, const char* prefix) {
  for (const auto& p : soup.positions) {
    out += prefix;
    append_double(out, p[0]);
    out += ' ';
    append_double(out, p[1]);
    out += ' ';
    append_double(out, p[2]);
    out += '\n';
  }
}

void append_face_lines(std::string& out, const TriangleSoup& soup, const char* prefix, uint64_t index_base) {
  for (const auto& t : soup.triangles) {
    out += prefix;
    append_uint(out, t[0] + index_base);
    out += ' ';
    append_uint(out, t[1] + index_base);
    out += ' ';
    append_uint(out, t[2] + index_base);
    out += '\n';
  }
}

}  // namespace io_detail

namespace {

using io_detail::LineReader;

bool ends_with_ci(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() && io_detail::iequals(std::string_view(s).substr(s.size() - suffix.size()), suffix);
}

const char* format_name(MeshFormat f) {
  switch (f) {
    case MeshFormat::kObj:
      return "OBJ";
    case MeshFormat::kOff:
      return "OFF";
    case MeshFormat::kPly:
      return "PLY";
    case MeshFormat::kStl:
      return "STL";
    case MeshFormat::kAssimp:
      return "Assimp";
    case MeshFormat::kAuto:
      break;
  }
  return "auto";
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

MeshFormat format_from_path(const std::string& path) {
  const size_t slash = path.find_last_of("/\\");
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  if (ends_with_ci(name, ".obj")) return MeshFormat::kObj;
  if (ends_with_ci(name, ".off")) return MeshFormat::kOff;
  if (ends_with_ci(name, ".ply")) return MeshFormat::kPly;
  if (ends_with_ci(name, ".stl")) return MeshFormat::kStl;
  if (assimp_extension(name)) return MeshFormat::kAssimp;
  return MeshFormat::kAuto;
}

MeshFormat sniff_format(const uint8_t* data, size_t size) {
  if (data == nullptr || size == 0) return MeshFormat::kAuto;
  // Binary STL first: its 80-byte header may start with "solid" like an ascii file.
  if (is_binary_stl_size(data, size)) return MeshFormat::kStl;
  // Binary glTF, FBX (binary or ascii) and XML formats such as COLLADA announce themselves; Assimp
  // reads them (or the load says it is not built in).
  for (const char* magic : {"glTF", "Kaydara FBX Binary", "; FBX", "<?xml", "<COLLADA"})
    if (size >= std::strlen(magic) && std::memcmp(data, magic, std::strlen(magic)) == 0) return MeshFormat::kAssimp;
  const char* begin = reinterpret_cast<const char*>(data);
  const char* end = begin + size;
  if (size >= 3 && std::memcmp(begin, "\xEF\xBB\xBF", 3) == 0) begin += 3;
  // Looking at the first meaningful line is enough; cap the scan so sniffing stays cheap.
  LineReader lines(begin, end);
  std::string_view line;
  while (lines.next(line) && lines.line_number() <= 1000) {
    if (lines.line_number() == 1 && line == "ply") return MeshFormat::kPly;
    std::string_view token;
    if (!io_detail::next_token(line, token) || token[0] == '#') continue;
    if (is_off_keyword(token, nullptr)) return MeshFormat::kOff;
    if (io_detail::iequals(token, "solid")) return MeshFormat::kStl;
    if (is_obj_keyword(token)) return MeshFormat::kObj;
    return MeshFormat::kAuto;
  }
  return MeshFormat::kAuto;
}

TriangleSoup read_mesh(const uint8_t* data, size_t size, MeshFormat format, const LoadLimits& limits) {
  if (size == 0) fail(ErrorCode::kEmptyMesh, "empty input");
  if (data == nullptr) fail(ErrorCode::kInvalidArgument, "read_mesh: null data with non-zero size");
  if (format == MeshFormat::kAuto) {
    format = sniff_format(data, size);
    if (format == MeshFormat::kAuto) fail(ErrorCode::kUnknownFormat, "cannot tell the mesh format from the content");
  }
  switch (format) {
    case MeshFormat::kObj:
      return read_obj(data, size, limits);
    case MeshFormat::kOff:
      return read_off(data, size, limits);
    case MeshFormat::kPly:
      return read_ply(data, size, limits);
    case MeshFormat::kStl:
      return read_stl(data, size, limits);
    case MeshFormat::kAssimp:
      return read_assimp(data, size, "", limits);
    case MeshFormat::kAuto:
      break;
  }
  fail(ErrorCode::kInvalidArgument, "read_mesh: unknown format value " + std::to_string(static_cast<int32_t>(format)));
}

TriangleSoup read_mesh_file(const std::string& path, MeshFormat format, const LoadLimits& limits) {
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (!file) fail(ErrorCode::kIo, "cannot open '" + path + "': " + std::strerror(errno));
  // fopen succeeds on a directory; reading it would fail later with a less clear message.
  struct stat info;
  if (fstat(fileno(file.get()), &info) != 0)
    fail(ErrorCode::kIo, "cannot read '" + path + "': " + std::strerror(errno));
  if (S_ISDIR(info.st_mode)) fail(ErrorCode::kIo, "cannot read '" + path + "': " + std::strerror(EISDIR));
  // The file is held whole while it is parsed, so its size comes out of the budget first.
  const uint64_t budget = limits.max_memory_bytes;
  const auto over_budget = [&](uint64_t bytes) {
    fail(ErrorCode::kLimitExceeded, path + ": the file has " + (S_ISREG(info.st_mode) ? "" : "more than ") +
                                        std::to_string(bytes) +
                                        " bytes, over max_memory_bytes = " + std::to_string(budget));
  };
  if (budget != 0 && S_ISREG(info.st_mode) && static_cast<uint64_t>(info.st_size) > budget)
    over_budget(static_cast<uint64_t>(info.st_size));
  // Assimp reads the file itself (a glTF's buffers and textures may be other files beside it).
  if ((format == MeshFormat::kAuto ? format_from_path(path) : format) == MeshFormat::kAssimp)
    return read_assimp_file(path, limits);
  std::string bytes;
  try {
    if (S_ISREG(info.st_mode) && info.st_size > 0) bytes.reserve(static_cast<size_t>(info.st_size));
    char chunk[1 << 16];
    for (;;) {
      const size_t got = std::fread(chunk, 1, sizeof chunk, file.get());
      bytes.append(chunk, got);
      if (budget != 0 && bytes.size() > budget) over_budget(budget);  // a pipe or a growing file
      if (got < sizeof chunk) break;
    }
  } catch (const std::bad_alloc&) {
    fail(ErrorCode::kOutOfMemory, "cannot hold '" + path + "' in memory");
  }
  if (std::ferror(file.get())) fail(ErrorCode::kIo, "cannot read '" + path + "': " + std::strerror(errno));
  if (format == MeshFormat::kAuto) format = format_from_path(path);
  LoadLimits rest = limits;
  if (budget != 0) rest.max_memory_bytes = std::max<uint64_t>(1, budget - bytes.size());
  try {
    return read_mesh(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), format, rest);
  } catch (const Error& e) {
    fail(e.code(), path + ": " + e.what());
  }
}

std::string write_mesh(const TriangleSoup& soup, MeshFormat format, bool binary) {
  switch (format) {
    case MeshFormat::kPly:
      return write_ply(soup, binary);
    case MeshFormat::kStl:
      return write_stl(soup, binary);
    case MeshFormat::kOff:
    case MeshFormat::kObj:
      if (binary)
        fail(ErrorCode::kInvalidArgument, std::string(format_name(format)) + " writer has no binary encoding");
      return format == MeshFormat::kOff ? write_off(soup) : write_obj(soup);
    case MeshFormat::kAssimp:
      fail(ErrorCode::kInvalidArgument, "meshes are read through Assimp, not written: save as OBJ, OFF, PLY or STL");
    case MeshFormat::kAuto:
      break;
  }
  fail(ErrorCode::kInvalidArgument,
       "write_mesh needs a concrete format, got " + std::to_string(static_cast<int32_t>(format)));
}

void write_mesh_file(const std::string& path, const TriangleSoup& soup, MeshFormat format, bool binary) {
  if (format == MeshFormat::kAuto) {
    format = format_from_path(path);
    if (format == MeshFormat::kAuto) fail(ErrorCode::kUnknownFormat, "cannot tell the mesh format of '" + path + "'");
  }
  const std::string bytes = write_mesh(soup, format, binary);
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "wb"));
  if (!file) fail(ErrorCode::kIo, "cannot create '" + path + "': " + std::strerror(errno));
  if (std::fwrite(bytes.data(), 1, bytes.size(), file.get()) != bytes.size())
    fail(ErrorCode::kIo, "cannot write '" + path + "': " + std::strerror(errno));
  std::FILE* raw = file.release();
  if (std::fclose(raw) != 0) fail(ErrorCode::kIo, "cannot write '" + path + "': " + std::strerror(errno));
}

}  // namespace topomatch
