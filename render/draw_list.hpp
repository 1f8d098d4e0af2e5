#pragma once
// The abstract frame: what to draw, with no OpenGL (MuJoCo's mjv_ scene). Built from robot state
// by render/animation.hpp, rasterised by render/frame_renderer.hpp in one GL pass.
// Positions in mm (world = robot base frame); sizes of lines and text in pixels.
#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "render/camera.hpp"

namespace softik::render {

struct Color {
  float r = 0, g = 0, b = 0, a = 1;  // 0..1, straight (not premultiplied) alpha
  Color with_alpha(float alpha) const { return {r, g, b, alpha}; }
  Color scaled(float k) const { return {r * k, g * k, b * k, a}; }
  static Color rgb(int r, int g, int b, float a = 1.0f) { return {r / 255.0f, g / 255.0f, b / 255.0f, a}; }
};

// The i-th segment's colour (a 10-colour categorical palette, repeating).
Color segment_color(int segment);

// A shaded cylinder from a to b (mm); capped with flat discs.
struct Cylinder {
  Eigen::Vector3f a, b;
  float radius = 1;
  Color color;
};

struct Sphere {
  Eigen::Vector3f center;
  float radius = 1;
  Color color;
};

// A polyline of constant pixel width; dashed when dash_px > 0 (dash and gap of that length).
struct Polyline {
  std::vector<Eigen::Vector3f> points;
  Color color;
  float width_px = 2;
  float dash_px = 0;
};

// Text anchored at a 3D point (centred on its projection, offset by pixels).
struct Label {
  Eigen::Vector3f anchor;
  std::string text;
  Color color;
  float dx_px = 0, dy_px = 0;
};

// Everything one 3D view shows.
struct SceneDrawList {
  std::vector<Cylinder> cylinders;
  std::vector<Sphere> spheres;
  std::vector<Polyline> lines;
  std::vector<Label> labels;
};

// A 3D view in a rectangle of the frame (pixels, origin top-left).
struct View {
  int x = 0, y = 0, width = 0, height = 0;
  Camera camera;  // its width/height equal the view's
  SceneDrawList scene;
  std::string caption;  // e.g. "iso", drawn in the view's corner
};

// One time series of a plot.
struct PlotSeries {
  std::string label;
  Color color;
  std::vector<float> t_s, value;
  bool dashed = false;
};

struct Plot {
  std::string title;  // "bending theta"
  std::string unit;   // "deg"
  std::vector<PlotSeries> series;
};

// A stack of plots sharing the time axis [t0_s, t1_s], with a cursor at cursor_s (NaN: none).
struct PlotPanel {
  int x = 0, y = 0, width = 0, height = 0;
  double t0_s = 0, t1_s = 1;
  double cursor_s = NAN;
  std::vector<Plot> plots;
};

struct FrameDrawList {
  int width = 0, height = 0;
  Color background = Color::rgb(250, 250, 248);
  std::vector<View> views;
  std::vector<PlotPanel> panels;  // zero or one in frames; one per still plot
  std::string title;              // top-left, large
  std::string subtitle;           // top-right (time)
};

}  // namespace softik::render
