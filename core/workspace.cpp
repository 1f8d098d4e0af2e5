// The workspace sampler: blocks of the low-discrepancy sequence on a thread pool, then the
// measures (core/workspace.hpp).
// Sections: [helpers] [sampling] [measures] [queries]
#include "core/workspace.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <thread>

#include "core/kinematics.hpp"
#include "core/status.hpp"

namespace softik::core {
namespace {

// [helpers] -----------------------------------------------------------------------------------

constexpr std::int64_t kBlock = 16384;  // samples per work item
constexpr int kMaxSlices = 24;
constexpr std::int64_t kStatSamples = 10'000'000;  // values kept for the percentiles (4 bytes each)

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// An upper bound on |tip| (mm): the summed longest arcs (a chord is never longer than its arc).
double reach_bound(const RobotModel& m) {
  double r = 0.0;
  for (const SegmentSpec& s : m.segments) {
    const double bend = std::max(std::abs(s.bending_min_rad), std::abs(s.bending_max_rad));
    r += (s.length_mm + s.extension_max_mm) *
         (m.compensate_drift ? 1.0 : drift_factor(bend, m.links));
  }
  return r;
}

// Percentiles of the values kept (the first kStatSamples samples); min, max and mean over all.
struct Extremes {
  double min = std::numeric_limits<double>::infinity(),
         max = -std::numeric_limits<double>::infinity();
  void add(double v) { min = std::min(min, v), max = std::max(max, v); }
  void merge(const Extremes& o) { min = std::min(min, o.min), max = std::max(max, o.max); }
};

Distribution distribution(const std::vector<float>& kept, const Extremes& all, double mean) {
  Distribution d;
  if (kept.empty()) return d;
  std::vector<float> s = kept;
  const auto at = [&](double f) {
    const auto k = static_cast<std::size_t>(std::llround(f * static_cast<double>(s.size() - 1)));
    std::nth_element(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(k), s.end());
    return static_cast<double>(s[k]);
  };
  d.median = at(0.5);
  d.p05 = at(0.05);
  d.p95 = at(0.95);
  d.min = all.min, d.max = all.max, d.mean = mean;
  return d;
}

// The grid the samples are counted in: the (r, z) profile (3D) or the X-Y plane (planar).
OccupancyGrid make_region(const RobotModel& m, double reach, double h) {
  const int n = static_cast<int>(std::ceil(2.0 * reach / h)) + 2;
  if (m.planar()) return OccupancyGrid::make(-0.5 * n * h, -0.5 * n * h, h, n, n, false);
  return OccupancyGrid::make(0.0, -0.5 * n * h, h, n / 2 + 1, n, true);
}

struct Partial {
  OccupancyGrid region;
  std::optional<VoxelGrid> voxels;  // 3D only, within max_voxels
  Extremes manip, cond;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
};

}  // namespace

std::int64_t workspace_region_cells(const RobotModel& model, double voxel_mm) {
  const double n = std::ceil(2.0 * reach_bound(model) / voxel_mm) + 2;
  const double cells = model.planar() ? n * n : (n / 2 + 1) * n;
  // Saturated, not cast: a huge reach (an extension bound of 1e63 mm) or a NaN would overflow.
  constexpr auto kMax = std::numeric_limits<std::int64_t>::max();
  return cells < 9.0e18 ? static_cast<std::int64_t>(cells) : kMax;
}

std::vector<double> slice_heights(double z_lo, double z_hi, double spacing_mm) {
  std::vector<double> z;
  if (!(z_hi > z_lo)) return z;
  double step = spacing_mm;
  const auto count_for = [&](double s) {
    return std::floor(z_hi / s) - std::ceil(z_lo / s) + 1;  // multiples in [z_lo, z_hi]
  };
  if (!(step > 0.0)) {
    step = std::pow(10.0, std::floor(std::log10((z_hi - z_lo) / 6.0)));
    for (int k = 0; k < 12 && count_for(step) > 6; ++k) step *= (k % 3 == 1 ? 2.5 : 2.0);
  }
  for (double k = std::ceil(z_lo / step); k * step <= z_hi && z.size() < kMaxSlices; k += 1.0) {
    const double h = k * step;
    if (h > z_lo && h < z_hi) z.push_back(h);
  }
  return z;
}

// [sampling] ----------------------------------------------------------------------------------

Workspace compute_workspace(const RobotModel& model, const WorkspaceOptions& options) {
  SOFTIK_CHECK(options.samples >= 1, "expected samples >= 1, got " << options.samples);
  SOFTIK_CHECK(options.voxel_mm > 0.0, "expected voxel_mm > 0, got " << options.voxel_mm);
  SOFTIK_CHECK(options.slices_mm >= 0.0, "expected slices_mm >= 0, got " << options.slices_mm);
  SOFTIK_CHECK(options.rows >= 0, "expected rows >= 0, got " << options.rows);
  SOFTIK_CHECK(options.threads >= 0, "expected threads >= 0, got " << options.threads);
  Workspace ws;
  ws.robot = model;
  ws.options = options;
  ws.samples = options.samples;
  ws.threads = options.threads > 0
                   ? options.threads
                   : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  ws.options.threads = ws.threads;
  ws.reach_bound_mm = reach_bound(model);
  const double h = options.voxel_mm;
  const double reach = ws.reach_bound_mm + h;

  const WorkspaceKernel kernel(model);
  const LowDiscrepancySequence sequence(kernel.space().dimension());
  const OccupancyGrid empty_region = make_region(model, reach, h);
  // The voxel cross-check's grid side (0: none; max_voxels bounds each thread's grid).
  int voxel_n = 0;
  if (!model.planar()) {
    const int n = static_cast<int>(std::ceil(2.0 * reach / h));
    if (static_cast<double>(n) * n * n <= static_cast<double>(options.max_voxels)) voxel_n = n;
  }
  const auto total = static_cast<std::size_t>(options.samples);
  const auto kept = static_cast<std::size_t>(std::min(options.samples, kStatSamples));
  std::vector<float> manip(kept), cond(kept);
  (void)total;
  const std::int64_t keep = std::min(options.rows, options.samples);
  ws.rows.resize(static_cast<std::size_t>(keep));
  const int vars = kVarsPerSegment * model.segment_count();

  std::vector<Partial> partials(static_cast<std::size_t>(ws.threads));
  std::atomic<std::int64_t> next_block{0};
  const std::int64_t blocks = (options.samples + kBlock - 1) / kBlock;
  // Sums per block, added in block order afterwards: the mean does not depend on the threads
  std::vector<std::array<double, 2>> block_sum(static_cast<std::size_t>(blocks), {0.0, 0.0});
  const auto t0 = std::chrono::steady_clock::now();
  const auto worker = [&](Partial& out) {
    // The thread's running figures live on its own stack and are moved out at the end: as
    // neighbours in `partials`, one thread's per-sample writes (its box corner) shared a cache line
    // with the other's grid header, read every sample (false sharing).
    Partial part;
    part.region = empty_region;
    if (voxel_n > 0)
      part.voxels = VoxelGrid::make(Eigen::Vector3d::Constant(-0.5 * voxel_n * h), h, voxel_n,
                                    voxel_n, voxel_n);
    WorkspaceKernel::Scratch scratch = kernel.make_scratch();
    std::vector<double> u(static_cast<std::size_t>(sequence.dimension())),
        q(static_cast<std::size_t>(vars));
    const bool planar = model.planar();
    for (std::int64_t b; (b = next_block.fetch_add(1, std::memory_order_relaxed)) < blocks;) {
      const std::int64_t end = std::min(options.samples, (b + 1) * kBlock);
      LowDiscrepancySequence::Cursor cursor(sequence, static_cast<std::uint64_t>(b * kBlock));
      // The block's sums in locals, stored once: neighbouring blocks' entries share a cache line,
      // and writing them per sample from two threads made the second thread worthless (false
      // sharing). Same additions in the same order: the sums are bitwise what they were.
      double sum_manip = 0.0, sum_cond = 0.0;
      for (std::int64_t n = b * kBlock; n < end; ++n) {
        cursor.next(u.data());
        kernel.configuration(u.data(), q.data());
        const TipSample s = kernel.evaluate(q.data(), scratch);
        const Eigen::Vector3d& p = s.tip_mm;
        part.lo = part.lo.cwiseMin(p);
        part.hi = part.hi.cwiseMax(p);
        const auto w = static_cast<float>(s.dexterity.manipulability);
        const auto c = static_cast<float>(s.dexterity.inverse_condition);
        if (planar) {
          part.region.add(p.x(), p.y(), w, c);
        } else {
          part.region.add(std::sqrt(p.x() * p.x() + p.y() * p.y()), p.z(), w, c);
          if (part.voxels) part.voxels->add(p);
        }
        const auto k = static_cast<std::size_t>(n);
        part.manip.add(s.dexterity.manipulability);
        part.cond.add(s.dexterity.inverse_condition);
        sum_manip += s.dexterity.manipulability;
        sum_cond += s.dexterity.inverse_condition;
        if (k < kept) {
          manip[k] = w;
          cond[k] = c;
        }
        if (n < keep) ws.rows[k] = {Eigen::Map<const Eigen::VectorXd>(q.data(), vars), s};
      }
      block_sum[static_cast<std::size_t>(b)] = {sum_manip, sum_cond};
    }
    out = std::move(part);
  };
  {
    std::vector<std::thread> pool;
    for (int t = 1; t < ws.threads; ++t)
      pool.emplace_back(worker, std::ref(partials[static_cast<std::size_t>(t)]));
    worker(partials[0]);
    for (std::thread& t : pool) t.join();
  }
  ws.sampling_s = seconds_since(t0);
  ws.samples_per_second = static_cast<double>(options.samples) / std::max(ws.sampling_s, 1e-12);

  // [measures] --------------------------------------------------------------------------------
  const auto t1 = std::chrono::steady_clock::now();
  ws.region = std::move(partials[0].region);
  ws.box_lo = partials[0].lo;
  ws.box_hi = partials[0].hi;
  for (std::size_t t = 1; t < partials.size(); ++t) {
    ws.region.merge(partials[t].region);
    ws.box_lo = ws.box_lo.cwiseMin(partials[t].lo);
    ws.box_hi = ws.box_hi.cwiseMax(partials[t].hi);
  }
  if (model.planar()) {
    ws.region_measure = measure_area(ws.region);
    ws.area_mm2 = ws.region_measure.corrected;
  } else {
    ws.region_measure = measure_revolved_volume(ws.region);
    ws.volume_mm3 = ws.region_measure.corrected;
    ws.area_mm2 = measure_area(ws.region).corrected;
    if (partials[0].voxels) {
      for (std::size_t t = 1; t < partials.size(); ++t)
        if (partials[t].voxels) partials[0].voxels->merge(*partials[t].voxels);
      ws.voxel_measure = measure_volume(*partials[0].voxels);
    }
    ws.slice_heights_mm = slice_heights(ws.box_lo.z(), ws.box_hi.z(), options.slices_mm);
    if (options.slices_mm > 0.0 &&
        ws.slice_heights_mm.size() == static_cast<std::size_t>(kMaxSlices))
      ws.warnings.push_back("slices_mm = " + std::to_string(options.slices_mm) +
                            " mm: only the lowest " + std::to_string(kMaxSlices) +
                            " horizontal slices are kept");
  }
  Extremes manip_all, cond_all;
  for (const Partial& p : partials) {
    manip_all.merge(p.manip);
    cond_all.merge(p.cond);
  }
  double manip_sum = 0.0, cond_sum = 0.0;
  for (const auto& b : block_sum) manip_sum += b[0], cond_sum += b[1];
  const double count = static_cast<double>(options.samples);
  ws.manipulability = distribution(manip, manip_all, manip_sum / count);
  ws.inverse_condition = distribution(cond, cond_all, cond_sum / count);
  const double density = ws.region_measure.mean_interior_count;
  if (density < 4.0) {
    std::ostringstream w;
    w.precision(3);
    w << "undersampled: " << density << " samples per interior " << h
      << " mm cell (under 4): the set has "
      << "holes and its " << (model.planar() ? "area" : "volume")
      << " is a lower bound; raise samples or voxel_mm";
    ws.warnings.push_back(w.str());
  }
  ws.analysis_s = seconds_since(t1);
  return ws;
}

// [queries] -----------------------------------------------------------------------------------

Reach reach_of(const Workspace& ws, const Eigen::Vector3d& p, std::optional<double> tolerance_mm) {
  const double tol = tolerance_mm.value_or(ws.options.voxel_mm);
  const Eigen::Vector2d in_plane = ws.planar() ? Eigen::Vector2d(p.x(), p.y())
                                               : Eigen::Vector2d(std::hypot(p.x(), p.y()), p.z());
  Reach r;
  r.distance_mm = distance_to_occupied(ws.region, in_plane);
  r.inside = r.distance_mm <= tol;
  return r;
}

std::vector<Reach> reach_of(const Workspace& ws, const std::vector<Eigen::Vector3d>& targets,
                            std::optional<double> tolerance_mm) {
  std::vector<Reach> out;
  out.reserve(targets.size());
  for (const Eigen::Vector3d& p : targets) out.push_back(reach_of(ws, p, tolerance_mm));
  return out;
}

std::vector<Dexterity> dexterity_along(const RobotModel& model,
                                       const std::vector<Configuration>& postures,
                                       DexterityScale scale) {
  const WorkspaceKernel kernel(model);
  WorkspaceKernel::Scratch scratch = kernel.make_scratch();
  std::vector<Dexterity> out;
  out.reserve(postures.size());
  for (const Configuration& q : postures) {
    SOFTIK_CHECK_SIZE(q.size(), kVarsPerSegment * model.segment_count());
    if (scale == DexterityScale::Raw) {
      out.push_back(kernel.evaluate(q.data(), scratch).dexterity);
      continue;
    }
    kernel.evaluate(q.data(), scratch, true);
    Eigen::Matrix3Xd& j = scratch.jacobian;  // planar: rows x, y, 0
    for (int k = 0; k < model.segment_count(); ++k)
      j.col(kVarsPerSegment * k) *= model.segments[k].length_mm;
    out.push_back(dexterity_from_gram(j * j.transpose(), model.planar(),
                                      std::numeric_limits<double>::quiet_NaN()));
  }
  return out;
}

}  // namespace softik::core
