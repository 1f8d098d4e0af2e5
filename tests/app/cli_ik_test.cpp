// End to end through the built binary (SOFTIK_BINARY): `softik ik` writes ik.csv / ik.json whose
// rows agree with forward kinematics recomputed here, exit codes follow the documented contract,
// bad input never creates or destroys an output folder, and `softik check` round-trips.
// Sections: [helpers] (CSV reader, two-segment robot) [ik outputs] [bad input] [softik check]
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/scene_loader.hpp"
#include "cli_support.hpp"
#include "core/kinematics.hpp"

namespace softik::app {
namespace {
namespace fs = std::filesystem;

using test::CliRun;
using test::softik;

fs::path test_dir(const std::string& name) { return test::scratch_dir("app-ik/cli", name); }
std::string read(const fs::path& file) { return test::read_file(file); }
void write(const fs::path& file, const std::string& text) { test::write_file(file, text); }

// [helpers]
// ----------------------------------------------------------------------------------------

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, sep)) cells.push_back(cell);
  return cells;
}

// ik.csv as header + rows of numbers (NaN for an empty or text cell, kept in `text`).
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::vector<std::vector<std::string>> text;
  std::size_t column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return header.size();
  }
  double at(std::size_t row, const std::string& name) const {
    const std::size_t i = column(name);
    return i < header.size() ? rows.at(row).at(i) : NAN;
  }
  std::string cell(std::size_t row, const std::string& name) const {
    const std::size_t i = column(name);
    return i < header.size() ? text.at(row).at(i) : std::string();
  }
};

Csv read_csv(const fs::path& file) {
  Csv csv;
  std::istringstream in(read(file));
  std::string line;
  if (std::getline(in, line)) csv.header = split(line, ',');
  while (std::getline(in, line)) {
    std::vector<std::string> cells = split(line, ',');
    if (!line.empty() && line.back() == ',') cells.emplace_back();  // a trailing empty cell
    std::vector<double> row;
    for (const std::string& c : cells) {
      char* end = nullptr;
      const double v = std::strtod(c.c_str(), &end);
      row.push_back(!c.empty() && end == c.c_str() + c.size() ? v : NAN);
    }
    EXPECT_EQ(row.size(), csv.header.size()) << line;
    csv.rows.push_back(row);
    csv.text.push_back(std::move(cells));
  }
  return csv;
}

// Two 3D segments, 24 points on a circle well inside the workspace.
const std::string kTwoSegmentScene = R"toml(name = "cli-two-seg"
title = "CLI test"
[robot]
dimension = 3
links = 5
[[robot.segments]]
length_mm = 60.0
extension_mm = [-6.0, 6.0]
bending_deg = [0.0, 120.0]
[[robot.segments]]
length_mm = 50.0
extension_mm = [-5.0, 5.0]
bending_deg = [0.0, 120.0]
[trajectory]
kind = "expression"
points = 24
duration_s = 2.0
t = [0.0, 6.283185307179586]
x = "20 + 10*cos(t)"
y = "10*sin(t)"
z = "95"
)toml";

// The same robot built here, independently of the loader.
core::RobotModel two_segment_robot() {
  core::RobotModel m;
  m.dimension = 3;
  m.links = 5;
  m.segments = {{60.0, -6.0, 6.0, 0.0, 120.0 * M_PI / 180.0},
                {50.0, -5.0, 5.0, 0.0, 120.0 * M_PI / 180.0}};
  return m;
}

const std::vector<std::string> kExpectedHeader = {
    "index",      "t",        "x_d",      "y_d",          "z_d",
    "x",          "y",        "z",        "error_mm",     "converged",
    "iterations", "solve_us", "restarts", "clearance_mm", "reason",
    "s1_dL",      "s1_theta", "s1_phi",   "s1_length",    "s1_chord_length",
    "s2_dL",      "s2_theta", "s2_phi",   "s2_length",    "s2_chord_length"};

// [ik outputs]
// -------------------------------------------------------------------------------------

TEST(CliIk, CsvRowsAgreeWithForwardKinematicsAndTheSummary) {
  const fs::path dir = test_dir("fk");
  write(dir / "scene.toml", kTwoSegmentScene);
  const CliRun r = softik("ik scene.toml -o result", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("result"), std::string::npos) << "the output folder is printed: " << r.out;

  const Csv csv = read_csv(dir / "result" / "ik.csv");
  // Exactly the documented leading columns, in order.
  ASSERT_GE(csv.header.size(), kExpectedHeader.size());
  EXPECT_EQ(
      std::vector<std::string>(csv.header.begin(), csv.header.begin() + kExpectedHeader.size()),
      kExpectedHeader);
  ASSERT_EQ(csv.rows.size(), 24u);

  const core::RobotModel model = two_segment_robot();
  const double lengths[2] = {60.0, 50.0};
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    EXPECT_EQ(csv.at(i, "index"), static_cast<double>(i));
    // Desired point on the circle (x - 20)^2 + y^2 = 10^2, z = 95.
    const Eigen::Vector3d pd(csv.at(i, "x_d"), csv.at(i, "y_d"), csv.at(i, "z_d"));
    EXPECT_NEAR(std::hypot(pd.x() - 20.0, pd.y()), 10.0, 1e-9);
    EXPECT_NEAR(pd.z(), 95.0, 1e-12);
    // The reached tip is the FK of the written configuration.
    core::Configuration q(6);
    for (int k = 0; k < 2; ++k) {
      const std::string s = k == 0 ? "s1_" : "s2_";
      q[3 * k] = csv.at(i, s + "dL");
      q[3 * k + 1] = csv.at(i, s + "theta");
      q[3 * k + 2] = csv.at(i, s + "phi");
      // Compensated model: the arc is L + dL; the n links are chords of it:
      // chord sum = (L + dL) * sin(theta / 2n) / (theta / 2n).
      const double arc = lengths[k] + q[3 * k];
      const double a = q[3 * k + 1] / (2.0 * model.links);
      const double chord = a == 0.0 ? arc : arc * std::sin(a) / a;
      EXPECT_NEAR(csv.at(i, s + "length"), arc, 1e-9) << "row " << i;
      EXPECT_NEAR(csv.at(i, s + "chord_length"), chord, 1e-9) << "row " << i;
      // Bounds from the scene.
      EXPECT_GE(q[3 * k], -lengths[k] / 10.0 - 1e-12);
      EXPECT_LE(q[3 * k], lengths[k] / 10.0 + 1e-12);
      EXPECT_GE(q[3 * k + 1], -1e-12);
      EXPECT_LE(q[3 * k + 1], 120.0 * M_PI / 180.0 + 1e-12);
    }
    const Eigen::Vector3d p(csv.at(i, "x"), csv.at(i, "y"), csv.at(i, "z"));
    EXPECT_LT((core::tip_position(model, q) - p).norm(), 1e-9) << "row " << i;
    EXPECT_NEAR(csv.at(i, "error_mm"), (p - pd).norm(), 1e-12) << "row " << i;
    EXPECT_LE(csv.at(i, "error_mm"), 1e-9) << "row " << i;
    EXPECT_EQ(csv.at(i, "converged"), 1.0);
    EXPECT_GE(csv.at(i, "solve_us"), 0.0);
    // Every point converges locally: no fallback, no obstacles (an empty cell), reason converged.
    EXPECT_EQ(csv.at(i, "restarts"), 0.0) << "row " << i;
    EXPECT_EQ(csv.cell(i, "clearance_mm"), "") << "row " << i;
    EXPECT_EQ(csv.cell(i, "reason"), "converged") << "row " << i;
  }

  const auto json = nlohmann::json::parse(read(dir / "result" / "ik.json"));
  EXPECT_EQ(json["points"], 24);
  EXPECT_EQ(json["converged"], 24);
  EXPECT_EQ(json["solver"], "sqp");
  EXPECT_EQ(json["scene"]["name"], "cli-two-seg");
  EXPECT_EQ(json["scene"]["title"], "CLI test");
  EXPECT_LE(json["max_error_mm"].get<double>(), 1e-9);
  EXPECT_LE(json["mean_error_mm"].get<double>(), json["max_error_mm"].get<double>());
  EXPECT_GE(json["median_solve_us"].get<double>(), 0.0);
  EXPECT_EQ(json["global"], "auto");
  EXPECT_EQ(json["fallback_points"], 0);
  EXPECT_EQ(json["restarts_total"], 0);
  EXPECT_EQ(json["reasons"]["outside_workspace"], 0);
  EXPECT_EQ(json["reasons"]["blocked"], 0);
  EXPECT_EQ(json["reasons"]["iteration_limit"], 0);
  EXPECT_TRUE(json["min_clearance_mm"].is_null());
  EXPECT_TRUE(json["versions"].contains("softik"));
  EXPECT_TRUE(json["versions"].contains("git_revision"));
  EXPECT_TRUE(json["versions"].contains("eigen"));
  EXPECT_TRUE(json["versions"].contains("nlopt"));
}

TEST(CliIk, DefaultOutputFolderIsOutSlashSceneName) {
  const fs::path dir = test_dir("default-out");
  write(dir / "scene.toml", kTwoSegmentScene);
  const CliRun r = softik("ik scene.toml", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out" / "cli-two-seg" / "ik.csv"));
  EXPECT_TRUE(fs::exists(dir / "out" / "cli-two-seg" / "ik.json"));
  EXPECT_NE(r.out.find("out/cli-two-seg"), std::string::npos) << r.out;
}

TEST(CliIk, PlanarRobotWritesZeroZAndPhi) {
  const fs::path dir = test_dir("planar");
  write(dir / "scene.toml", R"toml(name = "cli-planar"
[robot]
dimension = 2
[[robot.segments]]
length_mm = 64.4
[[robot.segments]]
length_mm = 64.4
[trajectory]
kind = "expression"
points = 10
t = [0.0, 6.283185307179586]
x = "90 + 10*cos(t)"
y = "40 + 10*sin(t)"

)toml");
  const CliRun r = softik("ik scene.toml -o result", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const Csv csv = read_csv(dir / "result" / "ik.csv");
  ASSERT_EQ(csv.rows.size(), 10u);
  core::RobotModel model;
  model.dimension = 2;
  model.segments = {{64.4, -6.44, 6.44, -140.0 * M_PI / 180.0, 140.0 * M_PI / 180.0},
                    {64.4, -6.44, 6.44, -140.0 * M_PI / 180.0, 140.0 * M_PI / 180.0}};
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    EXPECT_EQ(csv.at(i, "z"), 0.0);
    EXPECT_EQ(csv.at(i, "z_d"), 0.0);
    EXPECT_EQ(csv.at(i, "s1_phi"), 0.0);
    EXPECT_EQ(csv.at(i, "s2_phi"), 0.0);
    core::Configuration q(6);
    q << csv.at(i, "s1_dL"), csv.at(i, "s1_theta"), 0.0, csv.at(i, "s2_dL"), csv.at(i, "s2_theta"),
        0.0;
    const Eigen::Vector3d p(csv.at(i, "x"), csv.at(i, "y"), 0.0);
    EXPECT_LT((core::tip_position(model, q) - p).norm(), 1e-9) << "row " << i;
    EXPECT_EQ(csv.at(i, "converged"), 1.0);
  }
}

TEST(CliIk, UnreachableTargetGivesExitCodeOneAndIsFlagged) {
  const fs::path dir = test_dir("unreachable");
  std::string text = kTwoSegmentScene;
  text.replace(text.find("z = \"95\""), 8, "z = \"400\"");  // beyond the 121 mm reach
  write(dir / "scene.toml", text);
  const CliRun r = softik("ik scene.toml -o result", dir);
  EXPECT_EQ(r.code, 1) << r.err;
  const Csv csv = read_csv(dir / "result" / "ik.csv");
  ASSERT_EQ(csv.rows.size(), 24u);
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    EXPECT_EQ(csv.at(i, "converged"), 0.0);
    EXPECT_TRUE(std::isfinite(csv.at(i, "error_mm")));
    // The robot reaches at most 66 + 55 = 121 mm from its base; the targets are >= 400 mm away.
    EXPECT_GE(csv.at(i, "error_mm"), 400.0 - 121.0 - 1e-6);
  }
  const auto json = nlohmann::json::parse(read(dir / "result" / "ik.json"));
  EXPECT_EQ(json["converged"], 0);
}

// [bad input]
// --------------------------------------------------------------------------------------

// ---- bad input: exit 2, a message naming the place, and no output folder ----

struct BadCase {
  std::string label;
  std::string scene;    // scene text ("" = the file is not written: missing file)
  std::string message;  // expected part of stderr
  std::map<std::string, std::string> files = {};  // extra files beside the scene
};

TEST(CliIk, BadInputExitsTwoWithThePlaceAndCreatesNoOutputFolder) {
  const std::string robot = "[robot]\ndimension = 3\n[[robot.segments]]\nlength_mm = 64.4\n";
  const std::string traj =
      "[trajectory]\nkind = \"expression\"\npoints = 5\n"
      "t = [0.0, 1.0]\nx = \"10\"\ny = \"0\"\nz = \"60\"\n";
  const std::vector<BadCase> cases = {
      {"unknown-key", "name = \"x\"\nspeed = 3\n" + robot + traj,
       "scene.toml:2:9: speed: unknown key"},
      {"wrong-type", "name = \"x\"\n" + robot + "bending_deg = \"wide\"\n" + traj,
       "scene.toml:6:15: robot.segments[0].bending_deg: is a string"},
      {"out-of-range",
       "name = \"x\"\n[robot]\nlinks = 0\n[[robot.segments]]\nlength_mm = 64.4\n" + traj,
       "scene.toml:3:9: robot.links: is 0, out of range"},
      {"nan", "name = \"x\"\n[robot]\n[[robot.segments]]\nlength_mm = nan\n" + traj,
       "scene.toml:4:13: robot.segments[0].length_mm: is not finite"},
      {"inf", "name = \"x\"\n" + robot + "[ik]\ntolerance_mm = inf\n" + traj,
       "scene.toml:7:16: ik.tolerance_mm: is not finite"},
      {"zero-length", "name = \"x\"\n[robot]\n[[robot.segments]]\nlength_mm = 0.0\n" + traj,
       "scene.toml:4:13: robot.segments[0].length_mm: is 0, out of range"},
      {"analytic-two-segments",
       "name = \"x\"\n" + robot +
           "[[robot.segments]]\nlength_mm = 10.0\n[ik]\nsolver = \"analytic\"\n" + traj,
       "scene.toml:9:10: ik.solver: is \"analytic\" for a robot with 2 segments"},
      {"tip-angle-3d", "name = \"x\"\n" + robot + "[ik.secondary]\nkind = \"tip_angle\"\n" + traj,
       "scene.toml:7:8: ik.secondary.kind: is \"tip_angle\" on a 3D robot"},
      {"toml-syntax", "name = \"x\"\n[robot\n", "scene.toml:2:"},
      {"bad-name", "name = \"My Scene\"\n" + robot + traj, "scene.toml:1:8: name: is \"My Scene\""},
      {"missing-file", "", "scene.toml: scene file not found"},
      {"missing-waypoints",
       "name = \"x\"\n" + robot + "[trajectory]\nkind = \"waypoints\"\nfile = \"nope.csv\"\n",
       "nope.csv"},
      {"unreadable-csv-row",
       "name = \"x\"\n" + robot + "[trajectory]\nkind = \"waypoints\"\nfile = \"path.csv\"\n",
       "path.csv:3",
       {{"path.csv", "x,y,z\n10,0,60\n10,zero,60\n"}}},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.label);
    const fs::path dir = test_dir("bad-" + c.label);
    if (!c.scene.empty()) write(dir / "scene.toml", c.scene);
    for (const auto& [name, text] : c.files) write(dir / name, text);
    const CliRun r = softik("ik scene.toml -o result", dir);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << "stderr: " << r.err;
    // Nothing was created: no result, no staging folder, no default out/.
    std::vector<std::string> left;
    for (const auto& e : fs::directory_iterator(dir)) left.push_back(e.path().filename().string());
    for (const std::string& name : left)
      EXPECT_TRUE(name == "scene.toml" || c.files.count(name)) << "left behind: " << name;
  }
}

TEST(CliIk, EarlierOutputSurvivesAFailingRun) {
  const fs::path dir = test_dir("survive");
  write(dir / "scene.toml", kTwoSegmentScene);
  ASSERT_EQ(softik("ik scene.toml -o result", dir).code, 0);
  const std::string before = read(dir / "result" / "ik.csv");
  ASSERT_FALSE(before.empty());
  std::string bad = kTwoSegmentScene;
  bad.replace(bad.find("links = 5"), 9, "links = 5000");
  write(dir / "bad.toml", bad);
  const CliRun r = softik("ik bad.toml -o result", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(read(dir / "result" / "ik.csv"), before);
}

TEST(CliIk, RefusesToOverwriteAFolderSoftikDidNotWrite) {
  const fs::path dir = test_dir("foreign");
  write(dir / "scene.toml", kTwoSegmentScene);
  fs::create_directories(dir / "mine");
  write(dir / "mine" / "notes.txt", "keep");
  const CliRun r = softik("ik scene.toml -o mine", dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(read(dir / "mine" / "notes.txt"), "keep");
}

// [softik check]
// -----------------------------------------------------------------------------------

// ---- softik check ----

void expect_same_scene(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.title, b.title);
  EXPECT_EQ(a.description, b.description);
  EXPECT_EQ(a.robot.dimension, b.robot.dimension);
  EXPECT_EQ(a.robot.links, b.robot.links);
  EXPECT_EQ(a.robot.convention, b.robot.convention);
  EXPECT_EQ(a.robot.compensate_drift, b.robot.compensate_drift);
  ASSERT_EQ(a.robot.segment_count(), b.robot.segment_count());
  for (int k = 0; k < a.robot.segment_count(); ++k) {
    const core::SegmentSpec &x = a.robot.segments[k], &y = b.robot.segments[k];
    EXPECT_EQ(x.length_mm, y.length_mm);
    EXPECT_EQ(x.extension_min_mm, y.extension_min_mm);
    EXPECT_EQ(x.extension_max_mm, y.extension_max_mm);
    EXPECT_EQ(x.bending_min_rad, y.bending_min_rad);
    EXPECT_EQ(x.bending_max_rad, y.bending_max_rad);
  }
  EXPECT_EQ(a.ik.solver, b.ik.solver);
  EXPECT_EQ(a.ik.tolerance_mm, b.ik.tolerance_mm);
  EXPECT_EQ(a.ik.max_iterations, b.ik.max_iterations);
  EXPECT_EQ(a.ik.secondary, b.ik.secondary);
  EXPECT_EQ(a.ik.secondary_angle_rad, b.ik.secondary_angle_rad);
  EXPECT_EQ(a.ik.secondary_direction, b.ik.secondary_direction);
  EXPECT_EQ(a.trajectory.kind, b.trajectory.kind);
  EXPECT_EQ(a.trajectory.points, b.trajectory.points);
  EXPECT_EQ(a.trajectory.duration_s, b.trajectory.duration_s);
}

TEST(CliCheck, ResolvedSceneLoadsAgainToTheSameValues) {
  const fs::path dir = test_dir("check");
  std::string text =
      kTwoSegmentScene + "[ik.secondary]\nkind = \"tip_direction\"\ndirection = [1, 2, 2]\n";
  write(dir / "scene.toml", text);
  const CliRun r = softik("check scene.toml", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  write(dir / "resolved.toml", r.out);
  Result<Scene> original = load_scene_file(dir / "scene.toml");
  Result<Scene> resolved = load_scene_file(dir / "resolved.toml");
  ASSERT_TRUE(original.ok()) << original.error().message;
  ASSERT_TRUE(resolved.ok()) << resolved.error().message << "\n" << r.out;
  expect_same_scene(original.value(), resolved.value());
  // Defaults are spelled out.
  EXPECT_NE(r.out.find("max_iterations = 200"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("compensate_drift = true"), std::string::npos) << r.out;
  // Resolving a resolved scene changes nothing but the header comment naming the source.
  const CliRun again = softik("check resolved.toml", dir);
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(again.out.substr(again.out.find('\n')), r.out.substr(r.out.find('\n')));
}

TEST(CliCheck, DefaultSceneNeedsNoFile) {
  const fs::path dir = test_dir("check-default");
  const CliRun none = softik("check", dir);
  const CliRun named = softik("check default", dir);
  ASSERT_EQ(none.code, 0) << none.err;
  ASSERT_EQ(named.code, 0) << named.err;
  EXPECT_EQ(none.out, named.out);
  EXPECT_NE(none.out.find("<default>"), std::string::npos);
  write(dir / "resolved.toml", none.out);
  Result<Scene> resolved = load_scene_file(dir / "resolved.toml");
  Result<Scene> builtin = load_default_scene();
  ASSERT_TRUE(resolved.ok()) << resolved.error().message;
  ASSERT_TRUE(builtin.ok()) << builtin.error().message;
  EXPECT_EQ(builtin.value().source, "<default>");
  expect_same_scene(builtin.value(), resolved.value());
}

// Issue 13: numbers as written (shortest round trip), "did you mean" for keys and options, and a
// bare `softik` that lists the subcommands under the name `softik`.
TEST(CliCheck, ResolvedNumbersAreTheShortestThatReadBackExactly) {
  const fs::path dir = test_dir("check-numbers");
  std::string text = kTwoSegmentScene;
  text.replace(text.find("length_mm = 60.0"), 16, "length_mm = 64.4");
  write(dir / "scene.toml", text);
  const CliRun r = softik("check scene.toml", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("length_mm = 64.4\n"), std::string::npos) << r.out;
  // 0.1 + 0.2 style residues: no float token of 17 significant digits is left where a shorter
  // one reads back to the same double (the reload below compares every value exactly)
  EXPECT_EQ(r.out.find("64.400000000000006"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("000000000"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("999999999"), std::string::npos) << r.out;
  write(dir / "resolved.toml", r.out);
  Result<Scene> original = load_scene_file(dir / "scene.toml");
  Result<Scene> resolved = load_scene_file(dir / "resolved.toml");
  ASSERT_TRUE(original.ok() && resolved.ok());
  expect_same_scene(original.value(), resolved.value());
  EXPECT_EQ(original.value().robot.segments[0].length_mm,
            resolved.value().robot.segments[0].length_mm);
}

TEST(CliCheck, AStringWithQuotesTabsAndNewlinesReadsBackTheSame) {
  // The scene fuzzer's find: a title holding three single quotes and a newline was written as a
  // multi-line literal string that those quotes ended early, so the resolved scene did not load.
  const fs::path dir = test_dir("check-strings");
  const std::string title = R"(a '''b''' \"c\" \t\\ d\ne)";  // as written in TOML: escapes
  write(dir / "scene.toml", "name = \"strings\"\ntitle = \"" + title + "\"\n" +
                                kTwoSegmentScene.substr(kTwoSegmentScene.find("[robot]")));
  const CliRun r = softik("check scene.toml", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  write(dir / "resolved.toml", r.out);
  Result<Scene> original = load_scene_file(dir / "scene.toml");
  Result<Scene> resolved = load_scene_file(dir / "resolved.toml");
  ASSERT_TRUE(original.ok()) << original.error().message;
  ASSERT_TRUE(resolved.ok()) << resolved.error().message << "\n" << r.out;
  EXPECT_EQ(original.value().title, "a '''b''' \"c\" \t\\ d\ne");
  EXPECT_EQ(resolved.value().title, original.value().title);
}

TEST(CliCheck, AMisspelledKeyOrOptionSuggestsTheNearestOne) {
  const fs::path dir = test_dir("check-typo");
  std::string text = kTwoSegmentScene;
  text.replace(text.find("links = 5"), 9, "linkz = 5");
  write(dir / "scene.toml", text);
  const CliRun r = softik("check scene.toml", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("robot.linkz: unknown key (did you mean \"links\"?)"), std::string::npos)
      << r.err;
  const CliRun o = softik("run --gloden g", dir);
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("unknown option --gloden (did you mean --golden?)"), std::string::npos)
      << o.err;
  const CliRun bare = softik("", dir);
  EXPECT_EQ(bare.code, 2);
  for (const char* sub :
       {"ik", "check", "simulate", "render", "run", "nightly", "diff", "workspace"})
    EXPECT_NE(bare.out.find(std::string("\n  ") + sub + " "), std::string::npos) << sub << "\n"
                                                                                 << bare.out;
  EXPECT_NE(bare.out.find("Usage: softik "), std::string::npos) << bare.out;
  const CliRun help = softik("run --help", dir);
  EXPECT_NE(help.out.find("Usage: softik run "), std::string::npos) << help.out;
}

TEST(CliCheck, InvalidSceneExitsTwo) {
  const fs::path dir = test_dir("check-bad");
  write(dir / "scene.toml", "name = \"x\"\n[robot]\nlinks = -1\n");
  const CliRun r = softik("check scene.toml", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("scene.toml:3:9: robot.links"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

}  // namespace
}  // namespace softik::app
