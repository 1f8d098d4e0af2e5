// [ik] and [ik.secondary]: the IK solver and the secondary task (core/ik_solver.hpp).
#include "app/scene_schema.hpp"

namespace softik::app {

const TableSchema<Scene>& ik_table() {
  static const TableSchema<Scene> table = [] {
    TableSchema<Scene> t("ik");
    t.choice(
         "solver", [](auto& s) -> auto& { return s.ik.solver; }, core::kIkSolverNames,
         "`sqp`: NLopt SLSQP with the analytic gradient (the paper's method); `dls`: damped "
         "least squares with a null-space secondary task; `analytic`: the closed form, one "
         "segment only")
        .then([](TomlSection& ik, Scene& s, const Scene&) {
          if (s.ik.solver == core::IkSolverKind::Analytic && s.robot.segment_count() != 1)
            ik.fail("solver",
                    "is \"analytic\" for a robot with " + std::to_string(s.robot.segment_count()) +
                        " segments",
                    "\"sqp\" or \"dls\" (the closed form exists only for 1 segment)");
        });
    t.number(
        "tolerance_mm", [](auto& s) -> auto& { return s.ik.tolerance_mm; }, "mm", Range::positive(),
        "a point converges when the tip error is at most this");
    t.boolean(
        "compensate_drift", [](auto& s) -> auto& { return s.robot.compensate_drift; },
        "`true`: dL is the extension of the real arc (the links are its chords); `false`: "
        "the paper's raw rigid-link model (L + dL is the chord sum)");
    t.integer(
        "max_iterations", [](auto& s) -> auto& { return s.ik.max_iterations; }, 1, 100000,
        "per trajectory point");
    // The global fallback and the obstacles (issue 11; core/ik_global.hpp, core/clearance.hpp).
    t.choice(
        "global", [](auto& s) -> auto& { return s.ik.global; }, core::kGlobalSearchNames,
        "the global fallback: `auto` searches further only where the local solve misses the "
        "target, collides or stays on a straight (singular) start; `always` at every point; "
        "`off`: the paper's local method alone");
    t.integer(
        "restarts", [](auto& s) -> auto& { return s.ik.restarts; }, 0, 1000,
        "the fallback's budget of extra starts per point");
    t.integer(
        "restart_solutions", [](auto& s) -> auto& { return s.ik.restart_solutions; }, 1, 1000,
        "the fallback stops once this many starts reach the target (the one nearest the "
        "previous posture wins)");
    t.number(
        "clearance_mm", [](auto& s) -> auto& { return s.ik.clearance_mm; }, "mm",
        Range::non_negative(),
        "the smallest gap allowed between the body (`[robot] radius_mm`) and every "
        "`[[obstacles]]` solid; a hard constraint");
    t.step([](TomlSection& ik, Scene& s, const Scene&) {
      s.ik.obstacles.clear();
      for (const SceneObstacle& o : s.obstacles) s.ik.obstacles.push_back(o.shape);
      if (!s.ik.obstacles.empty() && s.ik.solver != core::IkSolverKind::Sqp)
        ik.fail("solver",
                std::string("is \"") + core::name_of(s.ik.solver) + "\" with " +
                    std::to_string(s.ik.obstacles.size()) + " [[obstacles]]",
                "\"sqp\" (the clearance is an SLSQP constraint)");
    });
    return t;
  }();
  return table;
}

const TableSchema<Scene>& ik_secondary_table() {
  static const TableSchema<Scene> table = [] {
    TableSchema<Scene> t("ik.secondary");
    t.choice(
         "kind", [](auto& s) -> auto& { return s.ik.secondary; }, core::kSecondaryTaskNames,
         "the lower-priority task: `tip_angle` for planar robots, `tip_direction` for 3D ones; "
         "`min_pressure` (3D, `[actuator]` bellows): the posture whose static pressures "
         "`u = H^+ (K + G)` have the smallest norm")
        .then([](TomlSection& sec, Scene& s, const Scene&) {
          const core::SecondaryTask kind = s.ik.secondary;
          if (kind == core::SecondaryTask::TipAngle && !s.robot.planar())
            sec.fail(
                "kind", "is \"tip_angle\" on a 3D robot",
                "\"tip_direction\" or \"none\" for dimension = 3 (tip_angle needs dimension = 2)");
          if (kind == core::SecondaryTask::TipDirection && s.robot.planar())
            sec.fail(
                "kind", "is \"tip_direction\" on a planar robot",
                "\"tip_angle\" or \"none\" for dimension = 2 (tip_direction needs dimension = 3)");
        })
        .then([](TomlSection& sec, Scene& s, const Scene&) {
          if (s.ik.secondary == core::SecondaryTask::MinPressure && s.robot.planar())
            sec.fail("kind", "is \"min_pressure\" on a planar robot",
                     "\"tip_angle\" or \"none\" for dimension = 2 (min_pressure needs a 3D robot "
                     "with bellows)");
        });
    t.number(
        "angle_deg", [](auto& s) -> auto& { return s.ik.secondary_angle_rad; }, "deg",
        Range::closed(-360.0, 360.0),
        "`tip_angle`: the tip's angle from the +X axis (the sum of theta)", Conversion::Degrees);
    t.direction(
        "direction", [](auto& s) -> auto& { return s.ik.secondary_direction; },
        "`tip_direction`: the desired tip tangent in the base frame");
    return t;
  }();
  return table;
}

}  // namespace softik::app
