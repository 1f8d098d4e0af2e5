// The palette is colour-blind safe: every pair of the colours a frame shows together (four
// segments, the IK, tracked and desired paths) stays apart by at least 15 CIELAB units (ΔE*76) for
// normal vision and under simulated protanopia, deuteranopia and tritanopia (Machado, Oliveira &
// Fernandes 2009, severity 1, applied in linear sRGB). Tableau-10 with a grey and black paths,
// the palette before, falls to ΔE 4.6 (orange and green under protanopia).
#include "render/palette.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace softik::render {
namespace {

using Mat = std::array<std::array<double, 3>, 3>;

const Mat kNormal = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
const Mat kProtan = {{{0.152286, 1.052583, -0.204868},
                      {0.114503, 0.786281, 0.099216},
                      {-0.003882, -0.048116, 1.051998}}};
const Mat kDeutan = {{{0.367322, 0.860646, -0.227968},
                      {0.280085, 0.672501, 0.047413},
                      {-0.011820, 0.042940, 0.968881}}};
const Mat kTritan = {{{1.255528, -0.076749, -0.178779},
                      {-0.078411, 0.930809, 0.147602},
                      {0.004733, 0.691367, 0.303900}}};

double to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

// CIELAB (D65) of a colour seen through `m`.
std::array<double, 3> lab(const Color& c, const Mat& m) {
  const double l[3] = {to_linear(c.r), to_linear(c.g), to_linear(c.b)};
  double s[3];
  for (int i = 0; i < 3; ++i)
    s[i] = std::clamp(m[i][0] * l[0] + m[i][1] * l[1] + m[i][2] * l[2], 0.0, 1.0);
  const double X = 0.4124 * s[0] + 0.3576 * s[1] + 0.1805 * s[2],
               Y = 0.2126 * s[0] + 0.7152 * s[1] + 0.0722 * s[2],
               Z = 0.0193 * s[0] + 0.1192 * s[1] + 0.9505 * s[2];
  auto f = [](double t) {
    return t > std::pow(6.0 / 29, 3) ? std::cbrt(t) : t / (3 * std::pow(6.0 / 29, 2)) + 4.0 / 29;
  };
  return {116 * f(Y) - 16, 500 * (f(X / 0.95047) - f(Y)), 200 * (f(Y) - f(Z / 1.08883))};
}

double min_delta_e(const std::vector<Color>& colors, const Mat& m) {
  double worst = 1e9;
  for (std::size_t i = 0; i < colors.size(); ++i)
    for (std::size_t j = i + 1; j < colors.size(); ++j) {
      const auto a = lab(colors[i], m), b = lab(colors[j], m);
      worst = std::min(worst, std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]));
    }
  return worst;
}

TEST(Palette, SegmentsAndPathRolesStayApartUnderColourBlindness) {
  for (const std::string& name : theme_names()) {
    const Theme& th = *find_theme(name);
    const std::vector<Color> shown = {
        segment_color(0),  segment_color(1),       segment_color(2),      segment_color(3),
        th.role(Role::Ik), th.role(Role::Tracked), th.role(Role::Desired)};
    for (const auto& [vision, m] : {std::pair{"normal", kNormal},
                                    {"protanopia", kProtan},
                                    {"deuteranopia", kDeutan},
                                    {"tritanopia", kTritan}})
      EXPECT_GE(min_delta_e(shown, m), 15.0) << name << " theme, " << vision;
  }
}

TEST(Palette, TheOldTableauPaletteFailsTheSameTest) {
  const std::vector<Color> old = {Color::rgb(31, 119, 180),  Color::rgb(255, 127, 14),
                                  Color::rgb(44, 160, 44),   Color::rgb(214, 39, 40),
                                  Color::rgb(150, 150, 150), Color::rgb(20, 20, 20)};
  EXPECT_LT(min_delta_e(old, kProtan), 15.0);
}

TEST(Palette, HexRoundTripsAndThemesAreFound) {
  Color c;
  ASSERT_TRUE(parse_hex("#0072B2", c));
  EXPECT_EQ(hex(c), "#0072b2");
  EXPECT_FALSE(parse_hex("#0072B", c));
  EXPECT_FALSE(parse_hex("0072B2x", c));
  EXPECT_EQ(hex(segment_color(0)), "#0072b2");
  EXPECT_EQ(hex(segment_color(5)), hex(segment_color(0)));
  EXPECT_TRUE(find_theme("paper"));
  EXPECT_FALSE(find_theme("sepia"));
  EXPECT_EQ(theme_or_light("sepia").name, "light");
  // Paper: white, black ink, heavier lines.
  EXPECT_EQ(hex(find_theme("paper")->background), "#ffffff");
  EXPECT_GT(find_theme("paper")->line_scale, 1.0f);
}

}  // namespace
}  // namespace softik::render
