// zlib streams (RFC 1950) of DEFLATE data (RFC 1951) from the project's own small encoder: LZ77
// over a 32 KiB window with hash chains, coded with the fixed Huffman codes (one block), or stored
// blocks. Enough for PNG thumbnails, whose flat backgrounds shrink a lot; not zlib's ratio.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace topomatch {

struct DeflateOptions {
  bool compress = true;     // false: stored (uncompressed) blocks only
  uint32_t max_chain = 32;  // earlier positions tried per match search, 1 to 4096 (more: smaller, slower)
};

// Adler-32 (RFC 1950 Sec. 8.2) of data, continuing from adler (1 for a new stream).
uint32_t adler32(const uint8_t* data, size_t size, uint32_t adler = 1);

// A complete zlib stream: the two-byte header, the DEFLATE blocks, the Adler-32 of data.
// Throws Error(kInvalidArgument) for a null data with a non-zero size or max_chain out of range.
std::vector<uint8_t> zlib_compress(const uint8_t* data, size_t size, const DeflateOptions& options = {});

}  // namespace topomatch
