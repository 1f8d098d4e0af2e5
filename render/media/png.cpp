#include "render/media/png.hpp"

#include <zlib.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>

#include "render/media/file_writer.hpp"
#include "render/media/input_file.hpp"

// stb_image_write with zlib as its deflate (STBIW_ZLIB_COMPRESS) ---------------------------------
namespace {
unsigned char* softik_zlib_compress(unsigned char* data, int data_len, int* out_len,
                                    int /*quality*/) {
  uLongf bound = compressBound(static_cast<uLong>(data_len));
  auto* out = static_cast<unsigned char*>(std::malloc(bound));
  if (!out) return nullptr;
  if (compress2(out, &bound, data, static_cast<uLong>(data_len), 1) != Z_OK) {
    std::free(out);
    return nullptr;
  }
  *out_len = static_cast<int>(bound);
  return out;
}
}  // namespace

#define STBIW_ZLIB_COMPRESS softik_zlib_compress
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb/stb_image_write.h>
#pragma GCC diagnostic pop

#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb/stb_image.h>
#pragma GCC diagnostic pop

namespace softik::media {
namespace {
// One fixed filter (1 = "sub") for every row: no per-row filter search. The globals are set once,
// before any thread writes, and never changed.
struct StbSetup {
  StbSetup() { stbi_write_force_png_filter = 1; }
} const kStbSetup;

void append_bytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(context);
  const auto* bytes = static_cast<const std::uint8_t*>(data);
  out->insert(out->end(), bytes, bytes + size);
}
}  // namespace

std::vector<std::uint8_t> encode_png(const std::uint8_t* rgba, int width, int height) {
  std::vector<std::uint8_t> out;
  out.reserve(static_cast<std::size_t>(width) * height);
  stbi_write_png_to_func(append_bytes, &out, width, height, 4, rgba, width * 4);
  return out;
}

Status write_png(const std::filesystem::path& file, const std::uint8_t* rgba, int width,
                 int height) {
  const std::vector<std::uint8_t> bytes = encode_png(rgba, width, height);
  if (bytes.empty()) return runtime_error(file.string() + ": PNG encoding failed");
  return write_file_atomic(file, bytes);
}

Result<Image> read_png(const std::filesystem::path& file) {
  Result<std::string> read = read_input_file(file, kMaxPngFileBytes, {"PNG file", "a PNG image"});
  if (!read.ok()) return read.error();
  const std::string& bytes = read.value();
  return decode_png(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(),
                    file.string());
}

Result<Image> decode_png(const std::uint8_t* data, std::size_t size, const std::string& name) {
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (size < 8 || std::memcmp(data, kSignature, 8) != 0)
    return invalid_input(name + ": not a PNG file");
  if (size > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    return invalid_input(name + ": PNG of " + std::to_string(size) + " bytes is too large");
  const auto* bytes = reinterpret_cast<const unsigned char*>(data);
  // The header first: refuse an oversized image before decoding (a 432 KB PNG can hold 4e8 pixels).
  int w = 0, h = 0, header_channels = 0;
  if (!stbi_info_from_memory(bytes, static_cast<int>(size), &w, &h, &header_channels))
    return invalid_input(name + ": corrupt PNG (" + stbi_failure_reason() + ")");
  const std::int64_t pixels_in_file = static_cast<std::int64_t>(w) * h;
  if (w <= 0 || h <= 0 || pixels_in_file > kMaxImagePixels)
    return invalid_input(name + ": PNG of " + std::to_string(w) + "x" + std::to_string(h) + " = " +
                         std::to_string(pixels_in_file) + " pixels, over the limit of " +
                         std::to_string(kMaxImagePixels) + " pixels (7680x4320, 8K UHD)");
  int channels = 0;
  unsigned char* pixels =
      stbi_load_from_memory(bytes, static_cast<int>(size), &w, &h, &channels, 4);
  if (!pixels) return invalid_input(name + ": corrupt PNG (" + stbi_failure_reason() + ")");
  Image image;
  image.width = w;
  image.height = h;
  image.rgba.assign(pixels, pixels + static_cast<std::size_t>(w) * h * 4);
  stbi_image_free(pixels);
  return image;
}

}  // namespace softik::media
