// scenes/README.md's key tables are what the scene schema says (app/scene_readme.hpp), and the
// schema's defaults are what the loader resolves.
#include "app/scene_readme.hpp"

#include <gtest/gtest.h>

#include <cstdlib>

#include "app/cli_support.hpp"
#include "app/scene_loader.hpp"
#include "app/scene_schema.hpp"

namespace softik::app {
namespace {
namespace fs = std::filesystem;

// Fails when the README's tables are stale; SOFTIK_UPDATE_SCENE_README=1 rewrites them in place.
TEST(SceneReadme, TablesMatchTheSchema) {
  const fs::path readme = fs::path(SOFTIK_SOURCE_DIR) / "scenes" / "README.md";
  const std::string text = test::read_file(readme);
  Result<std::string> fresh = regenerate_scene_readme(text);
  ASSERT_TRUE(fresh.ok()) << fresh.error().message;
  if (fresh.value() == text) return;
  const char* update = std::getenv("SOFTIK_UPDATE_SCENE_README");
  if (update && std::string(update) == "1") {
    test::write_file(readme, fresh.value());
    GTEST_SKIP() << "rewrote " << readme;
  }
  const fs::path expected = test::scratch_dir("scene-readme", "expected") / "README.md";
  test::write_file(expected, fresh.value());
  FAIL() << "scenes/README.md's key tables differ from the schema; see `diff " << readme.string()
         << " " << expected.string() << "`, and update with SOFTIK_UPDATE_SCENE_README=1 "
         << "build/release/tests/softik_app_tests --gtest_filter=SceneReadme.*";
}

// Every table of the schema is documented in the README exactly once.
TEST(SceneReadme, EveryTableHasOneBlock) {
  const std::string text = test::read_file(fs::path(SOFTIK_SOURCE_DIR) / "scenes" / "README.md");
  for (const std::string& id : scene_doc_ids()) {
    const std::string marker = "<!-- schema: " + id + " -->";
    const auto first = text.find(marker);
    EXPECT_NE(first, std::string::npos) << marker;
    EXPECT_EQ(text.find(marker, first + 1), std::string::npos) << marker << " twice";
  }
  EXPECT_FALSE(scene_doc_table("no.such.table").ok());
}

// A table's row for a key shows the default the loader resolves: the helix's pitch (declared by
// TrajectoryConfig's in-class default) and a planar robot's gravity (set by a step).
TEST(SceneReadme, DefaultsAreWhatTheLoaderResolves) {
  Result<Scene> helix = load_scene_text(
      "name = \"h\"\n[robot]\n[[robot.segments]]\nlength_mm = 64.4\n[trajectory]\nkind = \"helix\"\n",
      "h.toml");
  ASSERT_TRUE(helix.ok()) << helix.error().message;
  EXPECT_EQ(helix.value().trajectory.pitch_mm, core::TrajectoryConfig{}.pitch_mm);
  const std::string circle = scene_doc_table("trajectory.circle").value();
  EXPECT_NE(circle.find("| `pitch_mm` | number | mm per turn | `" +
                        show_number(core::TrajectoryConfig{}.pitch_mm) + "` (helix only) |"),
            std::string::npos)
      << circle;
  Result<Scene> planar = load_scene_text(
      "name = \"p\"\n[robot]\ndimension = 2\n[[robot.segments]]\nlength_mm = 64.4\n", "p.toml");
  ASSERT_TRUE(planar.ok()) << planar.error().message;
  EXPECT_EQ(planar.value().simulation.dynamics.gravity_mps2, Eigen::Vector3d(0.0, -9.81, 0.0));
  EXPECT_NE(
      scene_doc_table("dynamics").value().find("3D: `[0, 0, -9.81]`; planar: `[0, -9.81, 0]`"),
      std::string::npos);
}

// Every enum value has a name, and names map back to their values.
TEST(EnumNames, EveryValueRoundTrips) {
  auto check = [](const auto& table) {
    for (const auto& n : table) {
      EXPECT_STREQ(core::name_of(n.value), n.name);
      EXPECT_EQ(core::value_of<decltype(n.value)>(n.name), n.value);
    }
  };
  check(core::kConventionNames);
  check(core::kIkSolverNames);
  check(core::kGlobalSearchNames);
  check(core::kMassConventionNames);
  check(core::kMeasuredQuantityNames);
  check(core::kSecondaryTaskNames);
  check(core::kTrajectoryKindNames);
  check(core::kFlowerStyleNames);
  check(core::kControllerModeNames);
  check(core::kFeedforwardNames);
  check(core::kActuationKindNames);
  check(core::kIkReasonNames);
  check(core::kObstacleKindNames);
  // core's own to_string() of the IK's enums say the same names
  for (const auto& n : core::kIkReasonNames) EXPECT_STREQ(core::to_string(n.value), n.name);
  for (const auto& n : core::kObstacleKindNames) EXPECT_STREQ(core::to_string(n.value), n.name);
  EXPECT_EQ(std::size(core::kTrajectoryKindNames), 6u);  // Flower .. Waypoints
  EXPECT_FALSE(core::value_of<core::IkSolverKind>("newton").has_value());
}

}  // namespace
}  // namespace softik::app
