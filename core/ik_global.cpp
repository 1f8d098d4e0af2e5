// The IK's global fallback: deterministic well-spread starts, each polished by the local methods.
//
// Sections:
//   [Sequence]   the R_d low-discrepancy sequence
//   [Seeds]      mirrored branches, null-space perturbations, low-discrepancy points
//   [Search]     reach from a seed, pull toward the previous posture, choose
#include "core/ik_global.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include <Eigen/SVD>

namespace softik::core {

// ---------------------------------------------------------------------------------------------
// [Sequence]

void low_discrepancy_point(long k, int dim, double* out) {
  // g: the root > 1 of g^(d+1) = g + 1 (Newton from 2; d = 1: the golden ratio)
  double g = 2.0;
  for (int it = 0; it < 64; ++it) {
    const double gd = std::pow(g, dim);
    const double next = g - (gd * g - g - 1.0) / ((dim + 1) * gd - 1.0);
    if (next == g) break;
    g = next;
  }
  double a = 1.0;
  for (int j = 0; j < dim; ++j) {
    a /= g;
    // frac(0.5 + k a) without losing k a's fraction to a large product
    const double ka = std::fmod(static_cast<double>(k % (1L << 40)) * a, 1.0);
    double v = 0.5 + ka;
    out[j] = v - std::floor(v);
  }
}

}  // namespace softik::core

namespace softik::core::ik_detail {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kStraightRad = 1e-3;  // a segment bent less than this counts as straight
constexpr double kNullStep = 0.5;      // null-space perturbation (x units: rad, fractions of L)

// ---------------------------------------------------------------------------------------------
// [Seeds]

class Seeds {
 public:
  Seeds(Workspace& w, const Eigen::VectorXd& x_previous) : w_(w), L_(w.layout), ref_(x_previous) {
    add_mirrors();
    add_null_space();
  }

  // Start k (0-based) into x.
  void get(int k, Eigen::VectorXd* x) {
    const int mirrors = static_cast<int>(mirrors_.size());
    if (k < mirrors) {
      *x = mirrors_[static_cast<std::size_t>(k)];
      return;
    }
    // Then null-space perturbations and low-discrepancy points alternate
    const int j = k - mirrors;
    const int nulls = static_cast<int>(null_.size());
    if (j % 2 == 0 && j / 2 < nulls) {
      *x = null_[static_cast<std::size_t>(j / 2)];
      return;
    }
    const int lds = j < 2 * nulls ? j / 2 : j - nulls;
    spread(lds, x);
  }

 private:
  Workspace& w_;
  const Layout& L_;
  Eigen::VectorXd ref_;
  std::vector<Eigen::VectorXd> mirrors_, null_;

  double half_range(int k) const { return 0.5 * std::max(std::abs(L_.lo[k]), std::abs(L_.hi[k])); }

  // Reverses segment i's bend in x (in place); a straight segment is bent by `side` half ranges.
  void mirror_segment(int i, double side, Eigen::VectorXd* x) const {
    const int t = L_.per * i + 1;
    if (std::abs((*x)[t]) < kStraightRad) {
      (*x)[t] = side * half_range(t);
    } else if (L_.per == 2 || L_.signed_theta[static_cast<std::size_t>(i)]) {
      (*x)[t] = -(*x)[t];
    } else {
      (*x)[t + 1] += kPi;
    }
  }

  void add_mirrors() {
    for (int i = 0; i < L_.segments; ++i) {
      const bool straight = std::abs(ref_[L_.per * i + 1]) < kStraightRad;
      for (double side : {1.0, -1.0}) {
        Eigen::VectorXd x = ref_;
        mirror_segment(i, side, &x);
        L_.clamp(&x);
        mirrors_.push_back(x);
        if (!straight) break;
      }
    }
    if (L_.segments > 1) {
      Eigen::VectorXd x = ref_;
      for (int i = 0; i < L_.segments; ++i) mirror_segment(i, i % 2 == 0 ? 1.0 : -1.0, &x);
      L_.clamp(&x);
      mirrors_.push_back(x);
    }
  }

  void add_null_space() {
    w_.evaluate(ref_.data());
    const Eigen::MatrixXd J = w_.J1.topRows(L_.rows);
    if (L_.m <= L_.rows) return;
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);
    const Eigen::VectorXd& s = svd.singularValues();
    const double cut = 1e-9 * (s.size() ? s[0] : 1.0);
    int rank = 0;
    while (rank < s.size() && s[rank] > cut) ++rank;
    for (int c = rank; c < L_.m; ++c)
      for (double side : {1.0, -1.0}) {
        Eigen::VectorXd x = ref_ + side * kNullStep * svd.matrixV().col(c);
        L_.clamp(&x);
        null_.push_back(x);
      }
  }

  // Low-discrepancy point k over the bounds; phi within pi of the reference (signed-theta
  // segments: within pi / 2, the other half is the same postures with theta negated).
  void spread(int k, Eigen::VectorXd* x) const {
    std::vector<double> u(static_cast<std::size_t>(L_.m));
    low_discrepancy_point(k, L_.m, u.data());
    x->resize(L_.m);
    for (int j = 0; j < L_.m; ++j) {
      const double f = u[static_cast<std::size_t>(j)];
      if (L_.is_phi[static_cast<std::size_t>(j)]) {
        const bool half = L_.signed_theta[static_cast<std::size_t>(j / L_.per)];
        (*x)[j] = ref_[j] + (2.0 * f - 1.0) * (half ? 0.5 * kPi : kPi);
      } else {
        (*x)[j] = L_.lo[j] + f * (L_.hi[j] - L_.lo[j]);
      }
    }
  }
};

// ---------------------------------------------------------------------------------------------
// [Search]

// Takes x to the target (else toward the closest posture), collision-free when the workspace
// has obstacles, on an exploration budget of `budget` iterations per method.
void reach_from(Workspace& w, SqpStages& sqp, Eigen::VectorXd& x, int budget) {
  const double tol = w.options.tolerance_mm;
  if (!w.body) refine(w, x, budget, false);
  w.evaluate(x.data());
  if (w.pos_error > tol || !w.collision_free(x)) {
    sqp.run('C', x, budget);
    refine_collision_free(w, x, budget, false);
  }
}

// Pulls a reaching x to the nearest posture to w.x_prev that still reaches (and stays free).
void pull_toward_previous(Workspace& w, SqpStages& sqp, Eigen::VectorXd& x, int polish) {
  Eigen::VectorXd pulled = x;
  sqp.run('M', pulled);
  refine_collision_free(w, pulled, polish, false);
  w.evaluate(pulled.data());
  if (w.pos_error <= w.options.tolerance_mm && w.collision_free(pulled) &&
      posture_distance(w.layout, pulled, w.x_prev) <= posture_distance(w.layout, x, w.x_prev))
    x.swap(pulled);
  w.evaluate(x.data());
}

// Each phi within pi of the reference's (the same posture; an unwrapped phi stays continuous).
void wrap_phi(const Layout& L, const Eigen::VectorXd& reference, Eigen::VectorXd& x) {
  for (int k = 0; k < L.m; ++k)
    if (L.is_phi[static_cast<std::size_t>(k)])
      x[k] += 2 * kPi * std::round((reference[k] - x[k]) / (2 * kPi));
}

}  // namespace

double posture_distance(const Layout& L, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double sum = 0.0;
  for (int i = 0; i < L.segments; ++i) {
    const int k = L.per * i;
    const double de = a[k] - b[k];
    sum += de * de;
    if (L.per == 2) {
      const double dt = a[k + 1] - b[k + 1];
      sum += dt * dt;
    } else {
      const double dx = a[k + 1] * std::cos(a[k + 2]) - b[k + 1] * std::cos(b[k + 2]);
      const double dy = a[k + 1] * std::sin(a[k + 2]) - b[k + 1] * std::sin(b[k + 2]);
      sum += dx * dx + dy * dy;
    }
  }
  return std::sqrt(sum);
}

SearchOutcome global_search(Workspace& w, SqpStages& sqp, const Eigen::VectorXd& x_previous,
                            const Eigen::VectorXd& x_local) {
  const IkConfig& o = w.options;
  const double tol = o.tolerance_mm;
  const int polish = std::max(20, o.max_iterations / 4);
  const int explore = std::max(10, o.max_iterations / 8);  // per method and start
  const int evaluations_before = w.evaluations;
  w.x_prev = x_previous;

  SearchOutcome out;
  struct Best {
    Eigen::VectorXd x;
    double error = kInf, distance = kInf;
    bool reached = false, local = false;
  } best;
  int reaching = 0;  // starts that reached the target
  int agreeing = 0;  // starts that found the best closest distance (while none reached)
  // Keeps x when it beats the best so far: reaching beats not reaching; among reaching, the
  // nearest; among the others, the closest to the target, then the nearest.
  const auto consider = [&](Eigen::VectorXd& x, bool local) {
    wrap_phi(w.layout, x_previous, x);
    w.evaluate(x.data());
    const double error = w.pos_error;
    if (!std::isfinite(error) || !w.collision_free(x)) return;
    const bool reached = error <= tol;
    const double distance = posture_distance(w.layout, x, x_previous);
    reaching += reached;
    const double same = 1e-9 * (1.0 + best.error);
    bool better;
    if (reached != best.reached) {
      better = reached;
    } else if (reached) {
      better = distance < best.distance;
    } else {
      const bool agrees = std::abs(error - best.error) <= same;
      agreeing = error < best.error - same ? 1 : agreeing + agrees;
      better = error < best.error - same || (agrees && distance < best.distance);
    }
    if (!better) return;
    best.x = x;
    best.error = error;
    best.distance = distance;
    best.reached = reached;
    best.local = local;
  };
  const auto done = [&] {
    if (reaching >= o.restart_solutions) return true;
    // Unreachable so far: a quarter of the budget at least, and the best distance found repeatedly
    return reaching == 0 && 4 * out.restarts >= o.restarts && agreeing >= o.restart_solutions;
  };

  // The local result, pulled toward the previous posture like every other candidate
  {
    Eigen::VectorXd x = x_local;
    w.evaluate(x.data());
    if (w.pos_error <= tol && w.collision_free(x)) pull_toward_previous(w, sqp, x, polish);
    consider(x, true);
  }
  Seeds seeds(w, x_previous);
  Eigen::VectorXd x;
  while (out.restarts < o.restarts && !done()) {
    seeds.get(out.restarts, &x);
    ++out.restarts;
    reach_from(w, sqp, x, explore);
    w.evaluate(x.data());
    if (w.pos_error <= tol && w.collision_free(x)) pull_toward_previous(w, sqp, x, polish);
    consider(x, false);
  }
  // Unreachable: the closest posture found, polished on the full budget
  if (best.x.size() && !best.reached) {
    Eigen::VectorXd x_best = best.x;
    sqp.run('C', x_best);
    refine_collision_free(w, x_best, polish, false);
    consider(x_best, best.local);
  }
  out.x = best.x.size() ? best.x : x_local;
  out.local_kept = best.x.size() == 0 || best.local;
  out.evaluations = w.evaluations - evaluations_before;
  w.evaluate(out.x.data());
  return out;
}

}  // namespace softik::core::ik_detail
