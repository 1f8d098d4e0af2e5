// Static pressures and the min_pressure secondary task. The claims are relative to the dynamic
// model (whatever its K and G are): the pressures hold the posture (H u = K q + G at rest), and
// min_pressure lowers |u| against kind = none on a redundant robot while every point stays
// within the position tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "core/actuator.hpp"
#include "core/dynamics.hpp"
#include "core/ik_solver.hpp"
#include "core/kinematics.hpp"
#include "core/static_pressure.hpp"
#include "ik_test_paths.hpp"

namespace softik::core {
namespace {

// Two of the authors' actuators (64.4 mm) in the range their bellows reach under 0 to 100 kPa in
// the authors' model (0.09 mm of extension, about 60 deg of bending); the default limits
// (dL +-6.44 mm, theta up to 140 deg) would ask for static pressures of 10 to 20 MPa.
RobotModel two_segments() {
  RobotModel m;
  m.segments.assign(2, SegmentSpec{});
  for (SegmentSpec& s : m.segments) {
    s.extension_min_mm = -0.1;
    s.extension_max_mm = 0.1;
    s.bending_max_rad = 60.0 * M_PI / 180.0;
  }
  return m;
}

TEST(StaticPressure, PressuresHoldThePostureAtRestInTheDynamicModel) {
  const RobotModel m = two_segments();
  const StaticPressureSpec spec;  // published parameters, three bellows per segment
  StaticPressureModel model(m, spec);
  const PccDynamics dyn(m, spec.dynamics);
  const Eigen::MatrixXd H = input_map(spec.actuator, m.segment_count(), m.planar());
  test_paths::SplitMix64 rng{5};
  for (int trial = 0; trial < 10; ++trial) {
    Configuration q(6);
    q << rng.uniform(-6, 6), rng.uniform(0.05, 2.0), rng.uniform(-3, 3), rng.uniform(-6, 6),
        rng.uniform(0.05, 2.0), rng.uniform(-3, 3);
    const Eigen::VectorXd u = model.evaluate(q);
    ASSERT_EQ(u.size(), 6);
    // At rest (qd = qdd = 0, no creep) the equation of motion is K q + G = H u
    DynamicsData terms(dyn);
    const Eigen::VectorXd s = to_dynamics_state(m, q);
    dyn.evaluate(s, Eigen::VectorXd::Zero(s.size()), PccDynamics::kForcesOnly, terms);
    const Eigen::VectorXd residual = H * u - (terms.Kq + terms.G);
    EXPECT_LE(residual.norm(), 1e-9 * (terms.Kq + terms.G).norm()) << trial;
  }
}

TEST(StaticPressure, MinPressureLowersThePressureNormAgainstNoneAndKeepsThePosition) {
  const RobotModel m = two_segments();
  // A smooth reachable path (postures in bounds), 3 position equations for 6 unknowns
  // 60 points under the sanitizers too: on their 10-point path 5 were lower, and "more than half"
  // is a statement about the path, not about the build
  const test_paths::PosturePath gen = test_paths::smooth_posture_path(m, 60, 9, 1.0);
  IkConfig none;
  none.static_pressure = StaticPressureSpec{};
  IkConfig minp = none;
  minp.secondary = SecondaryTask::MinPressure;
  ASSERT_TRUE(validate_ik(m, minp).ok());
  const IkTrack a = solve_track(m, none, gen.path);
  const IkTrack b = solve_track(m, minp, gen.path);
  StaticPressureModel model(m, StaticPressureSpec{});
  double sum_none = 0.0, sum_min = 0.0;
  int lower = 0;
  for (std::size_t k = 0; k < a.points.size(); ++k) {
    const IkPoint& pa = a.points[k];
    const IkPoint& pb = b.points[k];
    ASSERT_TRUE(pb.converged) << k;
    EXPECT_LE((tip_position(m, pb.q) - pb.target_mm).norm(), minp.tolerance_mm) << k;
    // The reported pressures are the model's at the reported posture
    ASSERT_EQ(pb.static_pressure_pa.size(), 6);
    EXPECT_LE((pb.static_pressure_pa - model.evaluate(pb.q)).norm(),
              1e-6 * (1.0 + pb.static_pressure_pa.norm()));
    sum_none += pa.static_pressure_pa.norm();
    sum_min += pb.static_pressure_pa.norm();
    lower += pb.static_pressure_pa.norm() < pa.static_pressure_pa.norm();
  }
  EXPECT_LT(sum_min, 0.9 * sum_none) << "mean |u|: min_pressure " << sum_min / a.points.size()
                                     << " Pa, none " << sum_none / a.points.size() << " Pa";
  // Measured (authors' model, 60 points): mean |u| 184 kPa against 259 kPa, lower at 34 of 60.
  // Stage P is poorly scaled for this actuator (0.1 mm of extension costs ~300 kPa, a radian of
  // bending ~100 kPa; x is in fractions of L and rad) and at some points stays at the extension
  // bound the position stage left it on; with the old, 250x softer elongation it won at 57 of 60.
  EXPECT_GT(lower, static_cast<int>(a.points.size()) / 2) << lower << " of " << a.points.size();
}

TEST(StaticPressure, MinPressureNeedsTheStaticModelWithBellows) {
  const RobotModel m = two_segments();
  IkConfig o;
  o.secondary = SecondaryTask::MinPressure;
  EXPECT_FALSE(validate_ik(m, o).ok());
  o.static_pressure = StaticPressureSpec{};
  EXPECT_TRUE(validate_ik(m, o).ok());
  o.static_pressure->actuator.kind = ActuationKind::Direct;
  EXPECT_FALSE(validate_ik(m, o).ok());
}

}  // namespace
}  // namespace softik::core
