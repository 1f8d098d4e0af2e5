// [trajectory] table: kind-specific keys (scenes/README.md), and the waypoint CSV reader (core
// does no I/O). Only the keys of the chosen kind are read, so a key of another kind is "unknown".
#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "app/scene_budget.hpp"
#include "app/scene_csv.hpp"
#include "app/scene_sections.hpp"
#include "core/trajectory.hpp"
#include "render/input_file.hpp"

namespace softik::app {
namespace {

namespace fs = std::filesystem;
using core::FlowerStyle;
using core::TrajectoryKind;

constexpr double kPi = std::numbers::pi;

const std::vector<std::string> kKinds = {"flower", "circle", "helix", "line", "expression", "waypoints"};

TrajectoryKind kind_of(const std::string& s) {
  if (s == "circle") return TrajectoryKind::Circle;
  if (s == "helix") return TrajectoryKind::Helix;
  if (s == "line") return TrajectoryKind::Line;
  if (s == "expression") return TrajectoryKind::Expression;
  if (s == "waypoints") return TrajectoryKind::Waypoints;
  return TrajectoryKind::Flower;
}

const char* kind_name(TrajectoryKind k) {
  switch (k) {
    case TrajectoryKind::Flower: return "flower";
    case TrajectoryKind::Circle: return "circle";
    case TrajectoryKind::Helix: return "helix";
    case TrajectoryKind::Line: return "line";
    case TrajectoryKind::Expression: return "expression";
    case TrajectoryKind::Waypoints: return "waypoints";
  }
  return "flower";
}

// A point [x, y, z] in mm; planar robots may write [x, y].
Eigen::Vector3d point(TomlSection& t, std::string_view key, const Eigen::Vector3d& def, bool planar) {
  const Eigen::VectorXd v = t.vector(key, def, 3, planar ? 2 : 3);
  return {v[0], v[1], v[2]};
}

Eigen::Vector3d unit_vector(TomlSection& t, std::string_view key, const Eigen::Vector3d& def) {
  const Eigen::VectorXd v = t.vector(key, def, 3);
  if (!(v.norm() > 1e-12)) t.fail(key, "is the zero vector", "a non-zero [x, y, z] (normalised on load)");
  return unit_direction(Eigen::Vector3d(v[0], v[1], v[2]));
}

// Reads a waypoint CSV: a header `x,y,z` (planar: `x,y`), then one row of numbers per point (mm).
// Errors name the CSV file and line.
std::vector<Eigen::Vector3d> read_waypoints(TomlSection& t, const std::string& key, const fs::path& file,
                                            bool planar) {
  Result<std::string> text = render::read_input_file(
      file, render::kMaxWaypointFileBytes, {"waypoint file", "a CSV file (header x,y,z) relative to the scene file"});
  if (!text.ok()) t.fail(key, text.error().message, "");
  std::istringstream in{std::string(render::strip_utf8_bom(text.value()))};
  const std::string where = file.string();
  const auto csv_error = [&](int line, const std::string& what) -> void {
    throw SceneError(where + ":" + std::to_string(line) + ": " + t.key_path(key) + ": " + what);
  };
  const int columns = planar ? 2 : 3;
  const std::string header_expected = planar ? "x,y" : "x,y,z";
  std::vector<Eigen::Vector3d> pts;
  std::string line;
  int number = 0;
  bool header = false;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const std::vector<std::string> cells = split_csv_line(line);
    if (!header) {
      std::string h;
      for (std::size_t i = 0; i < cells.size(); ++i) h += (i ? "," : "") + cells[i];
      if (h != header_expected)
        csv_error(number, "header is \"" + h + "\" (expected \"" + header_expected + "\")");
      header = true;
      continue;
    }
    if (static_cast<int>(cells.size()) != columns)
      csv_error(number, "row has " + std::to_string(cells.size()) + " values (expected " +
                            std::to_string(columns) + " numbers " + header_expected + " in mm)");
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int c = 0; c < columns; ++c) {
      const std::string& s = cells[static_cast<std::size_t>(c)];
      std::size_t used = 0;
      double v = 0.0;
      bool ok = !s.empty();
      if (ok) {
        try {
          v = std::stod(s, &used);
        } catch (const std::exception&) {
          ok = false;
        }
      }
      if (!ok || used != s.size() || !std::isfinite(v))
        csv_error(number, "value \"" + s + "\" in column " + std::to_string(c + 1) +
                              " is not a finite number (expected " + header_expected + " in mm)");
      p[c] = v;
    }
    pts.push_back(p);
  }
  if (!header) csv_error(std::max(number, 1), "is empty (expected a header \"" + header_expected + "\" and rows)");
  if (pts.empty()) csv_error(number, "has no rows (expected at least one waypoint)");
  return pts;
}

}  // namespace

void load_trajectory_section(TomlSection& root, Scene& scene) {
  TomlSection t = root.section("trajectory");
  scene.has_trajectory = t.present();  // load_dynamics_sections: required unless mode = "pressures"
  core::TrajectorySpec& s = scene.trajectory;
  const bool planar = scene.robot.planar();
  s.kind = kind_of(t.choice("kind", "flower", kKinds));
  if (s.kind == TrajectoryKind::Flower)
    s.flower_style = t.choice("style", "rose", {"rose", "authors"}) == "authors" ? FlowerStyle::Authors : FlowerStyle::Rose;
  const bool authors = s.kind == TrajectoryKind::Flower && s.flower_style == FlowerStyle::Authors;

  // Sample count and duration
  const long long default_points = s.kind == TrajectoryKind::Waypoints ? 0 : authors ? 1000 : 1150;
  s.points = static_cast<int>(t.integer("points", default_points, s.kind == TrajectoryKind::Waypoints ? 0 : 1, 10000000));
  if (authors && s.points % 4 != 0)
    t.fail("points", "is " + std::to_string(s.points) + ", not a multiple of 4",
           "a multiple of 4: the authors' flower has four equal petals");
  s.duration_s = t.number("duration_s", 10.0, Range::non_negative());

  switch (s.kind) {
    case TrajectoryKind::Flower:
      if (authors) {
        s.centre_mm = point(t, "centre_mm", {100, 100, 100}, planar);
        s.radius_mm = t.number("radius_mm", 30.0, Range::positive());
        s.depth_mm = t.number("depth_mm", 15.0, Range::non_negative());
      } else {
        s.centre_mm = point(t, "centre_mm", {0, 0, 60}, planar);
        s.radius_mm = t.number("radius_mm", 25.0, Range::positive());
        s.petals = static_cast<int>(t.integer("petals", 4, 1, 64));
        s.normal = unit_vector(t, "normal", Eigen::Vector3d::UnitZ());
        s.start_deg = t.number("start_deg", 0.0, Range::closed(-360, 360));
      }
      break;
    case TrajectoryKind::Circle:
    case TrajectoryKind::Helix: {
      const bool helix = s.kind == TrajectoryKind::Helix;
      s.centre_mm = point(t, "centre_mm", helix ? Eigen::Vector3d(0, 0, 55) : Eigen::Vector3d(0, 0, 60), planar);
      s.radius_mm = t.number("radius_mm", helix ? 15.0 : 20.0, Range::positive());
      s.normal = unit_vector(t, "normal", Eigen::Vector3d::UnitZ());
      s.start_deg = t.number("start_deg", 0.0, Range::closed(-360, 360));
      s.turns = t.number("turns", helix ? 2.0 : 1.0, Range::positive());
      if (helix) s.pitch_mm = t.number("pitch_mm", 5.0);
      break;
    }
    case TrajectoryKind::Line:
      s.start_mm = point(t, "start_mm", {0, 0, 60}, planar);
      s.end_mm = point(t, "end_mm", {20, 0, 60}, planar);
      break;
    case TrajectoryKind::Expression: {
      const auto range = t.interval("t", {0.0, 2 * kPi});
      s.t_min = range[0];
      s.t_max = range[1];
      const std::pair<const char*, std::string*> exprs[] = {{"x", &s.x_expr}, {"y", &s.y_expr}, {"z", &s.z_expr}};
      for (const auto& [key, target] : exprs) {
        *target = t.string(key, "0");
        if (planar && std::string(key) == "z" && t.has("z") && *target != "0")
          t.fail("z", "is given for a planar robot", "no z (planar paths lie in the X-Y plane)");
        const Status st = core::check_expression(*target);
        if (!st.ok()) t.fail(key, st.error().message, "a muparser expression in t, e.g. \"175 + 50*cos(t)\"");
        const Status samples = core::check_expression_samples(*target, s.t_min, s.t_max, s.points);
        if (!samples.ok()) t.fail(key, samples.error().message, "a finite number at every sample of t");
      }
      break;
    }
    case TrajectoryKind::Waypoints: {
      s.waypoints_file = t.string_required("file");
      const fs::path file = resolve_scene_path(scene.source, s.waypoints_file);
      std::error_code ec;
      if (!fs::exists(file, ec))
        t.fail("file", "\"" + file.string() + "\" does not exist", "a CSV file (header x,y,z) relative to the scene file");
      s.waypoints_mm = read_waypoints(t, "file", file, planar);
      break;
    }
  }
  if (planar) {
    s.centre_mm.z() = 0.0;
    s.start_mm.z() = 0.0;
    s.end_mm.z() = 0.0;
  }
}

void write_trajectory_section(const Scene& scene, toml::table& root) {
  if (!scene.has_trajectory) return;
  const core::TrajectorySpec& s = scene.trajectory;
  const bool planar = scene.robot.planar();
  const auto vec = [planar](const Eigen::Vector3d& v) {
    toml::array a;
    a.push_back(v.x());
    a.push_back(v.y());
    if (!planar) a.push_back(v.z());
    return a;
  };
  const auto vec3 = [](const Eigen::Vector3d& v) {
    toml::array a;
    for (int i = 0; i < 3; ++i) a.push_back(v[i]);
    return a;
  };
  toml::table t;
  t.insert("kind", kind_name(s.kind));
  const bool authors = s.kind == TrajectoryKind::Flower && s.flower_style == FlowerStyle::Authors;
  if (s.kind == TrajectoryKind::Flower) t.insert("style", authors ? "authors" : "rose");
  t.insert("points", static_cast<long long>(s.points));
  t.insert("duration_s", s.duration_s);
  switch (s.kind) {
    case TrajectoryKind::Flower:
      t.insert("centre_mm", vec(s.centre_mm));
      t.insert("radius_mm", s.radius_mm);
      if (authors) {
        t.insert("depth_mm", s.depth_mm);
      } else {
        t.insert("petals", static_cast<long long>(s.petals));
        t.insert("normal", vec3(s.normal));
        t.insert("start_deg", s.start_deg);
      }
      break;
    case TrajectoryKind::Circle:
    case TrajectoryKind::Helix:
      t.insert("centre_mm", vec(s.centre_mm));
      t.insert("radius_mm", s.radius_mm);
      t.insert("normal", vec3(s.normal));
      t.insert("start_deg", s.start_deg);
      t.insert("turns", s.turns);
      if (s.kind == TrajectoryKind::Helix) t.insert("pitch_mm", s.pitch_mm);
      break;
    case TrajectoryKind::Line:
      t.insert("start_mm", vec(s.start_mm));
      t.insert("end_mm", vec(s.end_mm));
      break;
    case TrajectoryKind::Expression: {
      toml::array range;
      range.push_back(s.t_min);
      range.push_back(s.t_max);
      t.insert("t", std::move(range));
      t.insert("x", s.x_expr);
      t.insert("y", s.y_expr);
      if (!planar) t.insert("z", s.z_expr);
      break;
    }
    case TrajectoryKind::Waypoints:
      t.insert("file", s.waypoints_file);
      break;
  }
  root.insert("trajectory", std::move(t));
}

}  // namespace softik::app
