// [trajectory]: the desired tip path (core/trajectory.hpp), and the waypoint CSV reader (core
// does no I/O). Only the keys of the chosen kind (and flower style) apply, so a key of another
// kind is "unknown".
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app/scene_budget.hpp"
#include "app/scene_csv.hpp"
#include "app/scene_schema.hpp"
#include "core/trajectory.hpp"
#include "render/media/input_file.hpp"

namespace softik::app {
namespace {

namespace fs = std::filesystem;
using core::FlowerStyle;
using core::TrajectoryConfig;
using core::TrajectoryKind;

// Reads a waypoint CSV: a header `x,y,z` (planar: `x,y`), then one row of numbers per point (mm).
// Errors name the CSV file and line.
std::vector<Eigen::Vector3d> read_waypoints(TomlSection& t, const std::string& key,
                                            const fs::path& file, bool planar) {
  Result<std::string> text = media::read_input_file(
      file, media::kMaxWaypointFileBytes,
      {"waypoint file", "a CSV file (header x,y,z) relative to the scene file"});
  if (!text.ok()) t.fail(key, text.error().message, "");
  std::istringstream in{std::string(media::strip_utf8_bom(text.value()))};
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
  if (!header)
    csv_error(std::max(number, 1),
              "is empty (expected a header \"" + header_expected + "\" and rows)");
  if (pts.empty()) csv_error(number, "has no rows (expected at least one waypoint)");
  return pts;
}

// The defaults that depend on the kind (and flower style); the rest are TrajectoryConfig's
// in-class defaults (a rose flower's).
void apply_kind_defaults(TrajectoryConfig& s) {
  switch (s.kind) {
    case TrajectoryKind::Flower:
      if (s.flower_style == FlowerStyle::Authors) {
        s.points = 1000;
        s.centre_mm = Eigen::Vector3d(100, 100, 100);
        s.radius_mm = 30.0;
      }
      break;
    case TrajectoryKind::Circle:
      s.radius_mm = 20.0;
      break;
    case TrajectoryKind::Helix:
      s.centre_mm = Eigen::Vector3d(0, 0, 55);
      s.radius_mm = 15.0;
      s.turns = 2.0;
      break;
    case TrajectoryKind::Waypoints:
      s.points = 0;
      break;
    case TrajectoryKind::Line:
    case TrajectoryKind::Expression:
      break;
  }
}

// Which kinds a key belongs to.
using Applies = std::function<bool(const Scene&, const Scene&)>;
Applies kinds(std::initializer_list<TrajectoryKind> list) {
  const std::vector<TrajectoryKind> v(list);
  return [v](const Scene& s, const Scene&) {
    return std::find(v.begin(), v.end(), s.trajectory.kind) != v.end();
  };
}
bool rose(const Scene& s, const Scene&) {
  return s.trajectory.kind == TrajectoryKind::Flower &&
         s.trajectory.flower_style == FlowerStyle::Rose;
}
bool authors(const Scene& s, const Scene&) {
  return s.trajectory.kind == TrajectoryKind::Flower &&
         s.trajectory.flower_style == FlowerStyle::Authors;
}
bool rose_circle_helix(const Scene& s, const Scene& c) {
  return rose(s, c) || s.trajectory.kind == TrajectoryKind::Circle ||
         s.trajectory.kind == TrajectoryKind::Helix;
}

// An expression key must parse and be finite at every sample of t; planar robots have no z.
void check_expression_key(TomlSection& t, const std::string& key, const std::string& expression,
                          const TrajectoryConfig& spec, bool planar) {
  if (planar && key == "z" && t.has("z") && expression != "0")
    t.fail("z", "is given for a planar robot", "no z (planar paths lie in the X-Y plane)");
  const Status st = core::check_expression(expression);
  if (!st.ok())
    t.fail(key, st.error().message, "a muparser expression in t, e.g. \"175 + 50*cos(t)\"");
  const Status samples =
      core::check_expression_samples(expression, spec.t_min, spec.t_max, spec.points);
  if (!samples.ok()) t.fail(key, samples.error().message, "a finite number at every sample of t");
}

// Resolves the waypoint file against the scene's folder and reads it.
void load_waypoints(TomlSection& t, Scene& scene, const Scene&) {
  TrajectoryConfig& s = scene.trajectory;
  const fs::path file = resolve_scene_path(scene.source, s.waypoints_file);
  std::error_code ec;
  if (!fs::exists(file, ec))
    t.fail("file", "\"" + file.string() + "\" does not exist",
           "a CSV file (header x,y,z) relative to the scene file");
  s.waypoints_mm = read_waypoints(t, "file", file, scene.robot.planar());
}

}  // namespace

const TableSchema<Scene>& trajectory_table() {
  static const TableSchema<Scene> table = [] {
    TableSchema<Scene> t("trajectory");
    const auto flower = kinds({TrajectoryKind::Flower});
    const auto centred =
        kinds({TrajectoryKind::Flower, TrajectoryKind::Circle, TrajectoryKind::Helix});
    const auto circular = kinds({TrajectoryKind::Circle, TrajectoryKind::Helix});
    const auto expression = kinds({TrajectoryKind::Expression});
    // Kind and sampling
    t.choice(
         "kind", [](auto& s) -> auto& { return s.trajectory.kind; }, core::kTrajectoryKindNames,
         "the path's shape; each kind has its own keys (below)")
        .selects_case();
    t.choice(
         "style", [](auto& s) -> auto& { return s.trajectory.flower_style; },
         core::kFlowerStyleNames,
         "`rose`: a rose curve r = a cos(k u) about `centre_mm` in the plane orthogonal to "
         "`normal` (`petals` even: k = petals/2, u in [0, 2 pi]; odd: k = petals, u in [0, pi]); "
         "the default is a four-petal flower at z = 60 mm that a 64.4 mm segment with dL in "
         "[-6.44, 6.44] mm and theta in [0, 140] deg reaches everywhere (its centre is on the "
         "base axis, so the path crosses theta = 0). `authors`: the three-segment flower of the "
         "authors' MATLAB code (MATH.md section 10): four petals of points/4 samples each")
        .when(flower)
        .selects_case();
    t.step([](TomlSection&, Scene& s, const Scene&) { apply_kind_defaults(s.trajectory); });
    t.integer(
         "points", [](auto& s) -> auto& { return s.trajectory.points; }, 1, 10000000,
         "samples of the path; waypoints: `0` keeps the file's rows as they are, otherwise the "
         "polyline is resampled uniformly by arc length (first and last row kept); the "
         "authors' flower: a multiple of 4")
        .integer_range_by([](const Scene& s, const Scene&) {
          return std::array<long long, 2>{s.trajectory.kind == TrajectoryKind::Waypoints ? 0 : 1,
                                          10000000};
        })
        .then([](TomlSection& t, Scene& s, const Scene& c) {
          if (authors(s, c) && s.trajectory.points % 4 != 0)
            t.fail("points", "is " + std::to_string(s.trajectory.points) + ", not a multiple of 4",
                   "a multiple of 4: the authors' flower has four equal petals");
        });
    t.number(
        "duration_s", [](auto& s) -> auto& { return s.trajectory.duration_s; }, "s",
        Range::non_negative(),
        "time of the last sample; a render may have at most 216,000 frames (`1 + floor((duration_s "
        "+ hold_s) * fps)`, 2 hours at 30 fps), and the whole run must fit the memory budget "
        "([docs/limits.md](../docs/limits.md))");

    // flower, circle, helix
    t.vector3(
         "centre_mm", [](auto& s) -> auto& { return s.trajectory.centre_mm; }, "[x, y, z]", "mm",
         "centre of the flower or circle; of the helix's first circle", true, true)
        .when(centred);
    t.number(
         "radius_mm", [](auto& s) -> auto& { return s.trajectory.radius_mm; }, "mm",
         Range::positive(), "circle radius; flower: the petal length a")
        .when(centred);
    t.number(
         "depth_mm", [](auto& s) -> auto& { return s.trajectory.depth_mm; }, "mm",
         Range::non_negative(), "the authors' flower depth b")
        .when(authors);
    t.integer(
         "petals", [](auto& s) -> auto& { return s.trajectory.petals; }, 1, 64,
         "petals of the rose")
        .when(rose);
    t.direction(
         "normal", [](auto& s) -> auto& { return s.trajectory.normal; },
         "normal of the path's plane (with z: u is measured from +x)")
        .when(rose_circle_helix);
    t.number(
         "start_deg", [](auto& s) -> auto& { return s.trajectory.start_deg; }, "deg",
         Range::closed(-360, 360),
         "start angle of the path parameter (the rose: its rotation about `normal`)")
        .when(rose_circle_helix);
    t.number(
         "turns", [](auto& s) -> auto& { return s.trajectory.turns; }, "", Range::positive(),
         "turns of the circle or helix")
        .when(circular);
    t.number(
         "pitch_mm", [](auto& s) -> auto& { return s.trajectory.pitch_mm; }, "mm per turn", Range{},
         "rise along `normal` per turn (negative descends)")
        .when(kinds({TrajectoryKind::Helix}));

    // line
    t.vector3(
         "start_mm", [](auto& s) -> auto& { return s.trajectory.start_mm; }, "[x, y, z]", "mm",
         "first point", true, true)
        .when(kinds({TrajectoryKind::Line}));
    t.vector3(
         "end_mm", [](auto& s) -> auto& { return s.trajectory.end_mm; }, "[x, y, z]", "mm",
         "last point", true, true)
        .when(kinds({TrajectoryKind::Line}));

    // expression
    t.interval(
         "t", [](auto& s) -> auto& { return s.trajectory.t_min; },
         [](auto& s) -> auto& { return s.trajectory.t_max; }, "(parameter)", Range{},
         "range of the parameter t, sampled uniformly")
        .when(expression);
    const std::pair<const char*, std::string TrajectoryConfig::*> exprs[] = {
        {"x", &TrajectoryConfig::x_expr},
        {"y", &TrajectoryConfig::y_expr},
        {"z", &TrajectoryConfig::z_expr}};
    for (const auto& expr : exprs) {  // (no structured binding: clang 14 cannot capture one)
      const char* key = expr.first;
      const auto member = expr.second;
      const std::string name = key;
      t.string(
           key, [member](auto& s) -> auto& { return s.trajectory.*member; },
           "an expression in t (and the constant pi), mm, e.g. `\"175 + 50*cos(t)\"`; it must "
           "evaluate to a finite number at every sample (else exit 2, naming the key); planar "
           "robots: no `z` other than `\"0\"`")
          .when(expression)
          .then([name, member](TomlSection& t, Scene& s, const Scene&) {
            check_expression_key(t, name, s.trajectory.*member, s.trajectory, s.robot.planar());
          });
      if (name == "z") t.write_when([](const Scene& s, const Scene&) { return !s.robot.planar(); });
    }

    // waypoints
    t.string_required(
         "file", [](auto& s) -> auto& { return s.trajectory.waypoints_file; },
         "a CSV file relative to the scene file's folder (the current folder for the "
         "built-in scene): the header `x,y,z` (planar: `x,y`), then one row of finite "
         "numbers (mm) per waypoint; blank lines are skipped; a bad header or row is "
         "rejected as `path.csv:LINE: trajectory.file: ...` (exit 2)")
        .when(kinds({TrajectoryKind::Waypoints}))
        .range_doc("a path")
        .then(load_waypoints);

    // Planar paths lie in the X-Y plane.
    t.step([](TomlSection&, Scene& s, const Scene&) {
      if (!s.robot.planar()) return;
      s.trajectory.centre_mm.z() = 0.0;
      s.trajectory.start_mm.z() = 0.0;
      s.trajectory.end_mm.z() = 0.0;
    });
    return t;
  }();
  return table;
}

}  // namespace softik::app
