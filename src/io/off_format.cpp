#include "io/off_format.h"

#include "core/error.h"

#include <cstring>
#include <vector>

namespace topomatch {
namespace {

using io_detail::LineReader;
using io_detail::NumberStatus;

std::string at(size_t line) {
  return "OFF line " + std::to_string(line);
}

// Next line that is not blank once the comment is stripped.
bool next_data_line(LineReader& lines, std::string_view& line) {
  while (lines.next(line)) {
    line = io_detail::strip_comment(line);
    if (!io_detail::is_blank(line)) return true;
  }
  return false;
}

}  // namespace

bool is_off_keyword(std::string_view t, bool* supported) {
  size_t i = 0;
  bool ok = true;
  if (t.substr(0, 2) == "ST") i = 2;
  if (i < t.size() && t[i] == 'C') ++i;
  if (i < t.size() && t[i] == 'N') ++i;
  for (char variant : {'4', 'n'}) {
    if (i < t.size() && t[i] == variant) {
      ++i;
      ok = false;
    }
  }
  if (t.substr(i) != "OFF") return false;
  if (supported != nullptr) *supported = ok;
  return true;
}

TriangleSoup read_off(const uint8_t* data, size_t size, const LoadLimits& limits) {
  const char* begin = reinterpret_cast<const char*>(data);
  const char* end = begin + size;
  if (size >= 3 && std::memcmp(begin, "\xEF\xBB\xBF", 3) == 0) begin += 3;
  LineReader lines(begin, end);
  std::string_view line, token;

  if (!next_data_line(lines, line)) fail(ErrorCode::kEmptyMesh, "OFF: the input holds no data");
  io_detail::next_token(line, token);
  bool supported = false;
  if (!is_off_keyword(token, &supported))
    fail(ErrorCode::kMalformed,
         at(lines.line_number()) + ": expected an OFF header, found " + io_detail::quoted(token));
  if (!supported)
    fail(ErrorCode::kMalformed, at(lines.line_number()) + ": header " + io_detail::quoted(token) +
                                    " (homogeneous or n-dimensional OFF) is not supported");
  // The counts follow on the header line or on the next data line.
  if (io_detail::is_blank(line) && !next_data_line(lines, line))
    fail(ErrorCode::kTruncated, at(lines.line_number()) + ": input ends before the vertex and face counts");
  const size_t count_line = lines.line_number();
  uint64_t nv = 0, nf = 0;
  std::string_view nv_token, nf_token;
  io_detail::next_token(line, nv_token);
  if (nv_token == "BINARY") fail(ErrorCode::kMalformed, at(count_line) + ": binary OFF is not supported");
  if (!io_detail::parse_uint64(nv_token, nv) || !io_detail::next_token(line, nf_token) ||
      !io_detail::parse_uint64(nf_token, nf))
    fail(ErrorCode::kMalformed, at(count_line) + ": expected vertex and face counts");

  // The shortest vertex line is "0 0 0\n" and the shortest face line "3 0 1 2\n"; a count the
  // remaining bytes cannot hold is rejected before anything is allocated.
  const size_t rest = lines.remaining();
  if (nv > rest / 6 || nf > rest / 8 || nv * 6 + nf * 8 > static_cast<uint64_t>(rest) + 1)
    fail(ErrorCode::kTruncated, at(count_line) + ": declares " + std::to_string(nv) + " vertices and " +
                                    std::to_string(nf) + " faces but only " + std::to_string(rest) + " bytes follow");
  io_detail::check_limits(nv, nf, limits, at(count_line));
  if (nf == 0) fail(ErrorCode::kEmptyMesh, at(count_line) + ": declares no faces");

  TriangleSoup soup;
  soup.positions.resize(nv);
  soup.triangles.reserve(nf);
  for (uint64_t i = 0; i < nv; ++i) {
    if (!next_data_line(lines, line))
      fail(ErrorCode::kTruncated, at(lines.line_number()) + ": input ends after " + std::to_string(i) + " of " +
                                      std::to_string(nv) + " vertices");
    for (int k = 0; k < 3; ++k) {
      if (!io_detail::next_token(line, token))
        fail(ErrorCode::kMalformed, at(lines.line_number()) + ": expected 3 coordinates");
      const NumberStatus s = io_detail::parse_double(token, soup.positions[i][k]);
      if (s == NumberStatus::kBad)
        fail(ErrorCode::kMalformed, at(lines.line_number()) + ": " + io_detail::quoted(token) + " is not a number");
      if (s == NumberStatus::kNonFinite)
        fail(ErrorCode::kNonFinite,
             at(lines.line_number()) + ": coordinate " + io_detail::quoted(token) + " is not finite");
    }
  }

  std::vector<uint32_t> corners;
  for (uint64_t f = 0; f < nf; ++f) {
    if (!next_data_line(lines, line))
      fail(ErrorCode::kTruncated, at(lines.line_number()) + ": input ends after " + std::to_string(f) + " of " +
                                      std::to_string(nf) + " faces");
    const size_t ln = lines.line_number();
    int64_t n = 0;
    io_detail::next_token(line, token);
    if (!io_detail::parse_int64(token, n))
      fail(ErrorCode::kMalformed, at(ln) + ": expected a corner count, found " + io_detail::quoted(token));
    if (n < 3) fail(ErrorCode::kMalformed, at(ln) + ": face with " + std::to_string(n) + " corners (needs 3)");
    // Each index takes at least two characters, which bounds n before the resize.
    if (static_cast<uint64_t>(n) > line.size() / 2)
      fail(ErrorCode::kMalformed, at(ln) + ": face declares " + std::to_string(n) + " corners but lists fewer");
    corners.resize(static_cast<size_t>(n));
    for (int64_t k = 0; k < n; ++k) {
      int64_t index = 0;
      if (!io_detail::next_token(line, token))
        fail(ErrorCode::kMalformed,
             at(ln) + ": face declares " + std::to_string(n) + " corners but lists " + std::to_string(k));
      if (!io_detail::parse_int64(token, index)) {
        const bool overflow = !token.empty() && token.find_first_not_of("+-0123456789") == std::string_view::npos;
        fail(overflow ? ErrorCode::kOutOfRange : ErrorCode::kMalformed,
             at(ln) + ": " + io_detail::quoted(token) + (overflow ? " is out of range" : " is not a vertex index"));
      }
      if (index < 0 || static_cast<uint64_t>(index) >= nv)
        fail(ErrorCode::kOutOfRange,
             at(ln) + ": vertex index " + std::to_string(index) + " is outside [0, " + std::to_string(nv) + ")");
      corners[static_cast<size_t>(k)] = static_cast<uint32_t>(index);
    }
    if (!io_detail::add_polygon(soup, corners.data(), corners.size(), limits))
      io_detail::fail_triangle_limit(limits, at(ln));
  }
  return soup;
}

std::string write_off(const TriangleSoup& soup) {
  io_detail::check_writable(soup, "OFF");
  std::string out;
  out.reserve(32 + soup.positions.size() * 40 + soup.triangles.size() * 24);
  out += "OFF\n";
  io_detail::append_uint(out, soup.positions.size());
  out += ' ';
  io_detail::append_uint(out, soup.triangles.size());
  out += " 0\n";
  io_detail::append_vertex_lines(out, soup, "");
  io_detail::append_face_lines(out, soup, "3 ", 0);
  return out;
}

}  // namespace topomatch
