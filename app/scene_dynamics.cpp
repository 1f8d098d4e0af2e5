// [dynamics], [controller], [actuator]: the closed loop (core/simulation.hpp and the structs it
// holds). Defaults are the published values (MATH.md section 8, from the model authors' MATLAB
// code BJCaasenbrood/soft-robot-model-MATLAB, for the 17.3 g, 64.4 mm three-bellow actuator).
#include <numbers>

#include "app/scene_csv.hpp"
#include "app/scene_schema.hpp"

namespace softik::app {
namespace {

// [dynamics] start: the initial state.
constexpr core::EnumName<bool> kStartNames[] = {{false, "rest"}, {true, "reference"}};

// The robot's dynamics coordinates: 3 per segment (planar 2).
std::size_t dynamics_dof(const Scene& s) {
  return static_cast<std::size_t>((s.robot.planar() ? 2 : 3) * s.robot.segment_count());
}

bool pressures_mode(const Scene& s, const Scene&) {
  return s.simulation.controller.mode == core::ControllerMode::Pressures;
}

// [controller] file: columns t_s, u1_pa .. u<inputs>_pa (others ignored), rows in time order; the
// mode needs [dynamics] and bellows.
void load_pressures(TomlSection& ctl, Scene& scene, const Scene&) {
  const core::ActuatorConfig& a = scene.simulation.actuator;
  if (!scene.has_dynamics)
    ctl.fail("mode", "is \"pressures\", but the scene has no [dynamics] table",
             "a [dynamics] table");
  if (a.kind != core::ActuationKind::Bellows)
    ctl.fail("mode", "is \"pressures\" with actuator.kind = \"direct\"",
             "actuator.kind = \"bellows\"");
  const int inputs = a.bellows * scene.robot.segment_count();
  const NumericCsv csv = read_numeric_csv(ctl, "file", scene.source);
  const std::size_t t = csv.column(ctl, "file", "t_s");
  std::vector<std::size_t> u;
  for (int i = 1; i <= inputs; ++i)
    u.push_back(csv.column(ctl, "file", "u" + std::to_string(i) + "_pa"));
  core::PressureSchedule& p = scene.simulation.pressures;
  p = {};
  Eigen::VectorXd row(inputs);
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    if (r > 0 && !(csv.rows[r][t] > csv.rows[r - 1][t]))
      throw SceneError(csv.path.string() + ": " + ctl.key_path("file") +
                       ": t_s does not increase at data row " + std::to_string(r + 1));
    p.t_s.push_back(csv.rows[r][t]);
    for (int i = 0; i < inputs; ++i) row[i] = csv.rows[r][u[static_cast<std::size_t>(i)]];
    p.u_pa.push_back(row);
  }
}

bool curvature(const Scene& s, const Scene&) {
  return s.compare.spec.quantity == core::MeasuredQuantity::Curvature;
}
bool bending_angle(const Scene& s, const Scene& c) { return !curvature(s, c); }

// [compare] file: the measured record, in time order, from the named columns.
void load_record(TomlSection& cmp, Scene& scene, const Scene&) {
  Scene::MeasuredCompare& c = scene.compare;
  if (!scene.has_dynamics)
    cmp.fail("file", "compares a simulation, but the scene has no [dynamics] table",
             "a [dynamics] table");
  const bool curv = c.spec.quantity == core::MeasuredQuantity::Curvature;
  const NumericCsv csv = read_numeric_csv(cmp, "file", scene.source);
  const std::size_t t = csv.column(cmp, "time_column", c.time_column);
  std::vector<std::size_t> cols;
  if (curv)
    cols = {csv.column(cmp, "kx_column", c.kx_column), csv.column(cmp, "ky_column", c.ky_column)};
  else
    cols = {csv.column(cmp, "angle_column", c.angle_column)};
  c.record = {};
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    if (r > 0 && !(csv.rows[r][t] > csv.rows[r - 1][t]))
      throw SceneError(csv.path.string() + ": " + cmp.key_path("file") + ": " + c.time_column +
                       " does not increase at data row " + std::to_string(r + 1));
    c.record.t_s.push_back(csv.rows[r][t]);
    c.record.value.emplace_back(csv.rows[r][cols[0]], curv ? csv.rows[r][cols[1]] : 0.0);
  }
}

}  // namespace

const TableSchema<Scene>& dynamics_table() {
  static const TableSchema<Scene> table = [] {
    TableSchema<Scene> t("dynamics");
    t.number(
        "rate_hz", [](auto& s) -> auto& { return s.simulation.rate_hz; }, "Hz",
        Range::closed(1.0, 1e6),
        "control and integration rate; one sim.csv row per control step (paper exp. 2: 250 Hz). The "
        "steps, `(duration_s + hold_s) * rate_hz`, must fit the memory budget: about 5 million for "
        "one segment in the default 4 GiB ([docs/limits.md](../docs/limits.md))");
    t.integer(
        "substeps", [](auto& s) -> auto& { return s.simulation.substeps; }, 1, 1000,
        "integrator steps per control step (the control is held over the step)");
    t.number(
        "hold_s", [](auto& s) -> auto& { return s.simulation.hold_s; }, "s",
        Range::closed(0.0, 3600.0),
        "simulated time after the IK track's end, holding its last posture");
    t.choice(
        "start", [](auto& s) -> auto& { return s.simulation.start_at_reference; }, kStartNames,
        "initial state: straight and unstretched at rest (the paper: \"from the initial state "
        "of zero\"), or the first IK posture at rest");
    t.number(
        "line_density_kg_per_m",
        [](auto& s) -> auto& { return s.simulation.dynamics.line_density_kg_per_m; }, "kg/m",
        Range::positive(),
        "backbone line density m0/l0 at rest per unit rest length (0.017 / 0.064); segment mass = "
        "density x L (the code's convention scales it by 1 / (1 + eps), docs/MATH.md)");
    t.number(
        "radius_m", [](auto& s) -> auto& { return s.simulation.dynamics.radius_m; }, "m",
        Range::non_negative(),
        "cross-section radius; slice inertia dm r^2/(4 l) (I + t t^T) (the code's; docs/MATH.md)");
    t.number(
        "payload_kg", [](auto& s) -> auto& { return s.simulation.dynamics.payload_kg; }, "kg",
        Range::non_negative(), "point mass at the robot's tip");
    t.step([](TomlSection&, Scene& s, const Scene&) {
      if (s.robot.planar()) s.simulation.dynamics.gravity_mps2 = Eigen::Vector3d(0.0, -9.81, 0.0);
    });
    t.vector3(
        "gravity_mps2", [](auto& s) -> auto& { return s.simulation.dynamics.gravity_mps2; },
        "[x, y, z]", "m/s^2",
        "gravity in the world frame. 3D: the robot stands along +z (MATH.md: -z of the "
        "world). Planar robots lie in the X-Y plane, so softik takes that plane as vertical "
        "with -Y down (a softik choice: the paper's G(q_d) for its planar case needs gravity "
        "in the plane)",
        /*planar_xy=*/true);
    t.vector3(
        "elongation_stiffness", [](auto& s) -> auto& { return s.simulation.dynamics.elongation; },
        "[a1, a2, a3]", "", "`k_e(x) = a1 + a2 (tanh^2(a3 x) - 1)`, x = l0 eps (m), N/m");
    t.vector3(
        "bending_stiffness", [](auto& s) -> auto& { return s.simulation.dynamics.bending; },
        "[a4, a5, a6]", "",
        "`k_b(b) = A [a4 + a5 (tanh^2(a6 b) - 1)]`, b = l0 abs(kappa) (rad), N m");
    t.number(
        "asymmetry", [](auto& s) -> auto& { return s.simulation.dynamics.asymmetry; }, "",
        Range::non_negative(),
        "c in the bending asymmetry `A = 1 + c b (1 + sin(m phi))` (the MATLAB code's 0.5 x "
        "0.75; 0 = symmetric)");
    t.integer(
        "asymmetry_lobes", [](auto& s) -> auto& { return s.simulation.dynamics.asymmetry_lobes; },
        0, 64, "m in `sin(m phi)` (the number of bellows)");
    t.numbers(
        "damping", "[elongation, bending]", "", Range::non_negative(),
        "Rayleigh damping `R = diag(0.01, 3.02e-7, 3.02e-7)` per segment (the thesis prints "
        "1.05e-5 for bending)",
        [](auto& s) -> auto& { return s.simulation.dynamics.damping_elongation; },
        [](auto& s) -> auto& { return s.simulation.dynamics.damping_bending; });
    t.integer(
        "quadrature_points",
        [](auto& s) -> auto& { return s.simulation.dynamics.quadrature_points; }, 1, 8,
        "Gauss-Legendre points per segment for M, C, G");
    t.choice(
        "mass_convention", [](auto& s) -> auto& { return s.simulation.dynamics.mass_convention; },
        core::kMassConventionNames,
        "`code`: the authors' code (density `m0 / (l0 (1 + eps))`, slice inertia `r0^2 / (4 l)` per "
        "unit mass); `conserving`: mass conserved under stretch, thin-disc inertia `r0^2 / 4` (a "
        "Lagrangian system). Measured difference in docs/MATH.md section 8 (open loop 0.332 vs "
        "0.332 1/m, free oscillation 0.325 vs 2.10 deg RMS)");
    t.boolean(
        "creep", [](auto& s) -> auto& { return s.simulation.dynamics.creep; },
        "the creep (visco-elastic) states `lam_dot = -G1 lam - G2 qd`, force `+ Klm lam` (on in "
        "the authors' validations)");
    t.numbers(
        "creep_decay", "[elongation, bending]", "1/s", Range::non_negative(),
        "`G1 = diag(g1, g3, g3)` (the code's g1, g3 = g5)",
        [](auto& s) -> auto& { return s.simulation.dynamics.creep_decay[0]; },
        [](auto& s) -> auto& { return s.simulation.dynamics.creep_decay[1]; });
    t.numbers(
        "creep_coupling", "[elongation, bending]", "", Range::non_negative(),
        "`G2 = diag(g2, g4, g4)` (the code's g2, g4 = g6)",
        [](auto& s) -> auto& { return s.simulation.dynamics.creep_coupling[0]; },
        [](auto& s) -> auto& { return s.simulation.dynamics.creep_coupling[1]; });
    t.numbers(
        "creep_gain", "[elongation, bending]", "", Range::non_negative(),
        "`Klm = diag(mu_e, mu_b, mu_b)`",
        [](auto& s) -> auto& { return s.simulation.dynamics.creep_gain[0]; },
        [](auto& s) -> auto& { return s.simulation.dynamics.creep_gain[1]; });
    const auto dof = [](const Scene& s, const Scene&) { return dynamics_dof(s); };
    t.vector_of(
         "initial_state", [](auto& s) -> auto& { return s.simulation.initial_state; },
         "array of dof numbers", "", dof, Range{},
         "the state at t = 0 in dynamics coordinates, per segment `[eps, kx, ky]` (planar "
         "`[eps, k]`), curvatures per rest length in 1/m (a release from a bent posture: "
         "`scenes/paper/val-oscillation-1seg.toml`); not with `start = \"reference\"`; unset: "
         "straight, unstretched (or `start`)")
        .range_doc("dof numbers (3 per segment, planar 2), finite")
        .then([](TomlSection& t, Scene& s, const Scene&) {
          if (s.simulation.start_at_reference && s.simulation.initial_state.size() > 0)
            t.fail("initial_state", "is given with start = \"reference\"", "one of the two");
        });
    t.vector_of(
         "initial_rates", [](auto& s) -> auto& { return s.simulation.initial_rates; },
         "array of dof numbers", "", dof, Range{},
         "the state's rates at t = 0 (1/s, 1/(m s)); unset: zeros")
        .range_doc("dof numbers, finite");
    t.vector_of(
         "initial_creep", [](auto& s) -> auto& { return s.simulation.initial_creep; },
         "array of dof numbers", "", dof, Range{}, "the creep states at t = 0; unset: zeros")
        .range_doc("dof numbers, finite");
    t.number(
        "newton_tolerance", [](auto& s) -> auto& { return s.simulation.integrator.tolerance; }, "",
        Range::closed(1e-15, 1e-2),
        "trapezoidal Newton stop: the estimated error of every end velocity <= tol (1 + abs(v))");
    t.integer(
        "newton_max_iterations",
        [](auto& s) -> auto& { return s.simulation.integrator.max_iterations; }, 1, 1000,
        "per step; exceeding it ends the run as a step failure (exit 3)");
    return t;
  }();
  return table;
}

const TableSchema<Scene>& controller_table() {
  static const TableSchema<Scene> table = [] {
    TableSchema<Scene> t("controller");
    t.choice(
         "mode", [](auto& s) -> auto& { return s.simulation.controller.mode; },
         core::kControllerModeNames,
         "`pressures`: open loop, the bellow pressures of `file` applied as recorded (a replayed "
         "experiment); `[trajectory]` is then optional (without it no IK runs; with it the IK's "
         "targets are drawn for comparison); needs `[dynamics]` and bellows. "
         "`model`: `tau = M(q)[qdd_d + kv (qd_d - qd) + kp (q_d - q)] + K(q_d) q_d + G(q_d)` (paper "
         "Eq. controller1 with the stable signs, MATH.md section 9); `pd`: the same without M "
         "(the 3D experiment's form, paper gains kp = 0.16, kv = 0); `replay`: open loop (paper "
         "experiment 1): the commands of a `model` closed loop on the nominal robot (no "
         "`actuator.delay_s`, no `payload_kg`) are recorded and applied without feedback to the "
         "scene's robot")
        .selects_case();
    t.string_required(
         "file", [](auto& s) -> auto& { return s.pressures_file; },
         "a CSV relative to the scene file: header with `t_s` (s, increasing) and `u1_pa` .. "
         "`uN_pa` (Pa, N = bellows x segments, H's column order); other columns are ignored; "
         "linear interpolation between rows, the first / last row held outside, shifted by "
         "`actuator.delay_s` and saturated to `pressure_kpa`; the run spans the rows' times "
         "plus `hold_s`")
        .when(pressures_mode)
        .range_doc("a path")
        .then(load_pressures);
    // A closed-loop mode runs the IK on the (default) trajectory even without a [trajectory] table.
    t.step([](TomlSection&, Scene& s, const Scene& c) {
      if (!pressures_mode(s, c)) s.has_trajectory = true;
    });
    t.number(
        "kp", [](auto& s) -> auto& { return s.simulation.controller.kp; }, "",
        Range::non_negative(),
        "proportional gain times the identity (1/s^2 in `model` mode); paper 4-segment case: 1000");
    t.number(
        "kv", [](auto& s) -> auto& { return s.simulation.controller.kv; }, "",
        Range::non_negative(),
        "derivative gain times the identity (1/s in `model` mode); paper 4-segment case: 5");
    t.boolean(
        "reference_rates", [](auto& s) -> auto& { return s.simulation.controller.reference_rates; },
        "feed `qd_d` (and `qdd_d`) forward from central differences of the IK track; the "
        "paper sets both to 0 (\"slow paths\")");
    // core's default (the full feedforward) where it is defined: with the reference's rates.
    t.step([](TomlSection&, Scene& s, const Scene&) {
      core::ControllerConfig& k = s.simulation.controller;
      if (!k.reference_rates) k.feedforward = core::Feedforward::Static;
    });
    t.choice(
         "feedforward", [](auto& s) -> auto& { return s.simulation.controller.feedforward; },
         core::kFeedforwardNames,
         "what the law feeds forward besides `M(q) qdd_d`: `static` is `K(q_d) q_d + G(q_d)` (the "
         "paper's law); `full` adds the reference motion's Coriolis, damping and creep forces "
         "`C(q_d, qd_d) qd_d + R qd_d - Klm lam_d` (and, in `pd` mode, `M(q) qdd_d`), i.e. the "
         "model's whole inverse dynamics along the reference. Needs `reference_rates = true` (an "
         "error otherwise). On the paper's Experiment 2 circle (1 Hz) it takes the steady "
         "tracking error from 2.2 mm to 0.21 mm")
        .default_doc("`\"full\"` with `reference_rates`, else `\"static\"`")
        .then([](TomlSection& t, Scene& s, const Scene&) {
          const core::ControllerConfig& k = s.simulation.controller;
          if (k.feedforward == core::Feedforward::Full && !k.reference_rates)
            t.fail("feedforward",
                   "\"full\" feeds the reference's rates forward, but reference_rates is false",
                   "reference_rates = true, or feedforward = \"static\"");
        });
    t.number(
        "settle_percent", [](auto& s) -> auto& { return s.simulation.controller.settle_percent; },
        "%", Range::positive(),
        "settling time in sim.json: the first time after which the tip error stays below this "
        "share of the robot's maximum length (the paper's 2.5 % figure)");
    return t;
  }();
  return table;
}

const TableSchema<Scene>& actuator_table() {
  static const TableSchema<Scene> table = [] {
    TableSchema<Scene> t("actuator");
    t.step([](TomlSection&, Scene& s, const Scene&) {
      if (s.robot.planar()) s.simulation.actuator.kind = core::ActuationKind::Direct;
    });
    t.choice(
        "kind", [](auto& s) -> auto& { return s.simulation.actuator.kind; },
        core::kActuationKindNames,
        "`bellows`: `tau = H u` with pressures `u = H^+ tau_cmd` saturated to `pressure_kpa`; "
        "`direct`: the generalized forces act directly (fully actuated, the paper's planar case)");
    t.integer(
         "bellows", [](auto& s) -> auto& { return s.simulation.actuator.bellows; }, 3, 64,
         "m bellows per segment at `gamma_i = (i-1) 2 pi / m`")
        .integer_range_by([](const Scene& s, const Scene&) {
          return std::array<long long, 2>{s.robot.planar() ? 2 : 3, 64};
        });
    t.number(
        "alpha_elongation", [](auto& s) -> auto& { return s.simulation.actuator.alpha_elongation; },
        "J/Pa", Range::positive(),
        "`a_e`, row 1 of H (MATLAB code; the paper identifies its own alpha_1 = 8e-4, units "
        "not stated)");
    t.number(
        "alpha_bending", [](auto& s) -> auto& { return s.simulation.actuator.alpha_bending; },
        "J m/Pa", Range::positive(),
        "`a_k`: rows `a_k sin gamma_i` and `-a_k cos gamma_i` (the authors' code's; bellow i "
        "bends toward gamma_i - 90 deg; planar: `a_k cos gamma_i`; paper alpha_2 = 7.91e-7)");
    t.interval(
         "pressure_kpa", [](auto& s) -> auto& { return s.simulation.actuator.pressure_min_pa; },
         [](auto& s) -> auto& { return s.simulation.actuator.pressure_max_pa; }, "kPa",
         Range::closed(-1e4, 1e4), "regulator range", Conversion::Kilo)
        .range_doc("[-1e4, 1e4], min < max")
        .then([](TomlSection& t, Scene& s, const Scene&) {
          const core::ActuatorConfig& a = s.simulation.actuator;
          if (!(a.pressure_max_pa > a.pressure_min_pa))
            t.fail("pressure_kpa", "empty pressure range", "[min, max] with min < max");
        });
    t.number(
        "delay_s", [](auto& s) -> auto& { return s.simulation.actuator.delay_s; }, "s",
        Range::closed(0.0, 60.0),
        "regulator dead time, rounded to control steps (the paper's valves lag 100-150 ms)");
    // [ik.secondary] kind = "min_pressure" minimises this actuator's static pressures.
    t.step([](TomlSection& a, Scene& s, const Scene&) {
      if (s.ik.secondary != core::SecondaryTask::MinPressure) return;
      if (s.simulation.actuator.kind != core::ActuationKind::Bellows)
        a.fail("kind",
               std::string("is \"") + core::name_of(s.simulation.actuator.kind) +
                   "\" with [ik.secondary] kind = \"min_pressure\"",
               "\"bellows\" (min_pressure minimises the bellows' static pressures)");
      s.ik.static_pressure = core::StaticPressureSpec{s.simulation.dynamics, s.simulation.actuator};
    });
    return t;
  }();
  return table;
}

const TableSchema<Scene>& compare_table() {
  static const TableSchema<Scene> table = [] {
    TableSchema<Scene> t("compare");
    // The scene's defaults: no sensor offsets or rotation unless written (core::MeasuredSpec's
    // in-class values are the authors' settings).
    t.step([](TomlSection&, Scene& s, const Scene&) { s.compare.spec.rotation_rad = 0.0; });
    t.choice(
         "quantity", [](auto& s) -> auto& { return s.compare.spec.quantity; },
         core::kMeasuredQuantityNames,
         "`curvature` (1/m): the model's `(kx, ky)` maps to the sensor frame as the authors map it, "
         "`Rx(sensor_rotation_rad) [0, ky, -kx]`, components 2 and 3, against the measured `(kx - "
         "offset1, ky - offset2)`; the error is the 2-vector's norm. `bending_angle` (deg): `l0 (1 + "
         "eps) (cos psi kx + sin psi ky)` against the measured angle minus `offset1`")
        .selects_case();
    t.integer(
         "segment", [](auto& s) -> auto& { return s.compare.segment; }, 1, 100,
         "the segment whose state is compared")
        .range_doc("1..segments")
        .integer_range_by([](const Scene& s, const Scene&) {
          return std::array<long long, 2>{1, std::max(1, s.robot.segment_count())};
        })
        .then([](TomlSection&, Scene& s, const Scene&) {
          s.compare.spec.segment = s.compare.segment - 1;
        });
    t.string(
        "time_column", [](auto& s) -> auto& { return s.compare.time_column; },
        "the record's time column (s, increasing)");
    t.string(
         "kx_column", [](auto& s) -> auto& { return s.compare.kx_column; },
         "curvature: the measured x component (1/m)")
        .when(curvature);
    t.string(
         "ky_column", [](auto& s) -> auto& { return s.compare.ky_column; },
         "curvature: the measured y component (1/m)")
        .when(curvature);
    t.string(
         "angle_column", [](auto& s) -> auto& { return s.compare.angle_column; },
         "bending angle: the measured angle (deg)")
        .when(bending_angle);
    t.step([](TomlSection&, Scene& s, const Scene& c) {
      s.compare.sensor_offsets.assign(curvature(s, c) ? 2 : 1, 0.0);
    });
    t.vector_of(
         "sensor_offsets", [](auto& s) -> auto& { return s.compare.sensor_offsets; },
         "[o1, o2] (curvature) or [o1]", "1/m or deg",
         [](const Scene& s, const Scene& c) -> std::size_t { return curvature(s, c) ? 2 : 1; },
         Range{}, "subtracted from the measured columns (the authors: [0.36, 0.1] 1/m)")
        .then([](TomlSection&, Scene& s, const Scene&) {
          const std::vector<double>& o = s.compare.sensor_offsets;
          s.compare.spec.offsets[0] = o.empty() ? 0.0 : o[0];
          s.compare.spec.offsets[1] = o.size() > 1 ? o[1] : 0.0;
        });
    t.number(
         "sensor_rotation_rad", [](auto& s) -> auto& { return s.compare.spec.rotation_rad; }, "rad",
         Range::closed(-2 * std::numbers::pi, 2 * std::numbers::pi),
         "curvature: the sensor frame's rotation about x (the authors: -0.5 rad, their `rotx` takes "
         "radians)")
        .range_doc("[-2 pi, 2 pi]")
        .when(curvature);
    t.number(
         "bending_direction_deg",
         [](auto& s) -> auto& { return s.compare.spec.bending_direction_rad; }, "deg",
         Range::closed(-360.0, 360.0),
         "bending angle: the bending plane's direction psi (90: ky, the authors')",
         Conversion::Degrees)
        .when(bending_angle);
    t.string_required(
         "file", [](auto& s) -> auto& { return s.compare.file; },
         "a CSV relative to the scene file with a header of column names")
        .range_doc("a path")
        .then(load_record);
    return t;
  }();
  return table;
}

}  // namespace softik::app
