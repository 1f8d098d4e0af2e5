#pragma once
// The pass/fail verdict of a scene's [checks] against a run's stage summaries (core::IkSummary,
// core::SimSummary, computed once by the pipeline), the paper's numbers beside ours, and the run
// summary (summary.json) that nightly reports read back. Pure functions of the run's data: no I/O.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/ik_summary.hpp"
#include "core/sim_summary.hpp"
#include "core/status.hpp"
#include "report/checks.hpp"

namespace softik::report {

// The simulation against a measured record ([compare], core/measured.hpp).
struct MeasuredMetrics {
  bool present = false;
  std::string quantity;    // "curvature" | "bending angle"
  std::string unit;        // "1/m" | "deg"
  int samples = 0;         // simulated rows compared
  double rms_error = 0.0;  // RMS of the error norm, unit
  double max_error = 0.0;
};

// The trajectory against the robot's sampled workspace (the pipeline's workspace stage).
struct WorkspaceMetrics {
  bool present = false;         // the workspace was sampled (targets checked)
  std::int64_t samples = 0;     // configurations sampled
  double cell_mm = 0.0;         // its grid's cell; a target is outside when farther than this
                                // from every sampled tip
  int targets = 0;              // path samples checked
  int outside = 0;              // of them outside the sampled workspace and not reached by the IK
  double max_outside_mm = 0.0;  // the farthest one's distance from reachable tips: an upper bound,
                                // the smaller of its distance to the sampled tips and its IK error
  int sampled_outside = 0;      // outside the sampled workspace, reached by the IK or not (the
                                // difference: the sampling's misses near the rim)
  std::string warning;          // the sampling's first warning (too few samples per cell), or empty
  bool dexterity = false;       // manipulability and condition along the IK track
  double min_manipulability = 0.0;     // over the IK points (raw J, as workspace.csv)
  double min_inverse_condition = 0.0;  // over the IK points (strain-scaled J)
  int near_singular = 0;               // IK points below [checks] min_condition (0 without it)
};

// The stage summaries of a run and its timings: what the verdict, summary.json and the page read.
struct RunMetrics {
  core::IkSummary ik;
  std::optional<core::SimSummary> sim;  // when the run simulated
  MeasuredMetrics measured;             // with [compare]
  WorkspaceMetrics workspace;           // the path against the sampled workspace
  std::vector<std::pair<std::string, double>> stage_seconds;  // ("ik", 0.12), ... in run order
  double total_seconds = 0.0;                                 // sum of stage_seconds
  double robot_length_mm = 0.0;  // summed rest length of the segments (what IK error % refer to)
};

// One check of a scene's [checks] table against the run.
struct CheckOutcome {
  std::string key;         // "max_ik_error_mm"
  std::string label;       // "max IK error"
  std::string comparison;  // "<=" or ">="
  double threshold = 0.0;
  std::optional<double> value;  // nullopt: the run did not measure it (fails)
  std::string unit;             // "mm", "%", "ms"
  bool passed = false;
};

struct CheckReport {
  bool passed = true;                  // every outcome passed and the simulation did not fail
  std::vector<CheckOutcome> outcomes;  // in the order of report::ChecksConfig's fields
  std::vector<std::string> notes;      // e.g. "simulation failed: ..."
};

// One of the scene's [published] numbers beside this run's value of the same quantity (nullopt:
// the run did not measure it). Tracking is compared over the second half of the run.
struct PublishedComparison {
  std::string quantity;  // "mean IK error", "max tracking error (2nd half)", ...
  double paper = 0.0;
  std::optional<double> ours;
  std::string unit;  // "mm", "%", "ms"
};
std::vector<PublishedComparison> compare_with_published(const PublishedConfig& published,
                                                        const RunMetrics& metrics);

// Compares metrics to thresholds. A failed simulation fails the run even without checks.
CheckReport evaluate_checks(const ChecksConfig& checks, const RunMetrics& metrics);

// What nightly needs of a finished run (written as summary.json beside index.html).
struct RunSummary {
  std::string scene;  // scene name
  std::string title;
  std::string source;    // scene file
  std::string date_utc;  // ISO 8601
  std::string version, revision;
  bool passed = false;
  RunMetrics metrics;
  CheckReport checks;
  PublishedConfig published;
  std::string poster;  // relative path of the poster image, or empty
};

// JSON text of a summary (stable key order) and its parser (InvalidInput on malformed text).
std::string run_summary_json(const RunSummary& summary);
Result<RunSummary> parse_run_summary(std::string_view json_text);

// Formats a number for tables: 3 significant digits, scientific below 1e-3 or above 1e6.
std::string format_number(double v);

}  // namespace softik::report
