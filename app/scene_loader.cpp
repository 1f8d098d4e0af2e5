// Scene loader: TOML text -> validated Scene, and Scene -> resolved TOML (every default filled in).
// The top level, [robot], [[robot.segments]], [ik] and [ik.secondary] are read here; the other
// tables by their owners' section loaders (app/scene_sections.hpp).
#include "app/scene_loader.hpp"

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <system_error>

#include "app/scene_budget.hpp"
#include "app/scene_sections.hpp"
#include "app/toml_reader.hpp"
#include "app/toml_prescan.hpp"
#include "assets/assets.hpp"
#include "render/input_file.hpp"

namespace softik::app {
namespace fs = std::filesystem;
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr int kMaxSegments = 100;
constexpr const char* kDefaultSceneAsset = "scenes/default.toml";
constexpr const char* kDefaultSceneName = "<default>";
constexpr render::InputKind kSceneFileKind{
    "scene file", "a .toml scene file, or \"default\" for the built-in scene"};

bool valid_name(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-')) return false;
  return true;
}

// Top level: name, title, description.
void load_top_level(TomlSection& root, Scene& scene) {
  scene.name = root.string_required("name");
  if (!valid_name(scene.name))
    root.fail("name", "is \"" + scene.name + "\"",
              "1 to 64 characters from [a-z0-9-], e.g. \"flower-1seg\"");
  scene.title = root.string("title", scene.name);
  scene.description = root.string("description", "");
}

// One [[robot.segments]] table.
core::SegmentSpec load_segment(TomlSection& s, bool planar) {
  core::SegmentSpec seg;
  seg.length_mm = s.number_required("length_mm", Range::positive());
  const double L = seg.length_mm;
  const auto ext = s.interval("extension_mm", {-L / 10.0, L / 10.0});
  // The shortest segment must still have a positive length.
  if (!(L + ext[0] > 0.0)) {
    std::ostringstream what;
    what.precision(12);
    what << "lower bound " << ext[0] << " mm shortens the " << L << " mm segment to "
         << (L + ext[0]) << " mm";
    std::ostringstream expected;
    expected.precision(12);
    expected << "lo > -length_mm = " << -L;
    s.fail("extension_mm", what.str(), expected.str());
  }
  seg.extension_min_mm = ext[0];
  seg.extension_max_mm = ext[1];
  const Range bend = planar ? Range::closed(-360.0, 360.0) : Range::closed(0.0, 360.0);
  const std::array<double, 2> bend_def =
      planar ? std::array<double, 2>{-140.0, 140.0} : std::array<double, 2>{0.0, 140.0};
  const auto b = s.interval("bending_deg", bend_def, bend);
  seg.bending_min_rad = b[0] * kDegToRad;
  seg.bending_max_rad = b[1] * kDegToRad;
  return seg;
}

// [robot] and [[robot.segments]].
void load_robot(TomlSection& root, Scene& scene) {
  TomlSection robot = root.section("robot");
  if (!robot.present())
    root.fail("robot", "is missing", "a [robot] table with at least one [[robot.segments]]");
  core::RobotModel& m = scene.robot;
  m = core::RobotModel{};
  m.dimension = static_cast<int>(robot.integer("dimension", 3, 2, 3));
  m.links = static_cast<int>(robot.integer("links", 6, 1, 1000));
  const std::string conv = robot.choice("convention", "pcc", {"pcc", "paper"});
  m.convention = conv == "paper" ? core::Convention::Paper : core::Convention::Pcc;
  std::vector<TomlSection> segs = robot.sections("segments");
  if (segs.empty())
    robot.fail("segments", "is missing", "at least one [[robot.segments]] table");
  if (static_cast<int>(segs.size()) > kMaxSegments)
    robot.fail("segments", "has " + std::to_string(segs.size()) + " tables",
               "at most " + std::to_string(kMaxSegments) + " [[robot.segments]] tables");
  m.segments.clear();
  for (TomlSection& s : segs) m.segments.push_back(load_segment(s, m.planar()));
}

// [ik] and [ik.secondary]. Needs the robot (segment count, dimension).
void load_ik(TomlSection& root, Scene& scene) {
  TomlSection ik = root.section("ik");
  core::IkOptions& o = scene.ik;
  const std::string solver = ik.choice("solver", "sqp", {"sqp", "dls", "analytic"});
  o.solver = solver == "dls"        ? core::IkSolverKind::Dls
             : solver == "analytic" ? core::IkSolverKind::Analytic
                                    : core::IkSolverKind::Sqp;
  if (o.solver == core::IkSolverKind::Analytic && scene.robot.segment_count() != 1)
    ik.fail("solver",
            "is \"analytic\" for a robot with " + std::to_string(scene.robot.segment_count()) +
                " segments",
            "\"sqp\" or \"dls\" (the closed form exists only for 1 segment)");
  o.tolerance_mm = ik.number("tolerance_mm", 1e-9, Range::positive());
  scene.robot.compensate_drift = ik.boolean("compensate_drift", true);
  o.max_iterations = static_cast<int>(ik.integer("max_iterations", 200, 1, 100000));

  TomlSection sec = ik.section("secondary");
  const std::string kind = sec.choice("kind", "none", {"none", "tip_angle", "tip_direction"});
  if (kind == "tip_angle" && !scene.robot.planar())
    sec.fail("kind", "is \"tip_angle\" on a 3D robot",
             "\"tip_direction\" or \"none\" for dimension = 3 (tip_angle needs dimension = 2)");
  if (kind == "tip_direction" && scene.robot.planar())
    sec.fail("kind", "is \"tip_direction\" on a planar robot",
             "\"tip_angle\" or \"none\" for dimension = 2 (tip_direction needs dimension = 3)");
  o.secondary = kind == "tip_angle"       ? core::SecondaryTask::TipAngle
                : kind == "tip_direction" ? core::SecondaryTask::TipDirection
                                          : core::SecondaryTask::None;
  o.secondary_angle_rad = sec.number("angle_deg", 30.0, Range::closed(-360.0, 360.0)) * kDegToRad;
  const Eigen::VectorXd dir = sec.vector("direction", Eigen::Vector3d::UnitZ(), 3);
  if (!(dir.norm() > 1e-12))
    sec.fail("direction", "is the zero vector", "a non-zero [x, y, z] (normalised on load)");
  o.secondary_direction = unit_direction(Eigen::Vector3d(dir[0], dir[1], dir[2]));
}

Scene parse_scene(std::string_view text, const std::string& file) {
  if (Status s = prescan_toml(text, file); !s.ok()) throw SceneError(s.error().message);
  const toml::table doc = parse_toml(text, file);
  auto ctx = std::make_shared<TomlContext>();
  ctx->file = file;
  TomlSection root = root_section(ctx, doc);
  Scene scene;
  scene.source = file;
  load_top_level(root, scene);
  load_robot(root, scene);
  load_ik(root, scene);
  load_trajectory_section(root, scene);
  load_dynamics_sections(root, scene);
  load_render_section(root, scene);
  load_checks_section(root, scene);
  load_workspace_section(root, scene);
  check_unknown_keys(*ctx, doc);
  check_run_cost_at_load(root, scene);
  return scene;
}

// Degrees for output: the shortest decimal (up to 17 digits) that converts back to the same
// radians, so 140 deg is written as 140 and not as 140.00000000000003.
double degrees_for_output(double rad) {
  const double deg = rad / kDegToRad;
  for (int digits = 12; digits <= 17; ++digits) {
    std::ostringstream os;
    os.precision(digits);
    os << deg;
    const double back = std::stod(os.str());
    if (back * kDegToRad == rad) return back;
  }
  return deg;
}

toml::array pair(double a, double b) {
  toml::array arr;
  arr.push_back(a);
  arr.push_back(b);
  return arr;
}

}  // namespace

Result<Scene> load_scene_text(std::string_view text, const std::string& file) {
  try {
    return parse_scene(text, file);
  } catch (const SceneError& e) {
    return invalid_input(e.what());
  }
}

Result<Scene> load_scene_file(const fs::path& file) {
  Result<std::string> text = render::read_input_file(file, render::kMaxSceneFileBytes, kSceneFileKind);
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
  // Top level
  root.insert("name", scene.name);
  root.insert("title", scene.title);
  root.insert("description", scene.description);

  // [robot], [[robot.segments]]
  const core::RobotModel& m = scene.robot;
  toml::table robot;
  robot.insert("dimension", m.dimension);
  robot.insert("links", m.links);
  robot.insert("convention", m.convention == core::Convention::Paper ? "paper" : "pcc");
  toml::array segs;
  for (const core::SegmentSpec& s : m.segments) {
    toml::table t;
    t.insert("length_mm", s.length_mm);
    t.insert("extension_mm", pair(s.extension_min_mm, s.extension_max_mm));
    t.insert("bending_deg",
             pair(degrees_for_output(s.bending_min_rad), degrees_for_output(s.bending_max_rad)));
    segs.push_back(std::move(t));
  }
  robot.insert("segments", std::move(segs));
  root.insert("robot", std::move(robot));

  // [ik], [ik.secondary]
  const core::IkOptions& o = scene.ik;
  toml::table ik;
  ik.insert("solver", o.solver == core::IkSolverKind::Dls        ? "dls"
                      : o.solver == core::IkSolverKind::Analytic ? "analytic"
                                                                 : "sqp");
  ik.insert("tolerance_mm", o.tolerance_mm);
  ik.insert("compensate_drift", m.compensate_drift);
  ik.insert("max_iterations", o.max_iterations);
  toml::table sec;
  sec.insert("kind", o.secondary == core::SecondaryTask::TipAngle       ? "tip_angle"
                     : o.secondary == core::SecondaryTask::TipDirection ? "tip_direction"
                                                                        : "none");
  sec.insert("angle_deg", degrees_for_output(o.secondary_angle_rad));
  toml::array dir;
  for (int i = 0; i < 3; ++i) dir.push_back(o.secondary_direction[i]);
  sec.insert("direction", std::move(dir));
  ik.insert("secondary", std::move(sec));
  root.insert("ik", std::move(ik));

  // The other owners' tables
  write_trajectory_section(scene, root);
  write_dynamics_sections(scene, root);
  write_render_section(scene, root);
  write_checks_section(scene, root);
  write_workspace_section(scene, root);

  std::ostringstream os;
  os << "# Resolved scene " << scene.source << " (every default filled in)\n";
  os << format_toml(root) << "\n";
  return os.str();
}

}  // namespace softik::app
