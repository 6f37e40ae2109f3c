// What every kind's saved form shares (kinds/signature_io.h gives the layout): the 24-byte header,
// the trailing CRC-32C, and the roundings a kind applies when a signature is made so that a loaded
// signature equals the computed one exactly. For the kinds' own files; not used outside kinds/.
#pragma once

#include "core/byte_io.h"
#include "signature/signature.h"

#include <cstddef>
#include <cstdint>
#include <string>

namespace topomatch {

// The header fields a kind's payload gives meaning to: the format version and the two counts at
// bytes 12 and 16 (their meaning is per kind; signature_io.h).
struct SavedHeader {
  uint16_t version = 1;
  uint32_t bands = 0;
  uint32_t count = 0;
};

// A value in [0, 1] as a multiple of 1/65535 (NaN and values <= 0 as 0, >= 1 as 65535), and back.
uint16_t quantize_unit(double x);
double dequantize_unit(uint16_t q);
// x rounded to the nearest float, as a double.
double to_float_precision(double x);

// Writes the 24-byte header (magic, version, byte-order mark, kind, bands, count, zero flags).
void write_signature_header(ByteWriter& w, SignatureKind kind, const SavedHeader& header);
// Reads the 24-byte header: kMalformed for a bad magic or non-zero flags, kVersionMismatch for a
// format version outside [1, max_version] or another byte order; the kind is returned as read.
uint32_t read_signature_header(ByteReader& r, uint16_t max_version, SavedHeader* header);
// Appends the CRC-32C of everything written and returns the bytes.
std::string finish_signature(ByteWriter& w);
// Header + payload + CRC bytes.
constexpr size_t framed_signature_size(size_t payload) {
  return 24 + payload + 4;
}
// Checks that exactly payload bytes and the CRC follow the header (kTruncated, kMalformed for
// trailing bytes) and that the CRC matches (kCorruptData); r is at byte 24 of data.
void check_signature_body(const ByteReader& r, const uint8_t* data, uint64_t payload);
// The little-endian u32 at data[offset] (r.need must have covered it).
uint32_t peek_u32(const uint8_t* data, size_t offset);

}  // namespace topomatch
