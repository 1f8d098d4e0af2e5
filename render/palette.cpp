// The palette and the themes.
#include "render/palette.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace softik::render {

namespace {

// Okabe & Ito (2008), the eight colours of "Color Universal Design".
const Color kBlue = Color::rgb(0, 114, 178), kOrange = Color::rgb(230, 159, 0),
            kGreen = Color::rgb(0, 158, 115), kSky = Color::rgb(86, 180, 233),
            kYellow = Color::rgb(240, 228, 66), kVermillion = Color::rgb(213, 94, 0),
            kPurple = Color::rgb(204, 121, 167);

Theme make_light() {
  Theme t;
  t.name = "light";
  t.background = Color::rgb(250, 250, 248);
  t.ink = Color::rgb(34, 34, 34);
  t.muted = Color::rgb(90, 90, 90);
  t.grid = Color::rgb(204, 204, 200);
  t.plot_grid = Color::rgb(226, 226, 223);
  t.plot_frame = Color::rgb(150, 150, 150);
  t.shadow = Color::rgb(218, 218, 214);
  t.desired = Color::rgb(190, 190, 190);
  return t;
}

Theme make_dark() {
  Theme t;
  t.name = "dark";
  t.background = Color::rgb(28, 31, 36);
  t.ink = Color::rgb(236, 236, 236);
  t.muted = Color::rgb(170, 176, 184);
  t.grid = Color::rgb(62, 67, 74);
  t.plot_grid = Color::rgb(50, 55, 62);
  t.plot_frame = Color::rgb(110, 116, 124);
  t.shadow = Color::rgb(18, 20, 24);
  t.desired = Color::rgb(92, 92, 92);
  return t;
}

Theme make_paper() {
  Theme t;
  t.name = "paper";
  t.background = Color::rgb(255, 255, 255);
  t.ink = Color::rgb(0, 0, 0);
  t.muted = Color::rgb(40, 40, 40);
  t.grid = Color::rgb(200, 200, 200);
  t.plot_grid = Color::rgb(222, 222, 222);
  t.plot_frame = Color::rgb(0, 0, 0);
  t.shadow = Color::rgb(222, 222, 222);
  t.desired = Color::rgb(190, 190, 190);
  t.line_scale = 1.5f;
  return t;
}

const std::vector<Theme>& themes() {
  static const std::vector<Theme> all = {make_light(), make_dark(), make_paper()};
  return all;
}

}  // namespace

std::string hex(const Color& c) {
  auto b = [](float v) {
    return static_cast<int>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
  };
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", b(c.r), b(c.g), b(c.b));
  return buf;
}

bool parse_hex(std::string_view text, Color& c) {
  if (text.size() != 7 || text[0] != '#') return false;
  int v[3];
  for (int i = 0; i < 3; ++i) {
    int x = 0;
    for (int k = 0; k < 2; ++k) {
      const char ch = text[1 + 2 * i + k];
      const int d = ch >= '0' && ch <= '9'   ? ch - '0'
                    : ch >= 'a' && ch <= 'f' ? ch - 'a' + 10
                    : ch >= 'A' && ch <= 'F' ? ch - 'A' + 10
                                             : -1;
      if (d < 0) return false;
      x = 16 * x + d;
    }
    v[i] = x;
  }
  c = Color::rgb(v[0], v[1], v[2]);
  return true;
}

Color segment_color(int segment) {
  static const Color palette[] = {kBlue, kOrange, kGreen, kSky, kYellow};
  const int n = static_cast<int>(std::size(palette));
  return palette[((segment % n) + n) % n];
}

Color Theme::role(Role r) const {
  switch (r) {
    case Role::Desired:
      return desired;
    case Role::Ik:
      return kVermillion;
    case Role::Tracked:
      return kPurple;
    case Role::Target:
      return ink;
    case Role::Secondary:
      return ink;
  }
  return ink;
}

const std::vector<std::string>& theme_names() {
  static const std::vector<std::string> names = {"light", "dark", "paper"};
  return names;
}

const Theme* find_theme(std::string_view name) {
  for (const Theme& t : themes())
    if (t.name == name) return &t;
  return nullptr;
}

const Theme& theme_or_light(std::string_view name) {
  const Theme* t = find_theme(name);
  return t ? *t : themes().front();
}

}  // namespace softik::render
