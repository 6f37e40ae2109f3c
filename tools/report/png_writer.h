// PNG files (ISO/IEC 15948) of 8-bit pixels, in memory, and their base64 data: URI for a
// self-contained HTML page.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "report/deflate.h"

namespace topomatch {

struct PngOptions {
  bool filter = true;      // per row, the filter (PNG's 0-4) with the least sum of absolute bytes; false: 0 only
  DeflateOptions deflate;  // deflate.compress = false writes stored blocks
};

// PNG's CRC-32 (ISO 3309: polynomial 0x04C11DB7, reflected, complemented; not the CRC-32C of
// saved data), continuing from crc (0 for a new one).
uint32_t png_crc32(const uint8_t* data, size_t size, uint32_t crc = 0);

// A PNG of width x height pixels of channels bytes each (1 grey, 2 grey + alpha, 3 RGB, 4 RGBA),
// rows from the top: signature, IHDR, one IDAT, IEND. Throws Error(kInvalidArgument) for a null
// pixels, a zero or too large side (above 2^24) or another channel count.
std::vector<uint8_t> encode_png(const uint8_t* pixels, uint32_t width, uint32_t height, uint32_t channels,
                                const PngOptions& options = {});

// RFC 4648 base64 with padding.
std::string base64_encode(const uint8_t* data, size_t size);

// "data:image/png;base64,..." for an <img src>.
std::string png_data_uri(const std::vector<uint8_t>& png);

}  // namespace topomatch
