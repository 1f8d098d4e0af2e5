#include "app/render_options.hpp"

#include <iostream>
#include <regex>

#include "report/metrics.hpp"

namespace softik::app {
namespace fs = std::filesystem;

void add_render_overrides(CLI::App& cmd, RenderOverrides& o) {
  cmd.add_option("--size", o.size, "Frame size WIDTHxHEIGHT, even (default: the scene's [render], 1280x720)");
  cmd.add_option("--fps", o.fps, "Frames per second, 1..240 (default: the scene's, 30)");
  cmd.add_flag("--png", o.png, "Also write every frame as DIR/frames/frame_00000.png");
  cmd.add_option("--camera", o.camera, "Camera preset: auto|iso|top|front|side|plane");
  cmd.add_option("--second-camera", o.second_camera, "A second view side by side: none|iso|top|front|side|plane");
  cmd.add_option("--dpi", o.dpi,
                 "plots/*.png resolution, 96..384 dots per inch for the plots' size in points at 96 dpi "
                 "(sets [render] plot_scale = DPI / 96; default: the scene's, 96)");
}

Status apply_render_overrides(const RenderOverrides& o, render::RenderSettings& s) {
  if (!o.size.empty()) {
    static const std::regex re(R"(^\s*(\d{1,6})\s*[xX]\s*(\d{1,6})\s*$)");
    std::smatch m;
    if (!std::regex_match(o.size, m, re))
      return invalid_input("--size \"" + o.size + "\": expected WIDTHxHEIGHT, e.g. 1280x720");
    s.width = std::stoi(m[1]);
    s.height = std::stoi(m[2]);
  }
  if (o.fps) {
    if (*o.fps < 1 || *o.fps > 240)
      return invalid_input("--fps " + std::to_string(*o.fps) + ": expected 1..240 frames per second");
    s.fps = *o.fps;
  }
  if (o.dpi) {
    if (!(*o.dpi >= 96 && *o.dpi <= 384))
      return invalid_input("--dpi " + report::format_number(*o.dpi) + ": expected 96..384 dots per inch");
    s.plot_scale = *o.dpi / 96.0;
  }
  if (o.png) s.png_frames = true;
  if (!o.camera.empty()) s.camera = o.camera;
  if (!o.second_camera.empty()) s.second_camera = o.second_camera == "none" ? "" : o.second_camera;
  return render::validate(s);
}

fs::path golden_frames_dir(const render::RenderSettings& s, const fs::path& work) {
  return work / (s.png_frames ? "frames" : "keyframes");
}

Result<int> run_golden(const GoldenOptions& g, const render::RenderSettings& s, RunArtifacts& run,
                       const fs::path& work, const fs::path& target) {
  if (!g.enabled()) return 0;
  GoldenOptions with_masks = g;
  for (const auto& m : s.golden_mask) with_masks.masks.push_back({m[0], m[1], m[2], m[3]});
  Result<GoldenOutcome> r =
      apply_golden(with_masks, golden_frames_dir(s, work), run.render, work / "golden-diff", target / "golden-diff");
  if (!r.ok()) return r.error();
  const GoldenOutcome& o = r.value();
  std::cerr << o.console;
  if (o.mode == GoldenOutcome::Mode::Compared) {
    run.golden.compared = true;
    run.golden.passed = o.report.passed();
    run.golden.images = static_cast<int>(o.report.images.size());
    run.golden.failing = run.golden.images - o.report.count(report::Verdict::Pass);
    run.golden.html = o.html_fragment;
  }
  return static_cast<int>(o.exit_code);
}

}  // namespace softik::app
