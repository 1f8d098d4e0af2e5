#pragma once
// Golden frames for `softik render` and `softik run`: `--golden DIR` compares the frames a run
// wrote against DIR (a visual-regression check), `--update-golden` writes them into DIR instead
// (never done implicitly), with DIR/provenance.json telling where they were made.
//
// Integration in a subcommand (2 lines, plus using the outcome):
//   GoldenOptions golden;  add_golden_options(*cmd, golden);          // when building the command
//   auto g = apply_golden(golden, staging / "frames", summary, staging / "golden-diff",
//                         target / "golden-diff");            // after the frames exist
// then print g.value().console, merge g.value().exit_code, and give g.value().html_fragment (and
// g.value().report) to the HTML report.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/exit_code.hpp"
#include "core/status.hpp"
#include "render/media/render_summary.hpp"
#include "report/diff_report.hpp"

namespace softik::app {

struct GoldenOptions {
  std::string dir;         // --golden DIR ("" = no golden check)
  bool update = false;     // --update-golden: write DIR from this run's frames
  double threshold = 0.1;  // --golden-threshold (YIQ, as `softik diff --threshold`)
  std::optional<std::int64_t> max_diff_pixels;  // --golden-max-diff-pixels (default 0)
  std::optional<double> max_diff_ratio;         // --golden-max-diff-ratio
  std::vector<report::DiffOptions::Rect>
      masks;  // the scene's [render] golden_mask (ignored regions)
  bool enabled() const { return !dir.empty(); }
};

// Adds --golden, --update-golden, --golden-threshold, --golden-max-diff-pixels and
// --golden-max-diff-ratio to `cmd`; --update-golden requires --golden.
void add_golden_options(CLI::App& cmd, GoldenOptions& options);

// Checks the options before any work is done: InvalidInput when a comparison's golden folder does
// not exist (apply_golden checks the same).
Status check_golden_options(const GoldenOptions& options);

struct GoldenOutcome {
  enum class Mode { Off, Compared, Updated } mode = Mode::Off;
  report::DiffReport report;          // when Compared
  ExitCode exit_code = ExitCode::Ok;  // NotConverged (1) when a frame is over the limits
  std::string console;              // lines for the terminal (verdict, failures, provenance, page)
  std::string html_fragment;        // report::visual_regression_html(...) for the run's report
  std::filesystem::path diff_page;  // <diff_dir>/index.html when Compared
};

// The provenance of a render: its renderer string, MSAA and frame size, plus this machine's CPU
// and softik version.
report::Provenance render_provenance(const media::RenderSummary& render);

// Off when options.dir is empty. Update: replaces options.dir (atomically, via StagedDir; it must
// be empty, new or softik-written) with the *.png files of frames_dir and a provenance.json from
// `render`. Compare: compares options.dir against frames_dir (matched by name; missing and extra
// frames fail), writes the diff page, diff.json and failing images' evidence into diff_dir
// (created; normally a subfolder of the run's staging folder, e.g. "golden-diff"), and fills the
// console text and the HTML fragment (its links are relative to diff_dir's parent: "golden-diff/").
// `shown_diff_dir` is where diff_dir will be after the staging folder is committed (used in the
// console text, diff_page, and for the compared frames' folder in the page, diff.json and the
// approve command: <shown_diff_dir>/../<frames_dir's name>; "" = diff_dir). The frames compared
// are those in frames_dir: the key frames (keyframes/, [render] key_frames of them) or, with
// --png, every frame (frames/). InvalidInput when the golden folder is missing or holds
// unreadable PNGs.
Result<GoldenOutcome> apply_golden(const GoldenOptions& options,
                                   const std::filesystem::path& frames_dir,
                                   const media::RenderSummary& render,
                                   const std::filesystem::path& diff_dir,
                                   const std::filesystem::path& shown_diff_dir = {});

}  // namespace softik::app
