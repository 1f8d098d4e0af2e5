#pragma once
// Pictures of a sampled workspace (softik workspace), drawn in software, without a GL context:
// the point cloud coloured by a per-point value with the robot at rest inside it (shaded tubes,
// depth-tested against the points), and 2D slices (cells coloured by a value, the boundary
// contour, axes in mm). Text in DejaVu Sans (assets/DejaVuSans.ttf) through stb_truetype.
// Positions in mm; images 8-bit RGBA (media::Image). Deterministic: the same input gives
// the same pixels.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/workspace_grid.hpp"
#include "render/media/image.hpp"

namespace softik::render {

// Viridis (perceptually uniform, colour-blind safe) at t in [0, 1] (clamped), as 0..1 RGB.
Eigen::Vector3f viridis(float t);

struct CloudImageInput {
  std::string title, subtitle;
  bool planar = false;                  // X-Y plane seen from above; else an iso view
  std::vector<Eigen::Vector3d> points;  // mm
  std::vector<double> values;           // one per point, coloured over [0, value_max]
  double value_max = 1.0;
  std::string value_label;                          // colour bar caption, e.g. "manipulability"
  std::vector<std::vector<Eigen::Vector3d>> robot;  // link nodes per segment (posture at rest)
};
media::Image render_cloud_image(const CloudImageInput& in, int width, int height);

struct SliceImageInput {
  std::string title;
  std::string x_label, y_label;                        // "x (mm)", "z (mm)"
  const core::OccupancyGrid* grid = nullptr;           // cells coloured by best_manipulability
  std::vector<std::vector<Eigen::Vector2d>> contours;  // boundary, drawn dark
  double value_max = 1.0;
  std::string value_label;
  std::vector<std::vector<Eigen::Vector2d>>
      robot;                             // the rest posture in the slice's plane (per segment)
  std::vector<Eigen::Vector2d> markers;  // e.g. trajectory targets (red dots)
};
media::Image render_slice_image(const SliceImageInput& in, int width, int height);

}  // namespace softik::render
