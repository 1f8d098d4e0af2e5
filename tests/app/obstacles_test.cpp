// Issue 11 through the app: the [ik] fallback keys, [robot] radius_mm, [[obstacles]] and
// min_pressure reach the Scene (or fail at file:line:col naming the key, exit 2), and `softik`
// writes what the IK found: ik.csv's restarts / clearance_mm / reason columns against an
// independent sphere-capsule distance, ik.json's counts, the report's list of unconverged points
// and the [checks] min_clearance_mm verdict.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "app/scene_loader.hpp"
#include "cli_support.hpp"
#include "core/kinematics.hpp"
#include "core/static_pressure.hpp"
#include "report/metrics.hpp"
#include "scene_text.hpp"

namespace softik::app {
namespace {
namespace fs = std::filesystem;

constexpr double kPi = std::numbers::pi;

using test::kBase3d;
using test::load_error;
using test::load_ok;
using test::starts_with;

// [keys] ----------------------------------------------------------------------------------------

TEST(ObstacleKeys, DefaultsAreTheCoreOnes) {
  const Scene s = load_ok(kBase3d);
  const core::IkConfig core_defaults;
  EXPECT_EQ(s.ik.global, core_defaults.global);
  EXPECT_EQ(s.ik.restarts, core_defaults.restarts);
  EXPECT_EQ(s.ik.restart_solutions, core_defaults.restart_solutions);
  EXPECT_EQ(s.ik.clearance_mm, 0.0);
  EXPECT_EQ(s.robot.radius_mm, 0.0);
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_TRUE(s.ik.obstacles.empty());
  EXPECT_FALSE(s.ik.static_pressure.has_value());
}

TEST(ObstacleKeys, EveryKindReachesTheIkConfig) {
  std::string text = kBase3d;
  text.insert(text.find("[[robot.segments]]"), "radius_mm = 4.5\n");
  const Scene s = load_ok(
      text +
      "[ik]\nglobal = \"always\"\nrestarts = 7\nrestart_solutions = 2\nclearance_mm = 1.5\n"
      "[[obstacles]]\nkind = \"sphere\"\ncenter_mm = [40, 0, 50]\nradius_mm = 10\n"
      "[[obstacles]]\nkind = \"capsule\"\na_mm = [70, -40, 20]\nb_mm = [70, 40, 20]\nradius_mm = 4\n"
      "[[obstacles]]\nkind = \"box\"\ncenter_mm = [-30, 0, 60]\nsize_mm = [10, 40, 60]\n"
      "rotation_deg = [10, 20, 30]\n"
      "[[obstacles]]\nkind = \"plane\"\npoint_mm = [0, 0, -5]\nnormal = [0, 0, 2]\n");
  EXPECT_EQ(s.robot.radius_mm, 4.5);
  EXPECT_EQ(s.ik.global, core::GlobalSearch::Always);
  EXPECT_EQ(s.ik.restarts, 7);
  EXPECT_EQ(s.ik.restart_solutions, 2);
  EXPECT_EQ(s.ik.clearance_mm, 1.5);
  ASSERT_EQ(s.ik.obstacles.size(), 4u);
  const auto& o = s.ik.obstacles;
  EXPECT_EQ(o[0].kind, core::ObstacleKind::Sphere);
  EXPECT_EQ(o[0].center_mm, Eigen::Vector3d(40, 0, 50));
  EXPECT_EQ(o[0].radius_mm, 10.0);
  EXPECT_EQ(o[1].kind, core::ObstacleKind::Capsule);
  EXPECT_EQ(o[1].a_mm, Eigen::Vector3d(70, -40, 20));
  EXPECT_EQ(o[1].b_mm, Eigen::Vector3d(70, 40, 20));
  EXPECT_EQ(o[1].radius_mm, 4.0);
  EXPECT_EQ(o[2].kind, core::ObstacleKind::Box);
  EXPECT_EQ(o[2].size_mm, Eigen::Vector3d(10, 40, 60));
  // R = Rz(30) Ry(20) Rx(10), built here from the elementary matrices.
  auto rx = [](double a) {
    Eigen::Matrix3d m;
    m << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
    return m;
  };
  auto ry = [](double a) {
    Eigen::Matrix3d m;
    m << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
    return m;
  };
  auto rz = [](double a) {
    Eigen::Matrix3d m;
    m << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
    return m;
  };
  const Eigen::Matrix3d want = rz(30 * kPi / 180) * ry(20 * kPi / 180) * rx(10 * kPi / 180);
  EXPECT_LT((o[2].rotation - want).norm(), 1e-14);
  EXPECT_EQ(o[3].kind, core::ObstacleKind::Plane);
  EXPECT_EQ(o[3].point_mm, Eigen::Vector3d(0, 0, -5));
  EXPECT_EQ(o[3].normal, Eigen::Vector3d(0, 0, 1));  // normalised on load
  // The resolved scene loads back to the same obstacles.
  const Scene again = load_ok(resolved_scene_toml(s));
  ASSERT_EQ(again.ik.obstacles.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(again.ik.obstacles[i].kind, o[i].kind);
    EXPECT_EQ(again.ik.obstacles[i].center_mm, o[i].center_mm);
    EXPECT_EQ(again.ik.obstacles[i].rotation, o[i].rotation) << i;
    EXPECT_EQ(again.ik.obstacles[i].normal, o[i].normal) << i;
  }
  EXPECT_EQ(again.ik.clearance_mm, 1.5);
  EXPECT_EQ(again.robot.radius_mm, 4.5);
}

TEST(ObstacleKeys, PlanarRobotsWriteTwoVectors) {
  std::string text = kBase3d;
  text.replace(text.find("dimension = 3"), 13, "dimension = 2");
  const Scene s =
      load_ok(text +
              "[[obstacles]]\nkind = \"sphere\"\ncenter_mm = [40, 20]\nradius_mm = 5\n"
              "[[obstacles]]\nkind = \"box\"\ncenter_mm = [-30, 10]\nsize_mm = [10, 4]\n"
              "[[obstacles]]\nkind = \"plane\"\npoint_mm = [0, -3]\nnormal = [0, 1]\n");
  ASSERT_EQ(s.ik.obstacles.size(), 3u);
  EXPECT_EQ(s.ik.obstacles[0].center_mm, Eigen::Vector3d(40, 20, 0));
  EXPECT_EQ(s.ik.obstacles[1].size_mm, Eigen::Vector3d(10, 4, 10));  // depth: the larger edge
  EXPECT_EQ(s.ik.obstacles[2].normal, Eigen::Vector3d(0, 1, 0));
}

TEST(ObstacleKeys, MinPressureGetsTheStaticModelOfTheScene) {
  const Scene s =
      load_ok(kBase3d + "[ik.secondary]\nkind = \"min_pressure\"\n[actuator]\nbellows = 4\n");
  EXPECT_EQ(s.ik.secondary, core::SecondaryTask::MinPressure);
  ASSERT_TRUE(s.ik.static_pressure.has_value());
  EXPECT_EQ(s.ik.static_pressure->actuator.bellows, 4);
  EXPECT_EQ(s.ik.static_pressure->actuator.kind, core::ActuationKind::Bellows);
  EXPECT_EQ(s.ik.static_pressure->dynamics.gravity_mps2, s.simulation.dynamics.gravity_mps2);
  EXPECT_TRUE(core::validate_ik(s.robot, s.ik).ok());
}

TEST(ObstacleKeyErrors, BadValuesNameTheirPlace) {
  struct Case {
    std::string text, prefix;
  };
  const std::vector<Case> cases = {
      {kBase3d + "[ik]\nglobal = \"sometimes\"\n",
       "t.toml:7:10: ik.global: unknown value \"sometimes\""},
      {kBase3d + "[ik]\nrestarts = -1\n", "t.toml:7:12: ik.restarts:"},
      {kBase3d + "[ik]\nrestart_solutions = 0\n", "t.toml:7:21: ik.restart_solutions:"},
      {kBase3d + "[ik]\nclearance_mm = -0.5\n",
       "t.toml:7:16: ik.clearance_mm: is -0.5, out of range"},
      {"name = \"r\"\n[robot]\nradius_mm = -1\n[[robot.segments]]\nlength_mm = 64.4\n",
       "t.toml:3:13: robot.radius_mm: is -1, out of range"},
      // The second [[obstacles]] table (index 1), its missing radius.
      {kBase3d + "[[obstacles]]\nkind = \"sphere\"\ncenter_mm = [40, 0, 50]\nradius_mm = 10\n"
                 "[[obstacles]]\nkind = \"sphere\"\ncenter_mm = [0, 40, 50]\n",
       "t.toml:10:1: obstacles[1].radius_mm: is missing"},
      {kBase3d + "[[obstacles]]\ncenter_mm = [40, 0, 50]\nradius_mm = 10\n",
       "t.toml:6:1: obstacles[0].kind: is missing"},
      {kBase3d + "[[obstacles]]\nkind = \"cone\"\n",
       "t.toml:7:8: obstacles[0].kind: unknown value \"cone\""},
      {kBase3d +
           "[[obstacles]]\nkind = \"box\"\ncenter_mm = [40, 0, 50]\nsize_mm = [1, 1, 1]\nradius_mm = 3\n",
       "t.toml:10:13: obstacles[0].radius_mm: unknown key"},
      {kBase3d + "[[obstacles]]\nkind = \"box\"\ncenter_mm = [40, 0, 50]\nsize_mm = [1, 0, 1]\n",
       "t.toml:9:11: obstacles[0].size_mm: has an edge <= 0"},
      {kBase3d + "[[obstacles]]\nkind = \"sphere\"\ncenter_mm = [40, 0, 50]\nradius_mm = 0\n",
       "t.toml:9:13: obstacles[0].radius_mm: is 0, out of range"},
      {kBase3d + "[[obstacles]]\nkind = \"plane\"\npoint_mm = [0, 0, -1]\nnormal = [0, 0, 0]\n",
       "t.toml:9:10: obstacles[0].normal: is the zero vector"},
      // core::validate_obstacles: the base inside the obstacle, named at the table's own place.
      {kBase3d + "[[obstacles]]\nkind = \"sphere\"\ncenter_mm = [3, 0, 0]\nradius_mm = 5\n",
       "t.toml:8:13: obstacles[0].center_mm: the robot's base (the origin) is inside it"},
      {kBase3d + "[[obstacles]]\nkind = \"plane\"\npoint_mm = [0, 0, 10]\nnormal = [0, 0, 1]\n",
       "t.toml:8:12: obstacles[0].point_mm: the robot's base (the origin) is inside it"},
      // Obstacles are SLSQP constraints.
      {kBase3d +
           "[[obstacles]]\nkind = \"sphere\"\ncenter_mm = [40, 0, 50]\nradius_mm = 10\n[ik]\nsolver = \"dls\"\n",
       "t.toml:11:10: ik.solver: is \"dls\" with 1 [[obstacles]]"},
      {kBase3d + "[ik.secondary]\nkind = \"min_pressure\"\n[actuator]\nkind = \"direct\"\n",
       "t.toml:9:8: actuator.kind: is \"direct\" with [ik.secondary] kind = \"min_pressure\""},
  };
  for (const Case& c : cases) {
    const std::string m = load_error(c.text);
    EXPECT_TRUE(starts_with(m, c.prefix))
        << "got:      " << m << "\nexpected: " << c.prefix << "...";
  }
  std::string planar = kBase3d;
  planar.replace(planar.find("dimension = 3"), 13, "dimension = 2");
  const std::string m = load_error(planar + "[ik.secondary]\nkind = \"min_pressure\"\n");
  EXPECT_TRUE(
      starts_with(m, "t.toml:7:8: ik.secondary.kind: is \"min_pressure\" on a planar robot"))
      << m;
}

// [cli] -----------------------------------------------------------------------------------------

using test::CliRun;
using test::softik;

fs::path test_dir(const std::string& name) { return test::scratch_dir("app-obstacles/cli", name); }

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

// ik.csv as text cells by column name.
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  const std::string& cell(std::size_t row, const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return rows.at(row).at(i);
    static const std::string none = "<no column>";
    ADD_FAILURE() << "no column " << name;
    return none;
  }
  double at(std::size_t row, const std::string& name) const { return std::stod(cell(row, name)); }
};

Csv read_csv(const fs::path& file) {
  Csv csv;
  std::istringstream in(test::read_file(file));
  std::string line;
  if (std::getline(in, line)) csv.header = split(line);
  while (std::getline(in, line)) {
    csv.rows.push_back(split(line));
    EXPECT_EQ(csv.rows.back().size(), csv.header.size()) << line;
  }
  return csv;
}

// Distance from p to the segment [a, b], written here (not core's collision code).
double point_segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// The scene checked into scenes/: two segments reaching around a sphere, IK only.
constexpr double kSphereRadius = 10.0, kBodyRadius = 6.5, kClearance = 2.0;
const Eigen::Vector3d kSphereCenter(40.0, 0.0, 50.0);

TEST(CliObstacles, ClearanceColumnIsTheIndependentSphereCapsuleGap) {
  const fs::path dir = test_dir("clearance");
  const fs::path scene = fs::path(SOFTIK_SOURCE_DIR) / "scenes/obstacle-sphere-2seg.toml";
  const CliRun r = softik("ik '" + scene.string() + "' -o result", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Csv csv = read_csv(dir / "result" / "ik.csv");
  ASSERT_EQ(csv.rows.size(), 400u);
  const Result<Scene> loaded = load_scene_file(scene);
  ASSERT_TRUE(loaded.ok());
  const core::RobotModel& model = loaded.value().robot;
  ASSERT_EQ(model.radius_mm, kBodyRadius);
  double min_gap = std::numeric_limits<double>::infinity();
  long long restarts = 0;
  int fallback = 0;
  bool sphere_in_the_way = false;  // the straight line from the base to a target crosses the sphere
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    core::Configuration q(6);
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 3; ++j)
        q[3 * k + j] = csv.at(i, "s" + std::to_string(k + 1) + "_" +
                                     (j == 0   ? "dL"
                                      : j == 1 ? "theta"
                                               : "phi"));
    const std::vector<Eigen::Vector3d> nodes = core::link_nodes(model, q);
    double gap = std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a + 1 < nodes.size(); ++a)
      gap = std::min(gap, point_segment_distance(kSphereCenter, nodes[a], nodes[a + 1]) -
                              kSphereRadius - kBodyRadius);
    EXPECT_NEAR(csv.at(i, "clearance_mm"), gap, 1e-9) << "row " << i;
    EXPECT_GE(gap, kClearance - 1e-6) << "row " << i;  // a hard constraint
    EXPECT_EQ(csv.cell(i, "reason"), "converged") << "row " << i;
    EXPECT_LE(csv.at(i, "error_mm"), 1e-6) << "row " << i;
    const Eigen::Vector3d target(csv.at(i, "x_d"), csv.at(i, "y_d"), csv.at(i, "z_d"));
    sphere_in_the_way = sphere_in_the_way ||
                        point_segment_distance(kSphereCenter, Eigen::Vector3d::Zero(), target) <
                            kSphereRadius + kBodyRadius;
    min_gap = std::min(min_gap, gap);
    const double n = csv.at(i, "restarts");
    EXPECT_EQ(n, std::floor(n));
    EXPECT_GE(n, 0.0);
    restarts += static_cast<long long>(n);
    fallback += n > 0 ? 1 : 0;
  }
  EXPECT_TRUE(sphere_in_the_way) << "the scene should make the robot reach around the sphere";
  // The constraint is active somewhere: the path would cut the sphere without it.
  EXPECT_LT(min_gap, kClearance + 0.05);
  const auto json = nlohmann::json::parse(test::read_file(dir / "result" / "ik.json"));
  EXPECT_NEAR(json["min_clearance_mm"].get<double>(), min_gap, 1e-9);
  EXPECT_EQ(json["clearance_mm"].get<double>(), kClearance);
  EXPECT_EQ(json["restarts_total"].get<long long>(), restarts);
  EXPECT_EQ(json["fallback_points"].get<int>(), fallback);
  EXPECT_EQ(json["reasons"]["blocked"], 0);
}

// The scene as checked in passes its own [checks] (error, convergence, clearance >= 1.999 mm).
TEST(CliObstacles, TheObstacleScenePassesItsChecks) {
  const fs::path dir = test_dir("scene-run");
  const fs::path scene = fs::path(SOFTIK_SOURCE_DIR) / "scenes/obstacle-sphere-2seg.toml";
  const CliRun r = softik("run '" + scene.string() + "' -o out --no-render", dir);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  const auto summary = nlohmann::json::parse(test::read_file(dir / "out" / "summary.json"));
  EXPECT_TRUE(summary["passed"].get<bool>());
  EXPECT_EQ(summary["checks"]["outcomes"].size(), 3u);
  EXPECT_GE(summary["ik"]["min_clearance_mm"].get<double>(), 2.0 - 1e-6);
}

// One target far outside the workspace between reachable ones.
const std::string kUnreachableScene = R"toml(name = "unreachable"
[robot]
dimension = 3
[[robot.segments]]
length_mm = 64.4
[trajectory]
kind = "expression"
points = 5
duration_s = 2.0
t = [0.0, 1.0]
x = "10 + 490*(t > 0.4)*(t < 0.6)"
y = "0"
z = "62 - 2*(t > 0.4)*(t < 0.6)"
[ik]
restarts = 8
)toml";

TEST(CliObstacles, ReportListsTheUnconvergedPointWithItsReason) {
  const fs::path dir = test_dir("unreachable");
  test::write_file(dir / "scene.toml", kUnreachableScene);
  const CliRun r = softik("run scene.toml -o out --no-render", dir);
  ASSERT_NE(r.code, 2) << r.err;
  const Csv csv = read_csv(dir / "out" / "ik.csv");
  // The far target's row: reason outside_workspace, the fallback searched.
  std::size_t far = csv.rows.size();
  int unconverged = 0;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    if (csv.cell(i, "converged") == "0") {
      ++unconverged;
      far = i;
    }
  }
  ASSERT_EQ(unconverged, 1) << "only the far target misses";
  EXPECT_EQ(csv.cell(far, "reason"), "outside_workspace");
  EXPECT_GT(csv.at(far, "restarts"), 0.0);
  EXPECT_NEAR(csv.at(far, "x_d"), 500.0, 1e-9);
  // Its error: at least the distance from the target to the farthest reachable point (the robot
  // is at most 64.4 + 6.44 mm long).
  EXPECT_GE(csv.at(far, "error_mm"), 500.0 - 64.4 * 1.1);
  const auto json = nlohmann::json::parse(test::read_file(dir / "out" / "ik.json"));
  EXPECT_EQ(json["reasons"]["outside_workspace"], 1);
  EXPECT_EQ(json["fallback_points"].get<int>(), [&] {
    int n = 0;
    for (std::size_t i = 0; i < csv.rows.size(); ++i) n += csv.at(i, "restarts") > 0 ? 1 : 0;
    return n;
  }());
  // The page lists it: its index, target and reason in the unconverged table.
  const std::string html = test::read_file(dir / "out" / "index.html");
  const auto table = html.find("id=\"ik-unconverged\"");
  ASSERT_NE(table, std::string::npos) << "no list of unconverged points";
  const std::string rows = html.substr(table, html.find("</table>", table) - table);
  EXPECT_NE(rows.find("<td class=\"num\">" + std::to_string(far) + "</td>"), std::string::npos)
      << rows;
  const std::string target = "(" + report::format_number(500.0) + ", " +
                             report::format_number(0.0) + ", " + report::format_number(60.0) + ")";
  EXPECT_NE(rows.find(target), std::string::npos) << target << " in " << rows;
  EXPECT_NE(rows.find("outside the workspace"), std::string::npos) << rows;
}

TEST(CliObstacles, MinClearanceCheckPassesOrFailsOnTheMeasuredGap) {
  const fs::path dir = test_dir("check");
  std::string text =
      test::read_file(fs::path(SOFTIK_SOURCE_DIR) / "scenes/obstacle-sphere-2seg.toml");
  text = text.replace(text.find("points = 400"), 12, "points = 40");
  // A threshold above the required clearance: the run's gap stays near 2 mm, so it fails.
  const std::string failing =
      text.replace(text.find("min_clearance_mm = 1.999"), 24, "min_clearance_mm = 4.0");
  test::write_file(dir / "scene.toml", failing);
  const CliRun r = softik("run scene.toml -o out --no-render", dir);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  const Csv csv = read_csv(dir / "out" / "ik.csv");
  double min_gap = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < csv.rows.size(); ++i)
    min_gap = std::min(min_gap, csv.at(i, "clearance_mm"));
  const auto summary = nlohmann::json::parse(test::read_file(dir / "out" / "summary.json"));
  bool found = false;
  for (const auto& o : summary["checks"]["outcomes"]) {
    if (o["key"] != "min_clearance_mm") continue;
    found = true;
    EXPECT_FALSE(o["passed"].get<bool>());
    EXPECT_EQ(o["comparison"], ">=");
    EXPECT_NEAR(o["value"].get<double>(), min_gap, 1e-9);
  }
  EXPECT_TRUE(found);
  // The page's IK table says what the obstacles were and the gap the IK kept.
  const std::string html = test::read_file(dir / "out" / "index.html");
  const auto ik_table = html.find("id=\"ik-metrics\"");
  ASSERT_NE(ik_table, std::string::npos);
  const std::string ik_rows = html.substr(ik_table, html.find("</table>", ik_table) - ik_table);
  EXPECT_NE(ik_rows.find("1 sphere; body radius 6.5 mm"), std::string::npos) << ik_rows;
  EXPECT_NE(ik_rows.find(report::format_number(min_gap) + " mm (required 2 mm)"), std::string::npos)
      << ik_rows;
  // Without obstacles the check is not measured, and fails.
  test::write_file(
      dir / "free.toml",
      "name = \"free\"\n[robot]\n[[robot.segments]]\nlength_mm = 64.4\n"
      "[trajectory]\nkind = \"circle\"\npoints = 10\n[checks]\nmin_clearance_mm = 1\n");
  const CliRun f = softik("run free.toml -o free --no-render", dir);
  EXPECT_EQ(f.code, 1) << f.out << f.err;
  const auto free_summary = nlohmann::json::parse(test::read_file(dir / "free" / "summary.json"));
  for (const auto& o : free_summary["checks"]["outcomes"])
    if (o["key"] == "min_clearance_mm") EXPECT_TRUE(o["value"].is_null());
}

TEST(CliObstacles, BadObstacleIsExitTwoNamingTheTableAndNothingIsWritten) {
  const fs::path dir = test_dir("bad");
  test::write_file(
      dir / "bad.toml",
      kBase3d +
          "[[obstacles]]\nkind = \"sphere\"\ncenter_mm = [40, 0, 50]\nradius_mm = 10\n"
          "[[obstacles]]\nkind = \"box\"\ncenter_mm = [0, 0, 5]\nsize_mm = [20, 20, 20]\n"
          "[trajectory]\nkind = \"circle\"\npoints = 10\n");
  const CliRun r = softik("ik bad.toml -o out", dir);
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_NE(
      r.err.find(
          "bad.toml:12:13: obstacles[1].center_mm: the robot's base (the origin) is inside it"),
      std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// min_pressure through the app: the static model comes from the scene, every point is reached.
TEST(CliObstacles, MinPressureRunsEndToEnd) {
  const fs::path dir = test_dir("min-pressure");
  test::write_file(dir / "scene.toml", R"toml(name = "min-pressure"
[robot]
dimension = 3
[[robot.segments]]
length_mm = 64.4
[[robot.segments]]
length_mm = 64.4
[ik.secondary]
kind = "min_pressure"
[trajectory]
kind = "circle"
points = 8
centre_mm = [0, 0, 110]
radius_mm = 15
)toml");
  const CliRun r = softik("ik scene.toml -o out", dir);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const Csv csv = read_csv(dir / "out" / "ik.csv");
  ASSERT_EQ(csv.rows.size(), 8u);
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    EXPECT_EQ(csv.cell(i, "converged"), "1") << i;
    EXPECT_LE(csv.at(i, "error_mm"), 1e-9) << i;
  }
  const auto json = nlohmann::json::parse(test::read_file(dir / "out" / "ik.json"));
  EXPECT_EQ(json["secondary"]["kind"], "min_pressure");
  // The static pressures beside the postures: 3 bellows x 2 segments, in kPa, what the scene's
  // static model gives at the written posture; kind = "none" writes no such columns. (Lower than
  // none's is core's claim, tested there on its own path: on this circle, which needs mm of
  // contraction, it is not; see /work/notes/ikapp.md.)
  const Result<Scene> scene = load_scene_file(dir / "scene.toml");
  ASSERT_TRUE(scene.ok());
  ASSERT_TRUE(scene.value().ik.static_pressure.has_value());
  core::StaticPressureModel model(scene.value().robot, *scene.value().ik.static_pressure);
  std::string none = test::read_file(dir / "scene.toml");
  none.replace(none.find("\"min_pressure\""), 14, "\"none\"");
  test::write_file(dir / "none.toml", none);
  ASSERT_EQ(softik("ik none.toml -o none", dir).code, 0);
  const Csv plain = read_csv(dir / "none" / "ik.csv");
  ASSERT_EQ(plain.rows.size(), csv.rows.size());
  auto posture = [](const Csv& c, std::size_t i) {
    core::Configuration q(6);
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 3; ++j)
        q[3 * k + j] = c.at(i, "s" + std::to_string(k + 1) + "_" +
                                   (j == 0   ? "dL"
                                    : j == 1 ? "theta"
                                             : "phi"));
    return q;
  };
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const Eigen::VectorXd u = model.evaluate(posture(csv, i));
    ASSERT_EQ(u.size(), 6);
    for (int j = 0; j < 6; ++j)
      EXPECT_NEAR(csv.at(i, "u" + std::to_string(j + 1) + "_static_kpa"), u[j] * 1e-3,
                  1e-9 * (1 + std::abs(u[j])))
          << i;
  }
  EXPECT_EQ(std::find(plain.header.begin(), plain.header.end(), "u1_static_kpa"),
            plain.header.end());
}

}  // namespace
}  // namespace softik::app
