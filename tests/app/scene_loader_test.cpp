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

#include <unistd.h>

#include "scene_text.hpp"

namespace softik::app {
namespace {

constexpr double kPi = std::numbers::pi;

using test::kBase3d;
using test::load_error;
using test::load_ok;
using test::starts_with;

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
  const Scene s =
      load_ok(kBase3d + "[controller]\nreference_rates = true\nfeedforward = \"full\"\n");
  EXPECT_EQ(s.simulation.controller.feedforward, core::Feedforward::Full);
  // core's default: the full feedforward with the reference's rates; static without them.
  EXPECT_EQ(load_ok(kBase3d).simulation.controller.feedforward, core::Feedforward::Full);
  EXPECT_EQ(load_ok(kBase3d + "[controller]\nreference_rates = false\n")
                .simulation.controller.feedforward,
            core::Feedforward::Static);
  const std::string m = load_error(
      kBase3d + "[controller]\nreference_rates = false\nfeedforward = \"full\"\n");  // line 8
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
  EXPECT_TRUE(
      starts_with(m, "t.toml:4:9: robot.links: is a string (expected an integer in [1, 1000])"))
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
  EXPECT_TRUE(starts_with(m,
                          "t.toml:5:13: robot.segments[0].length_mm: is 0, out of range "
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
  const std::string m = load_error(kBase3d +
                                   "[[robot.segments]]\nlength_mm = 10\n"
                                   "[ik]\nsolver = \"analytic\"\n");  // line 9
  EXPECT_TRUE(starts_with(m, "t.toml:9:10: ik.solver: is \"analytic\" for a robot with 2 segments"))
      << m;
}

TEST(SceneLoaderErrors, UnknownSolverListsTheChoices) {
  const std::string m = load_error(kBase3d + "[ik]\nsolver = \"newton\"\n");
  EXPECT_TRUE(starts_with(m,
                          "t.toml:7:10: ik.solver: unknown value \"newton\" "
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
  EXPECT_TRUE(
      starts_with(m, "t.toml:7:8: ik.secondary.kind: is \"tip_direction\" on a planar robot"))
      << m;
}

TEST(SceneLoaderErrors, ZeroTipDirection) {
  const std::string m = load_error(kBase3d +
                                   "[ik.secondary]\nkind = \"tip_direction\"\n"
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
  EXPECT_TRUE(starts_with(m,
                          "t.toml:1:8: name: is \"Flower_1\" (expected 1 to 64 characters from "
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
  EXPECT_EQ(r.error().kind, ErrorKind::InvalidInput);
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

namespace softik::app {
namespace {

// The validation scenes' keys: open-loop pressures without a trajectory, initial states, creep,
// the mass convention and [compare], against the files in a scratch folder.
struct PressureScene : ::testing::Test {
  std::filesystem::path dir;
  void SetUp() override {
    dir =
        std::filesystem::temp_directory_path() / ("softik-pressures-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "p.csv")
        << "t_s,u1_pa,u2_pa,u3_pa,kx_per_m,ky_per_m\n0,1000,0,0,0.5,0.1\n1,2000,0,0,0.7,0.2\n";
    std::ofstream(dir / "bad.csv") << "t_s,u1_pa,u2_pa,u3_pa\n0,1,2,3\n1,1,x,3\n";
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  Result<Scene> load(const std::string& extra) {
    const std::filesystem::path f = dir / "s.toml";
    std::ofstream(f) << kBase3d << "[dynamics]\n" << extra;
    return load_scene_file(f);
  }
};

TEST_F(PressureScene, KeysReachTheSimulationConfigAndTheTrajectoryIsOptional) {
  Result<Scene> r = load(
      "creep = false\ncreep_decay = [1.0, 2.0]\ncreep_coupling = [3.0, 4.0]\ncreep_gain = [5.0, 6.0]\n"
      "mass_convention = \"conserving\"\ninitial_state = [0.0, 1.0, 2.0]\ninitial_creep = [0, 0, 1e-4]\n"
      "[controller]\nmode = \"pressures\"\nfile = \"p.csv\"\n"
      "[compare]\nfile = \"p.csv\"\nsensor_offsets = [0.36, 0.1]\nsensor_rotation_rad = -0.5\n"
      "[checks]\nmax_rms_error_vs_measured = 0.37\n[published]\nrms_error_vs_measured = 0.37\n");
  ASSERT_TRUE(r.ok()) << r.error().message;
  const Scene& s = r.value();
  EXPECT_FALSE(s.has_trajectory);
  const core::SimulationConfig& c = s.simulation;
  EXPECT_EQ(c.controller.mode, core::ControllerMode::Pressures);
  ASSERT_EQ(c.pressures.t_s.size(), 2u);
  EXPECT_EQ(c.pressures.u_pa[1][0], 2000.0);
  EXPECT_FALSE(c.dynamics.creep);
  EXPECT_EQ(c.dynamics.creep_decay[1], 2.0);
  EXPECT_EQ(c.dynamics.creep_coupling[0], 3.0);
  EXPECT_EQ(c.dynamics.creep_gain[1], 6.0);
  EXPECT_EQ(c.dynamics.mass_convention, core::MassConvention::Conserving);
  ASSERT_EQ(c.initial_state.size(), 3);
  EXPECT_EQ(c.initial_state[2], 2.0);
  EXPECT_EQ(c.initial_creep[2], 1e-4);
  EXPECT_EQ(c.initial_rates.size(), 0);
  ASSERT_TRUE(s.compare.present);
  EXPECT_EQ(s.compare.record.value[1][0], 0.7);
  EXPECT_EQ(s.compare.spec.offsets[0], 0.36);
  EXPECT_EQ(s.compare.spec.rotation_rad, -0.5);
  EXPECT_EQ(*s.checks.max_rms_error_vs_measured, 0.37);
  EXPECT_EQ(*s.checks.published.rms_error_vs_measured, 0.37);
  // The resolved scene loads back to the same values (no [trajectory] written).
  const std::string resolved = resolved_scene_toml(s);
  EXPECT_EQ(resolved.find("[trajectory]"), std::string::npos);
  std::ofstream(dir / "r.toml") << resolved;
  Result<Scene> back = load_scene_file(dir / "r.toml");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back.value().simulation.initial_state, c.initial_state);
  EXPECT_EQ(back.value().compare.spec.rotation_rad, -0.5);
  EXPECT_FALSE(back.value().has_trajectory);
}

TEST_F(PressureScene, BadInputNamesTheKeyOrTheCsvLine) {
  auto error = [&](const std::string& extra) {
    Result<Scene> r = load(extra);
    EXPECT_FALSE(r.ok()) << extra;
    return r.ok() ? std::string() : r.error().message;
  };
  EXPECT_NE(error("initial_state = [0.0, 1.0]\n").find("dynamics.initial_state"),
            std::string::npos);
  EXPECT_NE(error("[controller]\nmode = \"pressures\"\n").find("controller.file"),
            std::string::npos);
  EXPECT_NE(error("[controller]\nmode = \"pressures\"\nfile = \"bad.csv\"\n").find("bad.csv:3"),
            std::string::npos);
  EXPECT_NE(
      error("[controller]\nmode = \"pressures\"\nfile = \"none.csv\"\n").find("does not exist"),
      std::string::npos);
  const std::string col = error("[compare]\nfile = \"p.csv\"\nkx_column = \"kappa\"\n");
  EXPECT_NE(col.find("compare.kx_column"), std::string::npos) << col;
  EXPECT_NE(col.find("no column \"kappa\""), std::string::npos) << col;
  EXPECT_NE(error("[compare]\nfile = \"p.csv\"\nbending_direction_deg = 90\n").find("unknown"),
            std::string::npos);
  // A closed-loop mode still needs its trajectory: the default one is used, IK runs.
  Result<Scene> closed = load("");
  ASSERT_TRUE(closed.ok());
  EXPECT_TRUE(closed.value().has_trajectory);
}

}  // namespace
}  // namespace softik::app
