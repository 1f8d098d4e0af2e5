// Scene loader: every key of the top level, [robot], [[robot.segments]], [ik], [ik.secondary]
// reaches the Scene with the documented defaults and units, and every bad input is rejected as
// InvalidInput with `file:line:col: key.path: what (expected ...)`.
#include "app/scene_loader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

namespace softik::app {
namespace {

constexpr double kPi = std::numbers::pi;

// A minimal valid 3D scene; tests append or replace lines.
const std::string kBase3d =
    "name = \"base-3d\"\n"          // line 1
    "[robot]\n"                     // line 2
    "dimension = 3\n"               // line 3
    "[[robot.segments]]\n"          // line 4
    "length_mm = 64.4\n";           // line 5

// Loads text that must fail; returns the message.
std::string load_error(const std::string& text) {
  Result<Scene> r = load_scene_text(text, "t.toml");
  EXPECT_FALSE(r.ok()) << "expected an error for:\n" << text;
  if (r.ok()) return "";
  EXPECT_EQ(r.error().kind, ErrorKind::InvalidInput);
  EXPECT_EQ(r.error().exit_code(), ExitCode::InvalidInput);
  return r.error().message;
}

Scene load_ok(const std::string& text) {
  Result<Scene> r = load_scene_text(text, "t.toml");
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? r.value() : Scene{};
}

bool starts_with(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

TEST(SceneLoader, EveryOwnedKeyReachesTheSceneInInternalUnits) {
  const Scene s = load_ok(
      "name = \"four-seg\"\n"
      "title = \"Four\"\n"
      "description = \"d\"\n"
      "[robot]\n"
      "dimension = 2\n"
      "links = 12\n"
      "convention = \"pcc\"\n"
      "[[robot.segments]]\n"
      "length_mm = 50\n"
      "extension_mm = [-5.0, 2.5]\n"
      "bending_deg = [-90.0, 45.0]\n"
      "[[robot.segments]]\n"
      "length_mm = 30.5\n"
      "[ik]\n"
      "solver = \"dls\"\n"
      "tolerance_mm = 1e-6\n"
      "compensate_drift = false\n"
      "max_iterations = 77\n"
      "[ik.secondary]\n"
      "kind = \"tip_angle\"\n"
      "angle_deg = -45\n");
  EXPECT_EQ(s.source, "t.toml");
  EXPECT_EQ(s.name, "four-seg");
  EXPECT_EQ(s.title, "Four");
  EXPECT_EQ(s.description, "d");
  EXPECT_EQ(s.robot.dimension, 2);
  EXPECT_EQ(s.robot.links, 12);
  EXPECT_EQ(s.robot.convention, core::Convention::Pcc);
  ASSERT_EQ(s.robot.segment_count(), 2);
  EXPECT_DOUBLE_EQ(s.robot.segments[0].length_mm, 50.0);
  EXPECT_DOUBLE_EQ(s.robot.segments[0].extension_min_mm, -5.0);
  EXPECT_DOUBLE_EQ(s.robot.segments[0].extension_max_mm, 2.5);
  EXPECT_DOUBLE_EQ(s.robot.segments[0].bending_min_rad, -kPi / 2);
  EXPECT_DOUBLE_EQ(s.robot.segments[0].bending_max_rad, kPi / 4);
  // Defaults of the second segment: +-10 % of its length, planar bending +-140 deg.
  EXPECT_DOUBLE_EQ(s.robot.segments[1].length_mm, 30.5);
  EXPECT_DOUBLE_EQ(s.robot.segments[1].extension_min_mm, -3.05);
  EXPECT_DOUBLE_EQ(s.robot.segments[1].extension_max_mm, 3.05);
  EXPECT_DOUBLE_EQ(s.robot.segments[1].bending_min_rad, -140.0 * kPi / 180.0);
  EXPECT_DOUBLE_EQ(s.robot.segments[1].bending_max_rad, 140.0 * kPi / 180.0);
  EXPECT_EQ(s.ik.solver, core::IkSolverKind::Dls);
  EXPECT_DOUBLE_EQ(s.ik.tolerance_mm, 1e-6);
  EXPECT_FALSE(s.robot.compensate_drift);
  EXPECT_EQ(s.ik.max_iterations, 77);
  EXPECT_EQ(s.ik.secondary, core::SecondaryTask::TipAngle);
  EXPECT_DOUBLE_EQ(s.ik.secondary_angle_rad, -kPi / 4);
}

TEST(SceneLoader, AbsentKeysTakeTheDocumentedDefaults) {
  const Scene s = load_ok(kBase3d);
  EXPECT_EQ(s.title, "base-3d");  // title defaults to the name
  EXPECT_EQ(s.description, "");
  EXPECT_EQ(s.robot.links, 6);
  EXPECT_EQ(s.robot.convention, core::Convention::Pcc);
  EXPECT_TRUE(s.robot.compensate_drift);
  EXPECT_DOUBLE_EQ(s.robot.segments[0].extension_min_mm, -6.44);
  EXPECT_DOUBLE_EQ(s.robot.segments[0].extension_max_mm, 6.44);
  EXPECT_DOUBLE_EQ(s.robot.segments[0].bending_min_rad, 0.0);
  EXPECT_DOUBLE_EQ(s.robot.segments[0].bending_max_rad, 140.0 * kPi / 180.0);
  EXPECT_EQ(s.ik.solver, core::IkSolverKind::Sqp);
  EXPECT_DOUBLE_EQ(s.ik.tolerance_mm, 1e-9);
  EXPECT_EQ(s.ik.max_iterations, 200);
  EXPECT_EQ(s.ik.secondary, core::SecondaryTask::None);
}

TEST(SceneLoader, TipDirectionIsNormalised) {
  const Scene s = load_ok(kBase3d +
                          "[ik.secondary]\n"
                          "kind = \"tip_direction\"\n"
                          "direction = [3, 0, 4]\n");
  EXPECT_EQ(s.ik.secondary, core::SecondaryTask::TipDirection);
  EXPECT_NEAR(s.ik.secondary_direction.x(), 0.6, 1e-15);
  EXPECT_NEAR(s.ik.secondary_direction.y(), 0.0, 1e-15);
  EXPECT_NEAR(s.ik.secondary_direction.z(), 0.8, 1e-15);
}

TEST(SceneLoader, PaperConventionAndAnalyticSolverForOneSegment) {
  std::string text = kBase3d;
  text.replace(text.find("dimension = 3\n"), 14, "dimension = 3\nconvention = \"paper\"\n");
  const Scene s = load_ok(text + "[ik]\nsolver = \"analytic\"\n");
  EXPECT_EQ(s.robot.convention, core::Convention::Paper);
  EXPECT_EQ(s.ik.solver, core::IkSolverKind::Analytic);
}

// ---- bad input: each class names file:line:col and the key ----

TEST(SceneLoaderErrors, UnknownKeyIsNamedWithItsPlace) {
  const std::string m = load_error(kBase3d + "colour = 3\n");  // line 6, inside the segment
  EXPECT_TRUE(starts_with(m, "t.toml:6:10: robot.segments[0].colour: unknown key")) << m;
}

TEST(SceneLoader, FullFeedforwardReachesTheControllerAndNeedsTheReferenceRates) {
  const Scene s = load_ok(kBase3d + "[controller]\nreference_rates = true\nfeedforward = \"full\"\n");
  EXPECT_EQ(s.simulation.controller.feedforward, core::Feedforward::Full);
  // core's default: the full feedforward with the reference's rates; static without them.
  EXPECT_EQ(load_ok(kBase3d).simulation.controller.feedforward, core::Feedforward::Full);
  EXPECT_EQ(load_ok(kBase3d + "[controller]\nreference_rates = false\n").simulation.controller.feedforward,
            core::Feedforward::Static);
  const std::string m =
      load_error(kBase3d + "[controller]\nreference_rates = false\nfeedforward = \"full\"\n");  // line 8
  EXPECT_TRUE(starts_with(m, "t.toml:8:15: controller.feedforward: ")) << m;
  EXPECT_NE(m.find("reference_rates"), std::string::npos) << m;
}

TEST(SceneLoaderErrors, UnknownTopLevelTableIsRejected) {
  const std::string m = load_error(kBase3d + "[robto]\nlinks = 3\n");
  EXPECT_TRUE(starts_with(m, "t.toml:6:1: robto: unknown key")) << m;
}

TEST(SceneLoaderErrors, WrongTypeNamesTheTypeAndTheExpectation) {
  std::string text = kBase3d;
  text.replace(text.find("dimension = 3\n"), 14, "dimension = 3\nlinks = \"six\"\n");
  const std::string m = load_error(text);
  EXPECT_TRUE(starts_with(m, "t.toml:4:9: robot.links: is a string (expected an integer in [1, 1000])"))
      << m;
}

TEST(SceneLoaderErrors, OutOfRangeLinks) {
  std::string text = kBase3d;
  text.replace(text.find("dimension = 3\n"), 14, "dimension = 3\nlinks = 1001\n");
  const std::string m = load_error(text);
  EXPECT_TRUE(starts_with(m, "t.toml:4:9: robot.links: is 1001, out of range")) << m;
}

TEST(SceneLoaderErrors, DimensionOtherThanTwoOrThree) {
  std::string text = kBase3d;
  text.replace(text.find("dimension = 3"), 13, "dimension = 4");
  const std::string m = load_error(text);
  EXPECT_TRUE(starts_with(m, "t.toml:3:13: robot.dimension: is 4, out of range")) << m;
}

TEST(SceneLoaderErrors, NanIsRejected) {
  std::string text = kBase3d;
  text.replace(text.find("length_mm = 64.4"), 16, "length_mm = nan");
  const std::string m = load_error(text);
  EXPECT_TRUE(starts_with(m, "t.toml:5:13: robot.segments[0].length_mm: is not finite")) << m;
}

TEST(SceneLoaderErrors, InfInsideAnIntervalIsRejected) {
  const std::string m = load_error(kBase3d + "bending_deg = [0.0, inf]\n");
  EXPECT_NE(m.find("t.toml:6:"), std::string::npos) << m;
  EXPECT_NE(m.find("robot.segments[0].bending_deg: is not finite"), std::string::npos) << m;
}

TEST(SceneLoaderErrors, ZeroLengthSegmentCannotExist) {
  std::string text = kBase3d;
  text.replace(text.find("length_mm = 64.4"), 16, "length_mm = 0");
  const std::string m = load_error(text);
  EXPECT_TRUE(starts_with(m, "t.toml:5:13: robot.segments[0].length_mm: is 0, out of range "
                             "(expected a number > 0)"))
      << m;
}

TEST(SceneLoaderErrors, ExtensionThatShrinksTheSegmentToNothing) {
  const std::string m = load_error(kBase3d + "extension_mm = [-64.4, 1.0]\n");
  EXPECT_TRUE(starts_with(m, "t.toml:6:16: robot.segments[0].extension_mm: lower bound")) << m;
  EXPECT_NE(m.find("expected lo > -length_mm"), std::string::npos) << m;
}

TEST(SceneLoaderErrors, NegativeBendingIn3d) {
  const std::string m = load_error(kBase3d + "bending_deg = [-10.0, 90.0]\n");
  EXPECT_NE(m.find("robot.segments[0].bending_deg: is -10, out of range (expected a number in "
                   "[0, 360])"),
            std::string::npos)
      << m;
}

TEST(SceneLoaderErrors, IntervalWithLoAboveHi) {
  const std::string m = load_error(kBase3d + "extension_mm = [2.0, -2.0]\n");
  EXPECT_TRUE(starts_with(m, "t.toml:6:16: robot.segments[0].extension_mm: has lo > hi")) << m;
}

TEST(SceneLoaderErrors, RobotWithoutSegments) {
  const std::string m = load_error("name = \"x\"\n[robot]\ndimension = 3\n");
  EXPECT_TRUE(starts_with(m, "t.toml:2:1: robot.segments: is missing")) << m;
}

TEST(SceneLoaderErrors, AnalyticSolverNeedsOneSegment) {
  const std::string m = load_error(kBase3d + "[[robot.segments]]\nlength_mm = 10\n"
                                   "[ik]\nsolver = \"analytic\"\n");  // line 9
  EXPECT_TRUE(starts_with(m, "t.toml:9:10: ik.solver: is \"analytic\" for a robot with 2 segments"))
      << m;
}

TEST(SceneLoaderErrors, UnknownSolverListsTheChoices) {
  const std::string m = load_error(kBase3d + "[ik]\nsolver = \"newton\"\n");
  EXPECT_TRUE(starts_with(m, "t.toml:7:10: ik.solver: unknown value \"newton\" "
                             "(expected sqp|dls|analytic)"))
      << m;
}

TEST(SceneLoaderErrors, NonPositiveTolerance) {
  const std::string m = load_error(kBase3d + "[ik]\ntolerance_mm = 0.0\n");
  EXPECT_TRUE(starts_with(m, "t.toml:7:16: ik.tolerance_mm: is 0, out of range")) << m;
}

TEST(SceneLoaderErrors, TipAngleOnA3dRobot) {
  const std::string m = load_error(kBase3d + "[ik.secondary]\nkind = \"tip_angle\"\n");
  EXPECT_TRUE(starts_with(m, "t.toml:7:8: ik.secondary.kind: is \"tip_angle\" on a 3D robot")) << m;
}

TEST(SceneLoaderErrors, TipDirectionOnAPlanarRobot) {
  std::string text = kBase3d;
  text.replace(text.find("dimension = 3"), 13, "dimension = 2");
  const std::string m = load_error(text + "[ik.secondary]\nkind = \"tip_direction\"\n");
  EXPECT_TRUE(starts_with(m, "t.toml:7:8: ik.secondary.kind: is \"tip_direction\" on a planar robot"))
      << m;
}

TEST(SceneLoaderErrors, ZeroTipDirection) {
  const std::string m = load_error(kBase3d + "[ik.secondary]\nkind = \"tip_direction\"\n"
                                   "direction = [0, 0, 0]\n");
  EXPECT_TRUE(starts_with(m, "t.toml:8:13: ik.secondary.direction: is the zero vector")) << m;
}

TEST(SceneLoaderErrors, InvalidTomlSyntaxNamesThePlace) {
  const std::string m = load_error("name = \"x\"\n[robot\n");
  EXPECT_TRUE(starts_with(m, "t.toml:2:")) << m;
  EXPECT_NE(m.find("invalid TOML"), std::string::npos) << m;
}

TEST(SceneLoaderErrors, BadNameCharacters) {
  std::string text = kBase3d;
  text.replace(0, text.find('\n'), "name = \"Flower_1\"");
  const std::string m = load_error(text);
  EXPECT_TRUE(starts_with(m, "t.toml:1:8: name: is \"Flower_1\" (expected 1 to 64 characters from "
                             "[a-z0-9-]"))
      << m;
}

TEST(SceneLoaderErrors, MissingName) {
  const std::string m = load_error(kBase3d.substr(kBase3d.find('\n') + 1));
  EXPECT_TRUE(starts_with(m, "t.toml:1:1: name: is missing")) << m;
}

TEST(SceneLoaderErrors, MissingFileIsInvalidInput) {
  const std::filesystem::path missing =
      std::filesystem::path(SOFTIK_TEST_TMP) / "app-ik" / "does-not-exist.toml";
  Result<Scene> r = load_scene_file(missing);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().exit_code(), ExitCode::InvalidInput);
  EXPECT_TRUE(starts_with(r.error().message, missing.string() + ": scene file not found"))
      << r.error().message;
}

TEST(SceneLoader, FileErrorsNameTheFilePath) {
  const std::filesystem::path dir = std::filesystem::path(SOFTIK_TEST_TMP) / "app-ik" / "loader";
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "bad-links.toml";
  {
    std::string text = kBase3d;
    text.replace(text.find("dimension = 3\n"), 14, "dimension = 3\nlinks = 0\n");
    std::ofstream(file) << text;
  }
  Result<Scene> r = load_scene_file(file);
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(starts_with(r.error().message, file.string() + ":4:9: robot.links:"))
      << r.error().message;
}

}  // namespace
}  // namespace softik::app
