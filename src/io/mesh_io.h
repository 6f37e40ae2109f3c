// Entry points for reading and writing meshes: format from the file name or the content, then
// one reader per format (off_format, ply_format, stl_format, obj_format). Every reader returns a
// TriangleSoup with range-checked indices and finite positions; nothing is welded or repaired here.
// Errors are Error exceptions whose message names the line (text) or byte offset (binary).
#pragma once

#include "io/triangle_soup.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace topomatch {

// The numbers are those of the public header; never renumber.
// kAssimp: any format Assimp reads (assimp_format.h), when the library is built with it.
enum class MeshFormat : int32_t { kAuto = 0, kObj = 1, kOff = 2, kPly = 3, kStl = 4, kAssimp = 5 };

struct LoadLimits {
  uint64_t max_vertices = 1ull << 27;
  uint64_t max_faces = 1ull << 28;  // triangles after fan triangulation; also bounds declared face counts
  // Bytes a load may hold: a file's bytes, then the soup and the repaired mesh made from it,
  // estimated from the vertex and face counts (kLoadBytesPerVertex / kLoadBytesPerFace) before
  // anything is allocated. 0: no budget beyond the counts.
  uint64_t max_memory_bytes = 0;
};

// Peak bytes per vertex and per triangle of reading and repairing a mesh (soup, reader's own
// buffers, half-edge mesh and repair's temporaries): measured 160 per vertex-and-face on the
// costliest path, OBJ through tinyobjloader, 151 for OFF and PLY, with a 25% margin
// (tests/test_limits.cpp, load_memory_estimate_covers_the_measured_peak).
constexpr uint64_t kLoadBytesPerVertex = 200;
constexpr uint64_t kLoadBytesPerFace = 200;

// By extension, case-insensitive; kAuto if unknown.
MeshFormat format_from_path(const std::string& path);

// By content; kAuto if it cannot tell.
MeshFormat sniff_format(const uint8_t* data, size_t size);

// kAuto sniffs the content; kUnknownFormat if that fails. Empty input is kEmptyMesh.
TriangleSoup read_mesh(const uint8_t* data, size_t size, MeshFormat format, const LoadLimits& limits = {});

// kAuto: extension, then sniffing. An unreadable file is kIo with the path and strerror; parse
// errors keep their code and get the path in front of the message.
TriangleSoup read_mesh_file(const std::string& path, MeshFormat format, const LoadLimits& limits = {});

// OFF and OBJ are ascii only (binary=true is kInvalidArgument); PLY ascii or binary little
// endian; STL ascii or binary. Indices out of range are kInvalidArgument, NaN/Inf kNonFinite.
std::string write_mesh(const TriangleSoup& soup, MeshFormat format, bool binary = false);

// kAuto takes the format from the extension.
void write_mesh_file(const std::string& path, const TriangleSoup& soup, MeshFormat format, bool binary = false);

// Helpers shared by the format readers and writers; not part of the library's interface.
namespace io_detail {

// Splits text into lines ended by "\n", "\r\n" or a lone "\r" (tinyobjloader splits the same
// way, so OBJ line numbers agree). Never reads outside [begin, end).
class LineReader {
 public:
  LineReader(const char* begin, const char* end) : pos_(begin), begin_(begin), end_(end) {}
  bool next(std::string_view& line);                                    // false at the end of the input
  size_t line_number() const { return line_; }                          // 1-based number of the line last returned
  size_t offset() const { return static_cast<size_t>(pos_ - begin_); }  // of the next line
  size_t remaining() const { return static_cast<size_t>(end_ - pos_); }

 private:
  const char* pos_;
  const char* begin_;
  const char* end_;
  size_t line_ = 0;
};

// Pops the next token separated by blanks (space, tab, \f, \v); false if none is left.
bool next_token(std::string_view& line, std::string_view& token);
// Drops everything from the first '#'.
std::string_view strip_comment(std::string_view line);
bool is_blank(std::string_view line);
bool iequals(std::string_view a, std::string_view b);
// A token from a possibly binary file, quoted for a message: at most 32 printable characters.
std::string quoted(std::string_view token);

enum class NumberStatus { kOk, kBad, kNonFinite };
// The whole token must be a number; "nan", "inf" and overflow give kNonFinite.
NumberStatus parse_double(std::string_view token, double& value);
// The whole token must be an integer (optional sign); overflow is kBad.
bool parse_int64(std::string_view token, int64_t& value);
bool parse_uint64(std::string_view token, uint64_t& value);

// Vertex limit including what fits in a uint32 index and in the memory budget.
uint64_t vertex_limit(const LoadLimits& limits);
// Triangle limit including what fits in the memory budget.
uint64_t face_limit(const LoadLimits& limits);
// Estimated bytes of loading and repairing a mesh of that size.
uint64_t load_memory_estimate(uint64_t vertices, uint64_t faces);
// Throws kLimitExceeded with `where` in front of the message: a count above its limit, or the
// estimate of both above max_memory_bytes.
void check_limits(uint64_t vertices, uint64_t faces, const LoadLimits& limits, const std::string& where);

// Appends polygon corners [0, n), n >= 3, as the fan (0, i, i+1); corners are already
// range-checked. Returns false, adding nothing, when the triangles would pass face_limit(limits).
bool add_polygon(TriangleSoup& soup, const uint32_t* corners, size_t n, const LoadLimits& limits);
[[noreturn]] void fail_triangle_limit(const LoadLimits& limits, const std::string& where);

// Writers' shared checks: indices in range (kInvalidArgument), positions finite (kNonFinite).
void check_writable(const TriangleSoup& soup, const char* format_name);
// Shortest representation that reads back to the same double.
void append_double(std::string& out, double value);
void append_uint(std::string& out, uint64_t value);
// The ascii body shared by the OFF, PLY and OBJ writers: one "<prefix>x y z" line per vertex and
// one "<prefix>a b c" line per triangle, indices offset by index_base (1 for OBJ).
void append_vertex_lines(std::string& out, const TriangleSoup& soup, const char* prefix);
void append_face_lines(std::string& out, const TriangleSoup& soup, const char* prefix, uint64_t index_base);

}  // namespace io_detail
}  // namespace topomatch
