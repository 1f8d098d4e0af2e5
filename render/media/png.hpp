#pragma once
// PNG files: writing through stb_image_write with zlib's deflate (level 1) and a fixed filter
// (measured ~3x faster than stb's own deflate at 720p, and smaller), reading through stb_image
// (the only stb implementation in the binary).
#include <cstdint>
#include <filesystem>
#include <vector>

#include "core/status.hpp"
#include "render/media/image.hpp"

namespace softik::media {

// Encodes RGBA pixels (width x height, stride 4 * width) as PNG bytes in memory. Thread-safe.
std::vector<std::uint8_t> encode_png(const std::uint8_t* rgba, int width, int height);

// Writes a PNG file atomically (media::write_file_atomic). Runtime error when the file cannot be
// written. Thread-safe.
Status write_png(const std::filesystem::path& file, const std::uint8_t* rgba, int width, int height);
inline Status write_png(const std::filesystem::path& file, const Image& image) {
  return write_png(file, image.rgba.data(), image.width, image.height);
}

// Reads a PNG (any bit depth / colour type, converted to 8-bit RGBA). InvalidInput when the file
// is missing, unreadable or not a PNG, naming the file and the decoder's reason.
Result<Image> read_png(const std::filesystem::path& file);

}  // namespace softik::media
