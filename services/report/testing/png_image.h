// Test helper: reading PNG files back — a structural check of the signature and IHDR chunk, and
// decoding to 8-bit RGBA through libpng for pixel checks (is a screenshot blank?).
//
// Thread safety: pure functions (reads files).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace btrl::report::testing {

struct PngHeader {
  uint32_t width = 0, height = 0;
  int bit_depth = 0, color_type = 0;
};

// "" if `bytes` starts with the PNG signature and a well-formed IHDR chunk (length 13, its
// CRC-32 correct, non-zero size), else what is wrong. Fills *header when given.
std::string CheckPngStructure(const std::string& bytes, PngHeader* header = nullptr);

struct RgbaImage {
  int width = 0, height = 0;
  std::vector<uint8_t> pixels;  // width * height * 4, row-major
  const uint8_t* At(int x, int y) const { return &pixels[(static_cast<size_t>(y) * width + x) * 4]; }
};

// Decodes a PNG file; returns false (and says why in *error) when it does not decode.
bool ReadPng(const std::string& path, RgbaImage* image, std::string* error);

// In the rectangle [x, x + w) x [y, y + h) (clipped to the image): the fraction of pixels that
// differ from white by more than `tolerance` in any channel, and the number of distinct colours.
struct InkStats {
  double ink_fraction = 0;
  int distinct_colors = 0;
  int pixels = 0;
};
InkStats Ink(const RgbaImage& image, int x, int y, int w, int h, int tolerance = 24);

}  // namespace btrl::report::testing
