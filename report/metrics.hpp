#pragma once
// Numbers that summarise one run (IK, closed-loop tracking, pressures, timings), the pass/fail
// verdict of a scene's [checks] against them, and the run summary (summary.json) that nightly
// reports read back. Pure functions of the run's data: no I/O.
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/ik_solver.hpp"
#include "core/polyline_distance.hpp"
#include "core/simulation.hpp"
#include "core/status.hpp"
#include "core/trajectory.hpp"
#include "report/checks.hpp"

namespace softik::report {

struct IkMetrics {
  int points = 0;
  int converged = 0;
  double converged_pct = 0.0;       // 100 * converged / points (0 points: 0)
  double mean_error_mm = 0.0;       // mean over points of |p_d - FK(q)|
  double max_error_mm = 0.0;
  double rms_error_mm = 0.0;
  double mean_solve_ms = 0.0;       // mean solve time per point, ms
  double max_solve_ms = 0.0;
  double total_solve_s = 0.0;       // sum of per-point solve times, s
  double mean_iterations = 0.0;
  std::string solver;               // "sqp" | "dls" | "analytic"
  bool has_secondary = false;       // the scene asked for a secondary task
  int secondary_met = 0;
  double secondary_met_pct = 0.0;   // 100 * secondary_met / points
  double max_secondary_error_deg = 0.0;
};

struct TrackingMetrics {
  bool present = false;             // a simulation ran
  int steps = 0;
  double duration_s = 0.0;          // last - first logged time
  double rms_error_mm = 0.0;        // RMS over steps of |tip - target|
  double max_error_mm = 0.0;
  double final_error_mm = 0.0;
  double reference_mm = 0.0;        // what % refers to: the robot's maximum length (every segment
                                    // at its upper extension bound), mm, as sim.json
  double rms_error_pct = 0.0;       // 100 * rms_error_mm / reference_mm
  double max_error_pct = 0.0;
  double steady_max_error_mm = 0.0;   // max error over the second half of the run (after the
  double steady_max_error_pct = 0.0;  // start transient: the paper's runs start from rest)
  double steady_rms_error_mm = 0.0;
  // Path error: the distance from the tip to the nearest point of the desired path (the polyline
  // of the targets), wherever along the path it is, over the second half of the run. A lag along
  // the path does not count: this is the error a top view of both paths shows (the paper's
  // Experiment 1 figure), where the error above is the error at the same instant.
  double steady_max_path_error_mm = 0.0;
  double steady_rms_path_error_mm = 0.0;
  int warnings = 0;
  bool failed = false;              // the simulation ended early (NaN, divergence)
  std::string failure;
};

struct PressureMetrics {
  bool present = false;             // the log holds pressures (an under-actuated robot)
  int bellows = 0;                  // pressures per step
  double min_kpa = 0.0, max_kpa = 0.0;
  double limit_kpa = 100.0;         // |u| limit of the regulators, kPa
  double saturated_pct = 0.0;       // % of pressure samples with |u| >= 99.9 % of the limit
};

// The simulation against a measured record ([compare], core/measured.hpp).
struct MeasuredMetrics {
  bool present = false;
  std::string quantity;    // "curvature" | "bending angle"
  std::string unit;        // "1/m" | "deg"
  int samples = 0;         // simulated rows compared
  double rms_error = 0.0;  // RMS of the error norm, unit
  double max_error = 0.0;
};

struct RunMetrics {
  IkMetrics ik;
  TrackingMetrics tracking;
  PressureMetrics pressure;
  MeasuredMetrics measured;
  std::vector<std::pair<std::string, double>> stage_seconds;  // ("ik", 0.12), ...
  double total_seconds = 0.0;                                  // sum of stage_seconds
  double robot_length_mm = 0.0;  // summed rest length of the segments (what IK error % refer to)
};

// Summarises an IK track. `secondary` says whether the scene asked for a secondary task.
IkMetrics ik_metrics(const core::IkTrack& track, bool secondary);
// Summarises a closed-loop log; `reference_mm` (> 0) is the length tracking % refer to.
TrackingMetrics tracking_metrics(const core::SimLog& log, double reference_mm);
// Summarises a log's pressures (Pa in the log, kPa out) against `limit_kpa`.
PressureMetrics pressure_metrics(const core::SimLog& log, double limit_kpa = 100.0);

// One check of a scene's [checks] table against the run.
struct CheckOutcome {
  std::string key;          // "max_ik_error_mm"
  std::string label;        // "max IK error"
  std::string comparison;   // "<=" or ">="
  double threshold = 0.0;
  std::optional<double> value;  // nullopt: the run did not measure it (fails)
  std::string unit;         // "mm", "%", "ms"
  bool passed = false;
};

struct CheckReport {
  bool passed = true;                 // every outcome passed and the simulation did not fail
  std::vector<CheckOutcome> outcomes; // in the order of report::Checks' fields
  std::vector<std::string> notes;     // e.g. "simulation failed: ..."
};

// One of the scene's [published] numbers beside this run's value of the same quantity (nullopt:
// the run did not measure it). Tracking is compared over the second half of the run.
struct PublishedComparison {
  std::string quantity;  // "mean IK error", "max tracking error (2nd half)", ...
  double paper = 0.0;
  std::optional<double> ours;
  std::string unit;      // "mm", "%", "ms"
};
std::vector<PublishedComparison> compare_with_published(const Published& published, const RunMetrics& metrics);

// Compares metrics to thresholds. A failed simulation fails the run even without checks.
CheckReport evaluate_checks(const Checks& checks, const RunMetrics& metrics);

// What nightly needs of a finished run (written as summary.json beside index.html).
struct RunSummary {
  std::string scene;        // scene name
  std::string title;
  std::string source;       // scene file
  std::string date_utc;     // ISO 8601
  std::string version, revision;
  bool passed = false;
  RunMetrics metrics;
  CheckReport checks;
  Published published;
  std::string poster;       // relative path of the poster image, or empty
};

// JSON text of a summary (stable key order) and its parser (InvalidInput on malformed text).
std::string run_summary_json(const RunSummary& summary);
Result<RunSummary> parse_run_summary(std::string_view json_text);

// Formats a number for tables: 3 significant digits, scientific below 1e-3 or above 1e6.
std::string format_number(double v);

}  // namespace softik::report
