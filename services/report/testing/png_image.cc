#include "services/report/testing/png_image.h"

#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <set>

namespace btrl::report::testing {
namespace {

uint32_t BigEndian32(const std::string& b, size_t at) {
  return (static_cast<uint32_t>(static_cast<uint8_t>(b[at])) << 24) |
         (static_cast<uint32_t>(static_cast<uint8_t>(b[at + 1])) << 16) |
         (static_cast<uint32_t>(static_cast<uint8_t>(b[at + 2])) << 8) |
         static_cast<uint32_t>(static_cast<uint8_t>(b[at + 3]));
}

}  // namespace

std::string CheckPngStructure(const std::string& bytes, PngHeader* header) {
  static const char kSignature[8] = {'\x89', 'P', 'N', 'G', '\r', '\n', '\x1a', '\n'};
  if (bytes.size() < 8 + 25) return "shorter than a signature and an IHDR chunk";
  if (std::memcmp(bytes.data(), kSignature, 8) != 0) return "no PNG signature";
  if (BigEndian32(bytes, 8) != 13) return "first chunk length is not 13";
  if (bytes.compare(12, 4, "IHDR") != 0) return "first chunk is not IHDR";
  const uint32_t crc = static_cast<uint32_t>(
      crc32(0, reinterpret_cast<const Bytef*>(bytes.data() + 12), 17));
  if (crc != BigEndian32(bytes, 29)) return "IHDR CRC mismatch";
  PngHeader h{BigEndian32(bytes, 16), BigEndian32(bytes, 20), static_cast<uint8_t>(bytes[24]),
              static_cast<uint8_t>(bytes[25])};
  if (h.width == 0 || h.height == 0) return "zero image size";
  if (header) *header = h;
  return "";
}

bool ReadPng(const std::string& path, RgbaImage* image, std::string* error) {
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str())) {
    *error = png.message;
    return false;
  }
  png.format = PNG_FORMAT_RGBA;
  image->width = static_cast<int>(png.width);
  image->height = static_cast<int>(png.height);
  image->pixels.assign(PNG_IMAGE_SIZE(png), 0);
  if (!png_image_finish_read(&png, nullptr, image->pixels.data(), 0, nullptr)) {
    *error = png.message;
    png_image_free(&png);
    return false;
  }
  return true;
}

InkStats Ink(const RgbaImage& img, int x, int y, int w, int h, int tolerance) {
  InkStats s;
  const int x0 = std::max(0, x), y0 = std::max(0, y);
  const int x1 = std::min(img.width, x + w), y1 = std::min(img.height, y + h);
  std::set<uint32_t> colors;
  int ink = 0;
  for (int yy = y0; yy < y1; ++yy) {
    for (int xx = x0; xx < x1; ++xx) {
      const uint8_t* p = img.At(xx, yy);
      ++s.pixels;
      if (255 - p[0] > tolerance || 255 - p[1] > tolerance || 255 - p[2] > tolerance) ++ink;
      if (colors.size() < 100000) colors.insert((uint32_t{p[0]} << 16) | (uint32_t{p[1]} << 8) | p[2]);
    }
  }
  s.ink_fraction = s.pixels ? static_cast<double>(ink) / s.pixels : 0;
  s.distinct_colors = static_cast<int>(colors.size());
  return s;
}

}  // namespace btrl::report::testing
