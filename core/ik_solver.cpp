// Inverse kinematics along a trajectory (MATH.md section 7): the per-point driver.
//
// Sections:
//   [Point]      the local solve, the global fallback, the secondary stages, the outcome
//   [Track]      warm starts along the path, bookkeeping
//   [Public]     names, validation, the single-segment closed form
// The local methods are in core/ik_local.cpp, the global fallback in core/ik_global.cpp.
#include "core/ik_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

#include "core/enum_names.hpp"
#include "core/ik_global.hpp"
#include "core/ik_local.hpp"
#include "core/kinematics.hpp"

namespace softik::core {
namespace {

using namespace ik_detail;

constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------------------------
// [Point]

// Segment i bent less than 1e-9 rad: the theta = 0 singularity, where phi and, for targets
// along the tangent, theta have a vanishing gradient.
bool straight(const Layout& L, const Eigen::VectorXd& x, int i) {
  return std::abs(x[L.per * i + 1]) < 1e-9;
}

// The paper's local method from the warm start x (in place): the solver's stages as before this
// file grew a fallback. constrained (with obstacles): the stages keep the clearance and every
// Newton polish is undone when it collides; otherwise the obstacles are ignored.
int local_solve(Workspace& w, SqpStages* sqp, Eigen::VectorXd& x, int polish_iterations,
                bool constrained) {
  const IkConfig& options = w.options;
  int iterations = 0;
  const double tol = options.tolerance_mm;
  const bool pos_done = w.pos_error <= tol && (!w.body || !constrained || w.collision_free(x));
  const auto polish = [&](int max_iterations, bool use_secondary) {
    return constrained ? refine_collision_free(w, x, max_iterations, use_secondary)
                       : refine(w, x, max_iterations, use_secondary);
  };
  if (options.solver == IkSolverKind::Sqp) {
    // A: reach (with the secondary task), then polish the last digits by Newton steps
    if (!(pos_done && (!w.secondary || w.sec_error <= options.secondary_tolerance_rad)))
      iterations += sqp->run('A', x);
    iterations += polish(polish_iterations, true);
    // C: not reached: closest reachable posture
    if (w.pos_error > tol) {
      iterations += sqp->run('C', x);
      iterations += polish(polish_iterations, false);
    }
    // B: position met but the secondary task not: let it yield as little as possible
    if (w.secondary && w.pos_error <= tol && w.sec_error > options.secondary_tolerance_rad) {
      iterations += sqp->run('B', x);
      iterations += polish(polish_iterations, true);
    }
  } else {
    // DLS: both tasks; if the position is not met, position alone; then the secondary task
    // again in the position's null space (it only accepts steps that keep the position)
    iterations += refine(w, x, options.max_iterations, true);
    if (w.secondary && w.pos_error > tol) {
      iterations += refine(w, x, options.max_iterations, false);
      if (w.pos_error <= tol) iterations += refine(w, x, options.max_iterations, true);
    }
  }
  return iterations;
}

// Secondary stages on a posture that reaches the target: B (a residual task that is not met
// yields as little as possible) and P (min_pressure). Each is kept only if the position stays
// within the tolerance and the body collision-free.
int secondary_stages(Workspace& w, SqpStages& sqp, Eigen::VectorXd& x, int polish_iterations,
                     bool run_b) {
  const IkConfig& options = w.options;
  const double tol = options.tolerance_mm;
  int iterations = 0;
  w.evaluate(x.data());
  if (w.pos_error > tol) return 0;
  const auto stage = [&](char name, bool use_secondary) {
    const Eigen::VectorXd before = x;
    iterations += sqp.run(name, x);
    iterations += refine_collision_free(w, x, polish_iterations, use_secondary);
    w.evaluate(x.data());
    if (w.pos_error > tol || !w.collision_free(x)) {
      x = before;
      w.evaluate(x.data());
    }
  };
  if (run_b && w.secondary && w.sec_error > options.secondary_tolerance_rad) stage('B', true);
  if (w.min_pressure) stage('P', false);
  return iterations;
}

// Projected gradient of 1/2 |e|^2 at the current evaluation vanishes (relative 1e-4): x is a
// stationary point of the distance within the bounds.
bool distance_stationary(const Workspace& w, const Eigen::VectorXd& x) {
  const Layout& L = w.layout;
  const Eigen::VectorXd descent = w.J1.transpose() * w.e1;  // -gradient
  double sum = 0.0;
  for (int k = 0; k < L.m; ++k) {
    const double d = descent[k];
    const bool blocked = (x[k] <= L.lo[k] && d < 0.0) || (x[k] >= L.hi[k] && d > 0.0);
    if (!blocked) sum += d * d;
  }
  return std::sqrt(sum) <= 1e-4 * w.pos_error * std::max(1.0, w.J1.norm());
}

IkReason classify(Workspace& w, const Eigen::VectorXd& x) {
  w.evaluate(x.data());
  if (w.pos_error <= w.options.tolerance_mm) return IkReason::Converged;
  if (w.body && w.min_gap(x) <= w.options.clearance_mm + 1e3 * kClearanceMarginMm)
    return IkReason::Blocked;
  w.evaluate(x.data());
  return distance_stationary(w, x) ? IkReason::OutsideWorkspace : IkReason::IterationLimit;
}

Configuration rest_posture(const RobotModel& model) {
  Configuration q = Configuration::Zero(kVarsPerSegment * model.segment_count());
  for (int i = 0; i < model.segment_count(); ++i) {
    const SegmentSpec& s = model.segments[static_cast<std::size_t>(i)];
    q[3 * i] = std::clamp(0.0, s.extension_min_mm, s.extension_max_mm);
    q[3 * i + 1] = std::clamp(0.0, s.bending_min_rad, s.bending_max_rad);
  }
  return q;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// [Track]

IkTrack solve_track(const RobotModel& model, const IkConfig& options, const Trajectory& path,
                    const Configuration& initial) {
  SOFTIK_CHECK(validate_ik(model, options).ok(), validate_ik(model, options).error().message);
  SOFTIK_CHECK_SIZE(path.t_s.size(), path.p_mm.size());
  IkTrack track;
  track.solver = options.solver;
  track.points.resize(path.size());
  Workspace w(model, options);
  const Layout& L = w.layout;
  std::unique_ptr<SqpStages> sqp, sqp_free;
  if (options.solver == IkSolverKind::Sqp || options.global != GlobalSearch::Off || w.min_pressure)
    sqp = std::make_unique<SqpStages>(w);
  // With obstacles, a point whose previous posture was clear of them by more than kNearMm is
  // first solved ignoring them (as fast as without obstacles); a colliding result is solved
  // again from the same warm start with the clearance constraints
  constexpr double kNearMm = 1.0;
  if (w.body) sqp_free = std::make_unique<SqpStages>(w, false);

  // Warm start: the given configuration or the straight rest posture, in bounds
  Configuration q0 =
      initial.size() == kVarsPerSegment * model.segment_count() ? initial : rest_posture(model);
  Eigen::VectorXd x(L.m);
  L.to_x(q0, &x);
  L.clamp(&x);
  // The two previous solutions (for the first-order predictor of the warm start)
  Eigen::VectorXd x_last = x, x_last2 = x;
  int solved_in_a_row = 0;
  double last_gap = w.min_gap(x);
  std::vector<char> straight_start(static_cast<std::size_t>(L.segments));

  const std::size_t total = path.size();
  const std::size_t report_every = std::max<std::size_t>(1, (total + 99) / 100);
  const int polish_iterations = std::max(20, options.max_iterations / 4);

  for (std::size_t i = 0; i < total; ++i) {
    const auto start = std::chrono::steady_clock::now();
    IkPoint& pt = track.points[i];
    pt.t_s = path.t_s[i];
    pt.target_mm = path.p_mm[i];
    if (model.planar()) pt.target_mm.z() = 0.0;
    w.target = pt.target_mm;
    w.invalidate();
    int iterations = 0;
    // Warm start: the previous solution, extrapolated along the path when the two previous
    // points converged (x_k ~ 2 x_{k-1} - x_{k-2}: the targets move smoothly)
    if (options.extrapolate_warm_start && solved_in_a_row >= 2) {
      x = 2.0 * x_last - x_last2;
      L.clamp(&x);
    }

    bool closed_form_done = false;
    if (options.solver == IkSolverKind::Analytic) {
      // Closed form; out of bounds falls back to the closest reachable posture (DLS)
      Configuration qc;
      L.to_q(x.data(), &w.q);
      if (closed_form_ik(model, w.target, model.planar() ? 0.0 : w.q[2], &qc)) {
        L.to_x(qc, &x);
        L.clamp(&x);
        iterations = 1;
        closed_form_done = true;
        w.evaluate(x.data());
      }
    }
    bool singular = false;
    if (!closed_form_done) {
      reseed_straight_segments(w, x);
      w.x_prev = x;
      w.evaluate(x.data());
      for (int s = 0; s < L.segments; ++s)
        straight_start[static_cast<std::size_t>(s)] = straight(L, x, s);
      if (w.body && last_gap > options.clearance_mm + kNearMm) {
        Eigen::VectorXd x_free = x;
        iterations += local_solve(w, sqp_free.get(), x_free, polish_iterations, false);
        if (w.collision_free(x_free)) {
          x.swap(x_free);
        } else {
          w.evaluate(x.data());
          iterations += local_solve(w, sqp.get(), x, polish_iterations, true);
        }
      } else {
        iterations += local_solve(w, sqp.get(), x, polish_iterations, true);
      }
      // The local solve left a segment straight that started straight
      for (int s = 0; s < L.segments; ++s)
        singular = singular || (straight_start[static_cast<std::size_t>(s)] && straight(L, x, s));
    }

    // Global fallback: when the local solve missed (or collides, or sat on the singularity)
    w.evaluate(x.data());
    const bool local_ok = w.pos_error <= options.tolerance_mm && (!w.body || w.collision_free(x));
    const bool search =
        options.global == GlobalSearch::Always ||
        (options.global == GlobalSearch::Auto && !closed_form_done && (!local_ok || singular));
    bool searched_elsewhere = false;
    if (search) {
      const SearchOutcome s = global_search(w, *sqp, x_last, x);
      pt.restarts = s.restarts;
      iterations += s.evaluations;
      searched_elsewhere = !s.local_kept;
      x = s.x;
      if (searched_elsewhere) iterations += secondary_stages(w, *sqp, x, polish_iterations, true);
    }
    if (w.min_pressure && !searched_elsewhere)
      iterations += secondary_stages(w, *sqp, x, polish_iterations, false);
    // A colliding posture is never returned: the previous one stays when nothing better is free
    const bool kept_previous = w.body && !w.collision_free(x) && w.collision_free(x_last);
    if (kept_previous) x = x_last;

    // Bookkeeping (reported q canonical: theta >= 0 where the bounds say so)
    w.evaluate(x.data());
    const bool reached = w.pos_error <= options.tolerance_mm;
    // After a fallback the previous points lie on another branch: no extrapolation through it
    solved_in_a_row = reached ? (search ? 1 : solved_in_a_row + 1) : 0;
    x_last2.swap(x_last);
    x_last = x;
    pt.q = Configuration(kVarsPerSegment * model.segment_count());
    pt.q.setZero();
    L.to_q(x.data(), &pt.q);
    canonicalise(model, L, &pt.q);
    pt.tip_mm = w.jac.tip();
    if (model.planar()) pt.tip_mm.z() = 0.0;
    pt.error_mm = (pt.target_mm - pt.tip_mm).norm();
    pt.converged = std::isfinite(pt.error_mm) && pt.error_mm <= options.tolerance_mm;
    pt.iterations = iterations;
    pt.secondary_error = w.secondary ? w.sec_error : 0.0;
    pt.secondary_met = !w.secondary || w.sec_error <= options.secondary_tolerance_rad;
    if (w.body) pt.clearance_mm = last_gap = w.min_gap(x);
    if (w.pressure) pt.static_pressure_pa = w.pressures(x);
    pt.reason = pt.converged    ? IkReason::Converged
                : kept_previous ? IkReason::Blocked
                                : classify(w, x);
    w.evaluate(x.data());
    pt.solve_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    if (options.on_progress && ((i + 1) % report_every == 0 || i + 1 == total))
      options.on_progress(i + 1, total);
  }
  return track;
}

// ---------------------------------------------------------------------------------------------
// [Public]

const char* to_string(IkSolverKind kind) { return name_of(kind); }

const char* to_string(GlobalSearch mode) { return name_of(mode); }

const char* to_string(IkReason reason) {
  switch (reason) {
    case IkReason::Converged:
      return "converged";
    case IkReason::OutsideWorkspace:
      return "outside_workspace";
    case IkReason::Blocked:
      return "blocked";
    case IkReason::IterationLimit:
      return "iteration_limit";
  }
  return "unknown";
}

Status validate_ik(const RobotModel& model, const IkConfig& o) {
  if (model.segment_count() < 1)
    return invalid_input("robot.segments: at least one segment is needed");
  if (o.solver == IkSolverKind::Analytic && model.segment_count() != 1)
    return invalid_input(
        "ik.solver: \"analytic\" is the closed form of one segment, the robot has " +
        std::to_string(model.segment_count()) + " (expected sqp or dls)");
  if (o.secondary == SecondaryTask::TipAngle && !model.planar())
    return invalid_input(
        "ik.secondary.kind: tip_angle needs a planar robot (dimension = 2; expected tip_direction)");
  if (o.secondary == SecondaryTask::TipDirection && model.planar())
    return invalid_input(
        "ik.secondary.kind: tip_direction needs a spatial robot (dimension = 3; expected tip_angle)");
  if (o.secondary == SecondaryTask::TipDirection && !(o.secondary_direction.norm() > 0.0))
    return invalid_input("ik.secondary.direction: must be a non-zero vector");
  if (!(o.tolerance_mm > 0.0)) return invalid_input("ik.tolerance_mm: must be > 0");
  if (o.max_iterations < 1) return invalid_input("ik.max_iterations: must be >= 1");
  if (o.restarts < 0) return invalid_input("ik.restarts: must be >= 0");
  if (o.restart_solutions < 1) return invalid_input("ik.restart_solutions: must be >= 1");
  if (o.secondary == SecondaryTask::MinPressure) {
    if (!o.static_pressure)
      return invalid_input(
          "ik.secondary.kind: min_pressure needs the static model ([dynamics] and [actuator] tables)");
    if (o.static_pressure->actuator.kind != ActuationKind::Bellows)
      return invalid_input(
          "ik.secondary.kind: min_pressure needs bellows (actuator.kind = \"bellows\")");
  }
  if (!(model.radius_mm >= 0.0) || !std::isfinite(model.radius_mm))
    return invalid_input("robot.radius_mm: must be >= 0");
  if (!(o.clearance_mm >= 0.0) || !std::isfinite(o.clearance_mm))
    return invalid_input("ik.clearance_mm: must be >= 0");
  if (!o.obstacles.empty()) {
    if (o.solver != IkSolverKind::Sqp)
      return invalid_input(
          std::string(
              "ik.solver: obstacles need \"sqp\" (the clearance is an SLSQP constraint), got \"") +
          to_string(o.solver) + "\"");
    if (Status s = validate_obstacles(o.obstacles); !s.ok()) return s;
  }
  return Status::success();
}

bool closed_form_ik(const RobotModel& model, const Eigen::Vector3d& target, double phi_near,
                    Configuration* q) {
  SOFTIK_CHECK(model.segment_count() == 1, "expected 1 segment, got " << model.segment_count());
  const SegmentSpec& s = model.segments[0];
  *q = Configuration::Zero(3);
  double theta, l, phi;
  if (model.planar()) {
    // Planar: internal frame x = Y (bending), z = X (tangent); theta signed
    const double X = target.x(), Y = target.y();
    theta = 2.0 * std::atan2(Y, X);
    l = std::abs(Y) < 1e-300 ? X : (X * X + Y * Y) / (2.0 * Y) * theta;
    phi = 0.0;
  } else {
    const double r = std::hypot(target.x(), target.y()), z = target.z();
    if (r < 1e-300) {
      theta = 0.0;
      l = z;
      phi = phi_near;
    } else {
      theta = 2.0 * std::atan2(r, z);
      l = (r * r + z * z) / (2.0 * r) * theta;
      phi = std::atan2(target.y(), target.x());
      phi += 2 * kPi * std::round((phi_near - phi) / (2 * kPi));
    }
  }
  // With compensation dL extends the arc; without it, L + dL is the chord sum l / c(theta, n)
  const double dL =
      model.compensate_drift ? l - s.length_mm : l / drift_factor(theta, model.links) - s.length_mm;
  (*q) << dL, theta, phi;
  const double eps = 1e-12;
  return std::isfinite(dL) && l > 0.0 && dL >= s.extension_min_mm - eps &&
         dL <= s.extension_max_mm + eps && theta >= s.bending_min_rad - eps &&
         theta <= s.bending_max_rad + eps;
}

}  // namespace softik::core
