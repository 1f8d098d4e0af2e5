#pragma once
// The reachable workspace of a robot, sampled: where the tip can go and how well (dexterity).
// Options -> compute_workspace -> Workspace (one summary, computed once), then queries on it.
// Units: mm, rad; the robot's base frame (planar robots: the X-Y plane).
//
// Sampling: samples points of a scrambled Halton sequence in the configuration box (per
// segment dL and theta within their bounds, phi over [-pi, pi)), each through the IK's forward
// kinematics (drift compensation as the model says) and its position Jacobian
// (core/workspace_kernel.hpp). Blocks of the index range run on a thread pool; every result is
// independent of the thread count (integer sums, maxima, values stored by sample index).
//
// Measures: 3D robots are symmetric about the base axis (phi is unbounded: turning every phi by
// the same angle turns the whole robot about z, in both chaining conventions), so their
// workspace is the (r, z) profile, r = hypot(x, y), revolved about z: the volume is the
// boundary-corrected profile revolved (Pappus), the x-z slice is the profile mirrored, and the
// horizontal slices are circles of the profile. A 3D voxel occupancy at the same cell size, which
// assumes no symmetry, is the cross-check (core/workspace_grid.hpp describes the correction).
// Planar robots: the boundary-corrected area of the X-Y occupancy.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "core/workspace_grid.hpp"
#include "core/workspace_kernel.hpp"

namespace softik::core {

struct WorkspaceOptions {
  std::int64_t samples = 1'000'000;  // configurations sampled
  double voxel_mm = 1.0;             // cell size of the grids (profile, plane, voxels)
  double slices_mm = 0.0;            // spacing of the horizontal slices (3D); 0: automatic
  std::int64_t rows = 100'000;       // samples kept for workspace.csv and the point cloud: the
                                     // first `rows` of the sequence (themselves low-discrepancy)
  int threads = 0;                   // worker threads; 0: std::thread::hardware_concurrency()
  // Voxel cross-check only when its grid has at most this many cells (1 byte each).
  std::int64_t max_voxels = std::int64_t{1} << 27;
};

// Distribution of a per-sample value: min, max and mean over all samples, the percentiles over the
// first 10^7 (themselves low-discrepancy; float precision, 1e-7 relative).
struct Distribution {
  double min = 0.0, p05 = 0.0, median = 0.0, p95 = 0.0, max = 0.0, mean = 0.0;
};

// One kept sample (a workspace.csv row).
struct WorkspaceRow {
  Configuration q;  // (dL, theta, phi) per segment, mm and rad
  TipSample sample;
};

struct Workspace {
  RobotModel robot;
  WorkspaceOptions options;  // as used (threads resolved)
  std::int64_t samples = 0;
  int threads = 0;
  double sampling_s = 0.0;          // wall time of the sampling pass
  double analysis_s = 0.0;          // wall time of the measures
  double samples_per_second = 0.0;  // samples / sampling_s
  Eigen::Vector3d box_lo = Eigen::Vector3d::Zero(),
                  box_hi = Eigen::Vector3d::Zero();  // of the tips
  double reach_bound_mm = 0.0;                       // a priori bound on |tip| (the grids' extent)

  // 3D: the (r, z) profile (x = r from 0, y = z); planar: the X-Y plane.
  OccupancyGrid region;
  CellMeasure region_measure;                // 3D: revolved volume (mm^3); planar: area (mm^2)
  double volume_mm3 = 0.0;                   // 3D: the corrected revolved volume
  double area_mm2 = 0.0;                     // planar: the corrected area; 3D: the profile's area
  std::optional<CellMeasure> voxel_measure;  // 3D cross-check (nullopt: grid over max_voxels)
  std::vector<double> slice_heights_mm;      // 3D horizontal slices

  Distribution manipulability, inverse_condition;
  std::vector<WorkspaceRow> rows;  // the first options.rows samples
  // Sampling density: samples per interior cell of `region`; under 4 the boundary correction and
  // the set itself are unreliable (holes), and `warnings` says so.
  std::vector<std::string> warnings;

  bool planar() const { return robot.planar(); }
};

// Validates options (samples >= 1, voxel_mm > 0, slices_mm >= 0, rows >= 0, threads >= 0);
// throws std::logic_error otherwise (callers validate input first).
Workspace compute_workspace(const RobotModel& model, const WorkspaceOptions& options);

// Cells of the 2D grid compute_workspace counts in for this robot and cell size (the loader
// bounds it: each cell costs about 20 bytes per thread); saturates at INT64_MAX for a reach too
// large to count (and for NaN).
std::int64_t workspace_region_cells(const RobotModel& model, double voxel_mm);

// Heights of the horizontal slices: multiples of `spacing_mm` inside (z_lo, z_hi); spacing 0
// picks a round step (1, 2 or 5 x 10^k mm) that gives at most 6. At most 24 slices.
std::vector<double> slice_heights(double z_lo, double z_hi, double spacing_mm);

// Whether a target is in the sampled reachable set. Inside when it lies within `tolerance_mm` of
// an occupied cell (3D: of the (r, z) profile at r = hypot(x, y)). The sampled set misses at most
// about one cell at the boundary when the sampling is dense, so the default tolerance is one cell
// (voxel_mm): a target farther than that from every sampled tip is outside for certain to within
// the sampling's resolution.
struct Reach {
  bool inside = true;
  double distance_mm = 0.0;  // to the occupied cells (0 inside a cell)
};
Reach reach_of(const Workspace& ws, const Eigen::Vector3d& target_mm,
               std::optional<double> tolerance_mm = {});
std::vector<Reach> reach_of(const Workspace& ws, const std::vector<Eigen::Vector3d>& targets_mm,
                            std::optional<double> tolerance_mm = {});

// Dexterity along postures (e.g. an IK track's solutions), by the same kernel as the sampler.
//   Raw:    J in q's units (mm per mm for dL, mm per rad for theta and phi), as the sampler's
//           workspace.csv; its inverse condition mixes units (one 3D segment: at most ~0.035).
//   Strain: each segment's dL column times its rest length L (the variable is the strain dL / L),
//           so every column is mm per unit of a dimensionless variable (strain, rad) and the
//           inverse condition compares like with like (one 3D segment: about theta / 2 when
//           slightly bent, 0 straight). The rank, and so every singular posture, is unchanged.
enum class DexterityScale { Raw, Strain };
std::vector<Dexterity> dexterity_along(const RobotModel& model,
                                       const std::vector<Configuration>& postures,
                                       DexterityScale scale = DexterityScale::Raw);

}  // namespace softik::core
