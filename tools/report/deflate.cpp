#include "report/deflate.h"

#include <algorithm>
#include <string>

#include "core/error.h"

namespace topomatch {
namespace {

constexpr uint32_t kWindow = 32768;  // the largest distance DEFLATE codes
constexpr uint32_t kMinMatch = 3;
constexpr uint32_t kMaxMatch = 258;
constexpr uint32_t kHashBits = 15;

// RFC 1951 Sec. 3.2.5: length codes 257..285 and distance codes 0..29, their bases and extra bits.
constexpr uint16_t kLengthBase[29] = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                      31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
constexpr uint8_t kLengthExtra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                      2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
constexpr uint16_t kDistBase[30] = {1,    2,    3,    4,    5,    7,    9,    13,    17,    25,
                                    33,   49,   65,   97,   129,  193,  257,  385,   513,   769,
                                    1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
constexpr uint8_t kDistExtra[30] = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                    6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};

// DEFLATE packs bits from the least significant end of each byte; Huffman codes go most
// significant bit first, so they are reversed before they are put.
class BitWriter {
 public:
  explicit BitWriter(std::vector<uint8_t>& out) : out_(out) {}
  void put(uint32_t bits, int count) {
    acc_ |= uint64_t{bits} << used_;
    used_ += count;
    while (used_ >= 8) {
      out_.push_back(static_cast<uint8_t>(acc_));
      acc_ >>= 8;
      used_ -= 8;
    }
  }
  void put_code(uint32_t code, int length) {
    uint32_t r = 0;
    for (int i = 0; i < length; ++i) r |= ((code >> i) & 1u) << (length - 1 - i);
    put(r, length);
  }
  void align() {
    if (used_ > 0) put(0, 8 - used_);
  }

 private:
  std::vector<uint8_t>& out_;
  uint64_t acc_ = 0;
  int used_ = 0;
};

// The fixed literal/length code (RFC 1951 Sec. 3.2.6).
void put_literal_length(BitWriter& w, uint32_t symbol) {
  if (symbol < 144) {
    w.put_code(0x30 + symbol, 8);
  } else if (symbol < 256) {
    w.put_code(0x190 + symbol - 144, 9);
  } else if (symbol < 280) {
    w.put_code(symbol - 256, 7);
  } else {
    w.put_code(0xc0 + symbol - 280, 8);
  }
}

void put_match(BitWriter& w, uint32_t length, uint32_t distance) {
  int l = 28;
  while (kLengthBase[l] > length) --l;
  put_literal_length(w, 257 + l);
  if (kLengthExtra[l]) w.put(length - kLengthBase[l], kLengthExtra[l]);
  int d = 29;
  while (kDistBase[d] > distance) --d;
  w.put_code(d, 5);  // the fixed distance code: 5 bits, the code itself
  if (kDistExtra[d]) w.put(distance - kDistBase[d], kDistExtra[d]);
}

uint32_t hash3(const uint8_t* p) {
  const uint32_t v = uint32_t{p[0]} | uint32_t{p[1]} << 8 | uint32_t{p[2]} << 16;
  return (v * 2654435761u) >> (32 - kHashBits);
}

void deflate_fixed(const uint8_t* data, size_t size, uint32_t max_chain, BitWriter& w) {
  w.put(1, 1);  // BFINAL: the only block
  w.put(1, 2);  // BTYPE 01: fixed Huffman codes
  std::vector<int64_t> head(size_t{1} << kHashBits, -1);
  std::vector<int64_t> prev(kWindow, -1);
  const auto insert = [&](size_t at) {
    if (at + kMinMatch > size) return;
    const uint32_t h = hash3(data + at);
    prev[at % kWindow] = head[h];
    head[h] = static_cast<int64_t>(at);
  };
  size_t pos = 0;
  while (pos < size) {
    uint32_t best_len = 0, best_dist = 0;
    if (pos + kMinMatch <= size) {
      const uint32_t limit = static_cast<uint32_t>(std::min<size_t>(kMaxMatch, size - pos));
      int64_t cand = head[hash3(data + pos)];
      for (uint32_t chain = 0; cand >= 0 && chain < max_chain; ++chain) {
        const size_t dist = pos - static_cast<size_t>(cand);
        if (dist > kWindow) break;
        const uint8_t* a = data + cand;
        const uint8_t* b = data + pos;
        if (a[best_len] == b[best_len] || best_len == 0) {
          uint32_t len = 0;
          while (len < limit && a[len] == b[len]) ++len;
          if (len > best_len) {
            best_len = len;
            best_dist = static_cast<uint32_t>(dist);
            if (len == limit) break;
          }
        }
        const int64_t next = prev[static_cast<size_t>(cand) % kWindow];
        if (next >= cand) break;  // the slot was reused by a newer position: the chain ends here
        cand = next;
      }
    }
    if (best_len >= kMinMatch) {
      put_match(w, best_len, best_dist);
      for (uint32_t k = 0; k < best_len; ++k) insert(pos + k);
      pos += best_len;
    } else {
      put_literal_length(w, data[pos]);
      insert(pos);
      ++pos;
    }
  }
  put_literal_length(w, 256);  // end of block
  w.align();
}

void deflate_stored(const uint8_t* data, size_t size, BitWriter& w) {
  size_t pos = 0;
  do {
    const size_t n = std::min<size_t>(65535, size - pos);
    const bool last = pos + n == size;
    w.put(last ? 1 : 0, 1);
    w.put(0, 2);  // BTYPE 00: stored
    w.align();
    w.put(static_cast<uint32_t>(n & 0xff), 8);
    w.put(static_cast<uint32_t>(n >> 8), 8);
    w.put(static_cast<uint32_t>(~n & 0xff), 8);
    w.put(static_cast<uint32_t>((~n >> 8) & 0xff), 8);
    for (size_t k = 0; k < n; ++k) w.put(data[pos + k], 8);
    pos += n;
  } while (pos < size);
}

}  // namespace

uint32_t adler32(const uint8_t* data, size_t size, uint32_t adler) {
  constexpr uint32_t kMod = 65521;
  uint32_t a = adler & 0xffff, b = adler >> 16;
  while (size > 0) {
    const size_t n = std::min<size_t>(size, 5552);  // the most bytes before b can overflow 32 bits
    for (size_t i = 0; i < n; ++i) {
      a += data[i];
      b += a;
    }
    a %= kMod;
    b %= kMod;
    data += n;
    size -= n;
  }
  return b << 16 | a;
}

std::vector<uint8_t> zlib_compress(const uint8_t* data, size_t size, const DeflateOptions& options) {
  if (size > 0 && !data)
    fail(ErrorCode::kInvalidArgument, "zlib_compress: data is null with size " + std::to_string(size));
  if (options.max_chain < 1 || options.max_chain > 4096)
    fail(ErrorCode::kInvalidArgument, "zlib_compress: max_chain must be in [1, 4096]");
  // CMF 0x78: deflate with a 32 KiB window; FLG makes CMF * 256 + FLG a multiple of 31 (0x9c:
  // "default", 0x01: "fastest", for stored data).
  std::vector<uint8_t> out = {0x78, 0x9c};
  const size_t stored_size = 2 + size + (size / 65535 + 1) * 5;
  if (options.compress) {
    BitWriter w(out);
    deflate_fixed(data, size, options.max_chain, w);
  }
  if (!options.compress || out.size() > stored_size) {  // incompressible data: stored blocks are smaller
    out = {0x78, 0x01};
    out.reserve(stored_size + 4);
    BitWriter w(out);
    deflate_stored(data, size, w);
  }
  const uint32_t a = adler32(data, size);
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<uint8_t>(a >> shift));  // big-endian
  return out;
}

}  // namespace topomatch
