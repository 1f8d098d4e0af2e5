// [dynamics], [controller], [actuator]: the closed loop (core/simulation.hpp and the structs it
// holds). Defaults are the published values (MATH.md section 8, from the model authors' MATLAB
// code BJCaasenbrood/soft-robot-model-MATLAB, for the 17.3 g, 64.4 mm three-bellow actuator).
#include "app/scene_schema.hpp"

namespace softik::app {
namespace {

// [dynamics] start: the initial state.
constexpr core::EnumName<bool> kStartNames[] = {{false, "rest"}, {true, "reference"}};

}  // namespace

const TableSchema<Scene>& dynamics_table() {
  static const TableSchema<Scene> table = [] {
    TableSchema<Scene> t("dynamics");
    t.number("rate_hz", [](auto& s) -> auto& { return s.simulation.rate_hz; }, "Hz",
             Range::closed(1.0, 1e6),
             "control and integration rate; one sim.csv row per control step (paper exp. 2: 250 Hz). The "
             "steps, `(duration_s + hold_s) * rate_hz`, must fit the memory budget: about 5 million for "
             "one segment in the default 4 GiB ([docs/limits.md](../docs/limits.md))");
    t.integer("substeps", [](auto& s) -> auto& { return s.simulation.substeps; }, 1, 1000,
              "integrator steps per control step (the control is held over the step)");
    t.number("hold_s", [](auto& s) -> auto& { return s.simulation.hold_s; }, "s",
             Range::closed(0.0, 3600.0),
             "simulated time after the IK track's end, holding its last posture");
    t.choice("start", [](auto& s) -> auto& { return s.simulation.start_at_reference; }, kStartNames,
             "initial state: straight and unstretched at rest (the paper: \"from the initial state "
             "of zero\"), or the first IK posture at rest");
    t.number("line_density_kg_per_m",
             [](auto& s) -> auto& { return s.simulation.dynamics.line_density_kg_per_m; }, "kg/m",
             Range::positive(),
             "backbone line density m0/l0 at rest per unit rest length (0.017 / 0.064); segment mass = "
             "density x L (the code's convention scales it by 1 / (1 + eps), docs/MATH.md)");
    t.number("radius_m", [](auto& s) -> auto& { return s.simulation.dynamics.radius_m; }, "m",
             Range::non_negative(),
             "cross-section radius; slice inertia dm r^2/(4 l) (I + t t^T) (the code's; docs/MATH.md)");
    t.number("payload_kg", [](auto& s) -> auto& { return s.simulation.dynamics.payload_kg; }, "kg",
             Range::non_negative(), "point mass at the robot's tip");
    t.step([](TomlSection&, Scene& s, const Scene&) {
      if (s.robot.planar()) s.simulation.dynamics.gravity_mps2 = Eigen::Vector3d(0.0, -9.81, 0.0);
    });
    t.vector3("gravity_mps2", [](auto& s) -> auto& { return s.simulation.dynamics.gravity_mps2; },
              "[x, y, z]", "m/s^2",
              "gravity in the world frame. 3D: the robot stands along +z (MATH.md: -z of the "
              "world). Planar robots lie in the X-Y plane, so softik takes that plane as vertical "
              "with -Y down (a softik choice: the paper's G(q_d) for its planar case needs gravity "
              "in the plane)",
              /*planar_xy=*/true);
    t.vector3("elongation_stiffness", [](auto& s) -> auto& { return s.simulation.dynamics.elongation; },
              "[a1, a2, a3]", "",
              "`k_e(x) = a1 + a2 (tanh^2(a3 x) - 1)`, x = l0 eps (m), N/m");
    t.vector3("bending_stiffness", [](auto& s) -> auto& { return s.simulation.dynamics.bending; },
              "[a4, a5, a6]", "",
              "`k_b(b) = A [a4 + a5 (tanh^2(a6 b) - 1)]`, b = l0 abs(kappa) (rad), N m");
    t.number("asymmetry", [](auto& s) -> auto& { return s.simulation.dynamics.asymmetry; }, "",
             Range::non_negative(),
             "c in the bending asymmetry `A = 1 + c b (1 + sin(m phi))` (the MATLAB code's 0.5 x "
             "0.75; 0 = symmetric)");
    t.integer("asymmetry_lobes", [](auto& s) -> auto& { return s.simulation.dynamics.asymmetry_lobes; },
              0, 64, "m in `sin(m phi)` (the number of bellows)");
    t.numbers("damping", "[elongation, bending]", "", Range::non_negative(),
              "Rayleigh damping `R = diag(0.01, 3.02e-7, 3.02e-7)` per segment (the thesis prints "
              "1.05e-5 for bending)",
              [](auto& s) -> auto& { return s.simulation.dynamics.damping_elongation; },
              [](auto& s) -> auto& { return s.simulation.dynamics.damping_bending; });
    t.integer("quadrature_points",
              [](auto& s) -> auto& { return s.simulation.dynamics.quadrature_points; }, 1, 8,
              "Gauss-Legendre points per segment for M, C, G");
    t.number("newton_tolerance", [](auto& s) -> auto& { return s.simulation.integrator.tolerance; }, "",
             Range::closed(1e-15, 1e-2),
             "trapezoidal Newton stop: the estimated error of every end velocity <= tol (1 + abs(v))");
    t.integer("newton_max_iterations",
              [](auto& s) -> auto& { return s.simulation.integrator.max_iterations; }, 1, 1000,
              "per step; exceeding it ends the run as a step failure (exit 3)");
    return t;
  }();
  return table;
}

const TableSchema<Scene>& controller_table() {
  static const TableSchema<Scene> table = [] {
    TableSchema<Scene> t("controller");
    t.choice("mode", [](auto& s) -> auto& { return s.simulation.controller.mode; },
             core::kControllerModeNames,
             "`model`: `tau = M(q)[qdd_d + kv (qd_d - qd) + kp (q_d - q)] + K(q_d) q_d + G(q_d)` (paper "
             "Eq. controller1 with the stable signs, MATH.md section 9); `pd`: the same without M "
             "(the 3D experiment's form, paper gains kp = 0.16, kv = 0); `replay`: open loop (paper "
             "experiment 1): the commands of a `model` closed loop on the nominal robot (no "
             "`actuator.delay_s`, no `payload_kg`) are recorded and applied without feedback to the "
             "scene's robot");
    t.number("kp", [](auto& s) -> auto& { return s.simulation.controller.kp; }, "",
             Range::non_negative(),
             "proportional gain times the identity (1/s^2 in `model` mode); paper 4-segment case: 1000");
    t.number("kv", [](auto& s) -> auto& { return s.simulation.controller.kv; }, "",
             Range::non_negative(),
             "derivative gain times the identity (1/s in `model` mode); paper 4-segment case: 5");
    t.boolean("reference_rates", [](auto& s) -> auto& { return s.simulation.controller.reference_rates; },
              "feed `qd_d` (and `qdd_d`) forward from central differences of the IK track; the "
              "paper sets both to 0 (\"slow paths\")");
    // core's default (the full feedforward) where it is defined: with the reference's rates.
    t.step([](TomlSection&, Scene& s, const Scene&) {
      core::ControllerParams& k = s.simulation.controller;
      if (!k.reference_rates) k.feedforward = core::Feedforward::Static;
    });
    t.choice("feedforward", [](auto& s) -> auto& { return s.simulation.controller.feedforward; },
             core::kFeedforwardNames,
             "what the law feeds forward besides `M(q) qdd_d`: `static` is `K(q_d) q_d + G(q_d)` (the "
             "paper's law); `full` adds the reference motion's Coriolis, damping and creep forces "
             "`C(q_d, qd_d) qd_d + R qd_d - Klm lam_d` (and, in `pd` mode, `M(q) qdd_d`), i.e. the "
             "model's whole inverse dynamics along the reference. Needs `reference_rates = true` (an "
             "error otherwise). On the paper's Experiment 2 circle (1 Hz) it takes the steady "
             "tracking error from 2.2 mm to 0.21 mm")
        .default_doc("`\"full\"` with `reference_rates`, else `\"static\"`")
        .then([](TomlSection& t, Scene& s, const Scene&) {
          const core::ControllerParams& k = s.simulation.controller;
          if (k.feedforward == core::Feedforward::Full && !k.reference_rates)
            t.fail("feedforward",
                   "\"full\" feeds the reference's rates forward, but reference_rates is false",
                   "reference_rates = true, or feedforward = \"static\"");
        });
    t.number("settle_percent", [](auto& s) -> auto& { return s.simulation.controller.settle_percent; },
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
    t.choice("kind", [](auto& s) -> auto& { return s.simulation.actuator.kind; },
             core::kActuationKindNames,
             "`bellows`: `tau = H u` with pressures `u = H^+ tau_cmd` saturated to `pressure_kpa`; "
             "`direct`: the generalized forces act directly (fully actuated, the paper's planar case)");
    t.integer("bellows", [](auto& s) -> auto& { return s.simulation.actuator.bellows; }, 3, 64,
              "m bellows per segment at `gamma_i = (i-1) 2 pi / m`")
        .integer_range_by([](const Scene& s, const Scene&) {
          return std::array<long long, 2>{s.robot.planar() ? 2 : 3, 64};
        });
    t.number("alpha_elongation", [](auto& s) -> auto& { return s.simulation.actuator.alpha_elongation; },
             "J/Pa", Range::positive(),
             "`a_e`, row 1 of H (MATLAB code; the paper identifies its own alpha_1 = 8e-4, units "
             "not stated)");
    t.number("alpha_bending", [](auto& s) -> auto& { return s.simulation.actuator.alpha_bending; },
             "J m/Pa", Range::positive(),
             "`a_k`: rows `a_k sin gamma_i` and `-a_k cos gamma_i` (the authors' code's; bellow i "
             "bends toward gamma_i - 90 deg; planar: `a_k cos gamma_i`; paper alpha_2 = 7.91e-7)");
    t.interval("pressure_kpa", [](auto& s) -> auto& { return s.simulation.actuator.pressure_min_pa; },
               [](auto& s) -> auto& { return s.simulation.actuator.pressure_max_pa; }, "kPa",
               Range::closed(-1e4, 1e4), "regulator range", Conversion::Kilo)
        .range_doc("[-1e4, 1e4], min < max")
        .then([](TomlSection& t, Scene& s, const Scene&) {
          const core::ActuatorParams& a = s.simulation.actuator;
          if (!(a.pressure_max_pa > a.pressure_min_pa))
            t.fail("pressure_kpa", "empty pressure range", "[min, max] with min < max");
        });
    t.number("delay_s", [](auto& s) -> auto& { return s.simulation.actuator.delay_s; }, "s",
             Range::closed(0.0, 60.0),
             "regulator dead time, rounded to control steps (the paper's valves lag 100-150 ms)");
    return t;
  }();
  return table;
}

}  // namespace softik::app
