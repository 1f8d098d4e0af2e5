#pragma once
// The key tables of scenes/README.md, generated from the scene schema (app/scene_schema.hpp).
// The README holds blocks
//   <!-- schema: ID -->
//   | key | type | unit | default | range / values | meaning |
//   ...
//   <!-- /schema -->
// where ID is a table's path ("top" for the top level, "robot.segments", "ik.secondary", ...) or,
// for the path's kinds, "trajectory.flower", "trajectory.circle", "trajectory.line",
// "trajectory.expression", "trajectory.waypoints" ("trajectory" lists the keys every kind has).
// Text between blocks is the README's own. tests/app/scene_readme_test.cpp fails when the file
// is not what regenerate_scene_readme() makes of it, and tells how to update it.
#include <string>
#include <string_view>
#include <vector>

#include "core/status.hpp"

namespace softik::app {

// Every block id the schema documents, in README order (each must appear in the README once).
std::vector<std::string> scene_doc_ids();

// The markdown table of one block. InvalidInput for an unknown id.
Result<std::string> scene_doc_table(const std::string& id);

// The README with every block's table regenerated. InvalidInput for an unknown id or an
// unterminated block.
Result<std::string> regenerate_scene_readme(std::string_view readme);

}  // namespace softik::app
