// [workspace] table: how `softik workspace` samples the robot (scenes/README.md "## [workspace]").
// Every key is declared once, in kWorkspaceKeys: the loader, the resolved-scene writer and the
// documentation read that list (the schema port of issue 16 maps it one to one).
#include <cmath>
#include <cstdint>
#include <sstream>

#include "app/scene_sections.hpp"
#include "core/workspace.hpp"

namespace softik::app {
namespace {

// One key of [workspace]: an integer or a number field of core::WorkspaceOptions.
struct WorkspaceKey {
  const char* name;
  std::int64_t core::WorkspaceOptions::*integer = nullptr;  // integer keys
  double core::WorkspaceOptions::*number = nullptr;         // number keys
  double min, max;                                          // closed range
  const char* doc;
};

constexpr double kMaxSamples = 100'000'000;
constexpr std::int64_t kMaxRegionCells = std::int64_t{1} << 23;  // ~20 bytes each, per thread

const WorkspaceKey kWorkspaceKeys[] = {
    {"samples", &core::WorkspaceOptions::samples, nullptr, 1000, kMaxSamples,
     "configurations sampled (a scrambled Halton sequence inside the bounds; phi over a full turn)"},
    {"voxel_mm", nullptr, &core::WorkspaceOptions::voxel_mm, 0.01, 1000.0,
     "cell size (mm) of the occupancy grids: the (r, z) profile or the plane, and the voxels"},
    {"slices_mm", nullptr, &core::WorkspaceOptions::slices_mm, 0.0, 1e6,
     "spacing (mm) of the horizontal slices of 3D robots; 0 picks a round step giving at most 6"},
    {"rows", &core::WorkspaceOptions::rows, nullptr, 0, 10'000'000,
     "workspace.csv rows and point-cloud points: the first samples of the sequence (at most samples)"},
};

}  // namespace

void load_workspace_section(TomlSection& root, Scene& scene) {
  TomlSection t = root.section("workspace");
  core::WorkspaceOptions& o = scene.workspace;
  for (const WorkspaceKey& k : kWorkspaceKeys) {
    if (k.integer)
      o.*k.integer = t.integer(k.name, o.*k.integer, static_cast<long long>(k.min), static_cast<long long>(k.max));
    else
      o.*k.number = t.number(k.name, o.*k.number, Range::closed(k.min, k.max));
  }
  // The grid must fit: its extent is the robot's reach, its cells voxel_mm
  const std::int64_t cells = core::workspace_region_cells(scene.robot, o.voxel_mm);
  if (cells > kMaxRegionCells) {
    std::ostringstream what, expected;
    what << "is " << o.voxel_mm << " mm: a grid of " << cells << " cells over this robot's reach";
    double min_cell = o.voxel_mm * std::sqrt(static_cast<double>(cells) / kMaxRegionCells);
    min_cell = std::ceil(min_cell * 100.0) / 100.0;
    expected << "voxel_mm >= " << min_cell << " (at most " << kMaxRegionCells << " cells)";
    t.fail("voxel_mm", what.str(), expected.str());
  }
}

void write_workspace_section(const Scene& scene, toml::table& root) {
  const core::WorkspaceOptions& o = scene.workspace;
  toml::table t;
  for (const WorkspaceKey& k : kWorkspaceKeys) {
    if (k.integer)
      t.insert(k.name, static_cast<std::int64_t>(o.*k.integer));
    else
      t.insert(k.name, o.*k.number);
  }
  root.insert("workspace", std::move(t));
}

}  // namespace softik::app
