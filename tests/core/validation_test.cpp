// The model against the real actuator's measured data (scenes/paper/data, README there): the
// authors' two validations, with their error definitions as their scripts compute them
// (reproduced under GNU Octave: scenes/paper/data/README.md), softik's figure beside theirs.
//   open loop (val_1_link_openloop.m): RMS over the model's samples of |e|, e the 2-vector
//     difference between Rx(-0.5 rad) [0, ky, -kx] (components 2, 3) and the measured
//     (kx - 0.36, ky - 0.1); theirs 0.3728 1/m (creep on, 25 Hz).
//   free oscillation (val_1_link_natural.m): RMS over the model's samples of the bending angle
//     l0 (1 + eps) ky (deg) minus the measured one; theirs 0.3300 deg with creep, 3.09 without.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/measured.hpp"
#include "core/simulation.hpp"

namespace softik::core {
namespace {

std::vector<std::vector<double>> read_csv(const std::string& name) {
  const std::string path = std::string(SOFTIK_SOURCE_DIR) + "/scenes/paper/data/" + name;
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::vector<std::vector<double>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  return rows;
}

// Column c of rows at time t (column 0), linearly interpolated.
double interpolate(const std::vector<std::vector<double>>& rows, double t, int c) {
  if (t <= rows.front()[0]) return rows.front()[c];
  if (t >= rows.back()[0]) return rows.back()[c];
  std::size_t lo = 0, hi = rows.size() - 1;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (rows[mid][0] <= t ? lo : hi) = mid;
  }
  const double w = (t - rows[lo][0]) / (rows[hi][0] - rows[lo][0]);
  return (1 - w) * rows[lo][c] + w * rows[hi][c];
}

// The authors' actuator: one 64 mm segment, their parameters (softik's defaults).
RobotModel actuator() {
  RobotModel m;
  m.segments.assign(1, SegmentSpec{});
  m.segments[0].length_mm = 64.0;
  return m;
}

struct OpenLoopFigures {
  double rms, max;
};

OpenLoopFigures open_loop(double rate_hz, bool creep, MassConvention mc) {
  const auto rows = read_csv("caasenbrood-openloop-p123.csv");
  SimulationConfig cfg;
  cfg.rate_hz = rate_hz;
  cfg.dynamics.creep = creep;
  cfg.dynamics.mass_convention = mc;
  cfg.controller.mode = ControllerMode::Pressures;
  for (const auto& r : rows) {
    cfg.pressures.t_s.push_back(r[0]);
    cfg.pressures.u_pa.push_back(Eigen::Vector3d(r[1], r[2], r[3]));
  }
  Result<SimLog> sim = simulate(actuator(), cfg, IkTrack{});
  EXPECT_TRUE(sim.ok());
  const SimLog& log = sim.value();
  EXPECT_FALSE(log.failed) << log.failure;
  const double a = -0.5, c = std::cos(a), s = std::sin(a);
  double sum2 = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const double kx = log.q[i][1], ky = log.q[i][2];
    const double mx = c * ky + s * kx, my = s * ky - c * kx;  // Rx(a) [0, ky, -kx], rows 2, 3
    const double ex = mx - (interpolate(rows, log.t_s[i], 4) - 0.36);
    const double ey = my - (interpolate(rows, log.t_s[i], 5) - 0.1);
    const double e2 = ex * ex + ey * ey;
    sum2 += e2;
    worst = std::max(worst, std::sqrt(e2));
  }
  const OpenLoopFigures inline_figures{std::sqrt(sum2 / static_cast<double>(log.size())), worst};
  // core/measured.hpp's comparison (what scenes' [compare] uses) gives the same figures.
  MeasuredRecord rec;
  for (const auto& r : rows) {
    rec.t_s.push_back(r[0]);
    rec.value.emplace_back(r[4], r[5]);
  }
  const PccDynamics dyn(actuator(), cfg.dynamics);
  const Result<MeasuredComparison> cmp = compare_with_measured(log, dyn, MeasuredSpec{}, rec);
  EXPECT_TRUE(cmp.ok());
  if (cmp.ok()) {
    EXPECT_EQ(cmp.value().t_s.size(), log.size());
    EXPECT_NEAR(cmp.value().rms_error, inline_figures.rms, 1e-12);
    EXPECT_NEAR(cmp.value().max_error, inline_figures.max, 1e-12);
  }
  return inline_figures;
}

double oscillation(double rate_hz, bool creep, MassConvention mc) {
  const auto rows = read_csv("caasenbrood-oscillation-b17.csv");
  SimulationConfig cfg;
  cfg.rate_hz = rate_hz;
  cfg.dynamics.creep = creep;
  cfg.dynamics.mass_convention = mc;
  cfg.controller.mode = ControllerMode::Pressures;
  cfg.pressures.t_s = {0.0, 0.6};
  cfg.pressures.u_pa = StateRows{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  cfg.initial_state = Eigen::Vector3d(0.0, 0.0, 4.6);
  cfg.initial_creep = Eigen::Vector3d(0.0, 0.0, 1e-4);
  Result<SimLog> sim = simulate(actuator(), cfg, IkTrack{});
  EXPECT_TRUE(sim.ok());
  const SimLog& log = sim.value();
  EXPECT_FALSE(log.failed) << log.failure;
  double sum2 = 0.0;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const double beta = 0.064 * (1 + log.q[i][0]) * log.q[i][2] * 180.0 / M_PI;
    const double e = beta - interpolate(rows, log.t_s[i], 1);
    sum2 += e * e;
  }
  const double inline_rms = std::sqrt(sum2 / static_cast<double>(log.size()));
  MeasuredRecord rec;
  for (const auto& r : rows) {
    rec.t_s.push_back(r[0]);
    rec.value.emplace_back(r[1], 0.0);
  }
  MeasuredSpec spec;
  spec.quantity = MeasuredQuantity::BendingAngle;
  spec.offsets[0] = 0.0;
  const PccDynamics dyn(actuator(), cfg.dynamics);
  const Result<MeasuredComparison> cmp = compare_with_measured(log, dyn, spec, rec);
  EXPECT_TRUE(cmp.ok());
  if (cmp.ok()) EXPECT_NEAR(cmp.value().rms_error, inline_rms, 1e-12);
  return inline_rms;
}

// compare_with_measured on numbers worked by hand: two rows, a record of three.
TEST(MeasuredComparison, MapsToTheSensorFrameInterpolatesAndAverages) {
  SimLog log;
  log.t_s = {0.5, 1.5, 9.0};  // the last row lies outside the record and is left out
  log.q = StateRows{Eigen::Vector3d(0.0, 1.0, 2.0), Eigen::Vector3d(0.1, -1.0, 0.0),
                    Eigen::Vector3d(0.0, 0.0, 0.0)};
  MeasuredRecord rec;
  rec.t_s = {0.0, 1.0, 2.0};
  rec.value = {Eigen::Vector2d(1.0, 1.0), Eigen::Vector2d(3.0, 1.0), Eigen::Vector2d(3.0, -1.0)};
  const PccDynamics dyn(actuator(), DynamicsConfig{});
  MeasuredSpec spec;
  spec.rotation_rad = M_PI / 2;  // Rx(90 deg) [0, ky, -kx] = [0, kx, ky]
  spec.offsets[0] = 1.0;
  spec.offsets[1] = 0.0;
  const Result<MeasuredComparison> r = compare_with_measured(log, dyn, spec, rec);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r.value().t_s.size(), 2u);
  // t = 0.5: simulated (1, 2), measured (2, 1) - (1, 0) = (1, 1): error 1.
  // t = 1.5: simulated (-1, 0), measured (3, 0) - (1, 0) = (2, 0): error 3.
  EXPECT_NEAR(r.value().simulated[0][0], 1.0, 1e-15);
  EXPECT_NEAR(r.value().simulated[0][1], 2.0, 1e-15);
  EXPECT_NEAR(r.value().measured[1][0], 2.0, 1e-15);
  EXPECT_NEAR(r.value().rms_error, std::sqrt((1.0 + 9.0) / 2.0), 1e-14);
  EXPECT_NEAR(r.value().max_error, 3.0, 1e-14);
  // Bending angle: l0 (1 + eps) ky in degrees at psi = 90 deg.
  spec.quantity = MeasuredQuantity::BendingAngle;
  spec.offsets[0] = 0.0;
  const Result<MeasuredComparison> b = compare_with_measured(log, dyn, spec, rec);
  ASSERT_TRUE(b.ok());
  EXPECT_NEAR(b.value().simulated[0][0], 0.064 * 2.0 * 180.0 / M_PI, 1e-12);
  EXPECT_NEAR(b.value().measured[0][0], 2.0, 1e-15);
  // Bad input
  rec.t_s = {0.0, 0.0, 2.0};
  EXPECT_FALSE(compare_with_measured(log, dyn, spec, rec).ok());
  spec.segment = 1;
  rec.t_s = {0.0, 1.0, 2.0};
  EXPECT_FALSE(compare_with_measured(log, dyn, spec, rec).ok());
}

TEST(Validation, OpenLoopCurvatureIsNoWorseThanTheAuthorsModel) {
  const OpenLoopFigures ours = open_loop(25.0, true, MassConvention::Code);
  const OpenLoopFigures conserving = open_loop(25.0, true, MassConvention::Conserving);
  const OpenLoopFigures fine = open_loop(250.0, true, MassConvention::Code);
  std::printf("open loop, RMS |e| (1/m): ours %.4f (max %.3f) at 25 Hz, creep; theirs 0.3728\n",
              ours.rms, ours.max);
  std::printf("  mass-conserving variant %.4f; at 250 Hz %.4f\n", conserving.rms, fine.rms);
  RecordProperty("open_loop_rms_per_m", std::to_string(ours.rms));
  EXPECT_LE(ours.rms, 0.37);
}

TEST(Validation, FreeOscillationBendingAngleWithinFourTenthsOfADegree) {
  const double ours = oscillation(300.0, true, MassConvention::Code);
  const double no_creep = oscillation(300.0, false, MassConvention::Code);
  const double conserving = oscillation(300.0, true, MassConvention::Conserving);
  const double fine = oscillation(3000.0, true, MassConvention::Code);
  std::printf(
      "free oscillation, RMS (deg): ours %.4f with creep (theirs 0.3300), %.4f without "
      "(theirs 3.0903)\n  mass-conserving variant %.4f; at 3 kHz %.4f\n",
      ours, no_creep, conserving, fine);
  RecordProperty("oscillation_rms_deg", std::to_string(ours));
  EXPECT_LE(ours, 0.4);
  EXPECT_GT(no_creep, 2.0 * ours);  // the creep states are what makes it fit
}

}  // namespace
}  // namespace softik::core
