#pragma once
// The abstract frame: what to draw, with no OpenGL (MuJoCo's mjv_ scene). Built from robot state
// by render/animation.hpp, rasterised by render/frame_renderer.hpp in one GL pass. Positions in
// mm (world = robot base frame); sizes of lines and text in pixels; every text already placed by
// the layout pass (render/text_layout.hpp) in frame pixels, origin top-left.
#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "render/camera.hpp"
#include "render/figure.hpp"
#include "render/palette.hpp"
#include "render/text_layout.hpp"

namespace softik::render {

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

// A shaded box (mm): its centre, axes (columns, unit) and half edge lengths along them.
struct Box {
  Eigen::Vector3f center;
  Eigen::Matrix3f axes = Eigen::Matrix3f::Identity();
  Eigen::Vector3f half_size = Eigen::Vector3f::Ones();
  Color color;
};

// A polyline of constant pixel width, one ribbon with mitred joins; dashed when dash_px > 0.
struct Polyline {
  std::vector<Eigen::Vector3f> points;
  Color color;
  float width_px = 2;
  float dash_px = 0;
};

// A ring drawn over the view's geometry (not depth tested): the current target, outlined so it
// shows on any colour.
struct Marker {
  Eigen::Vector3f center;
  float radius_px = 6;
  Color ring, halo;
};

// Everything one 3D view shows.
struct SceneDrawList {
  std::vector<Cylinder> cylinders;
  std::vector<Sphere> spheres;
  std::vector<Box> boxes;  // obstacles ([[obstacles]] boxes and planes' slabs)
  std::vector<Polyline> lines;
  std::vector<Marker> markers;
};

// A 3D view in a rectangle of the frame (pixels, origin top-left).
struct View {
  int x = 0, y = 0, width = 0, height = 0;
  Camera camera;  // its width/height equal the view's
  SceneDrawList scene;
};

// A figure (render/figure.hpp) placed in the frame, shared between frames (the panel).
struct PlacedFigure {
  std::shared_ptr<const Figure> figure;
  float x = 0, y = 0;
  float scale = 1;  // figure pixels to frame pixels
};

struct FrameDrawList {
  int width = 0, height = 0;
  Color background = Color::rgb(250, 250, 248);
  bool transparent = false;  // clear to transparent (PNG stills); the colour stays the video's
  std::vector<View> views;
  std::vector<PlacedFigure> figures;  // frames: the plot panel; still plots: the plot
  double cursor_s = NAN;              // a cursor at this time on every time axis of figures[0]
  Color cursor = Color::rgb(34, 34, 34, 0.7f);
  std::vector<FigLine> overlay;  // 2D lines in frame pixels over the views (legend swatches)
  std::vector<TextItem> texts;   // title, time, captions, axis and tick labels, view legends
};

}  // namespace softik::render
