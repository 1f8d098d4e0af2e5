// Occupancy grids: boundary-corrected measures, slices, marching-squares contours, distances.
// Sections: [2D grid] [measures] [voxels] [slices] [contours] [distance]
#include "core/workspace_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include "core/status.hpp"

namespace softik::core {

// [2D grid] -----------------------------------------------------------------------------------

OccupancyGrid OccupancyGrid::make(double x0, double y0, double cell_mm, int nx, int ny,
                                  bool axis_at_x0) {
  SOFTIK_CHECK(cell_mm > 0.0 && nx > 0 && ny > 0, "expected a positive cell size and counts, got "
                                                      << cell_mm << " mm, " << nx << " x " << ny);
  OccupancyGrid g;
  g.x0 = x0, g.y0 = y0, g.cell_mm = cell_mm, g.nx = nx, g.ny = ny, g.axis_at_x0 = axis_at_x0;
  const auto n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  g.count.assign(n, 0);
  g.x_offset_sum.assign(n, 0);
  g.best_manipulability.assign(n, 0.0f);
  g.best_inverse_condition.assign(n, 0.0f);
  return g;
}

bool OccupancyGrid::occupied(int i, int j) const {
  if (axis_at_x0 && i < 0) i = -1 - i;
  return inside_grid(i, j) && count[index(i, j)] > 0;
}

int OccupancyGrid::cell_x(double x) const {
  return static_cast<int>(std::floor((x - x0) / cell_mm));
}
int OccupancyGrid::cell_y(double y) const {
  return static_cast<int>(std::floor((y - y0) / cell_mm));
}

void OccupancyGrid::add(double x, double y, float manipulability, float inverse_condition) {
  const double inv = 1.0 / cell_mm;  // (the compiler hoists nothing across calls: one division)
  const double u = (x - x0) * inv, v = (y - y0) * inv;
  const int i = std::clamp(static_cast<int>(std::floor(u)), 0, nx - 1);
  const int j = std::clamp(static_cast<int>(std::floor(v)), 0, ny - 1);
  const std::size_t k = index(i, j);
  ++count[k];
  const double frac = std::clamp(u - i, 0.0, 1.0);
  x_offset_sum[k] += static_cast<std::uint64_t>(std::min(frac * 0x1p32, 0x1p32 - 1.0));
  best_manipulability[k] = std::max(best_manipulability[k], manipulability);
  best_inverse_condition[k] = std::max(best_inverse_condition[k], inverse_condition);
}

void OccupancyGrid::merge(const OccupancyGrid& o) {
  SOFTIK_CHECK(o.nx == nx && o.ny == ny, "expected grids of one geometry");
  for (std::size_t k = 0; k < count.size(); ++k) {
    count[k] += o.count[k];
    x_offset_sum[k] += o.x_offset_sum[k];
    best_manipulability[k] = std::max(best_manipulability[k], o.best_manipulability[k]);
    best_inverse_condition[k] = std::max(best_inverse_condition[k], o.best_inverse_condition[k]);
  }
}

std::int64_t OccupancyGrid::occupied_cells() const {
  return std::count_if(count.begin(), count.end(), [](std::uint32_t c) { return c > 0; });
}

// [measures] ----------------------------------------------------------------------------------

namespace {

constexpr int kDensityReach = 2;  // interior cells within this many cells estimate the density

// Weight of every occupied cell of a 2D grid (1 interior, reachable fraction on the boundary).
std::vector<double> cell_weights_2d(const OccupancyGrid& g, CellMeasure& m) {
  std::vector<std::uint8_t> interior(g.count.size(), 0);
  double interior_sum = 0.0;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      if (!g.occupied(i, j)) continue;
      ++m.occupied;
      bool all = true;
      for (int dj = -1; dj <= 1 && all; ++dj)
        for (int di = -1; di <= 1 && all; ++di) all = g.occupied(i + di, j + dj);
      if (all) {
        interior[g.index(i, j)] = 1;
        ++m.interior;
        interior_sum += g.count[g.index(i, j)];
      }
    }
  m.boundary = m.occupied - m.interior;
  m.mean_interior_count = m.interior > 0 ? interior_sum / static_cast<double>(m.interior) : 0.0;
  std::vector<double> w(g.count.size(), 0.0);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t k = g.index(i, j);
      if (g.count[k] == 0) continue;
      if (interior[k]) {
        w[k] = 1.0;
        continue;
      }
      double sum = 0.0;
      int n = 0;
      for (int dj = -kDensityReach; dj <= kDensityReach; ++dj)
        for (int di = -kDensityReach; di <= kDensityReach; ++di) {
          int ii = i + di;
          const int jj = j + dj;
          if (g.axis_at_x0 && ii < 0) ii = -1 - ii;
          if (!g.inside_grid(ii, jj) || !interior[g.index(ii, jj)]) continue;
          sum += g.count[g.index(ii, jj)];
          ++n;
        }
      w[k] = n > 0 ? std::min(1.0, g.count[k] / (sum / n)) : 0.5;
    }
  return w;
}

}  // namespace

std::vector<double> reachable_fraction(const OccupancyGrid& g) {
  CellMeasure m;
  return cell_weights_2d(g, m);
}

CellMeasure measure_area(const OccupancyGrid& g) {
  CellMeasure m;
  const std::vector<double> w = cell_weights_2d(g, m);
  const double a = g.cell_mm * g.cell_mm;
  for (std::size_t k = 0; k < w.size(); ++k) m.corrected += w[k] * a;
  m.raw = static_cast<double>(m.occupied) * a;
  return m;
}

CellMeasure measure_revolved_volume(const OccupancyGrid& g) {
  CellMeasure m;
  const std::vector<double> w = cell_weights_2d(g, m);
  const double a = g.cell_mm * g.cell_mm;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const std::size_t k = g.index(i, j);
      if (g.count[k] == 0) continue;
      const double mean_offset = static_cast<double>(g.x_offset_sum[k]) / g.count[k] * 0x1p-32;
      const double r_mean = g.x0 + (i + mean_offset) * g.cell_mm;
      const double r_center = g.x0 + (i + 0.5) * g.cell_mm;
      m.corrected += 2.0 * std::numbers::pi * r_mean * w[k] * a;
      m.raw += 2.0 * std::numbers::pi * r_center * a;
    }
  return m;
}

// [voxels] ------------------------------------------------------------------------------------

VoxelGrid VoxelGrid::make(const Eigen::Vector3d& lo, double cell_mm, int nx, int ny, int nz) {
  SOFTIK_CHECK(cell_mm > 0.0 && nx > 0 && ny > 0 && nz > 0, "expected a positive voxel grid");
  VoxelGrid v;
  v.lo = lo, v.cell_mm = cell_mm, v.nx = nx, v.ny = ny, v.nz = nz;
  v.count.assign(static_cast<std::size_t>(nx) * ny * nz, 0);
  return v;
}

void VoxelGrid::add(const Eigen::Vector3d& p) {
  const Eigen::Vector3d c = (p - lo) / cell_mm;
  const int i = std::clamp(static_cast<int>(std::floor(c.x())), 0, nx - 1);
  const int j = std::clamp(static_cast<int>(std::floor(c.y())), 0, ny - 1);
  const int k = std::clamp(static_cast<int>(std::floor(c.z())), 0, nz - 1);
  std::uint8_t& cell = count[index(i, j, k)];
  cell = static_cast<std::uint8_t>(cell + (cell < 255));
}

void VoxelGrid::merge(const VoxelGrid& other) {
  SOFTIK_CHECK(other.nx == nx && other.ny == ny && other.nz == nz && other.cell_mm == cell_mm &&
                   other.lo == lo,
               "expected voxel grids of the same geometry");
  for (std::size_t n = 0; n < count.size(); ++n)
    count[n] = static_cast<std::uint8_t>(std::min(255, count[n] + other.count[n]));
}

CellMeasure measure_volume(const VoxelGrid& v) {
  CellMeasure m;
  const auto occ = [&](int i, int j, int k) {
    return i >= 0 && j >= 0 && k >= 0 && i < v.nx && j < v.ny && k < v.nz &&
           v.count[v.index(i, j, k)] > 0;
  };
  std::vector<std::uint8_t> interior(v.count.size(), 0);
  double interior_sum = 0.0;
  for (int k = 0; k < v.nz; ++k)
    for (int j = 0; j < v.ny; ++j)
      for (int i = 0; i < v.nx; ++i) {
        if (!occ(i, j, k)) continue;
        ++m.occupied;
        bool all = true;
        for (int dk = -1; dk <= 1 && all; ++dk)
          for (int dj = -1; dj <= 1 && all; ++dj)
            for (int di = -1; di <= 1 && all; ++di) all = occ(i + di, j + dj, k + dk);
        if (all) {
          interior[v.index(i, j, k)] = 1;
          ++m.interior;
          interior_sum += v.count[v.index(i, j, k)];
        }
      }
  m.boundary = m.occupied - m.interior;
  m.mean_interior_count = m.interior > 0 ? interior_sum / static_cast<double>(m.interior) : 0.0;
  const double h3 = v.cell_mm * v.cell_mm * v.cell_mm;
  m.raw = static_cast<double>(m.occupied) * h3;
  double weighted = static_cast<double>(m.interior);
  const int r = kDensityReach;
  for (int k = 0; k < v.nz; ++k)
    for (int j = 0; j < v.ny; ++j)
      for (int i = 0; i < v.nx; ++i) {
        const std::size_t c = v.index(i, j, k);
        if (v.count[c] == 0 || interior[c]) continue;
        double sum = 0.0;
        int n = 0;
        for (int dk = -r; dk <= r; ++dk)
          for (int dj = -r; dj <= r; ++dj)
            for (int di = -r; di <= r; ++di) {
              const int ii = i + di, jj = j + dj, kk = k + dk;
              if (ii < 0 || jj < 0 || kk < 0 || ii >= v.nx || jj >= v.ny || kk >= v.nz) continue;
              const std::size_t cc = v.index(ii, jj, kk);
              if (!interior[cc]) continue;
              sum += v.count[cc];
              ++n;
            }
        weighted += n > 0 ? std::min(1.0, v.count[c] / (sum / n)) : 0.5;
      }
  m.corrected = weighted * h3;
  return m;
}

// [slices] ------------------------------------------------------------------------------------

OccupancyGrid mirrored_profile(const OccupancyGrid& p) {
  OccupancyGrid g =
      OccupancyGrid::make(p.x0 - p.nx * p.cell_mm, p.y0, p.cell_mm, 2 * p.nx, p.ny, false);
  for (int j = 0; j < p.ny; ++j)
    for (int i = 0; i < p.nx; ++i) {
      const std::size_t src = p.index(i, j);
      for (const int dst_i : {p.nx + i, p.nx - 1 - i}) {
        const std::size_t dst = g.index(dst_i, j);
        g.count[dst] = p.count[src];
        g.best_manipulability[dst] = p.best_manipulability[src];
        g.best_inverse_condition[dst] = p.best_inverse_condition[src];
      }
    }
  return g;
}

OccupancyGrid horizontal_slice(const OccupancyGrid& p, double z_mm) {
  const double r_max = p.x0 + p.nx * p.cell_mm;
  const int n = 2 * static_cast<int>(std::ceil(r_max / p.cell_mm));
  OccupancyGrid g =
      OccupancyGrid::make(-0.5 * n * p.cell_mm, -0.5 * n * p.cell_mm, p.cell_mm, n, n, false);
  // The profile's reachable fraction, bilinear between cell centres (mirrored across the axis)
  const std::vector<double> f = reachable_fraction(p);
  const auto at = [&](int i, int j) {
    if (p.axis_at_x0 && i < 0) i = -1 - i;
    return p.inside_grid(i, j) ? f[p.index(i, j)] : 0.0;
  };
  const double v = (z_mm - p.y0) / p.cell_mm - 0.5;
  const int j = static_cast<int>(std::floor(v));
  const double tv = v - j;
  for (int b = 0; b < n; ++b)
    for (int a = 0; a < n; ++a) {
      const double r = g.center(a, b).norm();
      const double u = (r - p.x0) / p.cell_mm - 0.5;
      const int i = static_cast<int>(std::floor(u));
      const double tu = u - i;
      const double frac = (1 - tv) * ((1 - tu) * at(i, j) + tu * at(i + 1, j)) +
                          tv * ((1 - tu) * at(i, j + 1) + tu * at(i + 1, j + 1));
      if (!(frac > 0.0)) continue;
      const std::size_t dst = g.index(a, b);
      g.count[dst] = static_cast<std::uint32_t>(std::lround(std::min(frac, 1.0) * 1000.0));
      if (g.count[dst] == 0) continue;
      // The best values among the four profile cells interpolated
      for (int dj = 0; dj <= 1; ++dj)
        for (int di = 0; di <= 1; ++di) {
          int ii = i + di;
          if (p.axis_at_x0 && ii < 0) ii = -1 - ii;
          if (!p.inside_grid(ii, j + dj)) continue;
          const std::size_t src = p.index(ii, j + dj);
          g.best_manipulability[dst] =
              std::max(g.best_manipulability[dst], p.best_manipulability[src]);
          g.best_inverse_condition[dst] =
              std::max(g.best_inverse_condition[dst], p.best_inverse_condition[src]);
        }
    }
  return g;
}

// [contours] ----------------------------------------------------------------------------------

std::vector<std::vector<Eigen::Vector2d>> boundary_contours(const OccupancyGrid& g) {
  // Corners are cell centres carrying the reachable fraction (outside the grid 0); the contour is
  // its level 1/2, linearly interpolated along the edges. Edge points are keyed in doubled
  // coordinates: the edge between centres (i, j) and (i+1, j) is (2i+1, 2j), between (i, j) and
  // (i, j+1) is (2i, 2j+1).
  const std::vector<double> fraction = reachable_fraction(g);
  const auto value = [&](int i, int j) {
    return g.inside_grid(i, j) ? fraction[g.index(i, j)] : 0.0;
  };
  const auto occ = [&](int i, int j) { return value(i, j) >= 0.5; };
  using Key = std::pair<int, int>;
  std::map<Key, std::vector<Key>> links;
  const auto link = [&](Key a, Key b) {
    links[a].push_back(b);
    links[b].push_back(a);
  };
  for (int j = -1; j < g.ny; ++j)
    for (int i = -1; i < g.nx; ++i) {
      const bool c00 = occ(i, j), c10 = occ(i + 1, j), c11 = occ(i + 1, j + 1), c01 = occ(i, j + 1);
      const int code = c00 | (c10 << 1) | (c11 << 2) | (c01 << 3);
      if (code == 0 || code == 15) continue;
      const Key bottom{2 * i + 1, 2 * j}, right{2 * i + 2, 2 * j + 1}, top{2 * i + 1, 2 * j + 2},
          left{2 * i, 2 * j + 1};
      switch (code) {
        case 1:
        case 14:
          link(left, bottom);
          break;
        case 2:
        case 13:
          link(bottom, right);
          break;
        case 3:
        case 12:
          link(left, right);
          break;
        case 4:
        case 11:
          link(right, top);
          break;
        case 6:
        case 9:
          link(bottom, top);
          break;
        case 7:
        case 8:
          link(left, top);
          break;
        case 5:  // diagonal occupied corners kept apart (8-connected empty space)
          link(left, bottom);
          link(right, top);
          break;
        case 10:
          link(bottom, right);
          link(left, top);
          break;
        default:
          break;
      }
    }
  // The level-1/2 crossing on an edge, between its two centres
  const auto point = [&](Key k) {
    const int i0 = k.first >> 1, j0 = k.second >> 1;  // floor division of the doubled coordinates
    const int i1 = i0 + (k.first & 1), j1 = j0 + (k.second & 1);
    const double va = value(i0, j0), vb = value(i1, j1);
    const double t = std::clamp((va - 0.5) / (va - vb), 0.0, 1.0);
    const Eigen::Vector2d a = g.center(i0, j0), b = g.center(i1, j1);
    return Eigen::Vector2d(a + t * (b - a));
  };
  std::vector<std::vector<Eigen::Vector2d>> out;
  std::map<Key, bool> used;
  for (const auto& [start, _] : links) {
    if (used[start]) continue;
    std::vector<Eigen::Vector2d> line{point(start)};
    used[start] = true;
    Key prev = start, cur = start;
    for (;;) {
      const std::vector<Key>& next = links[cur];
      Key step = next.front();
      if (step == prev || used[step]) {
        bool found = false;
        for (const Key& k : next)
          if (!used[k]) step = k, found = true;
        if (!found) break;
      }
      used[step] = true;
      line.push_back(point(step));
      prev = cur;
      cur = step;
    }
    line.push_back(line.front());  // closed
    out.push_back(std::move(line));
  }
  return out;
}

// [distance] ----------------------------------------------------------------------------------

double distance_to_occupied(const OccupancyGrid& g, const Eigen::Vector2d& p) {
  const int ci = g.cell_x(p.x()), cj = g.cell_y(p.y());
  if (g.inside_grid(ci, cj) && g.count[g.index(ci, cj)] > 0) return 0.0;
  const auto dist_to_cell = [&](int i, int j) {
    const double xl = g.x0 + i * g.cell_mm, yl = g.y0 + j * g.cell_mm;
    const double dx = std::max({xl - p.x(), 0.0, p.x() - (xl + g.cell_mm)});
    const double dy = std::max({yl - p.y(), 0.0, p.y() - (yl + g.cell_mm)});
    return std::hypot(dx, dy);
  };
  double best = std::numeric_limits<double>::infinity();
  const int max_ring =
      std::max({std::abs(ci), std::abs(ci - g.nx), std::abs(cj), std::abs(cj - g.ny)}) + 1;
  for (int ring = 1; ring <= max_ring; ++ring) {
    // Cells of ring k lie at least (k - 1) h away
    if (best <= (ring - 1) * g.cell_mm) break;
    const int j0 = std::max(cj - ring, 0), j1 = std::min(cj + ring, g.ny - 1);
    for (int j = j0; j <= j1; ++j) {
      const auto visit = [&](int i) {
        if (g.inside_grid(i, j) && g.count[g.index(i, j)] > 0)
          best = std::min(best, dist_to_cell(i, j));
      };
      if (j == cj - ring || j == cj + ring) {
        for (int i = std::max(ci - ring, 0); i <= std::min(ci + ring, g.nx - 1); ++i) visit(i);
      } else {
        visit(ci - ring);
        visit(ci + ring);
      }
    }
  }
  return best;
}

}  // namespace softik::core
