#pragma once
// Comparing two PNG files or two folders of PNGs (matched by file name), and the evidence of it:
// DIR/<name>.diff.png for each failing image, DIR/expected/ and DIR/actual/ copies of the compared
// failing PNGs (so the page is self-contained), DIR/index.html (assets/templates/diff.mustache:
// the summary with a failing-only filter, each failing image side by side or as overlay, blink
// or slider, a magnified crop of each differing region, the --approve command) and DIR/diff.json
// (every figure); DIR/junit.xml on request. Used by `softik diff` and by the golden-frame checks
// of `softik render` / `softik run`.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "report/golden.hpp"
#include "report/image_diff.hpp"

namespace softik::report {

// Pass/fail limits per image. With neither set, an image passes only with 0 differing pixels.
struct DiffLimits {
  std::optional<std::int64_t> max_diff_pixels;  // pass when diff_pixels <= this
  std::optional<double> max_diff_ratio;         // pass when diff_pixels / pixels <= this (0..1)
};

enum class Verdict { Pass, Fail, SizeMismatch, Missing, Extra };
// "pass", "fail", "size-mismatch", "missing", "extra".
const char* verdict_name(Verdict v);

struct ImageEntry {
  std::string name;  // file name matched, e.g. "frame_00010.png"
  Verdict verdict = Verdict::Pass;
  ImageDiffStats stats;  // valid for Pass and Fail
  int expected_width = 0, expected_height = 0;
  int actual_width = 0, actual_height = 0;
  std::string message;  // why it failed, one line ("" when it passed)
  // Files in the output folder, relative to it ("" when not written).
  std::string expected_copy, actual_copy, diff_png;
  std::vector<DiffRegion> regions;  // differing regions (failing images), largest first
};

struct DiffReport {
  // The compared paths as they are after the run (callers replace a staging folder's path with
  // the folder it became: the page and diff.json name only paths that exist).
  std::string expected_path, actual_path;
  bool folders = false;  // two folders (else two files)
  DiffOptions options;
  DiffLimits limits;
  std::vector<ImageEntry> images;  // sorted by name; missing and extra ones included
  // provenance.json of the expected / actual folder (or of the folders holding the files).
  std::optional<Provenance> expected_provenance, actual_provenance;
  double seconds = 0.0;  // wall time of the comparison
  // The exact command that accepts the failing actual images as the new expected ones (shown on
  // the page when something failed; approve_command() makes it).
  std::string approve_command;

  int count(Verdict v) const;
  bool passed() const;  // every image within the limits, nothing missing or extra
};

// Whether stats are within the limits.
bool within_limits(const ImageDiffStats& stats, const DiffLimits& limits);

// Compares EXPECTED with ACTUAL: two PNG files, or two folders whose *.png files (top level only;
// other files such as provenance.json are ignored) are matched by name. When `out_dir` is not
// empty, writes the failing images' <stem>.diff.png and expected/ and actual/ copies into it
// (normally a StagedDir's staging path; the folder must exist). InvalidInput when a path is
// missing, a file and a folder are mixed, or a PNG cannot be read or decoded (names the file);
// Runtime when writing fails. Differences are data (verdicts), not errors.
Result<DiffReport> compare_images(const std::filesystem::path& expected,
                                  const std::filesystem::path& actual, const DiffOptions& options,
                                  const DiffLimits& limits, const std::filesystem::path& out_dir);

// `softik diff 'EXPECTED' 'ACTUAL' --approve` with the options that make the same images fail
// (threshold, limit, --include-aa, every --mask), absolute paths, shell-quoted.
std::string approve_command(const DiffReport& report);

// What --approve does: copies each failing actual image (fail, size mismatch, extra) over the
// expected one (via a temporary file and rename), never touching passing images; missing ones
// are listed, not deleted. Returns the names copied. Runtime error naming the file on failure.
Result<std::vector<std::string>> approve_failing(const DiffReport& report);

// diff.json: options, limits, masks, totals, provenance and every per-image figure (PSNR null =
// infinite), the regions and the approve command.
std::string diff_report_json(const DiffReport& report);

// junit.xml: one <testcase> per image (classname "softik.diff"), a <failure> for every image that
// does not pass (type = its verdict).
std::string diff_report_junit(const DiffReport& report);

// index.html: a complete, self-contained page (inline CSS and a few lines of vanilla JS, no
// network), from assets/templates/diff.mustache; every string from the inputs is escaped.
std::string diff_report_html(const DiffReport& report);

// An HTML fragment (a <section>, assets/templates/visual_regression.mustache) for a run's report:
// the verdict, a link to the full diff page and one strip of every compared frame (failing ones
// as their diff picture, marked), linking into the diff page. `link_prefix` is the path from that
// page to the diff folder ("golden-diff/"), `frames_prefix` to the compared frames ("keyframes/").
std::string visual_regression_html(const DiffReport& report, const std::string& link_prefix,
                                   const std::string& frames_prefix = "");

// Writes index.html and diff.json into `dir`.
Status write_diff_report(const DiffReport& report, const std::filesystem::path& dir);

// Console text: one line per failing image, a totals line, and when something failed and both
// sides have a provenance, the fields that differ.
std::string diff_report_text(const DiffReport& report);

}  // namespace softik::report
