// [checks] (pass/fail thresholds of a run, report/checks.hpp) and [published] (the paper's numbers,
// shown beside ours; never used for pass/fail). Every key is optional.
#include "app/scene_schema.hpp"

namespace softik::app {

const TableSchema<Scene>& checks_table() {
  static const TableSchema<Scene> table = [] {
    TableSchema<Scene> t("checks");
    t.optional_number(
        "max_ik_error_mm", [](auto& s) -> auto& { return s.checks.max_ik_error_mm; }, "mm",
        Range::non_negative(), "every point's IK error |p_d - FK(q)| is at most this");
    t.optional_number(
        "mean_ik_error_mm", [](auto& s) -> auto& { return s.checks.mean_ik_error_mm; }, "mm",
        Range::non_negative(), "the mean IK error over the path is at most this");
    t.optional_number(
        "min_converged_pct", [](auto& s) -> auto& { return s.checks.min_converged_pct; }, "%",
        Range::closed(0.0, 100.0),
        "at least this share of points converged (error <= `ik.tolerance_mm`)");
    t.optional_number(
        "max_tracking_error_pct", [](auto& s) -> auto& { return s.checks.max_tracking_error_pct; },
        "%", Range::non_negative(),
        "the closed-loop tip error |tip - target| never exceeds this share of the "
        "robot's maximum length (sum of `length_mm` + upper `extension_mm`, as `sim.json`)");
    t.optional_number(
        "max_tracking_error_mm", [](auto& s) -> auto& { return s.checks.max_tracking_error_mm; },
        "mm", Range::non_negative(), "the closed-loop tip error never exceeds this");
    t.optional_number(
        "max_steady_tracking_error_pct",
        [](auto& s) -> auto& { return s.checks.max_steady_tracking_error_pct; }, "%",
        Range::non_negative(),
        "the same over the second half of the run only (after the start transient; "
        "the paper's Fig. 6 bound of 2.5 % is of this kind)");
    t.optional_number(
        "max_steady_path_error_mm",
        [](auto& s) -> auto& { return s.checks.max_steady_path_error_mm; }, "mm",
        Range::non_negative(),
        "over the second half of the run, the tip is never farther than this from "
        "the desired path (the nearest point of the targets' polyline, wherever "
        "along the path: a lag does not count)");
    t.optional_number(
        "min_secondary_met_pct", [](auto& s) -> auto& { return s.checks.min_secondary_met_pct; },
        "%", Range::closed(0.0, 100.0), "at least this share of points meet the secondary task");
    t.optional_number(
        "max_saturation_pct", [](auto& s) -> auto& { return s.checks.max_saturation_pct; }, "%",
        Range::closed(0.0, 100.0),
        "at most this share of pressure samples sit at the regulator limit "
        "(|u| >= 99.9 % of 100 kPa)");
    t.optional_number(
        "max_ms_per_point", [](auto& s) -> auto& { return s.checks.max_ms_per_point; }, "ms",
        Range::positive(), "the mean IK solve time per point is at most this");
    t.optional_number(
        "max_rms_error_vs_measured",
        [](auto& s) -> auto& { return s.checks.max_rms_error_vs_measured; }, "1/m or deg",
        Range::non_negative(),
        "the RMS error of the simulation against `[compare]`'s measured record is at most "
        "this (its unit: 1/m for curvature, deg for bending angle)");
    // The path against the workspace: near-singular postures (issue 17).
    t.optional_number(
        "min_condition", [](auto& s) -> auto& { return s.checks.min_condition; }, "",
        Range::closed(0.0, 1.0),
        "every IK posture's inverse condition number sigma_min / sigma_max is at least "
        "this (0: singular, 1: isotropic), of the Jacobian in dimensionless variables: "
        "the extension as strain dL / L, the angles in rad (see \"The path against the "
        "workspace\" below); points below it are marked in the plots");
    t.optional_number(
        "min_clearance_mm", [](auto& s) -> auto& { return s.checks.min_clearance_mm; }, "mm",
        Range::closed(-1e6, 1e6),
        "the smallest gap between the body and the `[[obstacles]]` over the path is at "
        "least this (fails, not measured, without obstacles)");
    return t;
  }();
  return table;
}

const TableSchema<Scene>& published_table() {
  static const TableSchema<Scene> table = [] {
    TableSchema<Scene> t("published");
    t.string(
         "source", [](auto& s) -> auto& { return s.checks.published.source; },
         "where the numbers come from, e.g. `\"Keyvanara et al. 2023, Fig. 4\"`")
        .write_when(
            [](const Scene& s, const Scene&) { return !s.checks.published.source.empty(); });
    t.optional_number(
        "mean_ik_error_mm", [](auto& s) -> auto& { return s.checks.published.mean_ik_error_mm; },
        "mm", Range::non_negative(), "published mean IK error (Fig. 4: 8.41e-6, Fig. 5: 7.78e-5)");
    t.optional_number(
        "mean_ik_error_pct", [](auto& s) -> auto& { return s.checks.published.mean_ik_error_pct; },
        "%", Range::non_negative(),
        "the same as a share of the workspace (Fig. 5: 1.95e-5); ours is given as a "
        "share of the total rest length");
    t.optional_number(
        "ms_per_point", [](auto& s) -> auto& { return s.checks.published.ms_per_point; }, "ms",
        Range::non_negative(), "published IK time per point (Fig. 4: 2.67, MATLAB)");
    t.optional_number(
        "max_tracking_error_pct",
        [](auto& s) -> auto& { return s.checks.published.max_tracking_error_pct; }, "%",
        Range::non_negative(),
        "published closed-loop tracking error bound (Fig. 6: 2.5); compared with ours "
        "over the second half of the run");
    t.optional_number(
        "max_tracking_error_mm",
        [](auto& s) -> auto& { return s.checks.published.max_tracking_error_mm; }, "mm",
        Range::non_negative(), "the same in mm, the error at the same instant");
    t.optional_number(
        "max_path_error_mm", [](auto& s) -> auto& { return s.checks.published.max_path_error_mm; },
        "mm", Range::non_negative(),
        "published bound on the distance between the desired and the followed path "
        "(Experiment 1: 3, read off a top view of both paths); compared with our path "
        "error over the second half of the run");
    t.optional_number(
        "rms_error_vs_measured",
        [](auto& s) -> auto& { return s.checks.published.rms_error_vs_measured; }, "1/m or deg",
        Range::non_negative(),
        "the published model's RMS error against the same measured record (the model "
        "authors' validations: 0.37 1/m open loop, 0.33 deg free oscillation)");
    return t;
  }();
  return table;
}

}  // namespace softik::app
