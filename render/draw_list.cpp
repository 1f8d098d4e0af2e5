// Palette of the abstract draw list.
#include "render/draw_list.hpp"

namespace softik::render {

Color segment_color(int segment) {
  // Tableau-10: distinct, print-friendly, colour-blind tolerable in the first few entries.
  static const Color palette[] = {
      Color::rgb(31, 119, 180), Color::rgb(255, 127, 14), Color::rgb(44, 160, 44),
      Color::rgb(214, 39, 40),  Color::rgb(148, 103, 189), Color::rgb(140, 86, 75),
      Color::rgb(227, 119, 194), Color::rgb(127, 127, 127), Color::rgb(188, 189, 34),
      Color::rgb(23, 190, 207)};
  const int n = static_cast<int>(sizeof(palette) / sizeof(palette[0]));
  return palette[((segment % n) + n) % n];
}

}  // namespace softik::render
