// Scene tables owned by the dynamics stage: [dynamics], [controller], [actuator], [compare]
// (scenes/README.md documents every key, unit, default and its source).
#include <cmath>
#include <numbers>

#include "app/scene_csv.hpp"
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

// [elongation, bending] pairs (the creep's rates and gains).
std::array<double, 2> pair_of(TomlSection& s, std::string_view key, const std::array<double, 2>& def) {
  const auto v = s.numbers(key, {def[0], def[1]}, 2, 2, Range::non_negative());
  return {v[0], v[1]};
}

// An initial state vector: empty (absent) or exactly dof numbers.
Eigen::VectorXd state_vector(TomlSection& s, std::string_view key, int dof, Range range = {}) {
  if (!s.has(key)) return {};
  const auto v = s.numbers(key, {}, static_cast<std::size_t>(dof), static_cast<std::size_t>(dof), range);
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// [controller] file: columns t_s, u1_pa .. u<inputs>_pa (others ignored), rows in time order.
core::PressureSchedule read_pressures(TomlSection& ctl, const std::string& source, int inputs) {
  const NumericCsv csv = read_numeric_csv(ctl, "file", source);
  const std::size_t t = csv.column(ctl, "file", "t_s");
  std::vector<std::size_t> u;
  for (int i = 1; i <= inputs; ++i) u.push_back(csv.column(ctl, "file", "u" + std::to_string(i) + "_pa"));
  core::PressureSchedule p;
  Eigen::VectorXd row(inputs);
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    if (r > 0 && !(csv.rows[r][t] > csv.rows[r - 1][t]))
      throw SceneError(csv.path.string() + ": " + ctl.key_path("file") + ": t_s does not increase at data row " +
                       std::to_string(r + 1));
    p.t_s.push_back(csv.rows[r][t]);
    for (int i = 0; i < inputs; ++i) row[i] = csv.rows[r][u[static_cast<std::size_t>(i)]];
    p.u_pa.push_back(row);
  }
  return p;
}

// [compare]: a measured record and how the simulation maps onto it (core/measured.hpp).
void load_compare(TomlSection& root, Scene& scene) {
  TomlSection cmp = root.section("compare");
  Scene::MeasuredCompare& c = scene.compare;
  c.present = cmp.present();
  if (!c.present) return;
  if (!scene.has_dynamics) cmp.fail("file", "compares a simulation, but the scene has no [dynamics] table", "a [dynamics] table");
  core::MeasuredSpec& m = c.spec;
  const std::string quantity = cmp.choice("quantity", "curvature", {"curvature", "bending_angle"});
  m.quantity = quantity == "curvature" ? core::MeasuredQuantity::Curvature : core::MeasuredQuantity::BendingAngle;
  const bool curvature = m.quantity == core::MeasuredQuantity::Curvature;
  const int segments = scene.robot.segment_count();
  m.segment = static_cast<int>(cmp.integer("segment", 1, 1, segments)) - 1;
  c.time_column = cmp.string("time_column", "t_s");
  const std::size_t width = curvature ? 2 : 1;
  if (curvature)
    c.columns = {cmp.string("kx_column", "kx_per_m"), cmp.string("ky_column", "ky_per_m")};
  else
    c.columns = {cmp.string("angle_column", "bending_deg")};
  const auto offsets = cmp.numbers("sensor_offsets", std::vector<double>(width, 0.0), width, width);
  m.offsets[0] = offsets[0];
  m.offsets[1] = curvature ? offsets[1] : 0.0;
  if (curvature)
    m.rotation_rad = cmp.number("sensor_rotation_rad", 0.0, Range::closed(-2 * std::numbers::pi, 2 * std::numbers::pi));
  else
    m.bending_direction_rad = cmp.number("bending_direction_deg", 90.0, Range::closed(-360.0, 360.0)) * std::numbers::pi / 180.0;
  c.file = cmp.string_required("file");
  const NumericCsv csv = read_numeric_csv(cmp, "file", scene.source);
  const std::size_t t = csv.column(cmp, "time_column", c.time_column);
  std::vector<std::size_t> cols;
  for (std::size_t i = 0; i < c.columns.size(); ++i)
    cols.push_back(csv.column(cmp, curvature ? (i == 0 ? "kx_column" : "ky_column") : "angle_column", c.columns[i]));
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    if (r > 0 && !(csv.rows[r][t] > csv.rows[r - 1][t]))
      throw SceneError(csv.path.string() + ": " + cmp.key_path("file") + ": " + c.time_column +
                       " does not increase at data row " + std::to_string(r + 1));
    c.record.t_s.push_back(csv.rows[r][t]);
    c.record.value.emplace_back(csv.rows[r][cols[0]], curvature ? csv.rows[r][cols[1]] : 0.0);
  }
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
  p.mass_convention = dyn.choice("mass_convention", "code", {"code", "conserving"}) == "conserving"
                          ? core::MassConvention::Conserving
                          : core::MassConvention::Code;
  p.creep = dyn.boolean("creep", p.creep);
  p.creep_decay = pair_of(dyn, "creep_decay", p.creep_decay);
  p.creep_coupling = pair_of(dyn, "creep_coupling", p.creep_coupling);
  p.creep_gain = pair_of(dyn, "creep_gain", p.creep_gain);
  const int dof = (planar ? 2 : 3) * scene.robot.segment_count();
  c.initial_state = state_vector(dyn, "initial_state", dof);
  c.initial_rates = state_vector(dyn, "initial_rates", dof);
  c.initial_creep = state_vector(dyn, "initial_creep", dof);
  if (c.start_at_reference && c.initial_state.size() > 0)
    dyn.fail("initial_state", "is given with start = \"reference\"", "one of the two");
  c.integrator.tolerance = dyn.number("newton_tolerance", c.integrator.tolerance, Range::closed(1e-15, 1e-2));
  c.integrator.max_iterations =
      static_cast<int>(dyn.integer("newton_max_iterations", c.integrator.max_iterations, 1, 1000));

  TomlSection ctl = root.section("controller");
  core::ControllerParams& k = c.controller;
  const std::string mode = ctl.choice("mode", "model", {"model", "pd", "replay", "pressures"});
  k.mode = mode == "pd"          ? core::ControllerMode::Pd
           : mode == "replay"    ? core::ControllerMode::Replay
           : mode == "pressures" ? core::ControllerMode::Pressures
                                 : core::ControllerMode::Model;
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

  // Open-loop pressures: the schedule (one column per bellow of every segment), no IK needed.
  if (k.mode == core::ControllerMode::Pressures) {
    if (!scene.has_dynamics)
      ctl.fail("mode", "is \"pressures\", but the scene has no [dynamics] table", "a [dynamics] table");
    if (a.kind != core::ActuationKind::Bellows)
      ctl.fail("mode", "is \"pressures\" with actuator.kind = \"direct\"", "actuator.kind = \"bellows\"");
    scene.pressures_file = ctl.string_required("file");
    c.pressures = read_pressures(ctl, scene.source, a.bellows * scene.robot.segment_count());
  } else {
    scene.has_trajectory = true;  // the default trajectory when the table is absent
  }
  load_compare(root, scene);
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
  d.insert("mass_convention", p.mass_convention == core::MassConvention::Conserving ? "conserving" : "code");
  d.insert("creep", p.creep);
  d.insert("creep_decay", to_array(p.creep_decay.data(), 2));
  d.insert("creep_coupling", to_array(p.creep_coupling.data(), 2));
  d.insert("creep_gain", to_array(p.creep_gain.data(), 2));
  if (c.initial_state.size()) d.insert("initial_state", to_array(c.initial_state.data(), static_cast<int>(c.initial_state.size())));
  if (c.initial_rates.size()) d.insert("initial_rates", to_array(c.initial_rates.data(), static_cast<int>(c.initial_rates.size())));
  if (c.initial_creep.size()) d.insert("initial_creep", to_array(c.initial_creep.data(), static_cast<int>(c.initial_creep.size())));
  d.insert("newton_tolerance", c.integrator.tolerance);
  d.insert("newton_max_iterations", c.integrator.max_iterations);
  root.insert("dynamics", std::move(d));

  const core::ControllerParams& k = c.controller;
  toml::table t;
  t.insert("mode", k.mode == core::ControllerMode::Pd          ? "pd"
                   : k.mode == core::ControllerMode::Replay    ? "replay"
                   : k.mode == core::ControllerMode::Pressures ? "pressures"
                                                               : "model");
  if (k.mode == core::ControllerMode::Pressures) t.insert("file", scene.pressures_file);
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

  const Scene::MeasuredCompare& m = scene.compare;
  if (!m.present) return;
  const bool curvature = m.spec.quantity == core::MeasuredQuantity::Curvature;
  toml::table cmp;
  cmp.insert("file", m.file);
  cmp.insert("quantity", curvature ? "curvature" : "bending_angle");
  cmp.insert("segment", m.spec.segment + 1);
  cmp.insert("time_column", m.time_column);
  if (curvature) {
    cmp.insert("kx_column", m.columns[0]);
    cmp.insert("ky_column", m.columns[1]);
  } else {
    cmp.insert("angle_column", m.columns[0]);
  }
  cmp.insert("sensor_offsets", to_array(m.spec.offsets, curvature ? 2 : 1));
  if (curvature)
    cmp.insert("sensor_rotation_rad", m.spec.rotation_rad);
  else
    cmp.insert("bending_direction_deg", m.spec.bending_direction_rad * 180.0 / std::numbers::pi);
  root.insert("compare", std::move(cmp));
}

}  // namespace softik::app
