// softik diff EXPECTED ACTUAL: perceptual image comparison of two PNGs or two folders of PNGs,
// with an HTML page, diff.json and diff PNGs as evidence (report/diff_report.hpp).
#include <memory>

#include "app/cli_validators.hpp"
#include "app/commands.hpp"
#include "app/output_dir.hpp"
#include "report/diff_report.hpp"

namespace softik::app {
namespace {

struct DiffArgs {
  std::string expected, actual;
  std::string out_dir = "out/diff";
  report::DiffOptions options;
  std::optional<std::int64_t> max_diff_pixels;
  std::optional<double> max_diff_ratio;
  bool quiet = false;
};

// Compares, writes the evidence folder atomically, prints the verdict; returns the exit code.
int run_diff(const DiffArgs& args) {
  Result<StagedDir> staged = StagedDir::create(args.out_dir, {args.expected, args.actual});
  if (!staged.ok()) return report_error(staged.error());
  const report::DiffLimits limits{args.max_diff_pixels, args.max_diff_ratio};

  // Compare (diff PNGs and copies go straight into the staging folder).
  Result<report::DiffReport> r =
      report::compare_images(args.expected, args.actual, args.options, limits, staged.value().path());
  if (!r.ok()) return report_error(r.error());
  if (Status s = report::write_diff_report(r.value(), staged.value().path()); !s.ok())
    return report_error(s.error());
  if (Status s = staged.value().commit(); !s.ok()) return report_error(s.error());

  // Verdict on the console; the page is named so a CI log leads to it.
  const std::string text = report::diff_report_text(r.value());
  const std::string page = (staged.value().target() / "index.html").string();
  if (r.value().passed()) {
    if (!args.quiet) std::cout << text << "report: " << page << "\n";
    return static_cast<int>(ExitCode::Ok);
  }
  std::cerr << text << "diff page: " << page << "\n";
  return 1;
}

}  // namespace

void add_diff_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<DiffArgs>();
  auto* cmd = app.add_subcommand(
      "diff",
      "Compare PNG images (two files or two folders matched by name) with a perceptual YIQ "
      "distance and anti-aliasing detection (as pixelmatch). Exit 0 within limits, 1 over the "
      "limits or missing/extra/size-mismatched images, 2 invalid input.");
  cmd->add_option("EXPECTED", args->expected, "expected PNG file or folder of PNGs")->required();
  cmd->add_option("ACTUAL", args->actual, "actual PNG file or folder of PNGs")->required();
  cmd->add_option("-o,--out,--output", args->out_dir,
                  "folder for index.html, diff.json, <name>.diff.png and copies of failing PNGs "
                  "(replaced atomically)")
      ->capture_default_str();
  cmd->add_option("--threshold", args->options.threshold,
                  "per-pixel matching threshold 0..1 (smaller = more sensitive)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  auto* pixels = cmd->add_option("--max-diff-pixels", args->max_diff_pixels,
                                 "an image passes with at most N differing pixels (default 0)")
                     ->check(non_negative_count("a pixel count"));
  auto* ratio = cmd->add_option("--max-diff-ratio", args->max_diff_ratio,
                                "an image passes with a differing-pixel ratio of at most R (0..1)")
                    ->check(CLI::Range(0.0, 1.0));
  pixels->excludes(ratio);
  cmd->add_flag("--include-aa,--no-antialias", args->options.include_aa,
                "count anti-aliased pixels as differences (no anti-aliasing detection)");
  cmd->add_flag("-q,--quiet", args->quiet, "print nothing when everything passes");
  cmd->callback([args, &exit_code] { exit_code = run_diff(*args); });
}

}  // namespace softik::app
