#pragma once
// What a scene's [checks] table says: pass/fail thresholds of a run, and what its [published]
// table says: the paper's numbers for the same case, shown beside ours in the report (never used
// for pass/fail). evaluate_checks() (report/metrics.hpp) compares a run's metrics to the
// thresholds.
#include <optional>
#include <string>

namespace softik::report {

// The paper's published numbers for a scene ([published] table). All optional.
struct PublishedConfig {
  std::string source;                            // e.g. "Keyvanara et al. 2023, Fig. 4"
  std::optional<double> mean_ik_error_mm;        // mean |p_d - FK(q)| over the path, mm
  std::optional<double> mean_ik_error_pct;       // the same as % of the workspace (paper's wording)
  std::optional<double> ms_per_point;            // IK time per point, ms
  std::optional<double> max_tracking_error_pct;  // closed-loop tracking error bound, %
  std::optional<double> max_tracking_error_mm;   // tracking error bound, mm (the experiments)
  std::optional<double> max_path_error_mm;       // bound on the distance between the paths, mm
  std::optional<double> rms_error_vs_measured;   // the model's RMS error against the measured
                                                 // record ([compare]), in its unit (1/m or deg)
  bool any() const {
    return mean_ik_error_mm || mean_ik_error_pct || ms_per_point || max_tracking_error_pct ||
           max_tracking_error_mm || max_path_error_mm || rms_error_vs_measured;
  }
};

// Pass/fail thresholds. An absent threshold is not checked. A threshold on a quantity the run did
// not measure (e.g. tracking without [dynamics]) fails with "not measured".
struct ChecksConfig {
  std::optional<double> max_ik_error_mm;         // every point's IK error <= this, mm
  std::optional<double> min_converged_pct;       // converged points >= this, % of points
  std::optional<double> max_tracking_error_pct;  // max closed-loop tip error <= this, % (of the
                                                 // robot's maximum length)
  std::optional<double> max_steady_tracking_error_pct;  // the same over the second half of the run
                                                        // (after the start transient), %
  std::optional<double> mean_ik_error_mm;               // mean IK error <= this, mm
  std::optional<double> max_tracking_error_mm;          // max closed-loop tip error <= this, mm
  std::optional<double> max_steady_path_error_mm;   // max distance from the tip to the desired path
                                                    // over the second half of the run <= this, mm
  std::optional<double> min_secondary_met_pct;      // points meeting the secondary task >= this, %
  std::optional<double> max_saturation_pct;         // pressure samples at the limit <= this, %
  std::optional<double> max_ms_per_point;           // mean IK time per point <= this, ms
  std::optional<double> max_rms_error_vs_measured;  // RMS error against [compare]'s record <= this
                                                    // (1/m for curvature, deg for bending angle)
  std::optional<double> min_condition;              // the smallest inverse condition of the
                                                    // strain-scaled Jacobian along the IK track
                                                    // >= this (in [0, 1]; 0: singular)
  std::optional<double> min_clearance_mm;  // smallest gap body-obstacles over the path >= this, mm
  PublishedConfig published;               // [published], report only
};

}  // namespace softik::report
