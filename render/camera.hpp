#pragma once
// Cameras for the 3D views: look-at view matrices, perspective / orthographic projections, the
// named presets (iso, top, front, side, plane) and automatic framing of an axis-aligned box.
// World units are mm in the robot's base frame (3D: base tangent +z; planar: the X-Y plane).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "core/status.hpp"

namespace softik::render {

// Axis-aligned box (mm); empty until extended.
struct Bounds {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e300);
  bool empty() const { return lo.x() > hi.x(); }
  void extend(const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  Eigen::Vector3d center() const { return 0.5 * (lo + hi); }
  double radius() const { return 0.5 * (hi - lo).norm(); }
};

struct Camera {
  Eigen::Vector3d eye = {300, -300, 300};  // mm
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  bool orthographic = false;
  double fov_y_deg = 35.0;    // perspective
  double ortho_half_h = 100;  // orthographic: half the visible height (mm)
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

// Where a view looks from: the eye's direction from the target by azimuth (about +z, from +x
// towards +y) and elevation (above the x-y plane), the projection, and what frames it.
struct ViewSpec {
  double azimuth_deg = -51.34, elevation_deg = 27.97;  // iso: the eye towards (1, -1.25, 0.85)
  bool orthographic = false;
  double fov_deg = 35.0;                     // perspective: vertical field of view
  double zoom = 1.0;                         // > 1 magnifies
  std::optional<double> distance_mm;         // eye to target; unset: as close as the fit allows
  std::optional<Eigen::Vector3d> target_mm;  // unset: centred on the framed box
  // The unit vector from the target towards the eye.
  Eigen::Vector3d eye_direction() const;
};

// The preset's view: iso (perspective), front (from -y), side (from +x), top and plane (from +z, y
// up; all three orthographic). InvalidInput for an unknown name (the message lists the presets).
Result<ViewSpec> preset_view(const std::string& preset);

// Pixels kept free at a viewport's edges (room for tick labels).
struct Margins {
  float left = 0, right = 0, top = 0, bottom = 0;
};

// A camera from `spec` that shows every corner of `box` inside the viewport less the margins, as
// large as that allows (then times zoom), the box's projection centred there unless the spec sets
// the target (then the distance alone is fitted, or taken from distance_mm).
Camera frame_box(const ViewSpec& spec, const Bounds& box, int width, int height,
                 const Margins& margins = {});

// frame_box(preset_view(preset)) with a margin of 6 % of the viewport's height on every side.
Result<Camera> make_camera(const std::string& preset, const Bounds& box, int width, int height);

}  // namespace softik::render
