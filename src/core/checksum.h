// CRC-32C (Castagnoli): the checksum of every saved file and buffer. Uses the SSE4.2 crc32
// instruction when the CPU has it (chosen at run time, so the build stays generic), else a
// slicing-by-8 table; both give the same value.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace topomatch {
namespace checksum_detail {

inline const std::array<std::array<uint32_t, 256>, 8>& tables() {
  static const std::array<std::array<uint32_t, 256>, 8> t = [] {
    std::array<std::array<uint32_t, 256>, 8> x{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? (c >> 1) ^ 0x82F63B78u : c >> 1;
      x[0][i] = c;
    }
    for (uint32_t i = 0; i < 256; ++i)
      for (int s = 1; s < 8; ++s) x[s][i] = (x[s - 1][i] >> 8) ^ x[0][x[s - 1][i] & 0xffu];
    return x;
  }();
  return t;
}

inline uint32_t software(const uint8_t* p, size_t n, uint32_t crc) {
  const auto& t = tables();
  while (n >= 8) {
    const uint32_t lo = crc ^ (static_cast<uint32_t>(p[0]) | static_cast<uint32_t>(p[1]) << 8 |
                               static_cast<uint32_t>(p[2]) << 16 | static_cast<uint32_t>(p[3]) << 24);
    crc = t[7][lo & 0xff] ^ t[6][(lo >> 8) & 0xff] ^ t[5][(lo >> 16) & 0xff] ^ t[4][lo >> 24] ^ t[3][p[4]] ^
          t[2][p[5]] ^ t[1][p[6]] ^ t[0][p[7]];
    p += 8;
    n -= 8;
  }
  while (n--) crc = t[0][(crc ^ *p++) & 0xffu] ^ (crc >> 8);
  return crc;
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
__attribute__((target("sse4.2"))) inline uint32_t hardware(const uint8_t* p, size_t n, uint32_t crc) {
  uint64_t c = crc;
  while (n >= 8) {
    uint64_t v;
    std::memcpy(&v, p, 8);
    c = __builtin_ia32_crc32di(c, v);
    p += 8;
    n -= 8;
  }
  uint32_t c32 = static_cast<uint32_t>(c);
  while (n--) c32 = __builtin_ia32_crc32qi(c32, *p++);
  return c32;
}
inline bool has_hardware() {
  static const bool yes = __builtin_cpu_supports("sse4.2");
  return yes;
}
#else
inline uint32_t hardware(const uint8_t* p, size_t n, uint32_t crc) {
  return software(p, n, crc);
}
inline bool has_hardware() {
  return false;
}
#endif

}  // namespace checksum_detail

inline uint32_t crc32c(const uint8_t* data, size_t size, uint32_t crc = 0) {
  crc = ~crc;
  crc = checksum_detail::has_hardware() ? checksum_detail::hardware(data, size, crc)
                                        : checksum_detail::software(data, size, crc);
  return ~crc;
}

}  // namespace topomatch
