// A scene's run cost against the documented limits (issue 15, items 1 and 8): 64-bit counts from
// the closed forms (frames = 1 + floor(span fps), steps = round(span rate) + 1), the frame cap at
// its exact boundary, the memory budget naming the deciding key with its place, and the budget's
// environment override.
#include "app/scene_budget.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "app/scene_loader.hpp"

namespace softik::app {
namespace {

const std::string kScene =
    "name = \"b\"\n"            // 1
    "[robot]\n"                 // 2
    "[[robot.segments]]\n"      // 3
    "length_mm = 64.4\n"        // 4
    "[trajectory]\n"            // 5
    "points = 50\n"             // 6
    "duration_s = DURATION\n";  // 7

std::string scene_text(const std::string& duration, const std::string& extra = "") {
  std::string s = kScene;
  s.replace(s.find("DURATION"), 8, duration);
  return s + extra;
}

Scene load(const std::string& text) {
  Result<Scene> r = load_scene_text(text, "s.toml");
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? r.value() : Scene{};
}

std::string load_error(const std::string& text) {
  Result<Scene> r = load_scene_text(text, "s.toml");
  EXPECT_FALSE(r.ok());
  return r.ok() ? "" : r.error().message;
}

TEST(RunCost, CountsFollowTheClosedFormsIn64Bits) {
  Scene s = load(scene_text("2.0", "[dynamics]\nrate_hz = 250.0\nhold_s = 1.5\n"));
  RunCost c = estimate_run_cost(s, true, true);
  EXPECT_EQ(c.points, 50.0);
  EXPECT_EQ(c.span_s, 3.5);
  EXPECT_EQ(c.steps, 3.5 * 250 + 1);
  EXPECT_EQ(c.frames, 1 + 3.5 * 30);
  c = estimate_run_cost(s, false, true);  // no simulation: no hold
  EXPECT_EQ(c.steps, 0.0);
  EXPECT_EQ(c.frames, 61.0);
  // The 7.2e7 s: 2,160,000,001 frames, not -2147483647.
  s.trajectory.duration_s = 7.2e7;
  EXPECT_EQ(estimate_run_cost(s, false, true).frames, 2160000001.0);
}

TEST(RunCost, TheFrameCapHoldsAtItsExactBoundary) {
  // 1 + floor(d * 30) = 216000 at d = 215999 / 30; one more frame is refused.
  load(scene_text("7199.9667"));
  const std::string m = load_error(scene_text("7200.0"));
  EXPECT_EQ(
      m.rfind("s.toml:7:14: trajectory.duration_s: is 7200 s: 216001 video frames at 30 fps", 0),
      0u)
      << m;
  EXPECT_NE(m.find("at most 216000 frames, 7200 s at 30 fps"), std::string::npos) << m;
  // With dynamics, hold_s counts and is named.
  const std::string h =
      load_error(scene_text("7000.0", "[dynamics]\nrate_hz = 1.0\nhold_s = 300.0\n"));
  EXPECT_NE(h.find("is 7000 s + dynamics.hold_s = 300 s: 219001 video frames"), std::string::npos)
      << h;
}

TEST(RunCost, TheMemoryBudgetNamesTheKeyAndItsPlace) {
  const std::string m = load_error(scene_text("10.0", "[dynamics]\nrate_hz = 1e6\n"));
  EXPECT_EQ(m.rfind("s.toml:9:11: dynamics.rate_hz: is 1e+06 Hz over trajectory.duration_s = 10 s: "
                    "10000001 simulation steps, about ",
                    0),
            0u)
      << m;
  EXPECT_NE(m.find("within the 4 GiB memory budget"), std::string::npos) << m;
  std::string many = "name = \"b\"\n[robot]\n";
  for (int i = 0; i < 20; ++i) many += "[[robot.segments]]\nlength_mm = 5.0\n";
  const std::string p = load_error(many + "[trajectory]\npoints = 5000000\n");
  EXPECT_EQ(p.rfind("s.toml:44:10: trajectory.points: is 5000000 points, about ", 0), 0u) << p;
  // The estimate is the documented model.
  const Scene s = load(scene_text("10.0", "[dynamics]\nrate_hz = 1000.0\n"));
  const double steps = 10001, bellows = 3;
  EXPECT_DOUBLE_EQ(estimate_run_cost(s, true, false).memory_bytes,
                   kBaseBytes + 50 * (kPointBytes + kPointBytesPerSegment) +
                       steps * (kStepBytes + kStepBytesPerSegment + 8 * bellows));
}

TEST(RunCost, TheBudgetCanBeRaisedFromTheEnvironment) {
  const std::string text = scene_text("10.0", "[dynamics]\nrate_hz = 1e6\n");
  EXPECT_FALSE(load_scene_text(text, "s.toml").ok());
  ::setenv("SOFTIK_MEMORY_BUDGET_MIB", "1048576", 1);  // 1 TiB
  EXPECT_EQ(memory_budget_bytes(), std::uint64_t{1} << 40);
  EXPECT_TRUE(load_scene_text(text, "s.toml").ok());
  ::setenv("SOFTIK_MEMORY_BUDGET_MIB", "lots", 1);  // not a number: the default
  EXPECT_EQ(memory_budget_bytes(), kDefaultMemoryBudgetBytes);
  ::unsetenv("SOFTIK_MEMORY_BUDGET_MIB");
}

TEST(RunCost, CommandLineChangesAreCheckedWithTheOption) {
  Scene s = load(scene_text("1000.0"));
  EXPECT_TRUE(check_run_cost(s, false, true).ok());
  s.render.fps = 240;
  const Status st = check_run_cost(s, false, true, fps_option(240));
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("240001 video frames at 240 fps (with --fps 240)"),
            std::string::npos)
      << st.error().message;
  EXPECT_TRUE(check_run_cost(s, false, false).ok());  // --no-render
}

TEST(SceneKeyPlace, FindsTheKeyInTheSceneFile) {
  const std::string file = std::string(SOFTIK_TEST_TMP) + "/scene_key_place.toml";
  { std::ofstream(file) << scene_text("2.0", "[render]\nmsaa = 8\n"); }
  EXPECT_EQ(scene_key_place(file, "render.msaa"), file + ":9:8");
  EXPECT_EQ(scene_key_place(file, "trajectory.duration_s"), file + ":7:14");
  EXPECT_EQ(scene_key_place(file, "dynamics.rate_hz"), file);  // not written: the file alone
  EXPECT_EQ(scene_key_place("/nonexistent.toml", "render.msaa"), "/nonexistent.toml");
  EXPECT_NE(scene_key_place("<default>", "name"), "<default>");  // the built-in scene has a name
}

}  // namespace
}  // namespace softik::app
