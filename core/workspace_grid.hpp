#pragma once
// Occupancy grids of workspace samples and what is measured on them: boundary-corrected area and
// volume, boundary contours, and the point-in-reachable-set query. Units: mm.
//
// The volume of a cell set counted as "occupied when a sample falls in it" is biased: a cell on
// the boundary is counted whole although only part of it is reachable. The correction used here
// weighs each boundary cell (an occupied cell with an empty neighbour among its 8 in 2D, 26 in
// 3D) by its reachable fraction, estimated as its sample count over the mean count of the
// interior cells around it (the local sample density; low-discrepancy samples make the count a
// precise measure of the reachable part); a boundary cell with no interior cell within two cells
// counts one half (the mean reachable fraction of cells crossed by a smooth surface).
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace softik::core {

// A 2D grid of square cells: cell (i, j) covers [x0 + i h, x0 + (i+1) h) x [y0 + j h, ...).
// Used for the plane of planar robots (x, y) and for the (r, z) profile of 3D robots, whose
// workspace is symmetric about the base axis (phi is unbounded in the model): the region swept
// in the half plane r = hypot(x, y) >= 0 revolved about z is the workspace.
struct OccupancyGrid {
  double x0 = 0.0, y0 = 0.0, cell_mm = 1.0;
  int nx = 0, ny = 0;
  bool axis_at_x0 = false;  // (r, z) profile: the line x = x0 is the axis (mirror, not a boundary)
  std::vector<std::uint32_t> count;           // samples per cell
  std::vector<std::uint64_t> x_offset_sum;    // sum of (x - cell's x) / h * 2^32 over its samples
  std::vector<float> best_manipulability;     // the largest over the cell's samples (0: empty)
  std::vector<float> best_inverse_condition;  // the largest over the cell's samples (0: empty)

  static OccupancyGrid make(double x0, double y0, double cell_mm, int nx, int ny, bool axis_at_x0);
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * nx + i; }
  bool inside_grid(int i, int j) const { return i >= 0 && j >= 0 && i < nx && j < ny; }
  // Occupied (count > 0); outside the grid false, across the axis mirrored.
  bool occupied(int i, int j) const;
  // Cell of a point (may lie outside the grid).
  int cell_x(double x) const;
  int cell_y(double y) const;
  Eigen::Vector2d center(int i, int j) const {
    return {x0 + (i + 0.5) * cell_mm, y0 + (j + 0.5) * cell_mm};
  }
  // Records one sample (the caller keeps it inside the grid).
  void add(double x, double y, float manipulability, float inverse_condition);
  // Adds another grid of the same geometry (counts and sums add, the best values take the max).
  void merge(const OccupancyGrid& other);
  std::int64_t occupied_cells() const;
};

// What the boundary correction found on a grid.
struct CellMeasure {
  std::int64_t occupied = 0, boundary = 0, interior = 0;
  double raw = 0.0;        // occupied cells x cell area (mm^2), or their revolved volume (mm^3)
  double corrected = 0.0;  // boundary cells weighed by their reachable fraction
  double mean_interior_count = 0.0;  // samples per interior cell (the sampling density)
};

// Area (mm^2) of the grid's occupied region.
CellMeasure measure_area(const OccupancyGrid& grid);
// Volume (mm^3) of the (r, z) profile revolved about the axis (Pappus: 2 pi r dA, r the mean
// radius of the cell's samples).
CellMeasure measure_revolved_volume(const OccupancyGrid& profile);

// 3D voxel occupancy (sample counts saturating at 255) over a box, the cross-check of the
// revolved volume that assumes no symmetry.
struct VoxelGrid {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  double cell_mm = 1.0;
  int nx = 0, ny = 0, nz = 0;
  std::vector<std::uint8_t> count;
  static VoxelGrid make(const Eigen::Vector3d& lo, double cell_mm, int nx, int ny, int nz);
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * ny + j) * nx + i;
  }
  // Records one sample (counts saturate at 255). One grid per thread: two threads incrementing one
  // shared grid (atomically) moved its cache lines between the cores on every sample, and the
  // second thread made the sampler slower, not faster.
  void add(const Eigen::Vector3d& p);
  // Adds another grid of the same geometry (saturating).
  void merge(const VoxelGrid& other);
};
CellMeasure measure_volume(const VoxelGrid& voxels);

// The (r, z) profile mirrored into the full x-z plane through the axis (x = -r and x = +r):
// the slice y = 0 of the workspace.
OccupancyGrid mirrored_profile(const OccupancyGrid& profile);
// The horizontal slice at height z of the revolved profile, as an x-y grid with the profile's
// cell size over [-r_max, r_max]^2. Each cell's count is the profile's reachable fraction at the
// cell centre's radius and z (bilinear between profile cell centres), in thousandths: so
// reachable_fraction() and boundary_contours() of the slice read that fraction back. Its best
// values are the largest of the four profile cells interpolated.
OccupancyGrid horizontal_slice(const OccupancyGrid& profile, double z_mm);

// Reachable fraction of every cell (the boundary correction's weights: 1 interior, the estimate
// on the boundary, 0 empty), in the grid's index order.
std::vector<double> reachable_fraction(const OccupancyGrid& grid);

// Boundary of the reachable region as closed polylines, mm: marching squares on the cell centres
// at level 1/2 of the reachable fraction, linearly interpolated along the cell edges (so a
// boundary cell that is 70 % reachable moves the line past its centre).
std::vector<std::vector<Eigen::Vector2d>> boundary_contours(const OccupancyGrid& grid);

// Distance (mm) from a point of the grid's plane to the union of its occupied cells (squares);
// 0 inside an occupied cell. +infinity for an empty grid.
double distance_to_occupied(const OccupancyGrid& grid, const Eigen::Vector2d& p);

}  // namespace softik::core
