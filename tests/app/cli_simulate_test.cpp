// softik simulate end to end through the CLI: outputs, exit codes, partial logs on failure.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_support.hpp"

namespace fs = std::filesystem;

namespace {

fs::path tmp_dir(const std::string& name) { return softik::test::scratch_dir("h-dyn", name); }
std::string read(const fs::path& p) { return softik::test::read_file(p); }
int run(const std::string& args) { return softik::test::softik(args, fs::current_path()).code; }

// A circle the tip reaches at the rest length (z = 63.35 mm for r = 10 mm): the authors' actuator
// model barely extends (0.09 mm at 100 kPa).
std::string scene(const std::string& dynamics) {
  return R"toml(name = "sim-cli"
[robot]
dimension = 3
links = 6
[[robot.segments]]
length_mm = 64.4
extension_mm = [-6.44, 6.44]
bending_deg = [0.0, 140.0]
[trajectory]
kind = "expression"
points = 40
duration_s = 0.5
t = [0.0, 0.5]
x = "10*cos(4*t)"
y = "10*sin(4*t)"
z = "63.35"
)toml" + dynamics;
}

TEST(CliSimulate, WritesIkAndSimOutputsWithOneRowPerControlStep) {
  const fs::path d = tmp_dir("ok");
  std::ofstream(d / "s.toml") << scene("[dynamics]\nrate_hz = 200.0\nstart = \"reference\"\n");
  ASSERT_EQ(run("simulate " + (d / "s.toml").string() + " -o " + (d / "out").string()), 0);
  for (const char* f : {"ik.csv", "ik.json", "sim.csv", "sim.json"})
    EXPECT_TRUE(fs::exists(d / "out" / f)) << f;
  const std::string csv = read(d / "out" / "sim.csv");
  std::istringstream lines(csv);
  std::string header;
  std::getline(lines, header);
  EXPECT_EQ(header, "t,x,y,z,x_d,y_d,z_d,error_mm,q1,q2,q3,qd1,qd2,qd3,q_d1,q_d2,q_d3,u1,u2,u3");
  int rows = 0;
  for (std::string l; std::getline(lines, l);) ++rows;
  EXPECT_EQ(rows, 101);  // 0.5 s at 200 Hz, both ends
  const auto j = nlohmann::json::parse(read(d / "out" / "sim.json"));
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["steps"], 101);
  EXPECT_GT(j["real_time_factor"].get<double>(), 0.0);
  EXPECT_LT(j["max_error_mm"].get<double>(), 10.0);
  // The target of the same instant lies on the desired path: the path error can only be smaller.
  EXPECT_LE(j["steady_max_path_error_mm"].get<double>(), j["steady_max_error_mm"].get<double>());
  EXPECT_LE(j["steady_max_error_mm"].get<double>(), j["max_error_mm"].get<double>());
  EXPECT_GE(j["steady_rms_path_error_mm"].get<double>(), 0.0);
}

TEST(CliSimulate, BadDynamicsKeyIsExitTwoAndWritesNothing) {
  const fs::path d = tmp_dir("bad");
  std::ofstream(d / "s.toml") << scene("[dynamics]\nrate_hz = -5.0\n");
  EXPECT_EQ(run("simulate " + (d / "s.toml").string() + " -o " + (d / "out").string()), 2);
  EXPECT_FALSE(fs::exists(d / "out"));
  std::ofstream(d / "t.toml") << scene("[controller]\nmode = \"fuzzy\"\n");
  EXPECT_EQ(run("simulate " + (d / "t.toml").string() + " -o " + (d / "out").string()), 2);
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(CliSimulate, DivergenceIsExitThreeWithThePartialLogMarkedFailed) {
  const fs::path d = tmp_dir("diverge");
  std::ofstream(d / "s.toml") << scene(
      "[dynamics]\nrate_hz = 20.0\n[controller]\nkp = 1e7\nkv = 0.0\n[actuator]\nkind = \"direct\"\n");
  EXPECT_EQ(run("simulate " + (d / "s.toml").string() + " -o " + (d / "out").string()), 3);
  const auto j = nlohmann::json::parse(read(d / "out" / "sim.json"));
  EXPECT_EQ(j["status"], "failed");
  EXPECT_FALSE(j["failure"].get<std::string>().empty());
  EXPECT_GT(j["steps"].get<int>(), 0);
  EXPECT_LT(j["steps"].get<int>(), 11);
}

}  // namespace
