// Closed-loop, open-loop replay and pressure-schedule simulations of the PCC model (see
// simulation.hpp).
#include "core/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "core/integrator.hpp"
#include "core/kinematics.hpp"
#include "core/small_linalg.hpp"

namespace softik::core {

namespace {

// Linear interpolation of the IK targets in time (mm).
class TargetPath {
 public:
  explicit TargetPath(const IkTrack& track) {
    if (track.points.empty()) {
      t_.push_back(0.0);
      p_.push_back(Eigen::Vector3d::Zero());
    }
    for (const auto& p : track.points) {
      t_.push_back(p.t_s);
      p_.push_back(p.target_mm);
    }
  }
  Eigen::Vector3d at(double t) {
    if (t <= t_.front()) return p_.front();
    if (t >= t_.back()) return p_.back();
    while (i_ + 2 < t_.size() && t_[i_ + 1] <= t) ++i_;
    const double dt = t_[i_ + 1] - t_[i_];
    const double w = dt > 0 ? (t - t_[i_]) / dt : 0.0;
    return (1 - w) * p_[i_] + w * p_[i_ + 1];
  }

 private:
  std::vector<double> t_;
  std::vector<Eigen::Vector3d> p_;
  std::size_t i_ = 0;
};

// Inputs recorded by (or replayed into) a run: per control step, the commanded pressures (Pa)
// for bellows or the commanded tau for direct actuation, before the regulator delay.
using InputSeries = StateRows;

SimLog run(const RobotModel& model, const SimulationConfig& cfg, const IkTrack& track,
           const InputSeries* replay, InputSeries* record) {
  const auto wall0 = std::chrono::steady_clock::now();
  SimLog log;
  PccDynamics dyn(model, cfg.dynamics);
  const int n = dyn.dof();
  const bool bellows = cfg.actuator.kind == ActuationKind::Bellows;
  const bool planar = model.planar();
  const bool schedule = cfg.controller.mode == ControllerMode::Pressures && !replay;
  const bool full_ff = cfg.controller.feedforward == Feedforward::Full;
  log.has_reference = !track.points.empty();

  // Reference in dynamics coordinates (a single rest posture without a track).
  std::vector<double> ts;
  std::vector<Eigen::VectorXd> qs;
  for (const auto& p : track.points) {
    ts.push_back(p.t_s);
    qs.push_back(to_dynamics_state(model, p.q));
  }
  if (ts.empty()) {
    ts.push_back(schedule ? cfg.pressures.t_s.front() : 0.0);
    qs.push_back(Eigen::VectorXd::Zero(n));
  }
  Reference ref(ts, qs);
  TargetPath targets(track);

  Eigen::MatrixXd H, Hpinv;
  if (bellows) {
    H = input_map(cfg.actuator, model.segment_count(), planar);
    Hpinv = pressure_pseudo_inverse(H);
    log.bellows = static_cast<int>(H.cols());
  }
  const int inputs = bellows ? static_cast<int>(H.cols()) : n;
  const double h = 1.0 / cfg.rate_hz;
  const double t0 = schedule ? cfg.pressures.t_s.front() : ref.start();
  const double t_end = (schedule ? cfg.pressures.t_s.back() : ref.end()) + cfg.hold_s;
  const long steps = std::max(0L, static_cast<long>(std::llround((t_end - t0) * cfg.rate_hz)));
  const int delay_steps = static_cast<int>(std::llround(cfg.actuator.delay_s * cfg.rate_hz));
  DelayLine delay(delay_steps, Eigen::VectorXd::Zero(inputs));

  for (const auto& s : model.segments) log.max_length_mm += s.length_mm + s.extension_max_mm;
  log.mode = replay     ? "replay"
             : schedule ? "pressures"
                        : (cfg.controller.mode == ControllerMode::Pd ? "pd" : "model");

  Eigen::VectorXd q = Eigen::VectorXd::Zero(n), qd = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd lam = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd qr(n), qdr(n), qddr(n), tau_cmd(n), tau(n), tau_end(n), cmd(inputs),
      cmd_end(inputs), ff(n);
  if (cfg.start_at_reference) {
    ref.at(t0, qr, qdr, qddr);
    q = qr;
  }
  if (cfg.initial_state.size() == n) q = cfg.initial_state;
  if (cfg.initial_rates.size() == n) qd = cfg.initial_rates;
  if (cfg.initial_creep.size() == n) lam = cfg.initial_creep;
  DynamicsData tq(dyn), tr(dyn);
  Trapezoidal integ(dyn, cfg.integrator);
  ReferenceCreep ref_creep(dyn);
  const Eigen::VectorXd no_creep = Eigen::VectorXd::Zero(n);
  const bool check_fk = model.compensate_drift && model.convention == Convention::Pcc;
  double worst_fk = 0.0;
  double e0 = 0.0, balance = 0.0;
  const std::size_t reserve = static_cast<std::size_t>(steps + 1);
  log.t_s.reserve(reserve);
  log.tip_mm.reserve(reserve);
  log.target_mm.reserve(reserve);
  log.energy_j.reserve(reserve);
  log.energy_balance_j.reserve(reserve);
  for (StateRows* rows : {&log.q, &log.qd, &log.q_d, &log.lam}) {
    rows->set_width(n);
    rows->reserve(reserve);
  }
  log.u_pa.set_width(bellows ? inputs : 0);
  log.u_pa.reserve(reserve);
  if (record) {
    record->set_width(inputs);
    record->reserve(reserve);
  }
  // The schedule's pressures at time t (delayed, saturated), and the generalized force they give.
  auto scheduled = [&](double t, Eigen::VectorXd& u, Eigen::VectorXd& force) {
    cfg.pressures.at(t - cfg.actuator.delay_s, u);
    const int c = saturate_pressures(cfg.actuator, u);
    if (bellows) {
      mat_vec(H, u, force);
    } else {
      force = u;
    }
    return c;
  };

  for (long k = 0; k <= steps; ++k) {
    const double t = t0 + static_cast<double>(k) * h;
    ref.at(t, qr, qdr, qddr);
    if (!log.has_reference) qr = q;
    // M(q) and the energies: from the integrator's last step when it has them.
    const DynamicsData* cached = integ.data_at(q, qd, lam);
    if (!cached) {
      dyn.evaluate(q, qd, PccDynamics::kMass, tq);
      cached = &tq;
    }
    const DynamicsData& tqr = *cached;
    // Controller (or replayed command, or the schedule), then the regulator.
    const Eigen::VectorXd* applied = &cmd;
    if (schedule) {
      const int c = scheduled(t, cmd, tau);
      log.saturation_count += c;
      if (c > 0) ++log.saturated_steps;
    } else {
      if (replay) {
        const std::size_t i =
            std::min<std::size_t>(static_cast<std::size_t>(k), replay->size() - 1);
        cmd = (*replay)[i];
      } else {
        const Eigen::VectorXd& lam_d = full_ff ? ref_creep.at(t, qdr) : no_creep;
        reference_feedforward(cfg.controller, dyn, qr, qdr, lam_d, tr, ff);
        control_law(cfg.controller, q, qd, qr, qdr, qddr, tqr.M, ff, tau_cmd);
        if (bellows) {
          mat_vec(Hpinv, tau_cmd, cmd);
          const int c = saturate_pressures(cfg.actuator, cmd);
          log.saturation_count += c;
          if (c > 0) ++log.saturated_steps;
        } else {
          cmd = tau_cmd;
        }
      }
      if (record) record->push_back(cmd);
      applied = &delay.push(cmd);
      if (bellows) {
        mat_vec(H, *applied, tau);
      } else {
        tau = *applied;
      }
    }
    // Log the row: state at t and the input applied at t.
    const Eigen::Vector3d tip = tip_position_of_dynamics_state(model, q);  // the kinematic model's
    if (check_fk && (k % 10 == 0 || k == steps))
      worst_fk = std::max(worst_fk, (tip - 1e3 * dyn.tip_position_m(q)).norm());
    log.t_s.push_back(t);
    log.tip_mm.push_back(tip);
    log.target_mm.push_back(log.has_reference ? targets.at(t) : tip);
    log.q.push_back(q);
    log.qd.push_back(qd);
    log.q_d.push_back(qr);
    log.lam.push_back(lam);
    if (bellows) {
      log.u_pa.push_back(*applied);
    } else {
      log.u_pa.push_back(Eigen::VectorXd());  // width 0: no allocation
    }
    const double e = tqr.kinetic + tqr.gravity_energy + tqr.elastic_energy + dyn.creep_energy(lam);
    if (k == 0) e0 = e;
    log.energy_j.push_back(e);
    log.energy_balance_j.push_back(e - e0 - balance);
    if (k == steps) break;
    // Advance: a held input (trapezoidal ends equal), or the schedule at the substeps' ends.
    const double hs = h / cfg.substeps;
    for (int s = 0; s < cfg.substeps; ++s) {
      if (schedule) {
        if (s > 0) scheduled(t + s * hs, cmd, tau);
        scheduled(t + (s + 1) * hs, cmd_end, tau_end);
      }
      const StepResult r = integ.step(hs, tau, schedule ? tau_end : tau, q, qd, lam);
      log.newton_iterations += r.iterations;
      if (r.full_jacobian) ++log.full_jacobian_steps;
      if (!r.ok) {
        std::ostringstream os;
        os << "integrator step failed at t = " << t << " s (Newton did not converge after "
           << r.iterations << " iterations or produced non-finite values)";
        log.failed = true;
        log.failure = os.str();
        break;
      }
      balance += r.work - r.dissipated;
    }
    if (log.failed) break;
    // Divergence: the state left the model's range (strain beyond -90 % .. +1000 %, or a segment
    // bent by more than 20 turns).
    bool diverged = !q.allFinite() || !qd.allFinite() || !lam.allFinite();
    for (int s = 0; s < model.segment_count() && !diverged; ++s) {
      const int vps = dyn.vars_per_segment();
      const double eps = q[s * vps];
      const double kappa = q.segment(s * vps + 1, vps - 1).norm();
      if (eps < -0.9 || eps > 10.0 || kappa * dyn.rest_length_m(s) > 40 * M_PI) diverged = true;
    }
    if (diverged) {
      std::ostringstream os;
      os << "simulation diverged at t = " << (t + h)
         << " s (state non-finite or outside the model's range)";
      log.failed = true;
      log.failure = os.str();
      break;
    }
  }
  if (check_fk && worst_fk > 1e-6) {
    std::ostringstream os;
    os << "tip of the kinematic model differs from the dynamic backbone by up to " << worst_fk
       << " mm";
    log.warnings.push_back(os.str());
  }
  if (log.saturated_steps > 0) {
    std::ostringstream os;
    os << "pressures saturated in " << log.saturated_steps << " of " << log.size() << " steps";
    log.warnings.push_back(os.str());
  }
  if (log.full_jacobian_steps > 0) {
    std::ostringstream os;
    os << log.full_jacobian_steps << " steps needed the full Newton Jacobian (slow convergence)";
    log.warnings.push_back(os.str());
  }
  log.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return log;
}

}  // namespace

Result<SimLog> simulate(const RobotModel& model, const SimulationConfig& cfg,
                        const IkTrack& track) {
  const bool schedule = cfg.controller.mode == ControllerMode::Pressures;
  if (track.points.empty() && !schedule) return invalid_input("simulation: the IK track is empty");
  if (!(cfg.rate_hz > 0) || cfg.substeps < 1)
    return invalid_input("simulation: rate_hz must be > 0 and substeps >= 1");
  if (!schedule && cfg.controller.feedforward == Feedforward::Full &&
      !cfg.controller.reference_rates)
    return invalid_input(
        "simulation: the full feedforward needs the reference's rates (reference_rates)");
  for (const auto& p : track.points) {
    if (p.q.size() != kVarsPerSegment * model.segment_count())
      return invalid_input("simulation: IK posture size does not match the robot");
  }
  const int dof = (model.planar() ? 2 : 3) * model.segment_count();
  const struct {
    const Eigen::VectorXd& v;
    const char* name;
  } initial[] = {{cfg.initial_state, "initial_state"},
                 {cfg.initial_rates, "initial_rates"},
                 {cfg.initial_creep, "initial_creep"}};
  for (const auto& x : initial) {
    if (x.v.size() != 0 && (x.v.size() != dof || !x.v.allFinite())) {
      std::ostringstream os;
      os << "simulation: " << x.name << " needs " << dof << " finite values (per segment "
         << (model.planar() ? "eps, k" : "eps, kx, ky") << "), got " << x.v.size();
      return invalid_input(os.str());
    }
  }
  if (schedule) {
    const int inputs = cfg.actuator.kind == ActuationKind::Bellows
                           ? cfg.actuator.bellows * model.segment_count()
                           : dof;
    const std::string problem = cfg.pressures.check(inputs);
    if (!problem.empty()) return invalid_input("simulation: " + problem);
    return run(model, cfg, track, nullptr, nullptr);
  }
  if (cfg.controller.mode != ControllerMode::Replay)
    return run(model, cfg, track, nullptr, nullptr);
  // Open-loop replay (paper Experiment 1): record the inputs of a closed loop on the nominal
  // robot (no regulator delay, no payload), then apply them without feedback to the scene's robot.
  SimulationConfig nominal = cfg;
  nominal.controller.mode = ControllerMode::Model;
  nominal.actuator.delay_s = 0.0;
  nominal.dynamics.payload_kg = 0.0;
  InputSeries inputs;
  SimLog closed = run(model, nominal, track, nullptr, &inputs);
  if (inputs.empty()) return closed;
  SimLog open = run(model, cfg, track, &inputs, nullptr);
  open.saturation_count = closed.saturation_count;
  open.saturated_steps = closed.saturated_steps;
  if (closed.failed) {
    open.warnings.push_back("the recorded closed-loop run failed: " + closed.failure);
  }
  open.wall_s += closed.wall_s;
  return open;
}

}  // namespace softik::core
