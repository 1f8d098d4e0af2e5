#pragma once
// Reachable test paths for the IK (tests/core/*_test.cpp, tests/bench/ik_bench.cpp): forward
// kinematics of smooth in-bounds posture paths, so every target is reachable by construction.
// Deterministic on every standard library: SplitMix64 and explicit formulas, no std
// distributions (their output differs between implementations).
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "core/kinematics.hpp"
#include "core/model.hpp"
#include "core/trajectory.hpp"

namespace softik::core::test_paths {

// SplitMix64 (Steele, Lea, Flood 2014): uniform 64-bit words from a 64-bit state.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
};

struct PosturePath {
  std::vector<Configuration> q;  // the generating postures, in bounds
  Trajectory path;               // their tips, t_s = duration * k / (points - 1)
};

// Every variable a sum of two sines over the path (whole cycles between 0.5 and `cycles`, random
// phases) mapped into 98 % of its bounds; 3D phi drifts by up to one turn plus a sine. Smooth in
// the path parameter, so consecutive targets are close and the generating path is continuous.
inline PosturePath smooth_posture_path(const RobotModel& m, int points, std::uint64_t seed,
                                       double cycles = 2.0, double duration_s = 10.0) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  SplitMix64 rng{seed};
  const int n = 3 * m.segment_count();
  std::vector<double> f1(n), f2(n), p1(n), p2(n), w(n), drift(n);
  for (int j = 0; j < n; ++j) {
    f1[j] = rng.uniform(0.5, cycles);
    f2[j] = rng.uniform(0.5, cycles);
    p1[j] = rng.uniform(0.0, kTwoPi);
    p2[j] = rng.uniform(0.0, kTwoPi);
    w[j] = rng.uniform(0.2, 0.8);
    drift[j] = rng.uniform(-1.0, 1.0);
  }
  PosturePath out;
  for (int k = 0; k < points; ++k) {
    const double s = points > 1 ? static_cast<double>(k) / (points - 1) : 0.0;
    Configuration q = Configuration::Zero(n);
    for (int i = 0; i < m.segment_count(); ++i) {
      const SegmentSpec& seg = m.segments[static_cast<std::size_t>(i)];
      for (int v = 0; v < 3; ++v) {
        const int j = 3 * i + v;
        const double wave = w[j] * std::sin(kTwoPi * f1[j] * s + p1[j]) +
                            (1.0 - w[j]) * std::sin(kTwoPi * f2[j] * s + p2[j]);
        if (v == 0) {
          const double mid = 0.5 * (seg.extension_min_mm + seg.extension_max_mm);
          q[j] = mid + 0.49 * (seg.extension_max_mm - seg.extension_min_mm) * wave;
        } else if (v == 1) {
          const double mid = 0.5 * (seg.bending_min_rad + seg.bending_max_rad);
          q[j] = mid + 0.49 * (seg.bending_max_rad - seg.bending_min_rad) * wave;
        } else {
          q[j] = m.planar() ? 0.0 : p1[j] + kTwoPi * drift[j] * s + 0.5 * wave;
        }
      }
    }
    out.q.push_back(q);
    out.path.t_s.push_back(duration_s * s);
    out.path.p_mm.push_back(tip_position(m, q));
  }
  return out;
}

// The seed of smooth_posture_path(four_planar_wide(), 500, seed) for the first case: the
// local method alone (sqp and dls) misses 81 points in a row on it.
inline constexpr std::uint64_t kFourPlanarSeed = 22;

// A planar robot of `count` equal segments: length, extension [-ext, ext] mm, bending
// [-bend, bend] deg, `links` links per segment.
inline RobotModel planar_robot(int count, double length_mm, double ext_mm, double bend_deg,
                               int links = 6) {
  RobotModel m;
  m.dimension = 2;
  m.links = links;
  for (int i = 0; i < count; ++i) {
    SegmentSpec s;
    s.length_mm = length_mm;
    s.extension_min_mm = -ext_mm;
    s.extension_max_mm = ext_mm;
    s.bending_min_rad = -bend_deg * std::numbers::pi / 180.0;
    s.bending_max_rad = bend_deg * std::numbers::pi / 180.0;
    m.segments.push_back(s);
  }
  return m;
}

// The first case: four planar segments of 64.4 mm, extension [-6, 6] mm, bending
// [-120, 120] deg, 4 links.
inline RobotModel four_planar_wide() { return planar_robot(4, 64.4, 6.0, 120.0, 4); }

}  // namespace softik::core::test_paths
