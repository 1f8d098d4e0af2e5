// Signed distances of points and capsules to convex obstacles, with their gradients.
#include "core/collision.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace softik::core {
namespace {

constexpr double kHuge = 1e300;

// A unit vector orthogonal to v (v need not be unit; any unit vector when v = 0).
Eigen::Vector3d any_orthogonal(const Eigen::Vector3d& v) {
  const Eigen::Vector3d seed =
      std::abs(v.x()) < 0.9 * v.norm() ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d o = v.cross(seed);
  const double n = o.norm();
  return n > 0.0 ? Eigen::Vector3d(o / n) : Eigen::Vector3d::UnitX();
}

// Closest parameters (s, t) of the segments p(s) = a + s (b - a) and q(t) = c + t (d - c),
// s, t in [0, 1] (Ericson, Real-Time Collision Detection, 5.1.9).
void closest_segment_parameters(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                const Eigen::Vector3d& c, const Eigen::Vector3d& d, double* s_out,
                                double* t_out) {
  const Eigen::Vector3d d1 = b - a, d2 = d - c, r = a - c;
  const double aa = d1.squaredNorm(), ee = d2.squaredNorm(), f = d2.dot(r);
  constexpr double eps = 1e-300;
  double s = 0.0, t = 0.0;
  if (aa <= eps && ee <= eps) {
    s = t = 0.0;
  } else if (aa <= eps) {
    s = 0.0;
    t = std::clamp(f / ee, 0.0, 1.0);
  } else {
    const double cc = d1.dot(r);
    if (ee <= eps) {
      t = 0.0;
      s = std::clamp(-cc / aa, 0.0, 1.0);
    } else {
      const double bb = d1.dot(d2);
      const double denom = aa * ee - bb * bb;
      // Parallel segments (denom 0): any s works; take s = 0
      s = denom > 1e-14 * aa * ee ? std::clamp((bb * f - cc * ee) / denom, 0.0, 1.0) : 0.0;
      t = (bb * s + f) / ee;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-cc / aa, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((bb - cc) / aa, 0.0, 1.0);
      }
    }
  }
  *s_out = s;
  *t_out = t;
}

// Gap of a capsule to a ball-like obstacle (sphere or capsule): closest points given.
CapsuleGap ball_gap(const Eigen::Vector3d& on_segment, const Eigen::Vector3d& on_core, double t,
                    double radius_sum, const Eigen::Vector3d& segment) {
  CapsuleGap g;
  g.t = t;
  const Eigen::Vector3d diff = on_segment - on_core;
  const double dist = diff.norm();
  g.gap_mm = dist - radius_sum;
  const Eigen::Vector3d n = dist > 0.0 ? Eigen::Vector3d(diff / dist) : any_orthogonal(segment);
  g.d_a = (1.0 - t) * n;
  g.d_b = t * n;
  return g;
}

double box_signed_distance(const Obstacle& o, const Eigen::Vector3d& p, Eigen::Vector3d* gradient) {
  const Eigen::Vector3d local = o.rotation.transpose() * (p - o.center_mm);
  const Eigen::Vector3d half = 0.5 * o.size_mm;
  const Eigen::Vector3d excess = local.cwiseAbs() - half;  // per axis: > 0 outside that slab
  const Eigen::Vector3d outside = excess.cwiseMax(0.0);
  const double out_norm = outside.norm();
  Eigen::Vector3d n_local;
  double sd;
  if (out_norm > 0.0) {
    sd = out_norm;
    for (int k = 0; k < 3; ++k) n_local[k] = (local[k] < 0.0 ? -outside[k] : outside[k]) / out_norm;
  } else {
    // Inside: minus the distance to the nearest face
    int k = 0;
    excess.maxCoeff(&k);
    sd = excess[k];
    n_local.setZero();
    n_local[k] = local[k] < 0.0 ? -1.0 : 1.0;
  }
  if (gradient) *gradient = o.rotation * n_local;
  return sd;
}

// Gap of a capsule to a box. The box's signed distance along the segment is convex in t.
// Inside the box it is the largest of six linear functions (one per face, sigma x_k(t) - h_k in
// the box frame), and where the segment goes deepest (a negative minimum) the minimum is the
// minimax of those lines: exact from the end points and the lines' crossings, and where two
// faces tie the gradient is the convex combination of their normals that leaves t stationary
// (Danskin). Outside, the squared distance is piecewise quadratic along the segment (exact
// minimum), and the distance to a convex set being C1 there, the normal is the gradient.
CapsuleGap box_gap(const Obstacle& o, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                   double r) {
  const Eigen::Vector3d d = b - a;
  const Eigen::Vector3d la = o.rotation.transpose() * (a - o.center_mm);
  const Eigen::Vector3d ld = o.rotation.transpose() * d;
  const Eigen::Vector3d half = 0.5 * o.size_mm;
  // Face f = 2k + (sigma < 0): value c0 + c1 t
  double c0[6], c1[6];
  for (int k = 0; k < 3; ++k) {
    c0[2 * k] = la[k] - half[k];
    c1[2 * k] = ld[k];
    c0[2 * k + 1] = -la[k] - half[k];
    c1[2 * k + 1] = -ld[k];
  }
  const auto upper = [&](double t) {
    double v = c0[0] + c1[0] * t;
    for (int f = 1; f < 6; ++f) v = std::max(v, c0[f] + c1[f] * t);
    return v;
  };
  double t_in = 0.0, v_in = upper(0.0);
  const auto try_t = [&](double t) {
    if (!(t > 0.0 && t <= 1.0)) return;
    const double v = upper(t);
    if (v < v_in) {
      v_in = v;
      t_in = t;
    }
  };
  try_t(1.0);
  for (int f = 0; f < 6; ++f)
    for (int g = f + 1; g < 6; ++g)
      if (c1[f] != c1[g]) try_t((c0[g] - c0[f]) / (c1[f] - c1[g]));
  CapsuleGap out;
  if (v_in < 0.0) {
    // The faces active at t_in (within rounding): one, or two with slopes of opposite signs
    const double tie = 1e-12 * (1.0 + std::abs(v_in));
    int f_down = -1, f_up = -1, f_any = -1;
    for (int f = 0; f < 6; ++f) {
      if (c0[f] + c1[f] * t_in < v_in - tie) continue;
      f_any = f;
      if (c1[f] < 0.0 && (f_down < 0 || c1[f] < c1[f_down])) f_down = f;
      if (c1[f] > 0.0 && (f_up < 0 || c1[f] > c1[f_up])) f_up = f;
    }
    const auto normal = [&](int f) {
      Eigen::Vector3d n_local = Eigen::Vector3d::Zero();
      n_local[f / 2] = (f % 2 == 0) ? 1.0 : -1.0;
      return Eigen::Vector3d(o.rotation * n_local);
    };
    Eigen::Vector3d n;
    const bool interior = t_in > 0.0 && t_in < 1.0;
    if (interior && f_down >= 0 && f_up >= 0) {
      const double lambda = c1[f_up] / (c1[f_up] - c1[f_down]);  // weight of the falling face
      n = lambda * normal(f_down) + (1.0 - lambda) * normal(f_up);
    } else {
      // At an end point, or one face: the active face whose slope points out of [0, 1]
      int f = f_any;
      if (t_in == 0.0 && f_up >= 0) f = f_up;
      if (t_in == 1.0 && f_down >= 0) f = f_down;
      n = normal(f);
    }
    out.t = t_in;
    out.gap_mm = v_in - r;
    out.d_a = (1.0 - t_in) * n;
    out.d_b = t_in * n;
    return out;
  }
  // Outside: the squared distance is piecewise quadratic in t, with pieces bounded where a
  // coordinate crosses a face plane (x_k = +-h_k); each piece's minimum in closed form
  double cuts[8];
  int count = 0;
  cuts[count++] = 0.0;
  for (int k = 0; k < 3; ++k) {
    if (ld[k] == 0.0) continue;
    for (double side : {-1.0, 1.0}) {
      const double t = (side * half[k] - la[k]) / ld[k];
      if (t > 0.0 && t < 1.0) cuts[count++] = t;
    }
  }
  cuts[count++] = 1.0;
  for (int i = 1; i < count; ++i)  // insertion sort of at most 8
    for (int j = i; j > 0 && cuts[j] < cuts[j - 1]; --j) std::swap(cuts[j], cuts[j - 1]);
  double t = 0.0, best = kHuge;
  for (int c = 0; c + 1 < count; ++c) {
    const double t0 = cuts[c], t1 = cuts[c + 1], tm = 0.5 * (t0 + t1);
    // Per axis below / inside / above the slab at the piece's middle: A t^2 + B t + C
    double A = 0.0, B = 0.0, C = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double x = la[k] + tm * ld[k];
      if (x >= -half[k] && x <= half[k]) continue;
      const double off = la[k] - (x < 0.0 ? -half[k] : half[k]);
      A += ld[k] * ld[k];
      B += 2.0 * ld[k] * off;
      C += off * off;
    }
    const double tc = A > 0.0 ? std::clamp(-B / (2.0 * A), t0, t1) : t0;
    const double v = (A * tc + B) * tc + C;
    if (v < best) {
      best = v;
      t = tc;
    }
  }
  Eigen::Vector3d n;
  out.t = t;
  out.gap_mm = box_signed_distance(o, a + t * d, &n) - r;
  out.d_a = (1.0 - t) * n;
  out.d_b = t * n;
  return out;
}

}  // namespace

Obstacle Obstacle::sphere(const Eigen::Vector3d& center_mm, double radius_mm) {
  Obstacle o;
  o.kind = ObstacleKind::Sphere;
  o.center_mm = center_mm;
  o.radius_mm = radius_mm;
  return o;
}

Obstacle Obstacle::capsule(const Eigen::Vector3d& a_mm, const Eigen::Vector3d& b_mm,
                           double radius_mm) {
  Obstacle o;
  o.kind = ObstacleKind::Capsule;
  o.a_mm = a_mm;
  o.b_mm = b_mm;
  o.radius_mm = radius_mm;
  return o;
}

Obstacle Obstacle::box(const Eigen::Vector3d& center_mm, const Eigen::Vector3d& size_mm,
                       const Eigen::Matrix3d& rotation) {
  Obstacle o;
  o.kind = ObstacleKind::Box;
  o.center_mm = center_mm;
  o.size_mm = size_mm;
  o.rotation = rotation;
  return o;
}

Obstacle Obstacle::plane(const Eigen::Vector3d& point_mm, const Eigen::Vector3d& normal) {
  Obstacle o;
  o.kind = ObstacleKind::Plane;
  o.point_mm = point_mm;
  const double n = normal.norm();
  o.normal = n > 0.0 ? Eigen::Vector3d(normal / n) : normal;
  return o;
}

const char* to_string(ObstacleKind kind) {
  switch (kind) {
    case ObstacleKind::Sphere:
      return "sphere";
    case ObstacleKind::Capsule:
      return "capsule";
    case ObstacleKind::Box:
      return "box";
    case ObstacleKind::Plane:
      return "plane";
  }
  return "unknown";
}

double signed_distance(const Obstacle& o, const Eigen::Vector3d& p, Eigen::Vector3d* gradient) {
  switch (o.kind) {
    case ObstacleKind::Sphere:
    case ObstacleKind::Capsule: {
      const CapsuleGap g = capsule_gap(o, p, p, 0.0);
      if (gradient) *gradient = g.d_a + g.d_b;
      return g.gap_mm;
    }
    case ObstacleKind::Box:
      return box_signed_distance(o, p, gradient);
    case ObstacleKind::Plane:
      if (gradient) *gradient = o.normal;
      return o.normal.dot(p - o.point_mm);
  }
  return 0.0;
}

CapsuleGap capsule_gap(const Obstacle& o, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       double r) {
  const Eigen::Vector3d d = b - a;
  switch (o.kind) {
    case ObstacleKind::Sphere: {
      const double dd = d.squaredNorm();
      const double t = dd > 0.0 ? std::clamp((o.center_mm - a).dot(d) / dd, 0.0, 1.0) : 0.0;
      return ball_gap(a + t * d, o.center_mm, t, r + o.radius_mm, d);
    }
    case ObstacleKind::Capsule: {
      double s, t;
      closest_segment_parameters(a, b, o.a_mm, o.b_mm, &s, &t);
      return ball_gap(a + s * d, o.a_mm + t * (o.b_mm - o.a_mm), s, r + o.radius_mm, d);
    }
    case ObstacleKind::Box:
      return box_gap(o, a, b, r);
    case ObstacleKind::Plane: {
      // Linear along the segment: the lower end point (a on a tie)
      const double da = o.normal.dot(a - o.point_mm), db = o.normal.dot(b - o.point_mm);
      CapsuleGap g;
      g.t = db < da ? 1.0 : 0.0;
      g.gap_mm = std::min(da, db) - r;
      (g.t == 0.0 ? g.d_a : g.d_b) = o.normal;
      return g;
    }
  }
  return {};
}

Status validate_obstacles(const std::vector<Obstacle>& obstacles) {
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const Obstacle& o = obstacles[i];
    const std::string name = "obstacles[" + std::to_string(i) + "] (" + to_string(o.kind) + ")";
    const auto finite = [](const Eigen::Vector3d& v) { return v.allFinite(); };
    switch (o.kind) {
      case ObstacleKind::Sphere:
        if (!finite(o.center_mm)) return invalid_input(name + ": center_mm must be finite");
        if (!(o.radius_mm > 0.0 && std::isfinite(o.radius_mm)))
          return invalid_input(name + ": radius_mm must be > 0");
        break;
      case ObstacleKind::Capsule:
        if (!finite(o.a_mm) || !finite(o.b_mm))
          return invalid_input(name + ": a_mm and b_mm must be finite");
        if (!(o.radius_mm > 0.0 && std::isfinite(o.radius_mm)))
          return invalid_input(name + ": radius_mm must be > 0");
        break;
      case ObstacleKind::Box: {
        if (!finite(o.center_mm)) return invalid_input(name + ": center_mm must be finite");
        if (!(o.size_mm.minCoeff() > 0.0) || !finite(o.size_mm))
          return invalid_input(name + ": size_mm must be > 0 on every axis");
        const double orth =
            (o.rotation.transpose() * o.rotation - Eigen::Matrix3d::Identity()).norm();
        if (!(orth < 1e-9) || !(o.rotation.determinant() > 0.0))
          return invalid_input(name + ": rotation must be a proper rotation matrix");
        break;
      }
      case ObstacleKind::Plane:
        if (!finite(o.point_mm)) return invalid_input(name + ": point_mm must be finite");
        if (!(std::abs(o.normal.norm() - 1.0) < 1e-9))
          return invalid_input(name + ": normal must be a non-zero vector");
        break;
    }
    if (signed_distance(o, Eigen::Vector3d::Zero()) < 0.0)
      return invalid_input(name + ": the robot's base (the origin) is inside it");
  }
  return Status::success();
}

}  // namespace softik::core
