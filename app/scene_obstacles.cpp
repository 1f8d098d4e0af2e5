// [[obstacles]]: solids the robot's body (its links as capsules of [robot] radius_mm) keeps
// [ik] clearance_mm away from (core/collision.hpp). Each table is one sphere, capsule, box or
// half-space; planar robots may write points as [x, y] (z = 0).
#include <Eigen/Geometry>
#include <algorithm>
#include <numbers>

#include "app/scene_schema.hpp"

namespace softik::app {
namespace {

using core::ObstacleKind;

constexpr int kMaxObstacles = 64;
constexpr double kDegToRad = std::numbers::pi / 180.0;

auto kinds(std::initializer_list<ObstacleKind> list) {
  std::vector<ObstacleKind> v(list);
  return [v](const SceneObstacle& o, const Scene&) {
    return std::find(v.begin(), v.end(), o.shape.kind) != v.end();
  };
}

// A key the obstacle's kind cannot do without.
auto required(const char* key, const char* expected) {
  return [key, expected](TomlSection& t, SceneObstacle& o, const Scene&) {
    if (!t.has(key))
      t.fail(key, std::string("is missing for kind = \"") + core::name_of(o.shape.kind) + "\"",
             expected);
  };
}

// The key that places the obstacle (named when the base is inside it).
const char* placing_key(ObstacleKind kind) {
  switch (kind) {
    case ObstacleKind::Capsule:
      return "a_mm";
    case ObstacleKind::Plane:
      return "point_mm";
    case ObstacleKind::Sphere:
    case ObstacleKind::Box:
      break;
  }
  return "center_mm";
}

}  // namespace

const TableSchema<SceneObstacle>& obstacle_table() {
  static const TableSchema<SceneObstacle> table = [] {
    using K = ObstacleKind;
    TableSchema<SceneObstacle> t("obstacles");
    t.choice(
         "kind", [](auto& o) -> auto& { return o.shape.kind; }, core::kObstacleKindNames,
         "`sphere`, `capsule` (a segment swept by a ball), `box` or `plane` (a half-space: the "
         "robot stays on the side `normal` points to)")
        .default_doc("required")
        .then([](TomlSection& t, SceneObstacle&, const Scene&) {
          if (!t.has("kind"))
            t.fail("kind", "is missing", "\"sphere\", \"capsule\", \"box\" or \"plane\"");
        });
    t.vector3(
         "center_mm", [](auto& o) -> auto& { return o.shape.center_mm; }, "[x, y, z]", "mm",
         "`sphere`, `box`: the centre", /*planar_xy=*/true)
        .when(kinds({K::Sphere, K::Box}))
        .default_doc("required")
        .then(required("center_mm", "[x, y, z] in mm"));
    t.number_required(
         "radius_mm", [](auto& o) -> auto& { return o.shape.radius_mm; }, "mm", Range::positive(),
         "`sphere`, `capsule`: the radius")
        .when(kinds({K::Sphere, K::Capsule}));
    t.vector3(
         "a_mm", [](auto& o) -> auto& { return o.shape.a_mm; }, "[x, y, z]", "mm",
         "`capsule`: one end of its axis", true)
        .when(kinds({K::Capsule}))
        .default_doc("required")
        .then(required("a_mm", "[x, y, z] in mm"));
    t.vector3(
         "b_mm", [](auto& o) -> auto& { return o.shape.b_mm; }, "[x, y, z]", "mm",
         "`capsule`: the other end of its axis", true)
        .when(kinds({K::Capsule}))
        .default_doc("required")
        .then(required("b_mm", "[x, y, z] in mm"));
    t.vector3(
         "size_mm", [](auto& o) -> auto& { return o.shape.size_mm; }, "[x, y, z]", "mm",
         "`box`: the full edge lengths along its own axes; a planar robot's `[x, y]` gets the "
         "larger of the two as its depth along z",
         true)
        .when(kinds({K::Box}))
        .default_doc("required")
        .range_doc("> 0 each")
        .then(required("size_mm", "[x, y, z] in mm, each > 0"))
        .then([](TomlSection& t, SceneObstacle& o, const Scene& scene) {
          Eigen::Vector3d& size = o.shape.size_mm;
          if (scene.robot.planar() && t.numbers("size_mm", {}, 2, 3).size() == 2)
            size.z() = std::max(size.x(), size.y());
          if (!(size.minCoeff() > 0.0)) t.fail("size_mm", "has an edge <= 0", "every edge > 0 mm");
        });
    t.vector3(
         "rotation_deg", [](auto& o) -> auto& { return o.rotation_deg; }, "[rx, ry, rz]", "deg",
         "`box`: its axes turned about the base's x, then y, then z (extrinsic; R = Rz Ry Rx)")
        .when(kinds({K::Box}))
        .range_doc("finite");
    t.vector3(
         "point_mm", [](auto& o) -> auto& { return o.shape.point_mm; }, "[x, y, z]", "mm",
         "`plane`: a point on it", true)
        .when(kinds({K::Plane}))
        .default_doc("required")
        .then(required("point_mm", "[x, y, z] in mm"));
    t.vector3(
         "normal", [](auto& o) -> auto& { return o.shape.normal; }, "[x, y, z]", "",
         "`plane`: toward the side the robot stays on", true)
        .when(kinds({K::Plane}))
        .default_doc("required")
        .range_doc("non-zero, normalised on load; planar robots may write [x, y]")
        .then(required("normal", "a non-zero [x, y, z]"))
        .then([](TomlSection& t, SceneObstacle& o, const Scene&) {
          if (!(o.shape.normal.norm() > 1e-12))
            t.fail("normal", "is the zero vector", "a non-zero [x, y, z] (normalised on load)");
          o.shape.normal = schema_detail::unit_direction(o.shape.normal);
        });
    // The box's rotation matrix, then core's own checks (the base must be outside).
    t.step([](TomlSection& t, SceneObstacle& o, const Scene&) {
      if (!t.present()) return;  // the README's defaults
      const Eigen::Vector3d r = o.rotation_deg * kDegToRad;
      o.shape.rotation = (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
                          Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                          Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
                             .toRotationMatrix();
      if (o.shape.kind != ObstacleKind::Box) o.shape.rotation.setIdentity();
      if (Status s = core::validate_obstacles({o.shape}); !s.ok()) {
        // core names the obstacle "obstacles[0] (kind): ..."; this table knows its own place.
        const std::string& m = s.error().message;
        const auto colon = m.find("): ");
        const std::string what = colon == std::string::npos ? m : m.substr(colon + 3);
        t.fail(placing_key(o.shape.kind), what,
               "an obstacle clear of the robot's base at the origin (move or shrink it)");
      }
    });
    return t;
  }();
  return table;
}

SceneTable obstacles_entry() {
  SceneTable entry = array_entry(
      obstacle_table(), [](auto& s) -> auto& { return s.obstacles; }, 0, kMaxObstacles);
  // The README lists the keys of every kind, each saying which kinds it belongs to.
  entry.doc = [](const Scene& context) {
    std::vector<DocRow> rows;
    for (const auto& kind : core::kObstacleKindNames) {
      SceneObstacle defaults;
      defaults.shape.kind = kind.value;
      TomlSection empty(std::make_shared<TomlContext>(), nullptr, "obstacles", {});
      obstacle_table().read(empty, defaults, context, /*doc_only=*/true);
      for (DocRow& r : obstacle_table().doc(defaults, context)) {
        auto same = [&](const DocRow& d) { return d.key == r.key; };
        if (std::find_if(rows.begin(), rows.end(), same) == rows.end())
          rows.push_back(std::move(r));
      }
    }
    return rows;
  };
  return entry;
}

}  // namespace softik::app
