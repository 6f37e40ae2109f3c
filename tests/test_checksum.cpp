#include "core/checksum.h"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

namespace topomatch {
namespace {

TEST(Checksum, crc32c_matches_the_standard_check_value) {
  const std::string s = "123456789";  // the CRC catalogue's check input for CRC-32C
  EXPECT_EQ(crc32c(reinterpret_cast<const uint8_t*>(s.data()), s.size()), 0xE3069283u);
  EXPECT_EQ(crc32c(nullptr, 0), 0u);
}

TEST(Checksum, hardware_and_table_paths_agree_and_chain) {
  std::mt19937_64 rng(4);
  for (size_t n : {1, 7, 8, 9, 63, 64, 1000, 4097}) {
    std::vector<uint8_t> b(n);
    for (auto& x : b) x = static_cast<uint8_t>(rng());
    const uint32_t sw = ~checksum_detail::software(b.data(), n, ~0u);
    EXPECT_EQ(crc32c(b.data(), n), sw) << n;
    const size_t half = n / 2;
    EXPECT_EQ(crc32c(b.data() + half, n - half, crc32c(b.data(), half)), sw) << n;
  }
}

}  // namespace
}  // namespace topomatch
