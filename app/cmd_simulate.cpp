// softik simulate [SCENE] [-o DIR]: IK along the scene's trajectory, then the PCC dynamics under
// the scene's controller -> DIR/ik.csv, ik.json, sim.csv, sim.json.
// Exit codes: 0 ok, 1 some IK points did not converge, 2 bad input, 3 simulation trouble (the
// partial sim.csv is written and sim.json says "failed").
#include <iostream>
#include <memory>

#include "app/commands.hpp"
#include "app/output_dir.hpp"
#include "app/pipeline.hpp"
#include "app/scene_budget.hpp"
#include "app/scene_loader.hpp"
#include "report/metrics.hpp"

namespace softik::app {
namespace {

struct SimulateArgs {
  std::string scene;
  std::string output;
};

int run_simulate(const SimulateArgs& args) {
  Result<Scene> loaded = load_scene_argument(args.scene);
  if (!loaded.ok()) return report_error(loaded.error());
  Scene& scene = loaded.value();
  if (!scene.has_dynamics) {
    // No [dynamics] table: simulate with the published defaults.
    scene.has_dynamics = true;
    if (Status s = check_run_cost(scene, true, false, "`simulate`'s default [dynamics]"); !s.ok())
      return report_error(s.error());
  }
  const std::filesystem::path target = args.output.empty()
                                           ? std::filesystem::path("out") / scene.name
                                           : std::filesystem::path(args.output);
  const std::vector<std::filesystem::path> inputs = scene_input_paths(scene);
  if (Status s = check_output_target(target, inputs); !s.ok()) return report_error(s.error());
  RunArtifacts run;
  if (Status s = stage_ik(scene, run); !s.ok()) return report_error(s.error());
  const Status sim = stage_simulate(scene, run);
  if (!sim.ok() && !run.sim) return report_error(sim.error());
  Result<StagedDir> dir = StagedDir::create(target, inputs);
  if (!dir.ok()) return report_error(dir.error());
  if (Status s = write_ik_outputs(scene, run, dir.value().path()); !s.ok()) return report_error(s.error());
  if (Status s = write_sim_outputs(scene, run, dir.value().path()); !s.ok())
    return report_error(s.error());
  if (Status s = dir.value().commit(); !s.ok()) return report_error(s.error());
  const core::SimSummary sum = core::summarize(*run.sim, scene.simulation);
  const report::TrackingMetrics tm = report::tracking_metrics(*run.sim, run.sim->max_length_mm);
  std::cerr << "softik simulate: " << run.sim->size() << " steps, rms error " << sum.rms_error_mm
            << " mm (" << sum.rms_error_pct << " %), max " << sum.max_error_mm << " mm ("
            << sum.max_error_pct << " %); second half: max " << tm.steady_max_error_mm
            << " mm, path error max " << tm.steady_max_path_error_mm << " mm; "
            << sum.real_time_factor << "x real time\n";
  for (const std::string& w : run.sim->warnings) std::cerr << "softik simulate: warning: " << w << "\n";
  std::cout << dir.value().target().string() << "\n";
  if (!sim.ok()) return report_error(sim.error());
  return static_cast<int>(ik_exit_code(run));
}

}  // namespace

void add_simulate_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<SimulateArgs>();
  auto* cmd = app.add_subcommand(
      "simulate",
      "Solve IK along the scene's trajectory, then simulate the PCC dynamics tracking it; write "
      "DIR/ik.csv, ik.json, sim.csv, sim.json");
  cmd->add_option("SCENE", args->scene,
                  "Scene file (.toml), or \"default\" / nothing for the built-in scene");
  cmd->add_option("-o,--out,--output", args->output, "Output folder (default: out/<scene name>)");
  cmd->callback([args, &exit_code] { exit_code = run_simulate(*args); });
}

}  // namespace softik::app
