#include "io/stl_format.h"

#include "core/error.h"

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

namespace topomatch {
namespace {

using io_detail::NumberStatus;

constexpr size_t kHeaderSize = 84;  // 80-byte comment and the uint32 facet count
constexpr size_t kFacetSize = 50;   // normal, three corners (float32 x 12) and a uint16 attribute

uint32_t load_u32_le(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 | static_cast<uint32_t>(p[2]) << 16 |
         static_cast<uint32_t>(p[3]) << 24;
}

float load_f32_le(const uint8_t* p) {
  const uint32_t bits = load_u32_le(p);
  float value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

void put_u32_le(std::string& out, uint32_t v) {
  const char bytes[4] = {static_cast<char>(v & 0xff), static_cast<char>((v >> 8) & 0xff),
                         static_cast<char>((v >> 16) & 0xff), static_cast<char>((v >> 24) & 0xff)};
  out.append(bytes, 4);
}

void put_f32_le(std::string& out, double v) {
  const float f = static_cast<float>(v);
  uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  put_u32_le(out, bits);
}

bool starts_with_solid(const uint8_t* data, size_t size) {
  size_t i = 0;
  while (i < size && (data[i] == ' ' || data[i] == '\t' || data[i] == '\r' || data[i] == '\n')) ++i;
  if (size - i < 5) return false;
  std::string_view word(reinterpret_cast<const char*>(data + i), 5);
  if (!io_detail::iequals(word, "solid")) return false;
  return size - i == 5 || data[i + 5] == ' ' || data[i + 5] == '\t' || data[i + 5] == '\r' || data[i + 5] == '\n';
}

TriangleSoup read_binary(const uint8_t* data, size_t size, const LoadLimits& limits) {
  if (size < kHeaderSize)
    fail(ErrorCode::kTruncated, "STL byte " + std::to_string(size) + ": binary STL needs an 84-byte header");
  const uint64_t n = load_u32_le(data + 80);
  if (n > (size - kHeaderSize) / kFacetSize)
    fail(ErrorCode::kTruncated, "STL byte 80: declares " + std::to_string(n) + " facets (" +
                                    std::to_string(kHeaderSize + n * kFacetSize) + " bytes) but the input has " +
                                    std::to_string(size) + " bytes");
  io_detail::check_limits(3 * n, n, limits, "STL byte 80");
  if (n == 0) fail(ErrorCode::kEmptyMesh, "STL byte 80: no facets");
  TriangleSoup soup;
  soup.positions.resize(3 * n);
  soup.triangles.resize(n);
  for (uint64_t f = 0; f < n; ++f) {
    const size_t facet = kHeaderSize + f * kFacetSize;
    for (size_t c = 0; c < 3; ++c) {
      for (size_t k = 0; k < 3; ++k) {
        const size_t at = facet + 12 + 12 * c + 4 * k;
        const double v = load_f32_le(data + at);
        if (!std::isfinite(v))
          fail(ErrorCode::kNonFinite,
               "STL byte " + std::to_string(at) + ": facet " + std::to_string(f) + " has a non-finite coordinate");
        soup.positions[3 * f + c][k] = v;
      }
    }
    const uint32_t base = static_cast<uint32_t>(3 * f);
    soup.triangles[f] = {base, base + 1, base + 2};
  }
  return soup;
}

TriangleSoup read_ascii(const uint8_t* data, size_t size, const LoadLimits& limits) {
  const char* text = reinterpret_cast<const char*>(data);
  io_detail::LineReader lines(text, text + size);
  enum class State { kTop, kSolid, kFacet, kLoop, kEndFacet };
  State state = State::kTop;
  TriangleSoup soup;
  std::vector<uint32_t> corners;
  std::string_view line, token;
  auto at = [&] { return "STL line " + std::to_string(lines.line_number()); };
  auto expect = [&](const char* what) {
    fail(ErrorCode::kMalformed, at() + ": expected " + what + ", found " + io_detail::quoted(token));
  };
  const uint64_t max_vertices = io_detail::vertex_limit(limits);
  while (lines.next(line)) {
    if (!io_detail::next_token(line, token)) continue;
    switch (state) {
      case State::kTop:
        if (!io_detail::iequals(token, "solid")) expect("'solid'");
        state = State::kSolid;
        break;
      case State::kSolid:
        if (io_detail::iequals(token, "endsolid")) {
          state = State::kTop;
        } else if (io_detail::iequals(token, "facet")) {
          state = State::kFacet;  // the stored normal is not used
        } else {
          expect("'facet' or 'endsolid'");
        }
        break;
      case State::kFacet:
        if (!io_detail::iequals(token, "outer") || !io_detail::next_token(line, token) ||
            !io_detail::iequals(token, "loop"))
          expect("'outer loop'");
        corners.clear();
        state = State::kLoop;
        break;
      case State::kLoop:
        if (io_detail::iequals(token, "endloop")) {
          if (corners.size() < 3)
            fail(ErrorCode::kMalformed, at() + ": facet with " + std::to_string(corners.size()) + " corners (needs 3)");
          if (!io_detail::add_polygon(soup, corners.data(), corners.size(), limits))
            io_detail::fail_triangle_limit(limits, at());
          // Nothing declares the counts, so the memory budget is weighed as the facets come.
          io_detail::check_limits(soup.positions.size(), soup.triangles.size(), limits, at());
          state = State::kEndFacet;
        } else if (io_detail::iequals(token, "vertex")) {
          std::array<double, 3> p{};
          for (size_t k = 0; k < 3; ++k) {
            if (!io_detail::next_token(line, token)) fail(ErrorCode::kMalformed, at() + ": expected 3 coordinates");
            const NumberStatus s = io_detail::parse_double(token, p[k]);
            if (s == NumberStatus::kBad)
              fail(ErrorCode::kMalformed, at() + ": " + io_detail::quoted(token) + " is not a number");
            if (s == NumberStatus::kNonFinite)
              fail(ErrorCode::kNonFinite, at() + ": coordinate " + io_detail::quoted(token) + " is not finite");
          }
          if (soup.positions.size() >= max_vertices)
            fail(ErrorCode::kLimitExceeded, at() + ": more than " + std::to_string(max_vertices) + " vertices");
          corners.push_back(static_cast<uint32_t>(soup.positions.size()));
          soup.positions.push_back(p);
        } else {
          expect("'vertex' or 'endloop'");
        }
        break;
      case State::kEndFacet:
        if (!io_detail::iequals(token, "endfacet")) expect("'endfacet'");
        state = State::kSolid;
        break;
    }
  }
  // A missing final "endsolid" is common and harmless; stopping inside a facet is not.
  if (state != State::kTop && state != State::kSolid) fail(ErrorCode::kTruncated, at() + ": input ends inside a facet");
  if (soup.triangles.empty()) fail(ErrorCode::kEmptyMesh, "STL: no facets");
  return soup;
}

std::array<double, 3> unit_normal(const std::array<double, 3>& a, const std::array<double, 3>& b,
                                  const std::array<double, 3>& c) {
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  std::array<double, 3> n = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (length > 0 && std::isfinite(length))
    for (double& x : n) x /= length;
  else
    n = {0.0, 0.0, 0.0};
  return n;
}

}  // namespace

bool is_binary_stl_size(const uint8_t* data, size_t size) {
  if (data == nullptr || size < kHeaderSize) return false;
  return kHeaderSize + static_cast<uint64_t>(load_u32_le(data + 80)) * kFacetSize == size;
}

TriangleSoup read_stl(const uint8_t* data, size_t size, const LoadLimits& limits) {
  if (size == 0) fail(ErrorCode::kEmptyMesh, "STL: empty input");
  // Binary headers may start with "solid" too; ascii STL never holds a NUL byte while the facet
  // count and float data of a binary file nearly always do.
  const bool has_nul = std::memchr(data, 0, size < 4096 ? size : 4096) != nullptr;
  if (!is_binary_stl_size(data, size) && starts_with_solid(data, size) && !has_nul)
    return read_ascii(data, size, limits);
  return read_binary(data, size, limits);
}

std::string write_stl(const TriangleSoup& soup, bool binary) {
  io_detail::check_writable(soup, "STL");
  std::string out;
  if (binary) {
    if (soup.triangles.size() > 0xffffffffull) fail(ErrorCode::kInvalidArgument, "STL writer: too many facets");
    for (const auto& p : soup.positions)
      for (double x : p)
        if (std::fabs(x) > std::numeric_limits<float>::max())
          fail(ErrorCode::kInvalidArgument, "STL writer: coordinate " + std::to_string(x) + " does not fit in float32");
    out.reserve(kHeaderSize + soup.triangles.size() * kFacetSize);
    // The header must not start with "solid", or readers would take the file for ascii.
    std::string header = "binary STL written by topomatch";
    header.resize(80, '\0');
    out += header;
    put_u32_le(out, static_cast<uint32_t>(soup.triangles.size()));
    for (const auto& t : soup.triangles) {
      const auto& a = soup.positions[t[0]];
      const auto& b = soup.positions[t[1]];
      const auto& c = soup.positions[t[2]];
      for (double x : unit_normal(a, b, c)) put_f32_le(out, x);
      for (const auto* p : {&a, &b, &c})
        for (double x : *p) put_f32_le(out, x);
      out.append(2, '\0');
    }
    return out;
  }
  out.reserve(40 + soup.triangles.size() * 260);
  out += "solid topomatch\n";
  for (const auto& t : soup.triangles) {
    const auto& a = soup.positions[t[0]];
    const auto& b = soup.positions[t[1]];
    const auto& c = soup.positions[t[2]];
    const std::array<double, 3> n = unit_normal(a, b, c);
    out += "facet normal ";
    for (int k = 0; k < 3; ++k) {
      io_detail::append_double(out, n[k]);
      out += k < 2 ? ' ' : '\n';
    }
    out += " outer loop\n";
    for (const auto* p : {&a, &b, &c}) {
      out += "  vertex ";
      for (int k = 0; k < 3; ++k) {
        io_detail::append_double(out, (*p)[k]);
        out += k < 2 ? ' ' : '\n';
      }
    }
    out += " endloop\nendfacet\n";
  }
  out += "endsolid topomatch\n";
  return out;
}

}  // namespace topomatch
