// Simulation stage: the PCC dynamics tracking the IK postures; sim.csv / sim.json.
#include <chrono>

#include "app/output_dir.hpp"
#include "app/pipeline.hpp"
#include "core/measured.hpp"
#include "report/sim_writer.hpp"

namespace softik::app {

Status stage_simulate(const Scene& scene, RunArtifacts& run) {
  if (!scene.has_dynamics) return Status::success();
  const auto start = std::chrono::steady_clock::now();
  Result<core::SimLog> log = core::simulate(scene.robot, scene.simulation, run.ik);
  if (!log.ok()) return log.error();
  run.sim = std::move(log).value();
  run.stage_seconds.emplace_back(
      "simulate", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  // Numerical trouble: the partial log stays in run.sim (write_sim_outputs marks it failed).
  if (run.sim->failed) return runtime_error("simulate: " + run.sim->failure);
  if (scene.compare.present) {
    const core::PccDynamics dyn(scene.robot, scene.simulation.dynamics);
    Result<core::MeasuredComparison> cmp =
        core::compare_with_measured(*run.sim, dyn, scene.compare.spec, scene.compare.record);
    if (!cmp.ok()) return invalid_input(scene.source + ": compare: " + cmp.error().message);
    run.measured = std::move(cmp).value();
  }
  return Status::success();
}

Status write_sim_outputs(const Scene& scene, const RunArtifacts& run,
                         const std::filesystem::path& dir) {
  if (!run.sim) return Status::success();
  if (Status s = write_file_atomic(dir / "sim.csv", report::sim_csv(*run.sim)); !s.ok()) return s;
  return write_file_atomic(dir / "sim.json",
                           report::sim_json(*run.sim, scene.simulation, scene.name, scene.title));
}

}  // namespace softik::app
