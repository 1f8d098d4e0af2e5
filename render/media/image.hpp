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

// The image made `factor` times smaller in each direction: every output pixel is the mean of a
// factor x factor block (a box filter; rows and columns past the last whole block are dropped).
// factor >= 1; an image smaller than one block gives an empty image.
Image shrink(const Image& image, int factor);

}  // namespace softik::media
