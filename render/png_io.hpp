#pragma once
// PNG files: writing through stb_image_write with zlib's deflate (level 1) and a fixed filter
// (measured ~3x faster than stb's own deflate at 720p, and smaller), reading through stb_image.
// Pixels are 8-bit RGBA, rows top to bottom, tightly packed (stride = 4 * width).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/status.hpp"

namespace softik::render {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // size 4 * width * height
  bool empty() const { return width == 0 || height == 0; }
};

// Encodes RGBA pixels as PNG bytes (in memory). Thread-safe.
std::vector<std::uint8_t> encode_png(const std::uint8_t* rgba, int width, int height);

// Writes a PNG file (via a temporary sibling and rename: never a half file). Runtime error when
// the file cannot be written. Thread-safe.
Status write_png(const std::filesystem::path& file, const std::uint8_t* rgba, int width, int height);
inline Status write_png(const std::filesystem::path& file, const Image& image) {
  return write_png(file, image.rgba.data(), image.width, image.height);
}

// Reads a PNG (any bit depth / colour type, converted to 8-bit RGBA). InvalidInput when the file
// is missing, unreadable or not a PNG, naming the file and the decoder's reason.
Result<Image> read_png(const std::filesystem::path& file);

}  // namespace softik::render
