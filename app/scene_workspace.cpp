// [workspace]: how `softik workspace` samples the robot (core/workspace.hpp).
#include <cmath>
#include <cstdint>
#include <sstream>

#include "app/scene_schema.hpp"
#include "core/workspace.hpp"

namespace softik::app {
namespace {

constexpr std::int64_t kMaxRegionCells = std::int64_t{1} << 23;  // ~20 bytes each, per thread

// The grid must fit: its extent is the robot's reach, its cells voxel_mm.
void check_grid(TomlSection& t, Scene& scene, const Scene&) {
  const core::WorkspaceOptions& o = scene.workspace;
  const std::int64_t cells = core::workspace_region_cells(scene.robot, o.voxel_mm);
  if (cells <= kMaxRegionCells) return;
  std::ostringstream what, expected;
  what << "is " << o.voxel_mm << " mm: a grid of " << cells << " cells over this robot's reach";
  double min_cell = o.voxel_mm * std::sqrt(static_cast<double>(cells) / kMaxRegionCells);
  min_cell = std::ceil(min_cell * 100.0) / 100.0;
  expected << "voxel_mm >= " << min_cell << " (at most " << kMaxRegionCells << " cells)";
  t.fail("voxel_mm", what.str(), expected.str());
}

}  // namespace

const TableSchema<Scene>& workspace_table() {
  static const TableSchema<Scene> table = [] {
    TableSchema<Scene> t("workspace");
    t.integer(
        "samples", [](auto& s) -> auto& { return s.workspace.samples; }, 1000, 100'000'000,
        "configurations sampled, the points of a scrambled Halton sequence (low-discrepancy) "
        "inside the bounds (per segment `extension_mm` and `bending_deg`; phi over a full turn)");
    t.number(
        "voxel_mm", [](auto& s) -> auto& { return s.workspace.voxel_mm; }, "mm",
        Range::closed(0.01, 1000.0),
        "cell size of the occupancy grids (the (r, z) profile of 3D robots or the X-Y plane of "
        "planar ones, and the 3D voxels of the cross-check); the grid over the robot's reach "
        "may have at most 2^23 cells");
    t.number(
        "slices_mm", [](auto& s) -> auto& { return s.workspace.slices_mm; }, "mm",
        Range::closed(0.0, 1e6),
        "spacing of the horizontal slices of 3D robots (heights at its multiples, at most 24); 0 "
        "picks a round step (1, 2 or 5 x 10^k mm) giving at most 6");
    t.integer(
        "rows", [](auto& s) -> auto& { return s.workspace.rows; }, 0, 10'000'000,
        "rows of `workspace.csv` and points of the point cloud: the first samples of the "
        "sequence (at most `samples`)");
    // After every key (with or without the table): the grid must fit this robot's reach.
    t.step(check_grid);
    return t;
  }();
  return table;
}

}  // namespace softik::app
