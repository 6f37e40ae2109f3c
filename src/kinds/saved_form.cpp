#include "kinds/saved_form.h"

#include "core/checksum.h"
#include "core/error.h"

#include <cmath>

namespace topomatch {
namespace {

constexpr char kMagic[4] = {'T', 'M', 'S', 'G'};
constexpr uint16_t kByteOrderMark = 0x0102;

}  // namespace

uint16_t quantize_unit(double x) {
  if (!(x > 0)) return 0;  // also NaN
  if (x >= 1) return 65535;
  return static_cast<uint16_t>(std::lround(x * 65535.0));
}

double dequantize_unit(uint16_t q) {
  return q / 65535.0;
}

// GCC 12's SLP vectoriser dropped two of the three double->float->double round trips of a
// position when this was inlined into the loop (caught by the round-trip test at -O2/-O3; fine
// with -fno-tree-slp-vectorize and with clang), so the rounding stays out of line.
[[gnu::noinline]] double to_float_precision(double x) {
  return static_cast<double>(static_cast<float>(x));
}

void write_signature_header(ByteWriter& w, SignatureKind kind, const SavedHeader& header) {
  w.bytes(kMagic, 4);
  w.u16(header.version);
  w.u16(kByteOrderMark);
  w.u32(static_cast<uint32_t>(kind));
  w.u32(header.bands);
  w.u32(header.count);
  w.u32(0);
}

uint32_t read_signature_header(ByteReader& r, uint16_t max_version, SavedHeader* header) {
  r.need(24);
  for (int i = 0; i < 4; ++i)
    if (r.u8() != static_cast<uint8_t>(kMagic[i])) fail(ErrorCode::kMalformed, "not a topomatch signature (bad magic)");
  header->version = r.u16();
  if (header->version == 0 || header->version > max_version)
    fail(ErrorCode::kVersionMismatch, "signature format version " + std::to_string(header->version) +
                                          " is not supported (this library reads 1.." + std::to_string(max_version) +
                                          ")");
  if (r.u16() != kByteOrderMark) fail(ErrorCode::kVersionMismatch, "signature byte order is not little-endian");
  const uint32_t kind = r.u32();
  header->bands = r.u32();
  header->count = r.u32();
  if (r.u32() != 0) fail(ErrorCode::kMalformed, "signature byte 20: unknown flags");
  return kind;
}

std::string finish_signature(ByteWriter& w) {
  const uint32_t crc = crc32c(reinterpret_cast<const uint8_t*>(w.buffer().data()), w.size());
  w.u32(crc);
  return std::move(w.buffer());
}

uint32_t peek_u32(const uint8_t* data, size_t offset) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(data[offset + i]) << (8 * i);
  return v;
}

void check_signature_body(const ByteReader& r, const uint8_t* data, uint64_t payload) {
  const uint64_t body = payload + 4;
  r.need(body);
  if (r.remaining() != body)
    fail(ErrorCode::kMalformed, "signature has " + std::to_string(r.remaining() - body) + " trailing bytes");
  const size_t crc_offset = framed_signature_size(static_cast<size_t>(payload)) - 4;
  if (crc32c(data, crc_offset) != peek_u32(data, crc_offset))
    fail(ErrorCode::kCorruptData, "signature checksum mismatch");
}

}  // namespace topomatch
