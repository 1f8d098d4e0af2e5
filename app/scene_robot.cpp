// The scene's top level (name, title, description), [robot] and [[robot.segments]].
#include <numbers>
#include <sstream>

#include "app/scene_schema.hpp"

namespace softik::app {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

bool valid_name(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-')) return false;
  return true;
}

// The shortest segment must still have a positive length.
void check_extension(TomlSection& t, core::SegmentSpec& g, const Scene&) {
  const double L = g.length_mm;
  if (L + g.extension_min_mm > 0.0) return;
  std::ostringstream what;
  what.precision(12);
  what << "lower bound " << g.extension_min_mm << " mm shortens the " << L << " mm segment to "
       << (L + g.extension_min_mm) << " mm";
  std::ostringstream expected;
  expected.precision(12);
  expected << "lo > -length_mm = " << -L;
  t.fail("extension_mm", what.str(), expected.str());
}

}  // namespace

const TableSchema<Scene>& top_level_table() {
  static const TableSchema<Scene> table = [] {
    TableSchema<Scene> t("");
    t.string_required(
         "name", [](auto& s) -> auto& { return s.name; }, "names the output folder (`out/<name>`)")
        .range_doc("`[a-z0-9-]+`, 1..64 characters")
        .then([](TomlSection& root, Scene& s, const Scene&) {
          if (!valid_name(s.name))
            root.fail("name", "is \"" + s.name + "\"",
                      "1 to 64 characters from [a-z0-9-], e.g. \"flower-1seg\"");
        });
    t.step([](TomlSection&, Scene& s, const Scene&) { s.title = s.name; });
    t.string(
         "title", [](auto& s) -> auto& { return s.title; }, "shown in reports")
        .default_doc("the `name`");
    t.string(
        "description", [](auto& s) -> auto& { return s.description; }, "shown in reports");
    return t;
  }();
  return table;
}

const TableSchema<Scene>& robot_table() {
  static const TableSchema<Scene> table = [] {
    TableSchema<Scene> t("robot");
    t.integer(
         "dimension", [](auto& s) -> auto& { return s.robot.dimension; }, 2, 3,
         "`3` (spatial) or `2` (planar: X-Y plane, base tangent +X, phi = 0, signed theta)")
        .selects_case();
    t.integer(
        "links", [](auto& s) -> auto& { return s.robot.links; }, 1, 1000,
        "rigid links per segment");
    t.choice(
        "convention", [](auto& s) -> auto& { return s.robot.convention; }, core::kConventionNames,
        "`pcc`: torsion-free PCC chaining; `paper`: the authors' MATLAB chaining (MATH.md "
        "section 5)");
    t.number(
        "radius_mm", [](auto& s) -> auto& { return s.robot.radius_mm; }, "mm",
        Range::non_negative(),
        "the body's radius: every link is a capsule of this radius for `[[obstacles]]` "
        "(0: a line)");
    return t;
  }();
  return table;
}

const TableSchema<core::SegmentSpec>& segment_table() {
  static const TableSchema<core::SegmentSpec> table = [] {
    TableSchema<core::SegmentSpec> t("robot.segments");
    t.number_required(
        "length_mm", [](auto& g) -> auto& { return g.length_mm; }, "mm", Range::positive(),
        "rest length L");
    t.step([](TomlSection&, core::SegmentSpec& g, const Scene&) {
      g.extension_min_mm = -g.length_mm / 10.0;
      g.extension_max_mm = g.length_mm / 10.0;
    });
    t.interval(
         "extension_mm", [](auto& g) -> auto& { return g.extension_min_mm; },
         [](auto& g) -> auto& { return g.extension_max_mm; }, "mm", Range{},
         "bounds of dL; the segment never shrinks to nothing")
        .default_doc("`[-0.1 L, 0.1 L]`")
        .range_doc("lo <= hi, L + lo > 0")
        .then(check_extension);
    t.step([](TomlSection&, core::SegmentSpec& g, const Scene& scene) {
      if (scene.robot.planar()) g.bending_min_rad = -140.0 * kDegToRad;
    });
    t.interval(
         "bending_deg", [](auto& g) -> auto& { return g.bending_min_rad; },
         [](auto& g) -> auto& { return g.bending_max_rad; }, "deg", Range::closed(0, 360),
         "bounds of theta; in 3D the bending plane phi gives the sign", Conversion::Degrees)
        .range_by([](const core::SegmentSpec&, const Scene& scene) {
          return scene.robot.planar() ? Range::closed(-360.0, 360.0) : Range::closed(0.0, 360.0);
        });
    return t;
  }();
  return table;
}

}  // namespace softik::app
