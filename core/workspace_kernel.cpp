// The workspace sampler's kernel: scrambled Halton points, fused FK + position Jacobian for
// one 3D segment and for planar chains (core::TipJacobian for 3D chains), dexterity.
#include "core/workspace_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "core/kinematics.hpp"
#include "core/status.hpp"

namespace softik::core {
namespace {

// One segment's arc in its base frame: shape functions and arc length with their derivatives
// (MATH.md sections 2-4; the same expressions as core::arc_shape and core::segment_local).
struct LocalArc {
  double st, ct, v;          // sin theta, cos theta, 1 - cos theta
  double g, h, dg, dh;       // core::ArcShape
  double l, dl_ddL, dl_dth;  // arc length (mm) and its derivatives
};

LocalArc local_arc(const RobotModel& m, int segment, double dL, double theta) {
  LocalArc a;
  // One sin/cos pair of the half angle: sin t = 2 s c, cos t = 1 - 2 s^2, 1 - cos t = 2 s^2
  const double sh = std::sin(0.5 * theta), ch = std::cos(0.5 * theta);
  a.v = 2.0 * sh * sh;
  a.st = 2.0 * sh * ch;
  a.ct = 1.0 - a.v;
  if (std::abs(theta) < 1e-2) {
    const ArcShape s = arc_shape(theta);  // the series branch
    a.g = s.g, a.h = s.h, a.dg = s.dg, a.dh = s.dh;
  } else {
    const double t2 = theta * theta;
    a.g = a.v / theta;
    a.h = a.st / theta;
    a.dg = (theta * a.st - a.v) / t2;
    a.dh = (theta * a.ct - a.st) / t2;
  }
  const double base = m.segments[static_cast<std::size_t>(segment)].length_mm + dL;
  if (m.compensate_drift) {
    a.l = base, a.dl_ddL = 1.0, a.dl_dth = 0.0;
  } else {
    const double c = drift_factor(theta, m.links);
    a.l = base * c, a.dl_ddL = c, a.dl_dth = base * drift_factor_derivative(theta, m.links);
  }
  return a;
}

// Largest eigenvalue of a symmetric 3x3 matrix (trigonometric closed form).
double largest_eigenvalue(const Eigen::Matrix3d& a) {
  const double p1 = a(0, 1) * a(0, 1) + a(0, 2) * a(0, 2) + a(1, 2) * a(1, 2);
  const double q = (a(0, 0) + a(1, 1) + a(2, 2)) / 3.0;
  const double d0 = a(0, 0) - q, d1 = a(1, 1) - q, d2 = a(2, 2) - q;
  const double p2 = d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * p1;
  if (!(p2 > 0.0)) return q;
  const double p = std::sqrt(p2 / 6.0);
  // r = det((A - qI) / p) / 2, clamped against rounding
  const double b01 = a(0, 1), b02 = a(0, 2), b12 = a(1, 2);
  const double det_b =
      d0 * (d1 * d2 - b12 * b12) - b01 * (b01 * d2 - b12 * b02) + b02 * (b01 * b12 - d1 * b02);
  const double r = std::clamp(det_b / (2.0 * p * p * p), -1.0, 1.0);
  return q + 2.0 * p * std::cos(std::acos(r) / 3.0);
}

double det3(const Eigen::Matrix3d& a) {
  return a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1)) -
         a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0)) +
         a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
}

}  // namespace

SampleSpace sample_space(const RobotModel& model) {
  SampleSpace s;
  for (int i = 0; i < model.segment_count(); ++i) {
    const SegmentSpec& seg = model.segments[static_cast<std::size_t>(i)];
    s.lo.push_back(seg.extension_min_mm);
    s.span.push_back(seg.extension_max_mm - seg.extension_min_mm);
    s.slot.push_back(kVarsPerSegment * i);
    s.lo.push_back(seg.bending_min_rad);
    s.span.push_back(seg.bending_max_rad - seg.bending_min_rad);
    s.slot.push_back(kVarsPerSegment * i + 1);
    if (model.planar()) continue;
    s.lo.push_back(-std::numbers::pi);
    s.span.push_back(2.0 * std::numbers::pi);
    s.slot.push_back(kVarsPerSegment * i + 2);
  }
  return s;
}

LowDiscrepancySequence::LowDiscrepancySequence(int dimension) {
  SOFTIK_CHECK(dimension >= 1 && dimension <= 3000,
               "expected a dimension in [1, 3000], got " << dimension);
  for (int candidate = 2; static_cast<int>(bases_.size()) < dimension; ++candidate) {
    bool prime = true;
    for (const Base& p : bases_) {
      if (p.b * p.b > candidate) break;
      if (candidate % p.b == 0) prime = false;
    }
    if (!prime) continue;
    Base base;
    base.b = candidate;
    // K digits with b^K <= 2^53: the numerator and 1 / b^K stay exact in a double
    std::uint64_t scale = 1;
    while (scale <= (std::uint64_t{1} << 53) / static_cast<std::uint64_t>(candidate)) {
      scale *= static_cast<std::uint64_t>(candidate);
      ++base.digits;
    }
    base.inverse_scale = 1.0 / static_cast<double>(scale);
    base.weight.resize(static_cast<std::size_t>(base.digits));
    std::uint64_t w = scale;
    for (int k = 0; k < base.digits; ++k)
      base.weight[static_cast<std::size_t>(k)] = w /= static_cast<std::uint64_t>(candidate);
    // Fisher-Yates over the digits 1..b-1 (0 stays 0: trailing zeros stay zeros)
    base.perm.resize(static_cast<std::size_t>(candidate));
    for (int d = 0; d < candidate; ++d)
      base.perm[static_cast<std::size_t>(d)] = static_cast<std::uint16_t>(d);
    std::mt19937_64 rng(static_cast<std::uint64_t>(candidate));
    for (int i = candidate - 1; i >= 2; --i) {
      const auto j = 1 + static_cast<int>(rng() % static_cast<std::uint64_t>(i));  // in [1, i]
      std::swap(base.perm[static_cast<std::size_t>(i)], base.perm[static_cast<std::size_t>(j)]);
    }
    base.step.resize(static_cast<std::size_t>(candidate - 1));
    for (int d = 0; d + 1 < candidate; ++d)
      base.step[static_cast<std::size_t>(d)] =
          (static_cast<std::int64_t>(base.perm[static_cast<std::size_t>(d + 1)]) -
           base.perm[static_cast<std::size_t>(d)]) *
          static_cast<std::int64_t>(base.weight[0]);
    bases_.push_back(std::move(base));
  }
}

void LowDiscrepancySequence::point(std::uint64_t n, double* u) const {
  for (std::size_t j = 0; j < bases_.size(); ++j) {
    const Base& base = bases_[j];
    std::uint64_t m = n, num = 0;
    for (int k = 0; k < base.digits && m > 0; ++k) {
      const auto b = static_cast<std::uint64_t>(base.b);
      num += base.perm[m % b] * base.weight[static_cast<std::size_t>(k)];
      m /= b;
    }
    u[j] = static_cast<double>(num) * base.inverse_scale;
  }
}

LowDiscrepancySequence::Cursor::Cursor(const LowDiscrepancySequence& seq, std::uint64_t start)
    : seq_(&seq) {
  for (const Base& base : seq.bases_) {
    offset_.push_back(digits_.size());
    std::uint64_t m = start, num = 0;
    for (int k = 0; k < base.digits; ++k) {
      const auto b = static_cast<std::uint64_t>(base.b);
      const auto d = static_cast<std::uint16_t>(m % b);
      digits_.push_back(d);
      num += base.perm[d] * base.weight[static_cast<std::size_t>(k)];
      m /= b;
    }
    numerator_.push_back(num);
  }
}

void LowDiscrepancySequence::Cursor::next(double* u) {
  const std::size_t dims = numerator_.size();
  for (std::size_t j = 0; j < dims; ++j) {
    const Base& base = seq_->bases_[j];
    u[j] = static_cast<double>(numerator_[j]) * base.inverse_scale;
    // n + 1 in base b: the least significant digit steps, or wraps and carries
    std::uint16_t& d0 = digits_[offset_[j]];
    if (d0 + 1 < base.b) {
      numerator_[j] +=
          static_cast<std::uint64_t>(base.step[d0]);  // modular: a negative step wraps back
      ++d0;
    } else {
      carry(j);
    }
  }
}

void LowDiscrepancySequence::Cursor::carry(std::size_t j) {
  const Base& base = seq_->bases_[j];
  std::uint16_t* d = digits_.data() + offset_[j];
  for (int k = 0; k < base.digits; ++k) {
    const std::uint16_t old = d[k];
    const auto now = static_cast<std::uint16_t>(old + 1 == base.b ? 0 : old + 1);
    d[k] = now;
    numerator_[j] += static_cast<std::uint64_t>(
        (base.perm[now] - static_cast<std::int64_t>(base.perm[old])) *
        static_cast<std::int64_t>(base.weight[static_cast<std::size_t>(k)]));
    if (now != 0) break;
  }
}

Dexterity dexterity_from_gram(const Eigen::Matrix3d& a, bool planar, double det_j) {
  Dexterity d;
  const double det = std::isnan(det_j) ? (planar ? a(0, 0) * a(1, 1) - a(0, 1) * a(0, 1) : det3(a))
                                       : det_j * det_j;
  if (!(det > 0.0)) return d;  // singular (or rounding below 0)
  d.manipulability = std::sqrt(det);
  double lmax, lmin;
  if (planar) {
    const double tr = a(0, 0) + a(1, 1), diff = a(0, 0) - a(1, 1);
    lmax = 0.5 * (tr + std::sqrt(diff * diff + 4.0 * a(0, 1) * a(0, 1)));
    lmin = det / lmax;
  } else {
    // lambda_1 by the closed form; lambda_2 + lambda_3 and lambda_2 lambda_3 from the trace and
    // the determinant, so the smallest one does not lose its digits to cancellation
    lmax = largest_eigenvalue(a);
    const double sum = a(0, 0) + a(1, 1) + a(2, 2) - lmax;
    const double prod = det / lmax;
    const double mid = 0.5 * (sum + std::sqrt(std::max(sum * sum - 4.0 * prod, 0.0)));
    lmin = mid > 0.0 ? prod / mid : 0.0;
  }
  d.inverse_condition = std::clamp(std::sqrt(std::max(lmin, 0.0) / lmax), 0.0, 1.0);
  return d;
}

WorkspaceKernel::WorkspaceKernel(const RobotModel& model)
    : model_(model), space_(sample_space(model)) {
  SOFTIK_CHECK(model.segment_count() >= 1, "expected >= 1 segment, got " << model.segment_count());
}

WorkspaceKernel::Scratch WorkspaceKernel::make_scratch() const {
  Scratch s;
  s.q = Configuration::Zero(kVarsPerSegment * model_.segment_count());
  s.jacobian = Eigen::Matrix3Xd::Zero(3, kVarsPerSegment * model_.segment_count());
  const auto n = static_cast<std::size_t>(model_.segment_count());
  s.col_x.assign(2 * n, 0.0);
  s.col_y.assign(2 * n, 0.0);
  s.end_x.assign(n, 0.0);
  s.end_y.assign(n, 0.0);
  return s;
}

void WorkspaceKernel::configuration(const double* u, double* q) const {
  if (model_.planar()) std::fill(q, q + kVarsPerSegment * model_.segment_count(), 0.0);  // phi = 0
  for (int j = 0; j < space_.dimension(); ++j) {
    const auto k = static_cast<std::size_t>(j);
    q[space_.slot[k]] = space_.lo[k] + u[j] * space_.span[k];
  }
}

TipSample WorkspaceKernel::evaluate(const double* q, Scratch& s, bool jacobian) const {
  if (model_.planar()) return planar(q, s, jacobian);
  if (model_.segment_count() == 1) return one_segment_3d(q, s, jacobian);
  return chain_3d(q, s, jacobian);
}

TipSample WorkspaceKernel::one_segment_3d(const double* q, Scratch& s, bool jacobian) const {
  const LocalArc a = local_arc(model_, 0, q[0], q[1]);
  const double cp = std::cos(q[2]), sp = std::sin(q[2]);
  TipSample out;
  out.tip_mm = {a.l * cp * a.g, a.l * sp * a.g, a.l * a.h};
  // The columns (dL, theta, phi) of core::segment_local's dp_ddL, dp_dtheta, dp_dphi: the first
  // two lie in the bending plane (radial direction (cos phi, sin phi, 0) and z), the third is
  // l g along the normal (-sin phi, cos phi, 0). So the singular values are |l g| and those of
  // the 2x2 in-plane block M, in closed form; phi drops out.
  const double ar = a.dl_ddL * a.g, az = a.dl_ddL * a.h;
  const double br = a.dl_dth * a.g + a.l * a.dg, bz = a.dl_dth * a.h + a.l * a.dh;
  const double c = a.l * a.g;
  if (jacobian) {
    s.jacobian.col(0) << ar * cp, ar * sp, az;
    s.jacobian.col(1) << br * cp, br * sp, bz;
    s.jacobian.col(2) << -c * sp, c * cp, 0.0;
  }
  const double det_m = ar * bz - az * br;
  const double frob = ar * ar + az * az + br * br + bz * bz;
  const double big = 0.5 * (frob + std::sqrt(std::max(frob * frob - 4.0 * det_m * det_m, 0.0)));
  const double small = big > 0.0 ? det_m * det_m / big : 0.0;  // without cancellation
  const double c2 = c * c;
  out.dexterity.manipulability = std::abs(det_m * c);
  const double lmax = std::max(big, c2), lmin = std::min(small, c2);
  out.dexterity.inverse_condition = lmax > 0.0 ? std::sqrt(lmin / lmax) : 0.0;
  return out;
}

TipSample WorkspaceKernel::planar(const double* q, Scratch& s, bool jacobian) const {
  // In the output plane (MATH.md section 6): segment i's local tip is l (h, g) along its base
  // tangent, and its tip frame turns by theta_i. Accumulated: angle a, position p.
  const int n = model_.segment_count();
  double* jx = s.col_x.data();
  double* jy = s.col_y.data();
  double* endx = s.end_x.data();
  double* endy = s.end_y.data();
  double px = 0.0, py = 0.0, ca = 1.0, sa = 0.0;
  for (int i = 0; i < n; ++i) {
    const LocalArc a = local_arc(model_, i, q[3 * i], q[3 * i + 1]);
    // Local vectors (along the tangent, toward +Y): tip l (h, g), d/ddL, d/dtheta (own part)
    const double lx = a.l * a.h, ly = a.l * a.g;
    const double ux = a.dl_ddL * a.h, uy = a.dl_ddL * a.g;
    const double tx = a.dl_dth * a.h + a.l * a.dh, ty = a.dl_dth * a.g + a.l * a.dg;
    jx[2 * i] = ca * ux - sa * uy;
    jy[2 * i] = sa * ux + ca * uy;
    jx[2 * i + 1] = ca * tx - sa * ty;
    jy[2 * i + 1] = sa * tx + ca * ty;
    px += ca * lx - sa * ly;
    py += sa * lx + ca * ly;
    endx[i] = px, endy[i] = py;
    // Turn the frame by theta_i: (ca, sa) <- rotation by theta of (ca, sa)
    const double nc = ca * a.ct - sa * a.st, ns = sa * a.ct + ca * a.st;
    ca = nc, sa = ns;
  }
  // Turning segment i's tip frame swings everything beyond it: + perp(tip - end_i)
  for (int i = 0; i < n; ++i) {
    jx[2 * i + 1] -= py - endy[i];
    jy[2 * i + 1] += px - endx[i];
  }
  TipSample out;
  out.tip_mm = {px, py, 0.0};
  double a00 = 0.0, a01 = 0.0, a11 = 0.0;
  for (int c = 0; c < 2 * n; ++c) {
    a00 += jx[c] * jx[c];
    a01 += jx[c] * jy[c];
    a11 += jy[c] * jy[c];
  }
  // det(J J^T) by the Lagrange identity (a sum of squares: no cancellation near singular
  // postures) up to 16 columns, else a00 a11 - a01^2
  double det_j = std::numeric_limits<double>::quiet_NaN();
  if (n == 1) {
    det_j = jx[0] * jy[1] - jx[1] * jy[0];
  } else if (n <= 8) {
    double sum = 0.0;
    for (int c = 0; c < 2 * n; ++c)
      for (int d = c + 1; d < 2 * n; ++d) {
        const double m = jx[c] * jy[d] - jx[d] * jy[c];
        sum += m * m;
      }
    det_j = std::sqrt(sum);
  }
  Eigen::Matrix3d g = Eigen::Matrix3d::Zero();
  g(0, 0) = a00, g(0, 1) = g(1, 0) = a01, g(1, 1) = a11;
  out.dexterity = dexterity_from_gram(g, true, det_j);
  if (jacobian) {
    s.jacobian.setZero();
    for (int i = 0; i < n; ++i)
      for (int k = 0; k < 2; ++k) {
        s.jacobian(0, 3 * i + k) = jx[2 * i + k];
        s.jacobian(1, 3 * i + k) = jy[2 * i + k];
      }
  }
  return out;
}

TipSample WorkspaceKernel::chain_3d(const double* q, Scratch& s, bool jacobian) const {
  for (int k = 0; k < s.q.size(); ++k) s.q[k] = q[k];
  s.chain.evaluate(model_, s.q, false);
  const Eigen::Matrix3Xd& j = s.chain.position();
  if (jacobian) s.jacobian = j;
  TipSample out;
  out.tip_mm = s.chain.tip();
  out.dexterity =
      dexterity_from_gram(j * j.transpose(), false, std::numeric_limits<double>::quiet_NaN());
  return out;
}

}  // namespace softik::core
