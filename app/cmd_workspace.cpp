// softik workspace [SCENE] [-o DIR] [--samples N] [--threads N] [--rows N]: samples the robot's
// reachable workspace and dexterity -> DIR/workspace.json, workspace.csv, workspace.png,
// slices/*.png, index.html (core/workspace.hpp says how; scenes/README.md "## [workspace]" lists
// the keys).
#include <chrono>
#include <cstdio>
#include <ctime>
#include <future>
#include <iostream>
#include <memory>

#include "app/commands.hpp"
#include "app/output_dir.hpp"
#include "app/pipeline.hpp"
#include "app/scene_budget.hpp"
#include "app/scene_loader.hpp"
#include "core/kinematics.hpp"
#include "core/workspace.hpp"
#include "render/media/png.hpp"
#include "render/workspace_images.hpp"
#include "report/workspace_report.hpp"
#include "softik/version.hpp"

namespace softik::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct WorkspaceArgs {
  std::string scene;
  std::string output;
  std::int64_t samples = 0;  // 0: the scene's [workspace] samples
  int threads = 0;           // 0: every core
  std::int64_t rows = -1;    // -1: the scene's [workspace] rows
};

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// The rest posture's link nodes per segment (mm).
std::vector<std::vector<Eigen::Vector3d>> rest_posture(const core::RobotModel& m) {
  const std::vector<Eigen::Vector3d> nodes =
      core::link_nodes(m, core::Configuration::Zero(core::kVarsPerSegment * m.segment_count()));
  std::vector<std::vector<Eigen::Vector3d>> out;
  for (int k = 0; k < m.segment_count(); ++k)
    out.emplace_back(nodes.begin() + k * m.links, nodes.begin() + (k + 1) * m.links + 1);
  return out;
}

std::string height_name(double z) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "slices/z_%gmm.png", z);
  return buf;
}

// workspace.png and the slices into dir; their captions into in.
Status write_images(const core::Workspace& ws, const Scene& scene, const fs::path& dir,
                    report::WorkspaceReportInput& in) {
  const double vmax = ws.manipulability.max > 0 ? ws.manipulability.max : 1.0;
  const auto robot = rest_posture(ws.robot);
  std::error_code ec;
  fs::create_directories(dir / "slices", ec);
  if (ec)
    return runtime_error((dir / "slices").string() + ": cannot create (" + ec.message() + ")");

  // The slices' inputs (each drawn on the pool below)
  struct Slice {
    std::string file, caption;
    core::OccupancyGrid grid;
    std::string x_label, y_label;
    std::vector<std::vector<Eigen::Vector2d>> robot;
  };
  std::vector<Slice> slices;
  if (ws.planar()) {
    Slice s{"slices/plane.png", "X-Y plane: the reachable area", ws.region, "x (mm)", "y (mm)", {}};
    for (const auto& seg : robot) {
      s.robot.emplace_back();
      for (const auto& p : seg) s.robot.back().emplace_back(p.x(), p.y());
    }
    slices.push_back(std::move(s));
  } else {
    Slice s{"slices/xz.png",
            "x-z plane through the base axis (y = 0)",
            core::mirrored_profile(ws.region),
            "x (mm)",
            "z (mm)",
            {}};
    for (const auto& seg : robot) {
      s.robot.emplace_back();
      for (const auto& p : seg) s.robot.back().emplace_back(p.x(), p.z());
    }
    slices.push_back(std::move(s));
    for (double z : ws.slice_heights_mm) {
      char caption[64];
      std::snprintf(caption, sizeof caption, "horizontal slice z = %g mm", z);
      slices.push_back(
          {height_name(z), caption, core::horizontal_slice(ws.region, z), "x (mm)", "y (mm)", {}});
    }
  }

  // Draw and write: the cloud on its own thread, the slices on this one
  std::vector<Eigen::Vector3d> points;
  std::vector<double> values;
  points.reserve(ws.rows.size());
  values.reserve(ws.rows.size());
  for (const core::WorkspaceRow& r : ws.rows) {
    points.push_back(r.sample.tip_mm);
    values.push_back(r.sample.dexterity.manipulability);
  }
  auto cloud = std::async(std::launch::async, [&]() -> Status {
    render::CloudImageInput c;
    c.title = scene.title.empty() ? scene.name : scene.title;
    char sub[160];
    std::snprintf(sub, sizeof sub, "reachable workspace: %zu of %lld samples, robot at rest",
                  points.size(), static_cast<long long>(ws.samples));
    c.subtitle = sub;
    c.planar = ws.planar();
    c.points = points;
    c.values = values;
    c.value_max = vmax;
    c.value_label = "manipulability";
    c.robot = robot;
    return media::write_png(dir / "workspace.png", render::render_cloud_image(c, 1280, 960));
  });
  Status slice_status = Status::success();
  for (const Slice& s : slices) {
    render::SliceImageInput si;
    si.title = s.caption;
    si.x_label = s.x_label;
    si.y_label = s.y_label;
    si.grid = &s.grid;
    si.contours = core::boundary_contours(s.grid);
    si.value_max = vmax;
    si.value_label = "best manipulability";
    si.robot = s.robot;
    if (Status st = media::write_png(dir / s.file, render::render_slice_image(si, 900, 760));
        !st.ok()) {
      slice_status = st;
      break;
    }
    in.slices.push_back({s.file, s.caption});
  }
  Status cloud_status = cloud.get();
  if (!cloud_status.ok()) return cloud_status;
  if (!slice_status.ok()) return slice_status;
  in.cloud = {"workspace.png",
              ws.planar()
                  ? "Reachable tips in the X-Y plane, coloured by manipulability; the robot at rest"
                  : "Reachable tips coloured by manipulability; the robot at rest inside"};
  return Status::success();
}

int run_workspace(const WorkspaceArgs& args) {
  const auto start = Clock::now();
  // Bad input is rejected before anything is computed or written.
  Result<Scene> loaded = load_scene_argument(args.scene);
  if (!loaded.ok()) return report_error(loaded.error());
  Scene scene = std::move(loaded).value();
  core::WorkspaceOptions options = scene.workspace;
  if (args.samples > 0) options.samples = args.samples;
  options.threads = args.threads;
  if (args.rows >= 0) options.rows = args.rows;
  const fs::path target =
      args.output.empty() ? fs::path("out") / (scene.name + "-workspace") : fs::path(args.output);
  Result<StagedDir> dir = StagedDir::create(target, scene_input_paths(scene));
  if (!dir.ok()) return report_error(dir.error());

  // Sample and measure
  const core::Workspace ws = core::compute_workspace(scene.robot, options);
  report::WorkspaceReportInput in;
  in.stage_seconds.emplace_back("sampling", ws.sampling_s);
  in.stage_seconds.emplace_back("measures", ws.analysis_s);

  // Outputs: the CSV beside the images (both cores), then the report and the JSON summary
  const fs::path& out = dir.value().path();
  const auto t_out = Clock::now();
  auto csv = std::async(std::launch::async, [&]() -> Status {
    if (ws.rows.empty()) return Status::success();
    return write_file_atomic(out / "workspace.csv", report::workspace_csv(ws));
  });
  const Status images = write_images(ws, scene, out, in);
  const Status csv_status = csv.get();
  if (!images.ok()) return report_error(images.error());
  if (!csv_status.ok()) return report_error(csv_status.error());
  in.stage_seconds.emplace_back("images and csv", seconds_since(t_out));
  in.name = scene.name;
  in.title = scene.title;
  in.description = scene.description;
  in.source = scene.source;
  in.resolved_toml = resolved_scene_toml(scene);
  in.workspace = &ws;
  in.date_utc = utc_now_iso();
  in.version = kVersion;
  in.revision = kGitRevision;
  in.total_seconds = seconds_since(start);
  if (Status s = report::write_workspace_report(in, out); !s.ok()) return report_error(s.error());
  if (Status s = dir.value().commit(); !s.ok()) return report_error(s.error());

  // Summary on stderr, the folder on stdout (scripts read it).
  std::cerr << "softik workspace: " << ws.samples << " samples in " << ws.sampling_s << " s ("
            << ws.samples_per_second / 1e6 << " M/s, " << ws.threads << " threads); ";
  if (ws.planar())
    std::cerr << "area " << ws.area_mm2 << " mm^2";
  else
    std::cerr << "volume " << ws.volume_mm3 << " mm^3";
  std::cerr << "; total " << seconds_since(start) << " s\n";
  for (const std::string& w : ws.warnings) std::cerr << "softik workspace: warning: " << w << "\n";
  std::cout << dir.value().target().string() << "\n";
  return 0;
}

}  // namespace

void add_workspace_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<WorkspaceArgs>();
  auto* cmd = app.add_subcommand(
      "workspace",
      "Sample the reachable workspace and dexterity; write DIR/workspace.json, workspace.csv, workspace.png, "
      "slices/*.png and index.html");
  cmd->add_option("SCENE", args->scene,
                  "Scene file (.toml), or \"default\" / nothing for the built-in scene");
  cmd->add_option("-o,--out,--output", args->output,
                  "Output folder (default: out/<scene name>-workspace)");
  cmd->add_option("--samples", args->samples,
                  "Configurations to sample (default: [workspace] samples)")
      ->check(CLI::Range(kMinWorkspaceSamples, kMaxWorkspaceSamples));
  cmd->add_option("--threads", args->threads,
                  "Worker threads (default: every core; results do not depend on it)")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--rows", args->rows,
                  "Rows of workspace.csv and points of the cloud (default: [workspace] rows; 0: no "
                  "workspace.csv)")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{10'000'000}));
  cmd->callback([args, &exit_code] { exit_code = run_workspace(*args); });
}

}  // namespace softik::app
