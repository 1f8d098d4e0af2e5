#pragma once
// Writers of a simulation run's evidence: sim.csv (one row per control step) and sim.json
// (summary). Pure functions returning text; the pipeline writes the files (app/pipeline.cpp).
#include <string>
#include <vector>

#include "core/model.hpp"
#include "core/sim_summary.hpp"
#include "core/simulation.hpp"

namespace softik::report {

// sim.csv columns: t,x,y,z,x_d,y_d,z_d,error_mm, then q{j}, qd{j}, q_d{j} for j = 1..dof
// (3 per segment in 3D, 2 planar), then u{b} for b = 1..bellows (none when fully actuated).
std::vector<std::string> sim_csv_columns(int dof, int bellows);

// sim.csv text: the log's rows with the summary's per-step error. Units: s, mm (tip, target,
// error), SI for the state (strain, 1/m, and their rates), Pa for u. Numbers in the shortest
// round-trip form.
std::string sim_csv(const core::SimLog& log, const core::SimSummary& summary);

// sim.json: scene name/title, mode, rate, status ("ok" / "failed" + message), the summary
// (RMS/max error in mm and in % of the maximum length, settling time, saturation counts, energy
// drift, real-time factor), Newton statistics and the warnings.
std::string sim_json(const core::SimLog& log, const core::SimSummary& summary,
                     const core::SimulationConfig& cfg, const std::string& scene_name,
                     const std::string& scene_title);

}  // namespace softik::report
