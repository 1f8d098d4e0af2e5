// softik run [SCENE] [-o DIR] [render options] [--golden DIR [--update-golden]]: IK, simulation (when the scene has dynamics), rendering and the
// HTML report, written into one staged folder that replaces DIR only when complete.
#include <chrono>
#include <fstream>
#include <sstream>

#include "app/commands.hpp"
#include "app/output_dir.hpp"
#include "app/pipeline.hpp"
#include "app/render_options.hpp"
#include "app/scene_budget.hpp"
#include "app/scene_loader.hpp"
#include "report/metrics.hpp"
#include "report/verdict_line.hpp"

namespace softik::app {
namespace {

struct RunOptions {
  std::string scene = "default";
  std::string out;
  bool no_render = false;
  RenderOverrides render;
  GoldenOptions golden;
};

// Runs `stage` and records its wall time under `name`, unless the stage recorded its own.
template <class F>
Status timed(RunArtifacts& run, const char* name, F&& stage) {
  const std::size_t recorded = run.stage_seconds.size();
  const auto t0 = std::chrono::steady_clock::now();
  Status s = stage();
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (run.stage_seconds.size() == recorded) run.stage_seconds.emplace_back(name, sec);
  return s;
}

int run_scene(const RunOptions& opt) {
  // Scene and output folder (bad input leaves every folder as it was)
  auto scene_r = load_scene_argument(opt.scene);
  if (!scene_r.ok()) return report_error(scene_r.error());
  Scene scene = std::move(scene_r).value();
  if (auto s = apply_render_overrides(opt.render, scene.render); !s.ok()) return report_error(s.error());
  if (opt.no_render && opt.golden.enabled())
    return report_error(invalid_input("--golden needs the frames: it cannot be combined with --no-render"));
  if (auto s = check_golden_options(opt.golden); !s.ok()) return report_error(s.error());
  if (auto s = check_run_cost(scene, scene.has_dynamics, !opt.no_render, fps_option(opt.render.fps)); !s.ok())
    return report_error(s.error());
  if (!opt.no_render)
    if (auto s = check_render_support(scene); !s.ok()) return report_error(s.error());
  const std::filesystem::path dir = opt.out.empty() ? std::filesystem::path("out") / scene.name : std::filesystem::path(opt.out);
  const std::vector<std::filesystem::path> inputs = run_input_paths(scene, opt.golden);
  if (auto s = check_run_output(dir, inputs, opt.golden); !s.ok()) return report_error(s.error());
  auto staged_r = StagedDir::create(dir, inputs);
  if (!staged_r.ok()) return report_error(staged_r.error());
  StagedDir staged = std::move(staged_r).value();
  const std::filesystem::path& work = staged.path();

  // Stages, each timed
  RunArtifacts run;
  if (auto s = timed(run, "ik", [&] { return stage_ik(scene, run); }); !s.ok()) return report_error(s.error());
  if (auto s = timed(run, "write ik", [&] { return write_ik_outputs(scene, run, work); }); !s.ok())
    return report_error(s.error());
  if (scene.has_dynamics) {
    if (auto s = timed(run, "simulate", [&] { return stage_simulate(scene, run); }); !s.ok())
      return report_error(s.error());
    if (auto s = timed(run, "write sim", [&] { return write_sim_outputs(scene, run, work); }); !s.ok())
      return report_error(s.error());
  }
  if (!opt.no_render) {
    if (auto s = timed(run, "render", [&] { return stage_render(scene, run, work); }); !s.ok())
      return report_error(s.error());
    for (const auto& n : run.render.notes) std::cerr << "softik run: note: " << n << "\n";
    Result<int> g = run_golden(opt.golden, scene.render, run, work, dir);
    if (!g.ok()) return report_error(g.error());
  }
  if (auto s = stage_report(scene, run, work); !s.ok()) return report_error(s.error());

  // The verdict, as the report wrote it
  std::ifstream in(work / "summary.json");
  std::stringstream text;
  text << in.rdbuf();
  auto summary = report::parse_run_summary(text.str());
  if (!summary.ok()) return report_error(runtime_error((work / "summary.json").string() + ": " + summary.error().message));
  if (auto s = staged.commit(); !s.ok()) return report_error(s.error());
  std::cout << (dir / "index.html").string() << std::endl;
  if (!summary.value().passed) {
    const std::string what = report::failed_checks(summary.value().checks);  // names each failing check
    std::cerr << "softik: run " << scene.name << ": checks failed: " << (what.empty() ? "see the report" : what) << "\n";
    return static_cast<int>(ExitCode::NotConverged);
  }
  return 0;
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<RunOptions>();
  auto* cmd = app.add_subcommand(
      "run", "IK, simulation, rendering and an HTML report of one scene (exit 0 checks pass, "
             "1 a check failed, 2 invalid input, 3 runtime failure)");
  cmd->add_option("scene", opt->scene, "scene file, or 'default' for the built-in scene")
      ->capture_default_str();
  cmd->add_option("-o,--out,--output", opt->out, "output folder (default out/<scene name>)");
  cmd->add_flag("--no-render", opt->no_render, "skip the video and images (report with plots only)");
  add_render_overrides(*cmd, opt->render);
  add_golden_options(*cmd, opt->golden);
  cmd->callback([opt, &exit_code] { exit_code = run_scene(*opt); });
}

}  // namespace softik::app
