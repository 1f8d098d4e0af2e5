// softik simulate [SCENE] [-o DIR]: IK along the scene's trajectory, then the PCC dynamics under
// the scene's controller -> DIR/ik.csv, ik.json, sim.csv, sim.json.
// Exit codes: 0 ok, 1 some IK points did not converge, 2 bad input, 3 simulation trouble (the
// partial sim.csv is written and sim.json says "failed").
#include <iostream>
#include <memory>

#include "app/commands.hpp"
#include "app/pipeline.hpp"
#include "app/progress.hpp"
#include "app/scene_loader.hpp"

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
  PipelineOptions options;
  if (!scene.has_dynamics) {
    // Without a [dynamics] table: the published defaults (a cost the scene's own check did not
    // count).
    scene.has_dynamics = true;
    options.cost_option = "`simulate`'s default [dynamics]";
  }
  options.stop_after = Stage::Simulation;
  options.output = args.output;
  options.commit_failed_simulation = true;
  Result<RunResult> run = run_with_progress(scene, options);
  if (!run.ok()) return report_error(run.error());
  // Summary on stderr, the folder on stdout (scripts read it).
  const RunResult& r = run.value();
  const core::SimSummary& s = *r.sim_summary;
  std::cerr << "softik simulate: " << s.steps << " steps, rms error " << s.rms_error_mm << " mm ("
            << s.rms_error_pct << " %), max " << s.max_error_mm << " mm (" << s.max_error_pct
            << " %); second half: max " << s.steady_max_error_mm << " mm, path error max "
            << s.steady_max_path_error_mm << " mm; " << s.real_time_factor << "x real time\n";
  for (const std::string& w : r.sim->warnings)
    std::cerr << "softik simulate: warning: " << w << "\n";
  std::cout << r.folder.string() << "\n";
  if (s.failed) return report_error(runtime_error("simulate: " + s.failure));
  return static_cast<int>(run_exit_code(r));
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
