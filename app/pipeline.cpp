// run_pipeline: the stages of a run in order (app/pipeline.hpp).
// Sections: [helpers] [stages] [report] [pipeline]
#include "app/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>

#include "app/output_dir.hpp"
#include "app/scene_budget.hpp"
#include "app/scene_loader.hpp"
#include "core/dynamics.hpp"
#include "core/enum_names.hpp"
#include "core/measured.hpp"
#include "render/animation.hpp"
#include "render/media/file_writer.hpp"
#include "render/movie.hpp"
#include "render/run_data.hpp"
#include "render/video_probe.hpp"
#include "report/html_report.hpp"
#include "report/ik_writer.hpp"
#include "report/sim_writer.hpp"
#include "softik/version.hpp"

namespace softik::app {
namespace fs = std::filesystem;
namespace {

// [helpers] -------------------------------------------------------------------------------------

// Runs `stage` and records its wall time under `name`: the one clock of a run's stages.
template <class F>
auto timed(RunResult& run, const char* name, F&& stage) {
  const auto start = std::chrono::steady_clock::now();
  auto result = stage();
  run.stage_times.push_back(
      {name, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
  return result;
}

// Writes a data file of the run atomically and records it.
Status write_data(const fs::path& dir, RunResult& run, const std::string& name,
                  std::string_view text) {
  if (Status s = media::write_file_atomic(dir / name, text); !s.ok()) return s;
  run.files.add(name, media::FileKind::Data);
  return Status::success();
}

// Everything that can be bad input in the options and the run's size, before any work: render
// settings, golden options, the run's cost against the limits (docs/limits.md), the renderer's
// support of [render] msaa, and the output folder (which must not hold the run's own inputs).
Status check_options(const Scene& scene, const PipelineOptions& o, bool simulating, bool rendering,
                     const fs::path& target, const std::vector<fs::path>& inputs) {
  if (rendering)
    if (Status s = render::validate(scene.render); !s.ok()) return s;
  if (o.golden.enabled()) {
    if (!rendering)
      return invalid_input("--golden needs the frames: it cannot be combined with --no-render");
    if (scene.render.key_frames == 0 && !scene.render.png_frames)
      return invalid_input(
          "--golden compares the key frames (or, with --png, every frame), but "
          "render.key_frames is 0");
  }
  if (Status s = check_golden_options(o.golden); !s.ok()) return s;
  if (Status s = check_run_cost(scene, simulating, rendering, o.cost_option); !s.ok()) return s;
  if (rendering)
    if (Status s = check_render_support(scene); !s.ok()) return s;
  return check_run_output(target, inputs, o.golden);
}

// [stages] --------------------------------------------------------------------------------------

// IK along the path; ik.csv and ik.json.
Status stage_ik(const Scene& scene, const PipelineOptions& o, RunResult& run, const fs::path& dir) {
  // Open-loop pressures without a [trajectory]: nothing to solve (ik.* are written empty).
  if (scene.has_trajectory) {
    core::IkConfig options = scene.ik;
    if (o.progress)
      options.on_progress = [&o](std::size_t done, std::size_t total) {
        o.progress("ik", done, total);
      };
    run.ik =
        timed(run, "ik", [&] { return core::solve_track(scene.robot, options, run.trajectory); });
    if (run.ik.points.size() != run.trajectory.size())
      return runtime_error("ik: solver returned " + std::to_string(run.ik.points.size()) +
                           " points for a trajectory of " + std::to_string(run.trajectory.size()));
  }
  run.ik_summary = core::summarize(run.ik, scene.ik);
  return timed(run, "write ik", [&]() -> Status {
    report::IkRunInfo info{scene.name, scene.title, core::name_of(scene.ik.secondary)};
    if (Status s = write_data(dir, run, "ik.csv", report::ik_csv(scene.robot, run.ik)); !s.ok())
      return s;
    return write_data(dir, run, "ik.json", report::ik_json(scene.robot, run.ik_summary, info));
  });
}

// The path against the workspace: the robot's workspace sampled once (targets outside it, the
// outline for [render] workspace) and the dexterity of every IK posture. Nothing is written: the
// render and the report show it, summary.json keeps its summary.
void stage_workspace(const Scene& scene, bool sample, bool outline, RunResult& run) {
  render::WorkspaceOverlay& view = run.workspace_overlay;
  report::WorkspaceMetrics& m = run.workspace_metrics;
  view.min_condition = scene.checks.min_condition.value_or(0.0);
  view.in_panel = scene.render.workspace || scene.checks.min_condition.has_value();
  if (sample) {
    timed(run, "workspace", [&] {
      run.workspace = core::compute_workspace(scene.robot, run_workspace_options(scene));
      const std::vector<core::Reach> reach = core::reach_of(*run.workspace, run.trajectory.p_mm);
      m.present = true;
      m.samples = run.workspace->samples;
      m.cell_mm = run.workspace->options.voxel_mm;
      m.targets = static_cast<int>(reach.size());
      view.tolerance_mm = m.cell_mm;
      // A target the IK reached is reachable whatever the sampling says: its solution witnesses
      // it (the rim of a many-segment workspace, every variable near a bound, is sparsely sampled).
      for (std::size_t i = 0; i < reach.size(); ++i) {
        const bool reached = i < run.ik.points.size() && run.ik.points[i].converged;
        const bool outside = !reach[i].inside && !reached;
        view.target_outside.push_back(outside);
        m.sampled_outside += !reach[i].inside;
        if (!outside) continue;
        ++m.outside;
        // How far: at most the distance to the nearest sampled tip, and at most the IK's error
        // (its solution's tip is reachable too, and nearer where the sampling is sparse).
        double d = reach[i].distance_mm;
        if (i < run.ik.points.size() && std::isfinite(run.ik.points[i].error_mm))
          d = std::min(d, run.ik.points[i].error_mm);
        m.max_outside_mm = std::max(m.max_outside_mm, d);
      }
      if (!run.workspace->warnings.empty()) m.warning = run.workspace->warnings.front();
      if (outline) view.outline = render::workspace_outline(*run.workspace);
      return 0;
    });
  }
  if (run.ik.points.empty()) return;
  std::vector<core::Configuration> postures;
  postures.reserve(run.ik.points.size());
  for (const core::IkPoint& p : run.ik.points) postures.push_back(p.q);
  const std::vector<core::Dexterity> raw = core::dexterity_along(scene.robot, postures);
  const std::vector<core::Dexterity> scaled =
      core::dexterity_along(scene.robot, postures, core::DexterityScale::Strain);
  m.dexterity = true;
  m.min_manipulability = m.min_inverse_condition = HUGE_VAL;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    view.manipulability.push_back(raw[i].manipulability);
    view.inverse_condition.push_back(scaled[i].inverse_condition);
    m.min_manipulability = std::min(m.min_manipulability, raw[i].manipulability);
    m.min_inverse_condition = std::min(m.min_inverse_condition, scaled[i].inverse_condition);
    if (scaled[i].inverse_condition < view.min_condition) ++m.near_singular;
  }
}

// The closed loop tracking the IK postures; sim.csv and sim.json (also of a failed run).
Status stage_simulate(const Scene& scene, RunResult& run, const fs::path& dir) {
  Result<core::SimLog> log =
      timed(run, "simulate", [&] { return core::simulate(scene.robot, scene.simulation, run.ik); });
  if (!log.ok()) return log.error();
  run.sim = std::move(log).value();
  run.sim_summary = core::summarize(*run.sim, scene.simulation);
  // [compare]: the simulation against the measured record (of a run that did not fail).
  if (scene.compare.present && !run.sim_summary->failed) {
    const core::PccDynamics dyn(scene.robot, scene.simulation.dynamics);
    Result<core::MeasuredComparison> cmp =
        core::compare_with_measured(*run.sim, dyn, scene.compare.spec, scene.compare.record);
    if (!cmp.ok()) return invalid_input(scene.source + ": compare: " + cmp.error().message);
    run.measured = std::move(cmp).value();
  }
  return timed(run, "write sim", [&]() -> Status {
    if (Status s = write_data(dir, run, "sim.csv", report::sim_csv(*run.sim, *run.sim_summary));
        !s.ok())
      return s;
    return write_data(
        dir, run, "sim.json",
        report::sim_json(*run.sim, *run.sim_summary, scene.simulation, scene.name, scene.title));
  });
}

// video.mp4, poster.png, keyframes/, plots/ (and frames/).
Status stage_render(const Scene& scene, const PipelineOptions& o, RunResult& run,
                    const fs::path& dir) {
  render::ProgressFn progress;
  if (o.progress)
    progress = [&o](int done, int total) {
      o.progress("render", static_cast<std::size_t>(done), static_cast<std::size_t>(total));
    };
  Result<media::RenderSummary> r = timed(run, "render", [&]() -> Result<media::RenderSummary> {
    render::AnimationInput input = render::animation_input(
        scene.name, scene.title, scene.robot, scene.ik, run.trajectory, run.ik,
        run.sim ? &*run.sim : nullptr, run.sim_summary ? &*run.sim_summary : nullptr);
    input.workspace = run.workspace_overlay;
    const render::Animation animation(std::move(input), scene.render);
    media::Manifest written;
    Result<media::RenderSummary> out =
        render::render_movie(animation, scene.render, dir, progress, &written);
    if (!out.ok()) return out;
    // The files must be what the render claims (a stream, every frame): never a PASS otherwise.
    if (Status s = render::verify_movie_outputs(dir, out.value(), written); !s.ok())
      return s.error();
    for (const media::OutputFile& f : written.files()) run.files.add(f.path, f.kind);
    return out;
  });
  if (!r.ok()) return r.error();
  run.render = std::move(r).value();
  return Status::success();
}

// Compares (or updates) the golden frames: every frame when they were written, else the key
// frames; the scene's [render] golden_mask regions are ignored.
Status stage_golden(const Scene& scene, const PipelineOptions& o, RunResult& run,
                    const fs::path& dir, const fs::path& target) {
  if (!o.golden.enabled()) return Status::success();
  const std::string frames = run.files.contains(media::FileKind::Frame)
                                 ? run.files.folder(media::FileKind::Frame)
                                 : run.files.folder(media::FileKind::KeyFrame);
  GoldenOptions golden = o.golden;
  for (const auto& m : scene.render.golden_mask) golden.masks.push_back({m[0], m[1], m[2], m[3]});
  Result<GoldenOutcome> g =
      apply_golden(golden, dir / frames, *run.render, dir / "golden-diff", target / "golden-diff");
  if (!g.ok()) return g.error();
  run.golden = std::move(g).value();
  if (run.golden->mode == GoldenOutcome::Mode::Compared) {
    for (const report::ImageEntry& e : run.golden->report.images)
      for (const std::string* file : {&e.diff_png, &e.expected_copy, &e.actual_copy})
        if (!file->empty()) run.files.add("golden-diff/" + *file, media::FileKind::Evidence);
    for (const char* name : {"golden-diff/diff.json", "golden-diff/index.html"})
      run.files.add(name, media::FileKind::Evidence);
  }
  return Status::success();
}

// [report] --------------------------------------------------------------------------------------

// The verdict: the scene's [checks] against the summaries, and the golden frames as one more row.
report::CheckReport verdict_of(const Scene& scene, const RunResult& run,
                               const report::RunMetrics& m) {
  report::CheckReport verdict = report::evaluate_checks(scene.checks, m);
  if (run.golden && run.golden->mode == GoldenOutcome::Mode::Compared) {
    const report::DiffReport& d = run.golden->report;
    const int images = static_cast<int>(d.images.size());
    report::CheckOutcome o;
    o.key = "golden";
    o.label = "golden frames over the diff limits";
    o.comparison = "<=";
    o.threshold = 0.0;
    o.value = static_cast<double>(images - d.count(report::Verdict::Pass));
    o.unit = "of " + std::to_string(images) + " frames";
    o.passed = d.passed();
    verdict.passed = verdict.passed && o.passed;
    verdict.outcomes.push_back(std::move(o));
  }
  return verdict;
}

// index.html, report.css and summary.json.
Status stage_report(const Scene& scene, RunResult& run, const fs::path& dir) {
  report::RunReportInput in;
  in.name = scene.name;
  in.title = scene.title;
  in.description = scene.description;
  in.source = scene.source;
  in.resolved_toml = resolved_scene_toml(scene);
  in.dimension = scene.robot.dimension;
  for (const auto& s : scene.robot.segments) in.segment_lengths_mm.push_back(s.length_mm);
  in.checks = scene.checks;
  in.trajectory = &run.trajectory;
  in.ik = &run.ik;
  in.sim = run.sim ? &*run.sim : nullptr;
  in.robot = &scene.robot;
  in.ik_options = &scene.ik;
  in.render_settings = &scene.render;
  in.measured = run.measured ? &*run.measured : nullptr;
  in.workspace = &run.workspace_overlay;
  in.render = run.render ? &*run.render : nullptr;
  in.files = &run.files;
  report::RunMetrics& m = in.metrics;
  m.ik = run.ik_summary;
  m.sim = run.sim_summary;
  if (run.measured) {
    const core::MeasuredComparison& c = *run.measured;
    m.measured = {true,        c.components == 2 ? "curvature" : "bending angle",
                  c.unit,      static_cast<int>(c.t_s.size()),
                  c.rms_error, c.max_error};
  }
  m.workspace = run.workspace_metrics;
  for (const StageTime& t : run.stage_times) {
    m.stage_seconds.emplace_back(t.stage, t.seconds);
    m.total_seconds += t.seconds;
  }
  m.robot_length_mm = report::total_length_mm(in.segment_lengths_mm);
  run.verdict = verdict_of(scene, run, m);
  in.verdict = *run.verdict;
  if (run.golden && run.golden->mode == GoldenOutcome::Mode::Compared)
    in.visual_regression_html = run.golden->html_fragment;
  in.date_utc = utc_now_iso();
  in.version = kVersion;
  in.revision = kGitRevision;
  if (Status s = report::write_run_report(in, dir); !s.ok()) return s;
  for (const char* name : {"summary.json", "report.css", "index.html"})
    run.files.add(name, media::FileKind::Report);
  return Status::success();
}

}  // namespace

// [pipeline] ------------------------------------------------------------------------------------

Result<RunResult> run_pipeline(const Scene& scene, const PipelineOptions& o) {
  const bool simulating = o.stop_after >= Stage::Simulation && o.simulate && scene.has_dynamics;
  const bool rendering = o.stop_after >= Stage::Render && o.render;
  RunResult run;
  // Bad input first: options, the run's size and the output folder, then the path (an
  // expression may fail at a sample).
  const fs::path target = o.output.empty() ? fs::path("out") / scene.name : o.output;
  const std::vector<fs::path> inputs = run_input_paths(scene, o.golden);
  if (Status s = check_options(scene, o, simulating, rendering, target, inputs); !s.ok())
    return s.error();
  if (scene.has_trajectory) {
    Result<core::Trajectory> path = core::sample_trajectory(scene.trajectory);
    if (!path.ok()) return path.error();
    run.trajectory = std::move(path).value();
  }

  // The staged output folder replaces the target only when complete.
  Result<StagedDir> staged = StagedDir::create(target, inputs);
  if (!staged.ok()) return staged.error();
  const fs::path& dir = staged.value().path();
  run.folder = staged.value().target();

  // Stages
  if (Status s = stage_ik(scene, o, run, dir); !s.ok()) return s.error();
  const bool reporting = o.stop_after == Stage::Report;
  if (rendering || reporting) {
    const bool outline = rendering && scene.render.workspace;
    stage_workspace(scene, scene.has_trajectory && (outline || reporting), outline, run);
  }
  if (simulating) {
    if (Status s = stage_simulate(scene, run, dir); !s.ok()) return s.error();
    if (run.sim_summary->failed) {
      if (!(o.commit_failed_simulation && o.stop_after == Stage::Simulation))
        return runtime_error("simulate: " + run.sim_summary->failure);
      if (Status s = staged.value().commit(); !s.ok()) return s.error();
      return run;
    }
  }
  if (rendering) {
    if (Status s = stage_render(scene, o, run, dir); !s.ok()) return s.error();
    if (Status s = stage_golden(scene, o, run, dir, target); !s.ok()) return s.error();
  }
  if (o.stop_after == Stage::Report)
    if (Status s = stage_report(scene, run, dir); !s.ok()) return s.error();
  if (Status s = staged.value().commit(); !s.ok()) return s.error();
  return run;
}

core::WorkspaceOptions run_workspace_options(const Scene& scene) {
  core::WorkspaceOptions w = scene.workspace;
  w.samples = std::min(w.samples, kRunWorkspaceSamples);
  double reach_mm = 0.0;
  for (const core::SegmentSpec& seg : scene.robot.segments)
    reach_mm += seg.length_mm + std::max(0.0, seg.extension_max_mm);
  w.voxel_mm = std::max(w.voxel_mm, reach_mm / 100.0);
  w.rows = 0;
  w.threads = 0;
  w.max_voxels = 0;
  return w;
}

std::string utc_now_iso() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

double stage_seconds(const RunResult& run, std::string_view stage) {
  double seconds = 0.0;
  for (const StageTime& t : run.stage_times)
    if (t.stage == stage) seconds += t.seconds;
  return seconds;
}

ExitCode run_exit_code(const RunResult& run) {
  if (run.sim_summary && run.sim_summary->failed) return ExitCode::RuntimeFailure;
  if (run.verdict) return run.verdict->passed ? ExitCode::Ok : ExitCode::NotConverged;
  if (run.golden && run.golden->exit_code != ExitCode::Ok) return run.golden->exit_code;
  return run.ik_summary.converged < run.ik_summary.points ? ExitCode::NotConverged : ExitCode::Ok;
}

}  // namespace softik::app
