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
Status write_png(const std::filesystem::path& file, const std::uint8_t* rgba, int width,
                 int height);
inline Status write_png(const std::filesystem::path& file, const Image& image) {
  return write_png(file, image.rgba.data(), image.width, image.height);
}

// The largest image read_png() decodes: 7680 x 4320 (8K UHD), 33.2 Mpixel, 133 MB as RGBA
// (docs/limits.md). Larger images are refused from their header, before decoding.
inline constexpr std::int64_t kMaxImagePixels = std::int64_t{7680} * 4320;

// Reads a PNG (any bit depth / colour type, converted to 8-bit RGBA). InvalidInput when the file
// is missing, not a regular file, over media::kMaxPngFileBytes (256 MiB), not a PNG, over
// kMaxImagePixels or corrupt, naming the file and the reason.
Result<Image> read_png(const std::filesystem::path& file);
// The same from bytes in memory; `name` is used in messages.
Result<Image> decode_png(const std::uint8_t* data, std::size_t size, const std::string& name);

}  // namespace softik::media
