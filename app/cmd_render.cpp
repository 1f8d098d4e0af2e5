// softik render [SCENE] [-o DIR] [--size WxH] [--fps N] [--png] [--camera NAME]: IK (and the
// simulation when the scene has dynamics), then video.mp4, poster.png, plots/, keyframes/ and
// optionally frames/ in DIR, next to ik.* (and sim.*).
#include <iostream>
#include <memory>
#include <regex>

#include "app/commands.hpp"
#include "app/output_dir.hpp"
#include "app/pipeline.hpp"
#include "app/scene_loader.hpp"

namespace softik::app {
namespace {

struct RenderArgs {
  std::string scene;
  std::string output;
  std::string size;    // "1280x720"
  int fps = 0;         // 0: the scene's
  bool png = false;
  std::string camera;  // "": the scene's
  std::string second_camera;
};

// "WxH" -> settings; InvalidInput for anything else (validate() checks ranges and parity).
Status apply_size(const std::string& text, render::RenderSettings& s) {
  static const std::regex re(R"(^\s*(\d{1,6})\s*[xX]\s*(\d{1,6})\s*$)");
  std::smatch m;
  if (!std::regex_match(text, m, re))
    return invalid_input("--size \"" + text + "\": expected WIDTHxHEIGHT, e.g. 1280x720");
  s.width = std::stoi(m[1]);
  s.height = std::stoi(m[2]);
  return Status::success();
}

int run_render(const RenderArgs& args) {
  // Bad input (scene, size, camera) is rejected before the output folder is touched.
  Result<Scene> loaded = load_scene_argument(args.scene);
  if (!loaded.ok()) return report_error(loaded.error());
  Scene scene = std::move(loaded).value();
  render::RenderSettings& rs = scene.render;
  if (!args.size.empty())
    if (Status s = apply_size(args.size, rs); !s.ok()) return report_error(s.error());
  if (args.fps != 0) rs.fps = args.fps;
  if (args.png) rs.png_frames = true;
  if (!args.camera.empty()) rs.camera = args.camera;
  if (!args.second_camera.empty()) rs.second_camera = args.second_camera == "none" ? "" : args.second_camera;
  if (Status s = render::validate(rs); !s.ok()) return report_error(s.error());

  // Stages.
  RunArtifacts run;
  if (Status s = stage_ik(scene, run); !s.ok()) return report_error(s.error());
  if (scene.has_dynamics)
    if (Status s = stage_simulate(scene, run); !s.ok()) return report_error(s.error());
  const std::filesystem::path target =
      args.output.empty() ? std::filesystem::path("out") / scene.name : std::filesystem::path(args.output);
  Result<StagedDir> dir = StagedDir::create(target);
  if (!dir.ok()) return report_error(dir.error());
  if (Status s = write_ik_outputs(scene, run, dir.value().path()); !s.ok()) return report_error(s.error());
  if (scene.has_dynamics)
    if (Status s = write_sim_outputs(scene, run, dir.value().path()); !s.ok()) return report_error(s.error());
  if (Status s = stage_render(scene, run, dir.value().path()); !s.ok()) return report_error(s.error());
  if (Status s = dir.value().commit(); !s.ok()) return report_error(s.error());

  // Summary on stderr, the folder on stdout (scripts read it).
  const RenderSummary& r = run.render;
  std::cerr << "softik render: " << r.frames << " frames " << r.width << "x" << r.height << " @ " << r.fps
            << " fps, " << r.msaa << "x MSAA in " << r.seconds << " s (" << r.renderer << ")\n";
  std::cout << dir.value().target().string() << "\n";
  return static_cast<int>(ik_exit_code(run));
}

}  // namespace

void add_render_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<RenderArgs>();
  auto* cmd = app.add_subcommand(
      "render", "Solve (and simulate), then render DIR/video.mp4, poster.png, plots/*.png, keyframes/*.png");
  cmd->add_option("SCENE", args->scene, "Scene file (.toml), or \"default\" / nothing for the built-in scene");
  cmd->add_option("-o,--output", args->output, "Output folder (default: out/<scene name>)");
  cmd->add_option("--size", args->size, "Frame size WIDTHxHEIGHT, even (default: the scene's [render], 1280x720)");
  cmd->add_option("--fps", args->fps, "Frames per second (default: the scene's, 30)");
  cmd->add_flag("--png", args->png, "Also write every frame as DIR/frames/frame_00000.png");
  cmd->add_option("--camera", args->camera, "Camera preset: auto|iso|top|front|side|plane");
  cmd->add_option("--second-camera", args->second_camera, "A second view side by side: none|iso|top|front|side|plane");
  cmd->callback([args, &exit_code] { exit_code = run_render(*args); });
}

}  // namespace softik::app
