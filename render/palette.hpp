#pragma once
// The one palette of softik's pictures, shared by the 3D view, the plot panel, plots/*.png,
// plots/*.svg and the report's figures: one colour per segment and one per path role, all from
// Okabe & Ito's colour-blind-safe set (https://jfly.uni-koeln.de/color/), and three themes
// (`[render] theme`): light (the default, off-white), dark, paper (white, black ink, print
// weights).
#include <string>
#include <string_view>
#include <vector>

namespace softik::render {

struct Color {
  float r = 0, g = 0, b = 0, a = 1;  // 0..1, straight (not premultiplied) alpha
  Color with_alpha(float alpha) const { return {r, g, b, alpha}; }
  Color scaled(float k) const { return {r * k, g * k, b * k, a}; }
  // (1 - t) this + t other, alpha included.
  Color mixed(const Color& other, float t) const {
    return {r + (other.r - r) * t, g + (other.g - g) * t, b + (other.b - b) * t,
            a + (other.a - a) * t};
  }
  static Color rgb(int r, int g, int b, float a = 1.0f) {
    return {r / 255.0f, g / 255.0f, b / 255.0f, a};
  }
  bool operator==(const Color&) const = default;
};

// "#rrggbb" (alpha ignored), what SVG and CSS take.
std::string hex(const Color& c);
// Parses "#rrggbb"; false (c unchanged) for anything else.
bool parse_hex(std::string_view text, Color& c);

// The k-th segment's colour: blue, orange, bluish green, sky blue, yellow, then again (k >= 0).
Color segment_color(int segment);

// What a drawn path or marker stands for; the same colour wherever it appears.
enum class Role {
  Desired,    // the desired tip path (the trajectory)
  Ik,         // the IK's tip path and error
  Tracked,    // the simulated (closed-loop) tip path and error
  Target,     // the current target marker (a ring in ink over everything)
  Secondary,  // the secondary task: desired tip direction / angle
};

struct Theme {
  std::string name;         // light | dark | paper
  Color background;         // frame and plot background
  Color ink;                // text, axes, target ring
  Color muted;              // tick labels, captions
  Color grid;               // the 3D view's floor grid
  Color plot_grid;          // plot grid lines
  Color plot_frame;         // plot axes box
  Color shadow;             // ground shadow of the robot and paths (opaque, over the background)
  Color desired;            // Role::Desired on this background
  float line_scale = 1.0f;  // stroke widths (paper: print weights)
  // The colour of a role on this theme.
  Color role(Role r) const;
};

// The names accepted by `[render] theme`.
const std::vector<std::string>& theme_names();  // light, dark, paper
// The theme of that name; nullptr when there is none.
const Theme* find_theme(std::string_view name);
// find_theme, falling back to light.
const Theme& theme_or_light(std::string_view name);

}  // namespace softik::render
