// Box-filter shrinking of RGBA images (thumbnails).
#include "render/media/image.hpp"

#include <algorithm>

#include "core/status.hpp"

namespace softik::media {

Image shrink(const Image& in, int factor) {
  SOFTIK_CHECK(factor >= 1, "shrink factor must be at least 1");
  SOFTIK_CHECK_SIZE(in.rgba.size(), 4 * static_cast<std::size_t>(in.width) * in.height);
  Image out;
  out.width = in.width / factor;
  out.height = in.height / factor;
  if (out.empty()) return {};
  out.rgba.resize(4 * static_cast<std::size_t>(out.width) * out.height);
  const std::uint32_t n = static_cast<std::uint32_t>(factor) * static_cast<std::uint32_t>(factor);
  std::vector<std::uint32_t> sum(4 * static_cast<std::size_t>(out.width));
  for (int oy = 0; oy < out.height; ++oy) {
    std::fill(sum.begin(), sum.end(), 0u);
    for (int y = oy * factor; y < (oy + 1) * factor; ++y) {
      const std::uint8_t* row = in.rgba.data() + 4 * static_cast<std::size_t>(y) * in.width;
      for (int ox = 0; ox < out.width; ++ox)
        for (int x = ox * factor; x < (ox + 1) * factor; ++x)
          for (int c = 0; c < 4; ++c) sum[4 * ox + c] += row[4 * x + c];
    }
    std::uint8_t* dst = out.rgba.data() + 4 * static_cast<std::size_t>(oy) * out.width;
    for (std::size_t i = 0; i < sum.size(); ++i)
      dst[i] = static_cast<std::uint8_t>((sum[i] + n / 2) / n);  // rounded mean
  }
  return out;
}

}  // namespace softik::media
