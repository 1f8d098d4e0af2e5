// The sampled workspace against closed forms: one segment's (r, z) region (MATH.md section 4) is
// bounded by the arcs of the shortest and longest segment and the ray of the largest bend; its
// revolved volume and planar area are integrated numerically here, independently of the code.
#include "core/workspace.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>

#include "core/kinematics.hpp"

namespace softik::core {
namespace {

constexpr double kPi = std::numbers::pi;

RobotModel one_segment(int dimension) {
  RobotModel m;  // the default scene's segment: 64.4 mm, +-6.44 mm, 0..140 deg (planar +-140 deg)
  m.dimension = dimension;
  m.links = 6;
  SegmentSpec s;
  if (dimension == 2) s.bending_min_rad = -s.bending_max_rad;
  m.segments.push_back(s);
  return m;
}

// Simpson's rule with n (even) intervals.
template <class F>
double simpson(F f, double a, double b, int n = 20000) {
  const double h = (b - a) / n;
  double sum = f(a) + f(b);
  for (int k = 1; k < n; ++k) sum += f(a + k * h) * (k % 2 ? 4 : 2);
  return sum * h / 3;
}

// In the (r, z) half plane the tip of an arc of length l bent by theta lies at distance
// l sin(a)/a from the base in the direction a = theta/2 from the axis: for each a the reachable
// distances form [l_min, l_max] sin(a)/a. Revolved: V = int 2 pi r dA = (2 pi / 3)
// (l_max^3 - l_min^3) int sin(a) (sin(a)/a)^3 da; the planar region (a signed) has area
// (l_max^2 - l_min^2) / 2 int (sin(a)/a)^2 da.
double sinc(double a) { return a == 0.0 ? 1.0 : std::sin(a) / a; }

double one_segment_volume(const SegmentSpec& s) {
  const double lmin = s.length_mm + s.extension_min_mm, lmax = s.length_mm + s.extension_max_mm;
  const double integral = simpson([](double a) { return std::sin(a) * std::pow(sinc(a), 3); },
                                  s.bending_min_rad / 2, s.bending_max_rad / 2);
  return 2 * kPi / 3 * (std::pow(lmax, 3) - std::pow(lmin, 3)) * integral;
}

double one_segment_area(const SegmentSpec& s) {
  const double lmin = s.length_mm + s.extension_min_mm, lmax = s.length_mm + s.extension_max_mm;
  const double integral = simpson([](double a) { return std::pow(sinc(a), 2); },
                                  s.bending_min_rad / 2, s.bending_max_rad / 2);
  return 0.5 * (lmax * lmax - lmin * lmin) * integral;
}

// The region's boundary as polylines: both arcs, the ray at the largest bend (and the ray at the
// smallest when it is not the axis).
std::vector<std::vector<Eigen::Vector2d>> one_segment_boundary(const SegmentSpec& s) {
  const double lmin = s.length_mm + s.extension_min_mm, lmax = s.length_mm + s.extension_max_mm;
  const auto point = [](double l, double theta) {
    const double a = theta / 2;
    return Eigen::Vector2d(l * sinc(a) * std::sin(a), l * sinc(a) * std::cos(a));
  };
  std::vector<std::vector<Eigen::Vector2d>> out(s.bending_min_rad > 0 ? 4 : 3);
  const int n = 4000;
  for (int k = 0; k <= n; ++k) {
    const double t = s.bending_min_rad + (s.bending_max_rad - s.bending_min_rad) * k / n;
    out[0].push_back(point(lmin, t));
    out[1].push_back(point(lmax, t));
    const double l = lmin + (lmax - lmin) * k / n;
    out[2].push_back(point(l, s.bending_max_rad));
    if (out.size() == 4) out[3].push_back(point(l, s.bending_min_rad));
  }
  return out;
}

double distance_to_polylines(const Eigen::Vector2d& p,
                             const std::vector<std::vector<Eigen::Vector2d>>& lines) {
  double best = 1e300;
  for (const auto& line : lines)
    for (std::size_t k = 1; k < line.size(); ++k) {
      const Eigen::Vector2d a = line[k - 1], d = line[k] - a;
      const double t = std::clamp((p - a).dot(d) / std::max(d.squaredNorm(), 1e-300), 0.0, 1.0);
      best = std::min(best, (a + t * d - p).norm());
    }
  return best;
}

const Workspace& default_one_segment() {
  static const Workspace ws = compute_workspace(one_segment(3), WorkspaceOptions{});
  return ws;
}

TEST(Workspace, RegionCellsCountTheGridAndSaturateForAHugeReach) {
  // One 3D segment reaching at most 64.4 + 6.44 mm: n = ceil(2 * reach / 1) + 2 cells a side,
  // half of them (plus one) across the radius.
  RobotModel m = one_segment(3);
  const double n = std::ceil(2.0 * (64.4 + 6.44)) + 2;
  EXPECT_NEAR(static_cast<double>(workspace_region_cells(m, 1.0)), (n / 2 + 1) * n, 2.0 * n);
  // The fuzzer's scene: an extension bound of 8.9e63 mm (the old cast was undefined behaviour).
  m.segments[0].extension_max_mm = 8.9e63;
  EXPECT_EQ(workspace_region_cells(m, 1.0), std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(workspace_region_cells(one_segment(2), std::nan("")),
            std::numeric_limits<std::int64_t>::max());
}

TEST(Workspace, OneSegmentVolumeAtTheDefaultsIsTheRevolvedRegionTo2Percent) {
  const Workspace& ws = default_one_segment();
  const double expected = one_segment_volume(one_segment(3).segments[0]);
  EXPECT_NEAR(ws.volume_mm3, expected, 0.02 * expected);
  // Tighter in fact (the figure the notes quote)
  EXPECT_NEAR(ws.volume_mm3, expected, 0.002 * expected);
  std::cout << "volume " << ws.volume_mm3 << " mm^3 vs " << expected << " ("
            << 100 * (ws.volume_mm3 / expected - 1) << " %), uncorrected " << ws.region_measure.raw
            << ", voxels " << (ws.voxel_measure ? ws.voxel_measure->corrected : 0.0)
            << " (uncorrected " << (ws.voxel_measure ? ws.voxel_measure->raw : 0.0) << ")\n";
  // The uncorrected occupancy overestimates by the boundary cells
  EXPECT_GT(ws.region_measure.raw, ws.volume_mm3);
  EXPECT_TRUE(ws.warnings.empty()) << ws.warnings.front();
}

TEST(Workspace, OneSegmentVoxelCrossCheckAgrees) {
  const Workspace& ws = default_one_segment();
  ASSERT_TRUE(ws.voxel_measure.has_value());
  const double expected = one_segment_volume(one_segment(3).segments[0]);
  EXPECT_NEAR(ws.voxel_measure->corrected, expected, 0.03 * expected);
}

TEST(Workspace, OneSegmentBoundaryIsTheClosedFormToOneCell) {
  const Workspace& ws = default_one_segment();
  const double h = ws.options.voxel_mm;
  // Contours of the x-z slice (the profile mirrored, so that the axis is no boundary)
  const auto contours = boundary_contours(mirrored_profile(ws.region));
  const auto exact = one_segment_boundary(one_segment(3).segments[0]);
  // Every exact boundary point (away from the axis) lies within one cell of the sampled contour,
  double worst = 0.0;
  for (const auto& line : exact)
    for (const Eigen::Vector2d& p : line)
      if (p.x() >= 2 * h) worst = std::max(worst, distance_to_polylines(p, contours));
  EXPECT_LE(worst, h);
  // and every contour vertex on the right (x >= 2h) within one cell of the exact boundary
  double worst_back = 0.0;
  int vertices = 0;
  for (const auto& c : contours)
    for (const Eigen::Vector2d& v : c)
      if (v.x() >= 2 * h) {
        worst_back = std::max(worst_back, distance_to_polylines(v, exact));
        ++vertices;
      }
  EXPECT_LE(worst_back, h);
  EXPECT_GT(vertices, 150);
  std::cout << "boundary vs closed form: exact -> contour " << worst << " mm, contour -> exact "
            << worst_back << " mm (" << vertices << " vertices, cell " << h << " mm)\n";
}

TEST(Workspace, PlanarOneSegmentAreaIsTheClosedFormTo2Percent) {
  const Workspace ws = compute_workspace(one_segment(2), WorkspaceOptions{});
  const double expected = one_segment_area(one_segment(2).segments[0]);
  EXPECT_NEAR(ws.area_mm2, expected, 0.02 * expected);
  EXPECT_EQ(ws.volume_mm3, 0.0);
  std::cout << "planar area " << ws.area_mm2 << " mm^2 vs " << expected << " ("
            << 100 * (ws.area_mm2 / expected - 1) << " %), uncorrected " << ws.region_measure.raw
            << "\n";
}

TEST(Workspace, RowsAreTheirConfigurationsForwardKinematics) {
  const Workspace& ws = default_one_segment();
  ASSERT_EQ(ws.rows.size(), 100000u);
  for (const WorkspaceRow& r : ws.rows) {
    const Eigen::Vector3d tip = tip_position(ws.robot, r.q);
    ASSERT_LT((r.sample.tip_mm - tip).norm(), 1e-12) << r.q.transpose();
  }
}

TEST(VoxelGrid, CountsSaturateAndMergedGridsAddCellByCell) {
  // Each thread keeps its own grid; merging two must give what one grid of all samples gives.
  VoxelGrid a = VoxelGrid::make(Eigen::Vector3d::Zero(), 1.0, 4, 4, 4);
  VoxelGrid b = VoxelGrid::make(Eigen::Vector3d::Zero(), 1.0, 4, 4, 4);
  for (int n = 0; n < 200; ++n) a.add({0.5, 0.5, 0.5}), b.add({0.5, 0.5, 0.5});
  a.add({3.5, 2.5, 1.5});
  b.add({1.5, 1.5, 1.5});
  b.add({9.0, -9.0, 2.5});  // outside: clamped into the border cell (3, 0, 2)
  EXPECT_EQ(a.count[a.index(0, 0, 0)], 200);
  a.merge(b);
  EXPECT_EQ(a.count[a.index(0, 0, 0)], 255);  // 400 saturates
  EXPECT_EQ(a.count[a.index(3, 2, 1)], 1);
  EXPECT_EQ(a.count[a.index(1, 1, 1)], 1);
  EXPECT_EQ(a.count[a.index(3, 0, 2)], 1);
  int occupied = 0;
  for (std::uint8_t c : a.count) occupied += c > 0;
  EXPECT_EQ(occupied, 4);
}

TEST(Workspace, ResultsDoNotDependOnTheThreadCount) {
  RobotModel m = one_segment(3);
  m.segments.push_back(m.segments[0]);
  WorkspaceOptions o;
  o.samples = 200000;
  o.voxel_mm = 2.0;
  o.rows = 1000;
  o.threads = 1;
  const Workspace a = compute_workspace(m, o);
  o.threads = 3;
  const Workspace b = compute_workspace(m, o);
  EXPECT_EQ(a.volume_mm3, b.volume_mm3);
  EXPECT_EQ(a.region.count, b.region.count);
  EXPECT_EQ(a.region.x_offset_sum, b.region.x_offset_sum);
  EXPECT_EQ(a.manipulability.median, b.manipulability.median);
  EXPECT_EQ(a.box_lo, b.box_lo);
  EXPECT_EQ(a.box_hi, b.box_hi);
  ASSERT_TRUE(a.voxel_measure && b.voxel_measure);
  EXPECT_EQ(a.voxel_measure->corrected, b.voxel_measure->corrected);
  for (std::size_t k = 0; k < a.rows.size(); ++k)
    ASSERT_EQ(a.rows[k].sample.tip_mm, b.rows[k].sample.tip_mm);
}

TEST(Workspace, DistributionsAreThoseOfTheSamples) {
  RobotModel m = one_segment(3);
  WorkspaceOptions o;
  o.samples = 50000;
  o.rows = 50000;  // every sample kept: the distribution can be recomputed from the rows
  o.voxel_mm = 2.0;
  const Workspace ws = compute_workspace(m, o);
  std::vector<double> w;
  for (const WorkspaceRow& r : ws.rows) w.push_back(r.sample.dexterity.manipulability);
  double sum = 0.0;
  for (double x : w) sum += x;
  std::sort(w.begin(), w.end());
  EXPECT_NEAR(ws.manipulability.mean, sum / w.size(), 1e-9 * sum / w.size());
  EXPECT_EQ(ws.manipulability.min, w.front());
  EXPECT_EQ(ws.manipulability.max, w.back());
  EXPECT_NEAR(ws.manipulability.median, w[w.size() / 2], 1e-4 * w.back());  // float storage
  EXPECT_NEAR(ws.manipulability.p95, w[static_cast<std::size_t>(0.95 * (w.size() - 1) + 0.5)],
              1e-4 * w.back());
}

TEST(Workspace, TargetsOutsideAreMarkedOutside) {
  const Workspace& ws = default_one_segment();
  const SegmentSpec s = one_segment(3).segments[0];
  const double lmax = s.length_mm + s.extension_max_mm, lmin = s.length_mm + s.extension_min_mm;
  const auto arc_tip = [](double l, double theta, double phi) {
    const double a = theta / 2, d = l * sinc(a);
    return Eigen::Vector3d(d * std::sin(a) * std::cos(phi), d * std::sin(a) * std::sin(phi),
                           d * std::cos(a));
  };
  // Beyond the longest straight segment, inside the shortest, bent past 140 deg: outside
  const Reach beyond = reach_of(ws, Eigen::Vector3d(0, 0, lmax + 3.0));
  EXPECT_FALSE(beyond.inside);
  EXPECT_NEAR(beyond.distance_mm, 3.0, 1.0);
  EXPECT_FALSE(reach_of(ws, Eigen::Vector3d(0, 0, lmin - 3.0)).inside);
  EXPECT_FALSE(reach_of(ws, arc_tip(64.4, 160.0 * kPi / 180, 1.0)).inside);
  EXPECT_FALSE(reach_of(ws, Eigen::Vector3d(0, 0, -10)).inside);
  EXPECT_FALSE(reach_of(ws, Eigen::Vector3d(500, 500, 500)).inside);
  // Reachable: the rest posture, a bent one, the extremes within the tolerance
  EXPECT_TRUE(reach_of(ws, Eigen::Vector3d(0, 0, 64.4)).inside);
  EXPECT_TRUE(reach_of(ws, arc_tip(60.0, 100.0 * kPi / 180, -2.0)).inside);
  EXPECT_TRUE(reach_of(ws, arc_tip(lmax, 140.0 * kPi / 180, 0.3)).inside);
  EXPECT_EQ(reach_of(ws, arc_tip(64.4, 70.0 * kPi / 180, 0.3)).distance_mm, 0.0);
  // A tolerance of 0 rejects what lies just past the sampled cells
  EXPECT_FALSE(reach_of(ws, Eigen::Vector3d(0, 0, lmax + 1.6), 0.0).inside);
}

TEST(Workspace, PlanarTargetsOfThePaperCircleAreInsideAndFarPointsOutside) {
  RobotModel m;
  m.dimension = 2;
  for (int i = 0; i < 4; ++i) {
    SegmentSpec s;
    s.bending_min_rad = -kPi / 2;
    s.bending_max_rad = kPi / 2;
    m.segments.push_back(s);
  }
  WorkspaceOptions o;
  o.samples = 300000;
  o.voxel_mm = 2.0;
  const Workspace ws = compute_workspace(m, o);
  for (double t = 0; t < 2 * kPi; t += 0.1)
    EXPECT_TRUE(
        reach_of(ws, Eigen::Vector3d(175 + 50 * std::cos(t), 100 + 50 * std::sin(t), 0)).inside)
        << t;
  EXPECT_FALSE(reach_of(ws, Eigen::Vector3d(4 * 70.84 + 5, 0, 0)).inside);  // past the full reach
  EXPECT_FALSE(reach_of(ws, Eigen::Vector3d(-250, 0, 0)).inside);
}

TEST(Workspace, DexterityAlongPosturesIsTheKernels) {
  const RobotModel m = one_segment(3);
  std::vector<Configuration> qs = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(3, 1.0, 0.5)};
  const std::vector<Dexterity> d = dexterity_along(m, qs);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].manipulability, 0.0);
  EXPECT_GT(d[1].manipulability, 100.0);
  EXPECT_GT(d[1].inverse_condition, 0.0);
}

TEST(Workspace, SliceHeightsAreRoundMultiples) {
  EXPECT_EQ(slice_heights(15.2, 71.0, 20.0), (std::vector<double>{20, 40, 60}));
  const std::vector<double> z = slice_heights(15.2, 71.0, 0.0);  // step 10
  EXPECT_EQ(z, (std::vector<double>{20, 30, 40, 50, 60, 70}));
  const std::vector<double> big = slice_heights(-180, 280, 0.0);  // step 100
  EXPECT_EQ(big, (std::vector<double>{-100, 0, 100, 200}));
  EXPECT_TRUE(slice_heights(1, 1, 0).empty());
}

}  // namespace
}  // namespace softik::core
