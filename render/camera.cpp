// Look-at cameras, projections and the presets with automatic framing.
#include "render/camera.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace softik::render {

Eigen::Matrix4d Camera::view() const {
  const Eigen::Vector3d f = (target - eye).normalized();
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

Eigen::Matrix4d Camera::projection() const {
  const double aspect = static_cast<double>(width) / std::max(1, height);
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  const double n = near_mm, f = far_mm;
  if (orthographic) {
    const double t = ortho_half_h, r = t * aspect;
    p(0, 0) = 1.0 / r;
    p(1, 1) = 1.0 / t;
    p(2, 2) = -2.0 / (f - n);
    p(2, 3) = -(f + n) / (f - n);
    p(3, 3) = 1.0;
  } else {
    const double t = 1.0 / std::tan(0.5 * fov_y_deg * std::numbers::pi / 180.0);
    p(0, 0) = t / aspect;
    p(1, 1) = t;
    p(2, 2) = -(f + n) / (f - n);
    p(2, 3) = -2.0 * f * n / (f - n);
    p(3, 2) = -1.0;
  }
  return p;
}

Eigen::Vector3d Camera::project(const Eigen::Vector3d& world) const {
  const Eigen::Vector4d c = view_projection() * world.homogeneous();
  if (c.w() <= 1e-12) return {0, 0, 2.0};
  const Eigen::Vector3d ndc = c.head<3>() / c.w();
  return {(ndc.x() * 0.5 + 0.5) * width, (0.5 - ndc.y() * 0.5) * height, ndc.z()};
}

double Camera::pixels_per_mm() const {
  if (orthographic) return 0.5 * height / ortho_half_h;
  const double d = (target - eye).norm();
  return 0.5 * height / (d * std::tan(0.5 * fov_y_deg * std::numbers::pi / 180.0));
}

const std::vector<std::string>& camera_preset_names() {
  static const std::vector<std::string> names = {"iso", "top", "front", "side", "plane"};
  return names;
}

Result<Camera> make_camera(const std::string& preset, const Bounds& box_in, int width, int height) {
  Bounds box = box_in;
  if (box.empty()) box.extend(Eigen::Vector3d::Zero());
  const double radius = std::max(box.radius(), 10.0) * 1.08;  // margin
  Camera cam;
  cam.width = width;
  cam.height = height;
  cam.target = box.center();

  // Direction from target to eye, and the up vector, per preset.
  Eigen::Vector3d dir;
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  if (preset == "iso") {
    dir = Eigen::Vector3d(1.0, -1.25, 0.85).normalized();
  } else if (preset == "front") {
    dir = -Eigen::Vector3d::UnitY();
  } else if (preset == "side") {
    dir = Eigen::Vector3d::UnitX();
  } else if (preset == "top" || preset == "plane") {
    dir = Eigen::Vector3d::UnitZ();
    up = Eigen::Vector3d::UnitY();
  } else {
    return invalid_input("unknown camera \"" + preset + "\" (expected iso|top|front|side|plane)");
  }
  cam.up = up;

  // Fit the bounding sphere: orthographic views use the box's extent across the view.
  const double aspect = static_cast<double>(width) / std::max(1, height);
  if (preset == "iso") {
    cam.orthographic = false;
    const double half = 0.5 * cam.fov_y_deg * std::numbers::pi / 180.0;
    const double half_min = std::min(half, std::atan(std::tan(half) * aspect));
    const double dist = radius / std::sin(half_min);
    cam.eye = cam.target + dir * dist;
    cam.near_mm = std::max(0.5, dist - 3 * radius);
    cam.far_mm = dist + 3 * radius;
  } else {
    cam.orthographic = true;
    // Extent of the box along the view's right and up axes.
    const Eigen::Vector3d right = (-dir).cross(up).normalized();
    const Eigen::Vector3d e = 0.5 * (box.hi - box.lo);
    const double half_w = std::abs(right.x()) * e.x() + std::abs(right.y()) * e.y() + std::abs(right.z()) * e.z();
    const double half_h = std::abs(up.x()) * e.x() + std::abs(up.y()) * e.y() + std::abs(up.z()) * e.z();
    cam.ortho_half_h = std::max({half_h, half_w / aspect, 5.0}) * 1.22;  // room for tick labels
    cam.eye = cam.target + dir * (4 * radius);
    cam.near_mm = radius;
    cam.far_mm = 8 * radius;
  }
  return cam;
}

}  // namespace softik::render
