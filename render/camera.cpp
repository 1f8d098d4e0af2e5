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

Eigen::Vector3d ViewSpec::eye_direction() const {
  const double az = azimuth_deg * std::numbers::pi / 180.0,
               el = elevation_deg * std::numbers::pi / 180.0;
  return {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
}

Result<ViewSpec> preset_view(const std::string& preset) {
  ViewSpec v;
  if (preset == "iso") {
    const Eigen::Vector3d d = Eigen::Vector3d(1.0, -1.25, 0.85).normalized();
    v.azimuth_deg = std::atan2(d.y(), d.x()) * 180.0 / std::numbers::pi;
    v.elevation_deg = std::asin(d.z()) * 180.0 / std::numbers::pi;
  } else if (preset == "front") {
    v = {-90.0, 0.0, true};
  } else if (preset == "side") {
    v = {0.0, 0.0, true};
  } else if (preset == "top" || preset == "plane") {
    v = {-90.0, 90.0, true};
  } else {
    return invalid_input("unknown camera \"" + preset + "\" (expected iso|top|front|side|plane)");
  }
  return v;
}

Camera frame_box(const ViewSpec& spec, const Bounds& box_in, int width, int height,
                 const Margins& m) {
  Bounds box = box_in;
  if (box.empty()) box.extend(Eigen::Vector3d::Zero());
  Camera cam;
  cam.width = width;
  cam.height = height;
  cam.orthographic = spec.orthographic;
  cam.fov_y_deg = spec.fov_deg;
  const Eigen::Vector3d dir = spec.eye_direction();
  const double az = spec.azimuth_deg * std::numbers::pi / 180.0;
  // Looking straight down the vertical: screen-up is the horizontal direction away from the eye's
  // azimuth.
  cam.up = std::abs(dir.z()) > 0.9999 ? Eigen::Vector3d(-std::cos(az), -std::sin(az), 0.0)
                                      : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d right = (-dir).cross(cam.up).normalized(), upv = right.cross(-dir);
  const double R = std::max(box.radius(), 10.0);
  const double W = width, H = std::max(1, height);
  const double aw = std::max(W - m.left - m.right, 8.0), ah = std::max(H - m.top - m.bottom, 8.0);
  const double cx = 0.5 * (m.left - m.right),
               cy = 0.5 * (m.top - m.bottom);  // free region's centre - viewport's (px)
  std::vector<Eigen::Vector3d> corners;
  for (int c = 0; c < 8; ++c)
    corners.emplace_back((c & 1) ? box.hi.x() : box.lo.x(), (c & 2) ? box.hi.y() : box.lo.y(),
                         (c & 4) ? box.hi.z() : box.lo.z());
  Eigen::Vector3d target = spec.target_mm.value_or(box.center());
  const double zoom = std::max(spec.zoom, 1e-3);
  double D = 4 * R;
  if (spec.orthographic) {
    double smin = 1e300, smax = -1e300, umin = 1e300, umax = -1e300;
    for (const auto& c : corners) {
      const double s = (c - target).dot(right), u = (c - target).dot(upv);
      smin = std::min(smin, s);
      smax = std::max(smax, s);
      umin = std::min(umin, u);
      umax = std::max(umax, u);
    }
    double mm_per_px;
    if (!spec.target_mm) {
      target += right * (0.5 * (smin + smax)) + upv * (0.5 * (umin + umax));
      mm_per_px = std::max((smax - smin) / aw, (umax - umin) / ah);
    } else {
      mm_per_px = std::max(2 * std::max(-smin, smax) / aw, 2 * std::max(-umin, umax) / ah);
    }
    mm_per_px = std::max(mm_per_px, 1e-4) / zoom;
    if (!spec.target_mm) target += (-right * cx + upv * cy) * mm_per_px;
    cam.ortho_half_h = 0.5 * H * mm_per_px;
    D = std::max(spec.distance_mm.value_or(4 * R), 2 * R + (target - box.center()).norm());
    cam.near_mm = std::max(0.01, D - 2 * R - (target - box.center()).norm());
    cam.far_mm = D + 2 * R + (target - box.center()).norm();
  } else {
    const double f_px = 0.5 * H / std::tan(0.5 * spec.fov_deg * std::numbers::pi / 180.0);
    // The corners' pixel box seen from target + dir * d; false when a corner is behind the eye.
    auto pixel_box = [&](const Eigen::Vector3d& tgt, double d, double& x0, double& y0, double& x1,
                         double& y1) {
      const Eigen::Vector3d eye = tgt + dir * d;
      x0 = y0 = 1e300;
      x1 = y1 = -1e300;
      for (const auto& c : corners) {
        const Eigen::Vector3d v = c - eye;
        const double z = -v.dot(dir);
        if (z < 1e-3 * R) return false;
        const double sx = 0.5 * W + f_px * v.dot(right) / z, sy = 0.5 * H - f_px * v.dot(upv) / z;
        x0 = std::min(x0, sx);
        x1 = std::max(x1, sx);
        y0 = std::min(y0, sy);
        y1 = std::max(y1, sy);
      }
      return true;
    };
    auto fits = [&](const Eigen::Vector3d& tgt, double d) {
      double x0, y0, x1, y1;
      return pixel_box(tgt, d, x0, y0, x1, y1) && x0 >= m.left && x1 <= W - m.right &&
             y0 >= m.top && y1 <= H - m.bottom;
    };
    for (int round = 0; round < (spec.target_mm ? 1 : 4); ++round) {
      double lo = 0.05 * R, hi = 1000 * R;
      if (fits(target, lo)) hi = lo;
      for (int k = 0; k < 60 && hi - lo > 1e-6 * R; ++k) {
        const double mid = 0.5 * (lo + hi);
        (fits(target, mid) ? hi : lo) = mid;
      }
      D = hi;
      if (spec.target_mm) break;
      // Centre the corners' pixel box in the free region: move the target sideways by the offset.
      double x0, y0, x1, y1;
      if (!pixel_box(target, D, x0, y0, x1, y1)) break;
      const double dx = 0.5 * (x0 + x1) - (0.5 * W + cx), dy = 0.5 * (y0 + y1) - (0.5 * H + cy);
      const double depth = (box.center() - (target + dir * D)).dot(-dir);
      target += (right * dx - upv * dy) * (depth / f_px);
      // Leave a little slack for the next round's fit.
      if (std::abs(dx) < 0.25 && std::abs(dy) < 0.25) break;
    }
    if (spec.distance_mm) D = *spec.distance_mm;
    D /= zoom;
    cam.near_mm = std::max(0.5, std::min(D - 3 * R, 0.5 * D));
    cam.far_mm = D + 3 * R + (target - box.center()).norm();
  }
  cam.target = target;
  cam.eye = target + dir * D;
  return cam;
}

Result<Camera> make_camera(const std::string& preset, const Bounds& box, int width, int height) {
  auto spec = preset_view(preset);
  if (!spec.ok()) return spec.error();
  const float e = 0.06f * static_cast<float>(height);
  return frame_box(spec.value(), box, width, height, {e, e, e, e});
}

}  // namespace softik::render
