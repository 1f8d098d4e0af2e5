#pragma once
// An 8-bit RGBA image: rows top to bottom, tightly packed (stride = 4 * width).
#include <cstdint>
#include <vector>

namespace softik::media {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  // size 4 * width * height
  bool empty() const { return width == 0 || height == 0; }
};

}  // namespace softik::media
