#include "report/png_writer.h"

#include <array>
#include <cstdlib>
#include <string>

#include "core/error.h"

namespace topomatch {
namespace {

constexpr uint32_t kMaxSide = 1u << 24;

const std::array<uint32_t, 256>& crc_table() {
  static const std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t n = 0; n < 256; ++n) {
      uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xedb88320u ^ (c >> 1) : c >> 1;  // 0x04C11DB7 reflected
      t[n] = c;
    }
    return t;
  }();
  return table;
}

void put_u32(std::vector<uint8_t>& out, uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<uint8_t>(v >> shift));
}

void put_chunk(std::vector<uint8_t>& out, const char type[4], const std::vector<uint8_t>& data) {
  put_u32(out, static_cast<uint32_t>(data.size()));
  const size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  put_u32(out, png_crc32(out.data() + start, out.size() - start));  // over the type and the data
}

uint8_t paeth(uint8_t a, uint8_t b, uint8_t c) {
  const int p = int{a} + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}

// Row y filtered with filter type f into out (without the type byte); prior is the row above or null.
void filter_row(int f, const uint8_t* row, const uint8_t* prior, size_t n, size_t bpp, uint8_t* out) {
  for (size_t i = 0; i < n; ++i) {
    const uint8_t a = i >= bpp ? row[i - bpp] : 0, b = prior ? prior[i] : 0,
                  c = (i >= bpp && prior) ? prior[i - bpp] : 0;
    uint8_t pred = 0;
    switch (f) {
      case 1:
        pred = a;
        break;
      case 2:
        pred = b;
        break;
      case 3:
        pred = static_cast<uint8_t>((int{a} + b) / 2);
        break;
      case 4:
        pred = paeth(a, b, c);
        break;
      default:
        break;
    }
    out[i] = static_cast<uint8_t>(row[i] - pred);
  }
}

}  // namespace

uint32_t png_crc32(const uint8_t* data, size_t size, uint32_t crc) {
  const auto& t = crc_table();
  uint32_t c = ~crc;
  for (size_t i = 0; i < size; ++i) c = t[(c ^ data[i]) & 0xff] ^ (c >> 8);
  return ~c;
}

std::vector<uint8_t> encode_png(const uint8_t* pixels, uint32_t width, uint32_t height, uint32_t channels,
                                const PngOptions& options) {
  if (!pixels) fail(ErrorCode::kInvalidArgument, "encode_png: pixels is null");
  if (width < 1 || height < 1 || width > kMaxSide || height > kMaxSide)
    fail(ErrorCode::kInvalidArgument, "encode_png: width and height must be in [1, 2^24], not " +
                                          std::to_string(width) + " x " + std::to_string(height));
  if (channels < 1 || channels > 4)
    fail(ErrorCode::kInvalidArgument, "encode_png: channels must be 1 to 4, not " + std::to_string(channels));
  const size_t stride = size_t{width} * channels;
  if (stride + 1 > (size_t{1} << 40) / height) fail(ErrorCode::kLimitExceeded, "encode_png: the image is too large");

  // The filtered scanlines: a filter type byte, then the row.
  std::vector<uint8_t> raw(size_t{height} * (stride + 1));
  std::vector<uint8_t> trial(stride);
  for (uint32_t y = 0; y < height; ++y) {
    const uint8_t* row = pixels + size_t{y} * stride;
    const uint8_t* prior = y > 0 ? row - stride : nullptr;
    uint8_t* out = &raw[size_t{y} * (stride + 1)];
    int best = 0;
    if (options.filter) {
      // The heuristic of the PNG specification (Sec. 12.8): least sum of the bytes taken as signed.
      uint64_t best_cost = UINT64_MAX;
      for (int f = 0; f <= 4; ++f) {
        filter_row(f, row, prior, stride, channels, trial.data());
        uint64_t cost = 0;
        for (uint8_t v : trial) cost += v < 128 ? v : 256 - v;
        if (cost < best_cost) best_cost = cost, best = f;
      }
    }
    out[0] = static_cast<uint8_t>(best);
    filter_row(best, row, prior, stride, channels, out + 1);
  }

  static const uint8_t kColourType[5] = {0, 0, 4, 2, 6};  // grey, grey + alpha, RGB, RGBA
  std::vector<uint8_t> ihdr;
  put_u32(ihdr, width);
  put_u32(ihdr, height);
  ihdr.push_back(8);  // bit depth
  ihdr.push_back(kColourType[channels]);
  ihdr.push_back(0);  // compression: deflate
  ihdr.push_back(0);  // filter method 0 (the five filter types)
  ihdr.push_back(0);  // no interlace

  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  put_chunk(png, "IHDR", ihdr);
  put_chunk(png, "IDAT", zlib_compress(raw.data(), raw.size(), options.deflate));
  put_chunk(png, "IEND", {});
  return png;
}

std::string base64_encode(const uint8_t* data, size_t size) {
  static const char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 3 <= size; i += 3) {
    const uint32_t v = uint32_t{data[i]} << 16 | uint32_t{data[i + 1]} << 8 | data[i + 2];
    for (int k = 3; k >= 0; --k) out += kAlphabet[(v >> (6 * k)) & 63];
  }
  if (i < size) {
    const bool two = i + 1 < size;
    const uint32_t v = uint32_t{data[i]} << 16 | (two ? uint32_t{data[i + 1]} << 8 : 0);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += two ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string png_data_uri(const std::vector<uint8_t>& png) {
  return "data:image/png;base64," + base64_encode(png.data(), png.size());
}

}  // namespace topomatch
