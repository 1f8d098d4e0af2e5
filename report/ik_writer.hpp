#pragma once
// Writers of an IK run's evidence: ik.csv (one row per trajectory point) and ik.json (summary).
// Pure functions returning text; the pipeline writes the files (app/pipeline.cpp).
#include <string>
#include <vector>

#include "core/ik_solver.hpp"
#include "core/ik_summary.hpp"
#include "core/model.hpp"

namespace softik::report {

// What the JSON names beside the numbers.
struct IkRunInfo {
  std::string scene_name;
  std::string scene_title;
  std::string secondary = "none";  // "none" | "tip_angle" | "tip_direction"
};

// ik.csv column names for a robot with `segments` segments: the 15 leading columns
// index,t,x_d,y_d,z_d,x,y,z,error_mm,converged,iterations,solve_us,restarts,clearance_mm,reason
// (restarts: the global fallback's extra starts; clearance_mm: the smallest gap between the body
// and the obstacles, empty without [[obstacles]]; reason: converged | outside_workspace | blocked
// | iteration_limit), then per segment k = 1..N
// s{k}_dL,s{k}_theta,s{k}_phi,s{k}_length,s{k}_chord_length, then secondary_met,secondary_error.
// With static_pressures > 0 (the track has IkPoint::static_pressure_pa, min_pressure) they end
// with u1_static_kpa .. u{m}_static_kpa, the bellow pressures that hold the posture at rest.
std::vector<std::string> ik_csv_columns(int segments, int static_pressures = 0);

// ik.csv text: header line, then one line per point. Units s, mm, rad, us; s{k}_length is the
// compensated arc length (core::arc_length_mm), s{k}_chord_length the link chord sum; planar
// robots write z = 0 and phi = 0. Numbers in the shortest form that round-trips (std::to_chars).
std::string ik_csv(const core::RobotModel& model, const core::IkTrack& track);

// ik.json text (pretty-printed) of the track's summary: points, converged, mean/max error (mm),
// mean/median solve time (us), solver, secondary task and met count, the global fallback (mode,
// points that needed it, total restarts), the unconverged points by reason, the smallest
// clearance (mm, null without obstacles) and the required one, scene name/title, versions
// (softik, git revision, Eigen, NLopt).
std::string ik_json(const core::RobotModel& model, const core::IkSummary& summary,
                    const IkRunInfo& info);

}  // namespace softik::report
