// softik workspace end to end through the CLI: every CSV row against an independent FK of its
// configuration, the JSON summary against the rows, images and report, bad input, threads.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/scene_loader.hpp"
#include "cli_support.hpp"
#include "core/kinematics.hpp"
#include "render/media/png.hpp"

namespace fs = std::filesystem;

namespace {

using softik::test::read_file;
using softik::test::softik;

fs::path tmp_dir(const std::string& name) { return softik::test::scratch_dir("workspace", name); }

std::vector<std::vector<double>> csv_rows(const std::string& text, std::string& header) {
  std::istringstream lines(text);
  std::getline(lines, header);
  std::vector<std::vector<double>> rows;
  for (std::string l; std::getline(lines, l);) {
    std::vector<double> r;
    std::istringstream cells(l);
    for (std::string c; std::getline(cells, c, ',');) r.push_back(std::stod(c));
    rows.push_back(std::move(r));
  }
  return rows;
}

// A planar four-segment robot (the paper's Fig. 6) with a small [workspace] table.
const char* kPlanarScene = R"toml(name = "ws-planar"
[robot]
dimension = 2
links = 6
[[robot.segments]]
length_mm = 64.4
bending_deg = [-90.0, 90.0]
[[robot.segments]]
length_mm = 64.4
bending_deg = [-90.0, 90.0]
[[robot.segments]]
length_mm = 64.4
bending_deg = [-90.0, 90.0]
[[robot.segments]]
length_mm = 64.4
bending_deg = [-90.0, 90.0]
[trajectory]
kind = "expression"
points = 10
t = [0.0, 1.0]
x = "175 + 50*cos(t)"
y = "100 + 50*sin(t)"
[workspace]
samples = 200000
voxel_mm = 2.0
rows = 5000
)toml";

TEST(CliWorkspace, DefaultSceneRowsAreTheForwardKinematicsOfTheirConfigurations) {
  const fs::path d = tmp_dir("default");
  const auto r = softik("workspace -o out", d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "out\n");
  const fs::path out = d / "out";
  for (const char* f : {"workspace.json", "workspace.csv", "workspace.png", "slices/xz.png",
                        "index.html", "report.css"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  // The model the rows came from: the built-in scene, loaded independently of the command
  auto scene = softik::app::load_scene_argument("default");
  ASSERT_TRUE(scene.ok());
  const softik::core::RobotModel& model = scene.value().robot;
  std::string header;
  const auto rows = csv_rows(read_file(out / "workspace.csv"), header);
  EXPECT_EQ(header, "x,y,z,manipulability,condition,s1_dL,s1_theta,s1_phi");
  ASSERT_EQ(rows.size(), 100000u);
  const auto j = nlohmann::json::parse(read_file(out / "workspace.json"));
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
  double worst = 0.0;
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 8u);
    const softik::core::Configuration q = Eigen::Vector3d(row[5], row[6], row[7]);
    const Eigen::Vector3d tip = softik::core::tip_position(model, q);
    worst = std::max(worst, (tip - Eigen::Vector3d(row[0], row[1], row[2])).norm());
    // Inside the bounds, phi over a full turn
    ASSERT_GE(row[5], -6.44);
    ASSERT_LE(row[5], 6.44);
    ASSERT_GE(row[6], 0.0);
    ASSERT_LE(row[6], 140.0 * M_PI / 180.0);
    ASSERT_GE(row[4], 0.0);
    ASSERT_LE(row[4], 1.0);
    lo = lo.cwiseMin(tip);
    hi = hi.cwiseMax(tip);
  }
  EXPECT_LT(worst, 1e-12);
  // The summary's box holds every row; the rows nearly fill it (100000 of 1000000 samples)
  const auto& box = j["bounding_box_mm"];
  for (int a = 0; a < 3; ++a) {
    EXPECT_LE(box["min"][a].get<double>(), lo[a]);
    EXPECT_GE(box["max"][a].get<double>(), hi[a]);
    EXPECT_NEAR(box["min"][a].get<double>(), lo[a], 0.5);
    EXPECT_NEAR(box["max"][a].get<double>(), hi[a], 0.5);
  }
  EXPECT_EQ(j["samples"], 1000000);
  EXPECT_EQ(j["voxel_mm"], 1.0);
  EXPECT_GT(j["volume_mm3"].get<double>(), 1.5e5);
  EXPECT_LT(j["volume_mm3"].get<double>(), 1.6e5);
  EXPECT_LT(j["volume_mm3"].get<double>(), j["volume"]["uncorrected_mm3"].get<double>());
  EXPECT_EQ(j["manipulability"]["min"].get<double>() <= j["manipulability"]["median"].get<double>(),
            true);
  EXPECT_LE(j["manipulability"]["median"].get<double>(), j["manipulability"]["max"].get<double>());
  EXPECT_GT(j["samples_per_second"].get<double>(), 0.0);
  EXPECT_GT(j["time_s"].get<double>(), 0.0);
  EXPECT_TRUE(j["warnings"].empty());
  EXPECT_FALSE(j["slices_mm"].empty());
  for (const auto& z : j["slices_mm"]) {
    std::ostringstream f;
    f << "slices/z_" << z.get<double>() << "mm.png";
    EXPECT_TRUE(fs::exists(out / f.str())) << f.str();
  }
  auto png = softik::media::read_png(out / "workspace.png");
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.value().width, 1280);
  EXPECT_EQ(png.value().height, 960);
  const std::string html = read_file(out / "index.html");
  EXPECT_NE(html.find("src=\"workspace.png\""), std::string::npos);
  EXPECT_NE(html.find("src=\"slices/xz.png\""), std::string::npos);
  EXPECT_NE(html.find("href=\"workspace.csv\""), std::string::npos);
  EXPECT_NE(html.find("[workspace]"), std::string::npos);  // the resolved scene
}

TEST(CliWorkspace, PlanarRobotsGetAnAreaAndZeroZAndPhi) {
  const fs::path d = tmp_dir("planar");
  softik::test::write_file(d / "p.toml", kPlanarScene);
  const auto r = softik("workspace p.toml", d);
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path out = d / "out" / "ws-planar-workspace";
  EXPECT_EQ(r.out, out.lexically_relative(d).string() + "\n");
  const auto j = nlohmann::json::parse(read_file(out / "workspace.json"));
  EXPECT_FALSE(j.contains("volume_mm3"));
  // Inside the disc of the full reach, and more than the circle of the paper's Fig. 6 path
  const double area = j["area_mm2"].get<double>(), reach = 4 * 70.84;
  EXPECT_LT(area, M_PI * reach * reach);
  EXPECT_GT(area, M_PI * 50 * 50);
  EXPECT_TRUE(fs::exists(out / "slices" / "plane.png"));
  auto scene = softik::app::load_scene_file(d / "p.toml");
  ASSERT_TRUE(scene.ok());
  std::string header;
  const auto rows = csv_rows(read_file(out / "workspace.csv"), header);
  ASSERT_EQ(rows.size(), 5000u);
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 17u);
    EXPECT_EQ(row[2], 0.0);
    softik::core::Configuration q(12);
    for (int k = 0; k < 12; ++k) q[k] = row[5 + k];
    for (int s = 0; s < 4; ++s) ASSERT_EQ(q[3 * s + 2], 0.0);
    const Eigen::Vector3d tip = softik::core::tip_position(scene.value().robot, q);
    ASSERT_LT((tip - Eigen::Vector3d(row[0], row[1], row[2])).norm(), 1e-12);
  }
}

TEST(CliWorkspace, OutputsDoNotDependOnTheThreadCount) {
  const fs::path d = tmp_dir("threads");
  softik::test::write_file(d / "p.toml", kPlanarScene);
  ASSERT_EQ(softik("workspace p.toml --threads 1 -o one", d).code, 0);
  ASSERT_EQ(softik("workspace p.toml --threads 2 -o two", d).code, 0);
  EXPECT_EQ(read_file(d / "one" / "workspace.csv"), read_file(d / "two" / "workspace.csv"));
  const auto a = nlohmann::json::parse(read_file(d / "one" / "workspace.json"));
  const auto b = nlohmann::json::parse(read_file(d / "two" / "workspace.json"));
  EXPECT_EQ(a["area_mm2"], b["area_mm2"]);
  EXPECT_EQ(a["manipulability"], b["manipulability"]);
  EXPECT_EQ(read_file(d / "one" / "slices" / "plane.png"),
            read_file(d / "two" / "slices" / "plane.png"));
}

TEST(CliWorkspace, RowsOptionSetsTheCsvRowsAndZeroWritesNone) {
  const fs::path d = tmp_dir("rows");
  softik::test::write_file(d / "p.toml", kPlanarScene);  // [workspace] rows = 5000
  ASSERT_EQ(softik("workspace p.toml --samples 20000 --rows 123 -o some", d).code, 0);
  std::string header;
  EXPECT_EQ(csv_rows(read_file(d / "some" / "workspace.csv"), header).size(), 123u);
  ASSERT_EQ(softik("workspace p.toml --samples 20000 --rows 0 -o none", d).code, 0);
  EXPECT_FALSE(fs::exists(d / "none" / "workspace.csv"));
  EXPECT_TRUE(fs::exists(d / "none" / "workspace.json"));
  EXPECT_EQ(read_file(d / "none" / "index.html").find("workspace.csv"), std::string::npos);
  // The measures use every sample, not the rows: the area is the same with 0 and 123 rows
  const auto a = nlohmann::json::parse(read_file(d / "some" / "workspace.json"));
  const auto b = nlohmann::json::parse(read_file(d / "none" / "workspace.json"));
  EXPECT_EQ(a["area_mm2"], b["area_mm2"]);
  EXPECT_EQ(softik("workspace p.toml --rows -1 -o bad", d).code, 2);
  EXPECT_FALSE(fs::exists(d / "bad"));
}

TEST(CliWorkspace, BadInputNamesTheKeyAndWritesNothing) {
  const fs::path d = tmp_dir("bad");
  const std::string base =
      "name = \"ws-bad\"\n[robot]\n[[robot.segments]]\nlength_mm = 64.4\n[workspace]\n";
  struct Case {
    std::string table, message;
  };
  const Case cases[] = {
      {"samples = 10\n", "workspace.samples"}, {"voxel_mm = 0.0\n", "workspace.voxel_mm"},
      {"voxel_mm = 0.02\n", "voxel_mm >= "},  // a grid too large for the reach
      {"rows = -1\n", "workspace.rows"},       {"slices = 3\n", "workspace.slices"},  // unknown key
  };
  for (const Case& c : cases) {
    softik::test::write_file(d / "s.toml", base + c.table);
    const auto r = softik("workspace s.toml -o out", d);
    EXPECT_EQ(r.code, 2) << c.table << r.err;
    EXPECT_NE(r.err.find("s.toml:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(d / "out")) << c.table;
  }
  const auto r = softik("workspace --samples 5 -o out", d);
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(d / "out"));
  // A folder softik did not write is not replaced
  fs::create_directories(d / "mine");
  softik::test::write_file(d / "mine" / "notes.txt", "keep");
  EXPECT_EQ(softik("workspace -o mine --samples 1000", d).code, 2);
  EXPECT_EQ(read_file(d / "mine" / "notes.txt"), "keep");
}

}  // namespace
