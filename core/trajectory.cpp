// Trajectory generators: one sampler per TrajectoryKind, deterministic, mm and s.
#include "core/trajectory.hpp"

#include <muParser.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace softik::core {
namespace {

constexpr double kPi = std::numbers::pi;

// Fraction of the way along the path for sample i of count (0 for a single sample).
double fraction(int i, int count) { return count > 1 ? static_cast<double>(i) / (count - 1) : 0.0; }

// Orthonormal e1, e2 spanning the plane orthogonal to unit n (n = z gives x, y).
void plane_basis(const Eigen::Vector3d& normal, Eigen::Vector3d* e1, Eigen::Vector3d* e2) {
  const Eigen::Vector3d n = normal.normalized();
  const Eigen::Vector3d seed =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  *e1 = (seed - seed.dot(n) * n).normalized();
  *e2 = n.cross(*e1);
}

Status check_common(const TrajectoryConfig& spec) {
  if (spec.kind != TrajectoryKind::Waypoints && spec.points < 1)
    return invalid_input("trajectory.points: must be >= 1, got " + std::to_string(spec.points));
  if (!(spec.duration_s >= 0.0) || !std::isfinite(spec.duration_s))
    return invalid_input("trajectory.duration_s: must be a finite number >= 0");
  if (spec.kind != TrajectoryKind::Line && spec.kind != TrajectoryKind::Expression &&
      spec.kind != TrajectoryKind::Waypoints && spec.normal.norm() < 1e-12)
    return invalid_input("trajectory.normal: must be a non-zero vector");
  return Status::success();
}

// The parameter of an expression path at sample i of count.
double expression_parameter(double t_min, double t_max, int i, int count) {
  return t_min + (t_max - t_min) * fraction(i, count);
}

// Fills t_s for `count` samples spread over the duration.
void fill_times(const TrajectoryConfig& spec, int count, Trajectory* out) {
  out->t_s.resize(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i)
    out->t_s[static_cast<std::size_t>(i)] = spec.duration_s * fraction(i, count);
}

Result<Trajectory> sample_rose(const TrajectoryConfig& spec) {
  if (spec.petals < 1) return invalid_input("trajectory.petals: must be >= 1");
  // r = a cos(k u): k petals for odd k over u in [0, pi], 2k petals for even count over [0, 2 pi]
  const bool even = spec.petals % 2 == 0;
  const double k = even ? spec.petals / 2.0 : spec.petals;
  const double u_end = even ? 2.0 * kPi : kPi;
  Eigen::Vector3d e1, e2;
  plane_basis(spec.normal, &e1, &e2);
  const double start = spec.start_deg * kPi / 180.0;
  Trajectory tr;
  fill_times(spec, spec.points, &tr);
  tr.p_mm.reserve(static_cast<std::size_t>(spec.points));
  for (int i = 0; i < spec.points; ++i) {
    const double u = u_end * fraction(i, spec.points);
    const double r = spec.radius_mm * std::cos(k * u);
    tr.p_mm.push_back(spec.centre_mm + r * (std::cos(u + start) * e1 + std::sin(u + start) * e2));
  }
  return tr;
}

Result<Trajectory> sample_authors_flower(const TrajectoryConfig& spec) {
  if (spec.points % 4 != 0 || spec.points < 8)
    return invalid_input(
        "trajectory.points: the authors' flower has four equal petals: expected a multiple of 4 (>= 8), got " +
        std::to_string(spec.points));
  const int per = spec.points / 4;
  const double a = spec.radius_mm, b = spec.depth_mm;
  const Eigen::Vector3d& c = spec.centre_mm;
  Trajectory tr;
  fill_times(spec, spec.points, &tr);
  tr.p_mm.reserve(static_cast<std::size_t>(spec.points));
  // Petal j covers t in [-pi/2 + j pi, pi/2 + j pi] with `per` samples including both ends
  for (int petal = 0; petal < 4; ++petal) {
    const double t0 = -kPi / 2 + petal * kPi;
    for (int i = 0; i < per; ++i) {
      const double t = t0 + kPi * fraction(i, per);
      const double ct = std::cos(t), st = std::sin(t), act = std::abs(ct);
      Eigen::Vector3d p;
      switch (petal) {
        case 0:
          p = {c.x() + a * ct, c.y() - b * act, c.z() + a * st * ct};
          break;
        case 1:
          p = {c.x() + a * ct * st, c.y() + a * ct, c.z() + b * act};
          break;
        case 2:
          p = {c.x() + a * ct * st, c.y() + a * ct, c.z() - b * act};
          break;
        default:
          p = {c.x() + a * ct, c.y() + b * act, c.z() + a * st * ct};
          break;
      }
      tr.p_mm.push_back(p);
    }
  }
  return tr;
}

Result<Trajectory> sample_circle_or_helix(const TrajectoryConfig& spec, bool helix) {
  Eigen::Vector3d e1, e2;
  plane_basis(spec.normal, &e1, &e2);
  const Eigen::Vector3d n = spec.normal.normalized();
  const double start = spec.start_deg * kPi / 180.0;
  Trajectory tr;
  fill_times(spec, spec.points, &tr);
  tr.p_mm.reserve(static_cast<std::size_t>(spec.points));
  for (int i = 0; i < spec.points; ++i) {
    const double sweep = 2.0 * kPi * spec.turns * fraction(i, spec.points);
    const double u = start + sweep;
    Eigen::Vector3d p = spec.centre_mm + spec.radius_mm * (std::cos(u) * e1 + std::sin(u) * e2);
    if (helix) p += spec.pitch_mm * sweep / (2.0 * kPi) * n;
    tr.p_mm.push_back(p);
  }
  return tr;
}

Result<Trajectory> sample_line(const TrajectoryConfig& spec) {
  Trajectory tr;
  fill_times(spec, spec.points, &tr);
  tr.p_mm.reserve(static_cast<std::size_t>(spec.points));
  for (int i = 0; i < spec.points; ++i) {
    const double f = fraction(i, spec.points);
    tr.p_mm.push_back((1.0 - f) * spec.start_mm + f * spec.end_mm);
  }
  return tr;
}

// One muparser expression bound to the variable t.
class Expression {
 public:
  explicit Expression(double* t) {
    parser_.DefineVar("t", t);
    parser_.DefineConst("pi", kPi);
  }
  // Empty text means 0. Returns the parser's message on failure.
  bool set(const std::string& text, std::string* error) {
    try {
      parser_.SetExpr(text.empty() ? std::string("0") : text);
      parser_.Eval();  // forces parsing
      return true;
    } catch (const mu::Parser::exception_type& e) {
      *error = e.GetMsg();
      return false;
    }
  }
  double eval() const { return parser_.Eval(); }

 private:
  mu::Parser parser_;
};

Result<Trajectory> sample_expression(const TrajectoryConfig& spec) {
  if (!std::isfinite(spec.t_min) || !std::isfinite(spec.t_max))
    return invalid_input("trajectory.t: must be finite");
  double t = spec.t_min;
  Expression ex(&t), ey(&t), ez(&t);
  const std::pair<Expression*, const std::string*> exprs[] = {
      {&ex, &spec.x_expr}, {&ey, &spec.y_expr}, {&ez, &spec.z_expr}};
  const char* keys[] = {"trajectory.x", "trajectory.y", "trajectory.z"};
  for (int k = 0; k < 3; ++k) {
    std::string error;
    if (!exprs[k].first->set(*exprs[k].second, &error))
      return invalid_input(std::string(keys[k]) + ": " + error + " in \"" + *exprs[k].second +
                           "\"");
  }
  Trajectory tr;
  fill_times(spec, spec.points, &tr);
  tr.p_mm.reserve(static_cast<std::size_t>(spec.points));
  try {
    for (int i = 0; i < spec.points; ++i) {
      t = expression_parameter(spec.t_min, spec.t_max, i, spec.points);
      const Eigen::Vector3d p(ex.eval(), ey.eval(), ez.eval());
      for (int k = 0; k < 3; ++k)
        if (!std::isfinite(p[k]))
          return invalid_input(std::string(keys[k]) + ": evaluates to " + std::to_string(p[k]) +
                               " at t = " + std::to_string(t) + " (expected a finite number)");
      tr.p_mm.push_back(p);
    }
  } catch (const mu::Parser::exception_type& e) {
    return invalid_input("trajectory: expression evaluation failed: " + e.GetMsg());
  }
  return tr;
}

Result<Trajectory> sample_waypoints(const TrajectoryConfig& spec) {
  const auto& w = spec.waypoints_mm;
  if (w.empty()) return invalid_input("trajectory.file: no waypoints");
  for (const Eigen::Vector3d& p : w)
    if (!p.allFinite()) return invalid_input("trajectory.file: waypoint is not finite");
  const int count = static_cast<int>(w.size());
  Trajectory tr;
  if (spec.points <= 0 || spec.points == count || count == 1) {
    fill_times(spec, count, &tr);
    tr.p_mm = w;
    return tr;
  }
  // Resample the polyline uniformly by arc length
  std::vector<double> s(w.size(), 0.0);
  for (std::size_t i = 1; i < w.size(); ++i) s[i] = s[i - 1] + (w[i] - w[i - 1]).norm();
  fill_times(spec, spec.points, &tr);
  tr.p_mm.reserve(static_cast<std::size_t>(spec.points));
  std::size_t seg = 0;
  for (int i = 0; i < spec.points; ++i) {
    const double target = s.back() * fraction(i, spec.points);
    while (seg + 2 < w.size() && s[seg + 1] < target) ++seg;
    const double len = s[seg + 1] - s[seg];
    const double f = len > 0.0 ? std::clamp((target - s[seg]) / len, 0.0, 1.0) : 0.0;
    tr.p_mm.push_back((1.0 - f) * w[seg] + f * w[seg + 1]);
  }
  tr.p_mm.back() = w.back();
  return tr;
}

}  // namespace

Status check_expression(const std::string& expression) {
  double t = 0.0;
  Expression e(&t);
  std::string error;
  if (!e.set(expression, &error)) return invalid_input(error);
  try {
    if (!std::isfinite(e.eval())) return invalid_input("evaluates to a non-finite number at t = 0");
  } catch (const mu::Parser::exception_type& ex) {
    return invalid_input(ex.GetMsg());
  }
  return Status::success();
}

Status check_expression_samples(const std::string& expression, double t_min, double t_max,
                                int points) {
  double t = t_min;
  Expression e(&t);
  std::string error;
  if (!e.set(expression, &error)) return invalid_input(error);
  try {
    for (int i = 0; i < points; ++i) {
      t = expression_parameter(t_min, t_max, i, points);
      const double v = e.eval();
      if (!std::isfinite(v))
        return invalid_input("evaluates to " + std::to_string(v) + " at t = " + std::to_string(t) +
                             " (sample " + std::to_string(i) + " of " + std::to_string(points) +
                             ")");
    }
  } catch (const mu::Parser::exception_type& ex) {
    return invalid_input(ex.GetMsg());
  }
  return Status::success();
}

Result<Trajectory> sample_trajectory(const TrajectoryConfig& spec) {
  if (Status s = check_common(spec); !s.ok()) return s.error();
  switch (spec.kind) {
    case TrajectoryKind::Flower:
      return spec.flower_style == FlowerStyle::Authors ? sample_authors_flower(spec)
                                                       : sample_rose(spec);
    case TrajectoryKind::Circle:
      return sample_circle_or_helix(spec, false);
    case TrajectoryKind::Helix:
      return sample_circle_or_helix(spec, true);
    case TrajectoryKind::Line:
      return sample_line(spec);
    case TrajectoryKind::Expression:
      return sample_expression(spec);
    case TrajectoryKind::Waypoints:
      return sample_waypoints(spec);
  }
  return invalid_input("trajectory.kind: unknown kind");
}

}  // namespace softik::core
