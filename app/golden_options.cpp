#include "app/golden_options.hpp"

#include <algorithm>
#include <sstream>
#include <vector>

#include "app/cli_validators.hpp"
#include "app/output_dir.hpp"

namespace softik::app {
namespace fs = std::filesystem;

void add_golden_options(CLI::App& cmd, GoldenOptions& o) {
  auto* golden =
      cmd.add_option("--golden", o.dir,
                     "compare the rendered key frames (every frame with --png) against this "
                     "golden folder (the report gains a visual-regression section; exit 1 on "
                     "a regression)");
  cmd.add_flag("--update-golden", o.update,
               "write the rendered frames and provenance.json into the --golden folder instead "
               "of comparing (replaces it)")
      ->needs(golden);
  cmd.add_option("--golden-threshold", o.threshold, "per-pixel YIQ threshold 0..1 for --golden")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  auto* pixels = cmd.add_option("--golden-max-diff-pixels", o.max_diff_pixels,
                                "a golden frame passes with at most N differing pixels (default 0)")
                     ->check(non_negative_count("a pixel count"));
  auto* ratio = cmd.add_option("--golden-max-diff-ratio", o.max_diff_ratio,
                               "a golden frame passes with a differing-pixel ratio of at most R")
                    ->check(CLI::Range(0.0, 1.0));
  pixels->excludes(ratio);
}

report::Provenance render_provenance(const media::RenderSummary& render) {
  return report::machine_provenance(render.renderer, render.msaa, render.width, render.height);
}

namespace {

// Replaces the golden folder with the frames' PNGs and a provenance file.
Result<GoldenOutcome> update_golden(const GoldenOptions& o, const fs::path& frames_dir,
                                    const media::RenderSummary& render) {
  std::error_code ec;
  if (!fs::is_directory(frames_dir, ec))
    return runtime_error("golden update: no frames folder " + frames_dir.string() +
                         " (the render wrote no PNG frames)");
  std::vector<fs::path> pngs;
  for (const auto& e : fs::directory_iterator(frames_dir, ec))
    if (e.is_regular_file() && e.path().extension() == ".png") pngs.push_back(e.path());
  if (ec) return runtime_error(frames_dir.string() + ": cannot list: " + ec.message());
  if (pngs.empty())
    return runtime_error("golden update: " + frames_dir.string() + " holds no PNG frames");
  std::sort(pngs.begin(), pngs.end());

  Result<StagedDir> staged = StagedDir::create(o.dir);
  if (!staged.ok()) return staged.error();
  for (const fs::path& p : pngs) {
    fs::copy_file(p, staged.value().path() / p.filename(), fs::copy_options::overwrite_existing,
                  ec);
    if (ec) return runtime_error("golden update: cannot copy " + p.string() + ": " + ec.message());
  }
  if (Status s = report::write_provenance(staged.value().path(), render_provenance(render));
      !s.ok())
    return s.error();
  if (Status s = staged.value().commit(); !s.ok()) return s.error();

  GoldenOutcome g;
  g.mode = GoldenOutcome::Mode::Updated;
  g.console =
      "golden frames updated: " + std::to_string(pngs.size()) + " frames into " + o.dir + "\n";
  return g;
}

}  // namespace

Status check_golden_options(const GoldenOptions& o) {
  if (!o.enabled() || o.update) return Status::success();
  std::error_code ec;
  if (!fs::is_directory(o.dir, ec))
    return invalid_input("--golden " + o.dir + ": no such folder (create it with --update-golden)");
  return Status::success();
}

Result<GoldenOutcome> apply_golden(const GoldenOptions& o, const fs::path& frames_dir,
                                   const media::RenderSummary& render, const fs::path& diff_dir,
                                   const fs::path& shown_diff_dir) {
  if (!o.enabled()) return GoldenOutcome{};
  if (o.update) return update_golden(o, frames_dir, render);

  // Compare golden (expected) with this run's frames (actual).
  if (Status s = check_golden_options(o); !s.ok()) return s.error();
  std::error_code ec;
  fs::create_directories(diff_dir, ec);
  if (ec) return runtime_error(diff_dir.string() + ": cannot create: " + ec.message());
  report::DiffOptions options;
  options.threshold = o.threshold;
  options.masks = o.masks;
  Result<report::DiffReport> r = report::compare_images(
      o.dir, frames_dir, options, {o.max_diff_pixels, o.max_diff_ratio}, diff_dir);
  if (!r.ok()) return r.error();
  report::DiffReport report = std::move(r).value();
  if (!report.actual_provenance) report.actual_provenance = render_provenance(render);
  // The page, diff.json and the approve command name the frames where they will be, not the
  // staging folder they are in now
  if (!shown_diff_dir.empty()) {
    report.actual_path = (shown_diff_dir.parent_path() / frames_dir.filename()).string();
    report.approve_command = report::approve_command(report);
  }
  if (Status s = report::write_diff_report(report, diff_dir); !s.ok()) return s.error();

  // Verdict, console lines and the report fragment.
  GoldenOutcome g;
  g.mode = GoldenOutcome::Mode::Compared;
  g.diff_page = (shown_diff_dir.empty() ? diff_dir : shown_diff_dir) / "index.html";
  g.exit_code = report.passed() ? ExitCode::Ok : ExitCode::NotConverged;
  std::ostringstream console;
  console << "golden frames " << o.dir << ":\n" << report::diff_report_text(report);
  if (!report.passed()) console << "golden diff page: " << g.diff_page.string() << "\n";
  g.console = console.str();
  g.html_fragment = report::visual_regression_html(report, diff_dir.filename().string() + "/",
                                                   frames_dir.filename().string() + "/");
  g.report = std::move(report);
  return g;
}

}  // namespace softik::app
