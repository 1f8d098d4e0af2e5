// softik diff EXPECTED ACTUAL [--mask x,y,w,h]... [--junit FILE] [--approve]: perceptual image
// comparison of two PNGs or two folders of PNGs, with an HTML page, diff.json and diff PNGs as
// evidence (report/diff_report.hpp); --approve then copies the failing actual images over the
// expected ones (never done implicitly).
#include <memory>
#include <regex>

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
  std::vector<std::string> masks;  // "x,y,w,h"
  std::string junit;
  bool approve = false;
  bool quiet = false;
};

// "x,y,w,h" with w, h > 0 (pixels).
Result<report::DiffOptions::Rect> parse_mask(const std::string& text) {
  static const std::regex re(
      R"(^\s*(-?\d{1,6})\s*,\s*(-?\d{1,6})\s*,\s*(\d{1,6})\s*,\s*(\d{1,6})\s*$)");
  std::smatch m;
  if (!std::regex_match(text, m, re) || std::stoi(m[3]) == 0 || std::stoi(m[4]) == 0)
    return invalid_input("--mask \"" + text +
                         "\": expected x,y,w,h in pixels with w, h > 0, e.g. 0,0,200,24");
  return report::DiffOptions::Rect{std::stoi(m[1]), std::stoi(m[2]), std::stoi(m[3]),
                                   std::stoi(m[4])};
}

// Compares, writes the evidence folder atomically, prints the verdict; returns the exit code.
int run_diff(const DiffArgs& args_in) {
  DiffArgs args = args_in;
  for (const std::string& m : args.masks) {
    auto rect = parse_mask(m);
    if (!rect.ok()) return report_error(rect.error());
    args.options.masks.push_back(rect.value());
  }
  Result<StagedDir> staged = StagedDir::create(args.out_dir, {args.expected, args.actual});
  if (!staged.ok()) return report_error(staged.error());
  const report::DiffLimits limits{args.max_diff_pixels, args.max_diff_ratio};

  // Compare (diff PNGs and copies go straight into the staging folder).
  Result<report::DiffReport> r = report::compare_images(args.expected, args.actual, args.options,
                                                        limits, staged.value().path());
  if (!r.ok()) return report_error(r.error());
  if (Status s = report::write_diff_report(r.value(), staged.value().path()); !s.ok())
    return report_error(s.error());
  if (Status s = staged.value().commit(); !s.ok()) return report_error(s.error());
  if (!args.junit.empty())
    if (Status s = write_file_atomic(args.junit, report::diff_report_junit(r.value())); !s.ok())
      return report_error(s.error());

  // --approve: the failing actual images become the expected ones
  if (args.approve && !r.value().passed()) {
    auto copied = report::approve_failing(r.value());
    if (!copied.ok()) return report_error(copied.error());
    std::cerr << report::diff_report_text(r.value()) << "approved " << copied.value().size()
              << " images into " << args.expected << ":";
    for (const auto& n : copied.value()) std::cerr << " " << n;
    std::cerr << "\n";
    for (const auto& e : r.value().images)
      if (e.verdict == report::Verdict::Missing)
        std::cerr << "not approved: " << e.name << " is missing from " << args.actual
                  << " (delete it from " << args.expected << " by hand if that is intended)\n";
    std::cerr << "diff page (before approval): "
              << (staged.value().target() / "index.html").string() << "\n";
    return 0;
  }

  // Verdict on the console; the page is named so a CI log leads to it.
  const std::string text = report::diff_report_text(r.value());
  const std::string page = (staged.value().target() / "index.html").string();
  if (r.value().passed()) {
    if (!args.quiet) std::cout << text << "report: " << page << "\n";
    return static_cast<int>(ExitCode::Ok);
  }
  std::cerr << text << "diff page: " << page << "\n"
            << "to accept the failing images: " << r.value().approve_command << "\n";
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
  cmd->add_option("--mask", args->masks,
                  "x,y,w,h: ignore this rectangle (pixels, repeatable), e.g. the time text")
      ->allow_extra_args(false);
  cmd->add_option("--junit", args->junit, "also write a JUnit XML file (one testcase per image)");
  cmd->add_flag(
      "--approve", args->approve,
      "copy the failing actual images over the expected ones (only those; exit 0 once done)");
  cmd->add_flag("-q,--quiet", args->quiet, "print nothing when everything passes");
  cmd->callback([args, &exit_code] { exit_code = run_diff(*args); });
}

}  // namespace softik::app
