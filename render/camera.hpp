#pragma once
// Cameras for the 3D views: look-at view matrices, perspective / orthographic projections, the
// named presets (iso, top, front, side, plane) and automatic framing of an axis-aligned box.
// World units are mm in the robot's base frame (3D: base tangent +z; planar: the X-Y plane).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/status.hpp"

namespace softik::render {

// Axis-aligned box (mm); empty until extended.
struct Bounds {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e300);
  bool empty() const { return lo.x() > hi.x(); }
  void extend(const Eigen::Vector3d& p) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
  Eigen::Vector3d center() const { return 0.5 * (lo + hi); }
  double radius() const { return 0.5 * (hi - lo).norm(); }
};

struct Camera {
  Eigen::Vector3d eye = {300, -300, 300};  // mm
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  bool orthographic = false;
  double fov_y_deg = 35.0;     // perspective
  double ortho_half_h = 100;   // orthographic: half the visible height (mm)
  double near_mm = 1.0, far_mm = 10000.0;
  int width = 640, height = 480;  // viewport size in pixels

  // World -> eye (right-handed, camera looks along -z of the eye frame).
  Eigen::Matrix4d view() const;
  // Eye -> clip (OpenGL conventions, depth -1..1).
  Eigen::Matrix4d projection() const;
  Eigen::Matrix4d view_projection() const { return projection() * view(); }
  // World point -> viewport pixel (x right, y down, origin at the viewport's top-left corner,
  // pixel centres at +0.5) and NDC depth in z. Points behind the camera get z > 1.
  Eigen::Vector3d project(const Eigen::Vector3d& world) const;
  // Pixels per mm at the target distance (for sizing labels and ticks).
  double pixels_per_mm() const;
};

// The preset names accepted by scenes and the CLI.
const std::vector<std::string>& camera_preset_names();  // iso, top, front, side, plane

// A preset aimed at `box` so that all of it is visible in a width x height viewport with a
// small margin. `planar` robots default to the orthographic X-Y view for "plane" and "top".
// InvalidInput for an unknown name (the message lists the presets).
Result<Camera> make_camera(const std::string& preset, const Bounds& box, int width, int height);

}  // namespace softik::render
