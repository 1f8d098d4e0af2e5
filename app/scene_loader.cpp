// Scene loader: TOML text -> validated Scene, and Scene -> resolved TOML (every default filled
// in), both by walking the scene schema (app/scene_schema.hpp) table by table.
#include "app/scene_loader.hpp"

#include <fstream>
#include <sstream>
#include <system_error>

#include "app/scene_budget.hpp"
#include "app/scene_schema.hpp"
#include "app/toml_prescan.hpp"
#include "app/toml_reader.hpp"
#include "assets/assets.hpp"
#include "render/media/input_file.hpp"

namespace softik::app {
namespace fs = std::filesystem;
namespace {

constexpr const char* kDefaultSceneAsset = "scenes/default.toml";
constexpr const char* kDefaultSceneName = "<default>";
constexpr media::InputKind kSceneFileKind{
    "scene file", "a .toml scene file, or \"default\" for the built-in scene"};

bool simulated(const Scene& s) { return s.has_dynamics; }

Scene parse_scene(std::string_view text, const std::string& file) {
  if (Status s = prescan_toml(text, file); !s.ok()) throw SceneError(s.error().message);
  const toml::table doc = parse_toml(text, file);
  auto ctx = std::make_shared<TomlContext>();
  ctx->file = file;
  TomlSection root = root_section(ctx, doc);
  Scene scene;
  scene.source = file;
  for (const SceneTable& table : scene_tables()) table.read(root, scene);
  check_unknown_keys(*ctx, doc);
  check_run_cost_at_load(root, scene);
  return scene;
}

}  // namespace

const std::vector<SceneTable>& scene_tables() {
  static const std::vector<SceneTable> tables = {
      table_entry(top_level_table()),
      table_entry(
          robot_table(),
          {.required = true, .missing = "a [robot] table with at least one [[robot.segments]]"}),
      array_entry(
          segment_table(), [](auto& s) -> auto& { return s.robot.segments; }, 1, 100),
      // Before [ik]: the solver must suit them, and [ik] hands their shapes to the IK.
      obstacles_entry(),
      table_entry(ik_table()),
      table_entry(ik_secondary_table()),
      // Optional only in [controller] mode = "pressures" (the controller table says so).
      table_entry(trajectory_table(),
                  {.written = [](const Scene& s) { return s.has_trajectory; },
                   .on_present = [](Scene& s, bool present) { s.has_trajectory = present; }}),
      table_entry(dynamics_table(),
                  {.written = simulated,
                   .on_present = [](Scene& s, bool present) { s.has_dynamics = present; }}),
      // The actuator before the controller: a pressure schedule has a column per bellow.
      table_entry(actuator_table(), {.written = simulated}),
      table_entry(controller_table(), {.written = simulated}),
      table_entry(compare_table(),
                  {.written = [](const Scene& s) { return s.compare.present; },
                   .on_present = [](Scene& s, bool present) { s.compare.present = present; }}),
      table_entry(render_table()),
      table_entry(render_camera_table(), {.written = render_camera_written, .shorthand = true}),
      table_entry(checks_table(), {.omit_if_empty = true}),
      table_entry(published_table(), {.omit_if_empty = true}),
      table_entry(workspace_table()),
  };
  return tables;
}

Result<Scene> load_scene_text(std::string_view text, const std::string& file) {
  try {
    return parse_scene(text, file);
  } catch (const SceneError& e) {
    return invalid_input(e.what());
  }
}

Result<Scene> load_scene_file(const fs::path& file) {
  Result<std::string> text =
      media::read_input_file(file, media::kMaxSceneFileBytes, kSceneFileKind);
  if (!text.ok()) return text.error();
  return load_scene_text(text.value(), file.string());
}

Result<Scene> load_default_scene() {
  const auto text = assets::find(kDefaultSceneAsset);
  if (!text) return runtime_error("the built-in scene scenes/default.toml is not embedded");
  return load_scene_text(*text, kDefaultSceneName);
}

Result<Scene> load_scene_argument(const std::string& argument) {
  if (argument.empty() || argument == "default") return load_default_scene();
  return load_scene_file(argument);
}

std::string resolved_scene_toml(const Scene& scene) {
  toml::table root;
  for (const SceneTable& table : scene_tables()) table.write(scene, root);
  std::ostringstream os;
  os << "# Resolved scene " << scene.source << " (every default filled in)\n";
  os << format_toml(root) << "\n";
  return os.str();
}

}  // namespace softik::app
