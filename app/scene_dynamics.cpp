// Scene tables owned by the dynamics stage: [dynamics], [controller], [actuator]
// (scenes/README.md documents every key, unit, default and its source).
#include <cmath>

#include "app/scene_sections.hpp"

namespace softik::app {

namespace {

std::array<double, 3> triple(TomlSection& s, std::string_view key, const std::array<double, 3>& def) {
  Eigen::VectorXd d(3);
  d << def[0], def[1], def[2];
  const Eigen::VectorXd v = s.vector(key, d, 3);
  return {v[0], v[1], v[2]};
}

toml::array to_array(const double* v, int n) {
  toml::array a;
  for (int i = 0; i < n; ++i) a.push_back(v[i]);
  return a;
}

}  // namespace

void load_dynamics_sections(TomlSection& root, Scene& scene) {
  core::SimulationConfig& c = scene.simulation;
  const bool planar = scene.robot.planar();
  TomlSection dyn = root.section("dynamics");
  scene.has_dynamics = dyn.present();
  c.rate_hz = dyn.number("rate_hz", c.rate_hz, Range::closed(1.0, 1e6));
  c.substeps = static_cast<int>(dyn.integer("substeps", c.substeps, 1, 1000));
  c.hold_s = dyn.number("hold_s", c.hold_s, Range::closed(0.0, 3600.0));
  c.start_at_reference = dyn.choice("start", "rest", {"rest", "reference"}) == "reference";
  core::DynamicsParams& p = c.dynamics;
  p.line_density_kg_per_m = dyn.number("line_density_kg_per_m", p.line_density_kg_per_m, Range::positive());
  p.radius_m = dyn.number("radius_m", p.radius_m, Range::non_negative());
  p.payload_kg = dyn.number("payload_kg", p.payload_kg, Range::non_negative());
  Eigen::VectorXd g_def = p.gravity_mps2;
  if (planar) g_def = Eigen::Vector3d(0.0, -9.81, 0.0);
  p.gravity_mps2 = dyn.vector("gravity_mps2", g_def, 3, planar ? 2 : 3);
  p.elongation = triple(dyn, "elongation_stiffness", p.elongation);
  p.bending = triple(dyn, "bending_stiffness", p.bending);
  p.asymmetry = dyn.number("asymmetry", p.asymmetry, Range::non_negative());
  p.asymmetry_lobes = static_cast<int>(dyn.integer("asymmetry_lobes", p.asymmetry_lobes, 0, 64));
  {
    Eigen::VectorXd d(2);
    d << p.damping_elongation, p.damping_bending;
    const Eigen::VectorXd v = dyn.vector("damping", d, 2, -1, Range::non_negative());
    p.damping_elongation = v[0];
    p.damping_bending = v[1];
  }
  p.quadrature_points = static_cast<int>(dyn.integer("quadrature_points", p.quadrature_points, 1, 8));
  c.integrator.tolerance = dyn.number("newton_tolerance", c.integrator.tolerance, Range::closed(1e-15, 1e-2));
  c.integrator.max_iterations =
      static_cast<int>(dyn.integer("newton_max_iterations", c.integrator.max_iterations, 1, 1000));

  TomlSection ctl = root.section("controller");
  core::ControllerParams& k = c.controller;
  const std::string mode = ctl.choice("mode", "model", {"model", "pd", "replay"});
  k.mode = mode == "pd" ? core::ControllerMode::Pd
                        : (mode == "replay" ? core::ControllerMode::Replay : core::ControllerMode::Model);
  k.kp = ctl.number("kp", k.kp, Range::non_negative());
  k.kv = ctl.number("kv", k.kv, Range::non_negative());
  k.reference_rates = ctl.boolean("reference_rates", k.reference_rates);
  // core's default (the full feedforward) where it is defined: with the reference's rates.
  const bool ff_full = k.feedforward == core::Feedforward::Full && k.reference_rates;
  const std::string ff = ctl.choice("feedforward", ff_full ? "full" : "static", {"static", "full"});
  k.feedforward = ff == "full" ? core::Feedforward::Full : core::Feedforward::Static;
  if (k.feedforward == core::Feedforward::Full && !k.reference_rates)
    ctl.fail("feedforward", "\"full\" feeds the reference's rates forward, but reference_rates is false",
             "reference_rates = true, or feedforward = \"static\"");
  k.settle_percent = ctl.number("settle_percent", k.settle_percent, Range::positive());

  TomlSection act = root.section("actuator");
  core::ActuatorParams& a = c.actuator;
  const std::string kind = act.choice("kind", planar ? "direct" : "bellows", {"bellows", "direct"});
  a.kind = kind == "direct" ? core::ActuationKind::Direct : core::ActuationKind::Bellows;
  a.bellows = static_cast<int>(act.integer("bellows", a.bellows, planar ? 2 : 3, 64));
  a.alpha_elongation = act.number("alpha_elongation", a.alpha_elongation, Range::positive());
  a.alpha_bending = act.number("alpha_bending", a.alpha_bending, Range::positive());
  const auto pr = act.interval("pressure_kpa", {a.pressure_min_pa * 1e-3, a.pressure_max_pa * 1e-3},
                               Range::closed(-1e4, 1e4));
  if (!(pr[1] > pr[0])) act.fail("pressure_kpa", "empty pressure range", "[min, max] with min < max");
  a.pressure_min_pa = pr[0] * 1e3;
  a.pressure_max_pa = pr[1] * 1e3;
  a.delay_s = act.number("delay_s", a.delay_s, Range::closed(0.0, 60.0));
}

void write_dynamics_sections(const Scene& scene, toml::table& root) {
  if (!scene.has_dynamics) return;
  const core::SimulationConfig& c = scene.simulation;
  const core::DynamicsParams& p = c.dynamics;
  toml::table d;
  d.insert("rate_hz", c.rate_hz);
  d.insert("substeps", c.substeps);
  d.insert("hold_s", c.hold_s);
  d.insert("start", c.start_at_reference ? "reference" : "rest");
  d.insert("line_density_kg_per_m", p.line_density_kg_per_m);
  d.insert("radius_m", p.radius_m);
  d.insert("payload_kg", p.payload_kg);
  d.insert("gravity_mps2", to_array(p.gravity_mps2.data(), 3));
  d.insert("elongation_stiffness", to_array(p.elongation.data(), 3));
  d.insert("bending_stiffness", to_array(p.bending.data(), 3));
  d.insert("asymmetry", p.asymmetry);
  d.insert("asymmetry_lobes", p.asymmetry_lobes);
  const double damping[2] = {p.damping_elongation, p.damping_bending};
  d.insert("damping", to_array(damping, 2));
  d.insert("quadrature_points", p.quadrature_points);
  d.insert("newton_tolerance", c.integrator.tolerance);
  d.insert("newton_max_iterations", c.integrator.max_iterations);
  root.insert("dynamics", std::move(d));

  const core::ControllerParams& k = c.controller;
  toml::table t;
  t.insert("mode", k.mode == core::ControllerMode::Pd       ? "pd"
                   : k.mode == core::ControllerMode::Replay ? "replay"
                                                            : "model");
  t.insert("kp", k.kp);
  t.insert("kv", k.kv);
  t.insert("reference_rates", k.reference_rates);
  t.insert("feedforward", k.feedforward == core::Feedforward::Full ? "full" : "static");
  t.insert("settle_percent", k.settle_percent);
  root.insert("controller", std::move(t));

  const core::ActuatorParams& a = c.actuator;
  toml::table u;
  u.insert("kind", a.kind == core::ActuationKind::Direct ? "direct" : "bellows");
  u.insert("bellows", a.bellows);
  u.insert("alpha_elongation", a.alpha_elongation);
  u.insert("alpha_bending", a.alpha_bending);
  const double pr[2] = {a.pressure_min_pa * 1e-3, a.pressure_max_pa * 1e-3};
  u.insert("pressure_kpa", to_array(pr, 2));
  u.insert("delay_s", a.delay_s);
  root.insert("actuator", std::move(u));
}

}  // namespace softik::app
