// PCC dynamics: backbone kinematics with time derivatives (dual numbers), mass quadrature, closed-
// form hyperelastic forces. See dynamics.hpp for the model and conventions.
#include "core/dynamics.hpp"

#include <cmath>
#include <numbers>
#include <type_traits>

#include "core/status.hpp"

namespace softik::core {

namespace {

// ---- dual numbers: value and time derivative along qd --------------------------------------
struct Dual {
  double v = 0.0, d = 0.0;
};
inline Dual operator+(Dual a, Dual b) { return {a.v + b.v, a.d + b.d}; }
inline Dual operator-(Dual a, Dual b) { return {a.v - b.v, a.d - b.d}; }
inline Dual operator-(Dual a) { return {-a.v, -a.d}; }
inline Dual operator*(Dual a, Dual b) { return {a.v * b.v, a.v * b.d + a.d * b.v}; }
inline Dual operator*(double s, Dual a) { return {s * a.v, s * a.d}; }
inline Dual operator*(Dual a, double s) { return {s * a.v, s * a.d}; }
inline Dual operator+(Dual a, double s) { return {a.v + s, a.d}; }
inline Dual operator+(double s, Dual a) { return {a.v + s, a.d}; }
inline Dual operator-(double s, Dual a) { return {s - a.v, -a.d}; }

inline double val(double x) { return x; }
inline double val(Dual x) { return x.v; }
inline double der(double) { return 0.0; }
inline double der(Dual x) { return x.d; }

template <class T>
using V3 = std::array<T, 3>;

template <class T>
inline V3<T> cross(const V3<T>& a, const V3<T>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
template <class T>
inline T dot(const V3<T>& a, const V3<T>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
// Row-major 3x3: m[r][c].
template <class T>
using M3 = std::array<V3<T>, 3>;
template <class T>
inline V3<T> mul(const M3<T>& m, const V3<T>& x) {
  return {dot(m[0], x), dot(m[1], x), dot(m[2], x)};
}
template <class T>
inline M3<T> mul(const M3<T>& a, const M3<T>& b) {
  M3<T> r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
  return r;
}

// E_k and E_k' lifted to the scalar type (E_k' needs E_k'' for its time derivative).
inline void lift(const std::array<std::array<double, 3>, 3>& e, double, int k, double& f,
                 double& fp) {
  f = e[k][0];
  fp = e[k][1];
}
inline void lift(const std::array<std::array<double, 3>, 3>& e, Dual u, int k, Dual& f, Dual& fp) {
  f = {e[k][0], e[k][1] * u.d};
  fp = {e[k][1], e[k][2] * u.d};
}

// One point of a segment's arc in the segment's base frame: position, rotation, and the
// Jacobian columns (position and spatial angular velocity) for (eps, kx, ky).
template <class T>
struct ArcPoint {
  V3<T> p;
  M3<T> R;
  V3<T> jp[3], jw[3];
};

template <class T>
void arc_point(double sigma, double l0, const T& eps, const T& kx, const T& ky, ArcPoint<T>& out,
               bool full_rotation) {
  const double dadeps = sigma * l0;
  const T a = dadeps * (1.0 + eps);
  const T a2 = a * a;
  const T u = a2 * (kx * kx + ky * ky);
  std::array<std::array<double, 3>, 3> e;
  arc_functions(val(u), e);
  T E1, E1p, E2, E2p, E3, E3p;
  lift(e, u, 0, E1, E1p);
  lift(e, u, 1, E2, E2p);
  lift(e, u, 2, E3, E3p);
  (void)E3p;
  // Position and its partials.
  out.p = {kx * a2 * E2, ky * a2 * E2, a * E1};
  const T s2 = E2 + u * E2p;
  out.jp[0] = {dadeps * (2.0 * a * kx * s2), dadeps * (2.0 * a * ky * s2),
               dadeps * (E1 + 2.0 * u * E1p)};
  const T a4 = a2 * a2;
  const T cross_term = 2.0 * a4 * kx * ky * E2p;
  out.jp[1] = {a2 * (E2 + 2.0 * a2 * kx * kx * E2p), cross_term, 2.0 * a2 * a * kx * E1p};
  out.jp[2] = {cross_term, a2 * (E2 + 2.0 * a2 * ky * ky * E2p), 2.0 * a2 * a * ky * E1p};
  // Rotation R = I + E1 [v] + E2 [v]^2, v = a (-ky, kx, 0).
  const V3<T> v = {-(a * ky), a * kx, T{}};
  // Columns R e_c = e_c + E1 v x e_c + E2 (v v_c - u e_c).
  // (Only the tangent column c = 2 unless the full rotation is asked for.)
  for (int c = full_rotation ? 0 : 2; c < 3; ++c) {
    V3<T> ec = {T{}, T{}, T{}};
    ec[c] = T{} + 1.0;
    const V3<T> vx = cross(v, ec);
    for (int r = 0; r < 3; ++r) out.R[r][c] = ec[r] + E1 * vx[r] + E2 * (v[r] * v[c] - u * ec[r]);
  }
  // Angular velocity columns: left Jacobian J_l(v) dv/dq, J_l x = x + E2 v x x + E3 (v (v.x) - u x).
  const V3<T> dv[3] = {{-(dadeps * ky), dadeps * kx, T{}}, {T{}, a, T{}}, {-a, T{}, T{}}};
  for (int c = 0; c < 3; ++c) {
    const V3<T>& x = dv[c];
    const V3<T> vx = cross(v, x);
    const T vdx = dot(v, x);
    for (int r = 0; r < 3; ++r) out.jw[c][r] = x[r] + E2 * vx[r] + E3 * (v[r] * vdx - u * x[r]);
  }
}

// int_0^x (c0 + c1 (tanh^2(c2 s) - 1)) s ds and the integrand's stiffness at x. tanh and
// ln cosh (overflow-free) share one expm1.
void stiffness_integral(double x, const std::array<double, 3>& c, double& energy, double& k) {
  const double y = c[2] * x;
  const double ay = std::abs(y);
  const double em = std::expm1(-2.0 * ay);  // e^(-2|y|) - 1
  const double tha = -em / (2.0 + em);       // tanh |y|
  const double th = (y < 0.0) ? -tha : tha;
  k = c[0] + c[1] * (th * th - 1.0);
  // B(x) = x tanh(c x)/c - ln cosh(c x)/c^2 = x^2/2 - c^2 x^4/4 + ...
  double b;
  if (ay < 1e-4) {
    b = x * x * (0.5 - 0.25 * y * y);
  } else {
    const double log_cosh = ay + std::log1p(1.0 + em) - std::numbers::ln2;
    b = x * th / c[2] - log_cosh / (c[2] * c[2]);
  }
  energy = 0.5 * c[0] * x * x - c[1] * b;
}

template <class T>
struct Work {
  std::vector<V3<T>> jbv, jbw;  // base frame Jacobian columns of the current segment
  std::vector<V3<T>> jv, jw;    // point Jacobian columns
};

}  // namespace

namespace {

// Series coefficients of E_k (k = 1, 2, 3) and of its first and second derivatives, computed once
// at compile time exactly as the series loop computed them (same operations, same rounding).
struct ArcSeries {
  double f[3][13], fp[3][13], fpp[3][13];
};

constexpr ArcSeries make_arc_series() {
  ArcSeries s{};
  for (int k = 1; k <= 3; ++k) {
    double inv_fact = 1.0;
    for (int i = 2; i <= k; ++i) inv_fact /= i;
    for (int j = 0; j <= 12; ++j) {
      s.f[k - 1][j] = ((j % 2 == 0) ? 1.0 : -1.0) * inv_fact;
      inv_fact /= static_cast<double>((2 * j + k + 1) * (2 * j + k + 2));
    }
    for (int j = 0; j <= 12; ++j) {
      s.fp[k - 1][j] = j * s.f[k - 1][j];
      s.fpp[k - 1][j] = j * (j - 1) * s.f[k - 1][j];
    }
  }
  return s;
}

constexpr ArcSeries kArcSeries = make_arc_series();

}  // namespace

void arc_functions(double u, std::array<std::array<double, 3>, 3>& e) {
  if (u < 1.0) {
    // Series E_k = sum_j (-1)^j u^j / (2j + k)!, terms to j = 12 (error < 1e-26), and its
    // term-wise derivatives (no division by u); Horner on the precomputed coefficients.
    for (int k = 0; k < 3; ++k) {
      const double* c = kArcSeries.f[k];
      const double* cp = kArcSeries.fp[k];
      const double* cpp = kArcSeries.fpp[k];
      // For u < 1/4 terms to j = 8 do (remainders below 4e-20).
      const int top = (u < 0.25) ? 8 : 12;
      double f = c[top], fp = cp[top], fpp = cpp[top];
      for (int j = top - 1; j >= 0; --j) f = f * u + c[j];
      for (int j = top - 1; j >= 1; --j) fp = fp * u + cp[j];
      for (int j = top - 1; j >= 2; --j) fpp = fpp * u + cpp[j];
      e[k] = {f, fp, fpp};
    }
    return;
  }
  // Closed forms: E0 = cos x, E1 = sin x / x, E_k = (1/(k-1)! - E_{k-2}) / u;
  // E_k' = (E_{k-1} - k E_k) / (2u), E_k'' = (E_{k-1}' - (k+2) E_k') / (2u).
  const double x = std::sqrt(u);
  const double E0 = std::cos(x);
  const double E1 = std::sin(x) / x;
  const double E2 = (1.0 - E0) / u;
  const double E3 = (1.0 - E1) / u;
  const double E1p = (E0 - E1) / (2.0 * u);
  const double E2p = (E1 - 2.0 * E2) / (2.0 * u);
  const double E3p = (E2 - 3.0 * E3) / (2.0 * u);
  // E0' = -E1/2 (d cos(sqrt u)/du).
  const double E0p = -0.5 * E1;
  const double E1pp = (E0p - 3.0 * E1p) / (2.0 * u);
  const double E2pp = (E1p - 4.0 * E2p) / (2.0 * u);
  const double E3pp = (E2p - 5.0 * E3p) / (2.0 * u);
  e[0] = {E1, E1p, E1pp};
  e[1] = {E2, E2p, E2pp};
  e[2] = {E3, E3p, E3pp};
}

void gauss_legendre_01(int count, std::vector<double>& nodes, std::vector<double>& weights) {
  SOFTIK_CHECK(count >= 1 && count <= 8, "quadrature points in [1, 8], got " << count);
  nodes.assign(count, 0.0);
  weights.assign(count, 0.0);
  for (int i = 0; i < count; ++i) {
    // Newton on P_n from the Chebyshev-like initial guess.
    double x = std::cos(std::numbers::pi * (i + 0.75) / (count + 0.5));
    double dp = 1.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= count; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      if (count == 1) {
        p1 = x;
        p0 = 1.0;
      }
      dp = count * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    // Recompute the derivative at the converged node for the weight.
    double p0 = 1.0, p1 = x;
    for (int k = 2; k <= count; ++k) {
      const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
      p0 = p1;
      p1 = p2;
    }
    dp = (count == 1) ? 1.0 : count * (x * p1 - p0) / (x * x - 1.0);
    nodes[i] = 0.5 * (1.0 - x);
    weights[i] = 1.0 / ((1.0 - x * x) * dp * dp);  // 2/((1-x^2) P'^2) scaled by 1/2
  }
}

PccDynamics::PccDynamics(const RobotModel& model, const DynamicsParams& params)
    : params_(params) {
  segments_ = model.segment_count();
  planar_ = model.planar();
  vps_ = planar_ ? 2 : 3;
  n_ = segments_ * vps_;
  SOFTIK_CHECK(segments_ >= 1, "at least one segment, got " << segments_);
  for (const auto& s : model.segments) {
    l0_.push_back(s.length_mm * 1e-3);
    mass_.push_back(params.line_density_kg_per_m * s.length_mm * 1e-3);
  }
  gauss_legendre_01(params.quadrature_points, nodes_, weights_);
  if (planar_) {
    // local x -> world Y, local y -> world Z, local z -> world X.
    base_ << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  } else {
    base_.setIdentity();
  }
  gravity_local_ = base_.transpose() * params.gravity_mps2;
  damping_.resize(n_);
  for (int i = 0; i < segments_; ++i) {
    damping_[i * vps_] = params.damping_elongation;
    for (int c = 1; c < vps_; ++c) damping_[i * vps_ + c] = params.damping_bending;
  }
}

namespace {

// The shared kinematic sweep: calls visit(seg, weight_mass, point, Jv, Jw, ncols) for every
// quadrature point and, with the payload, the tip. T = double (values) or Dual (with rates).
template <class T, class Visit>
void sweep(int segments, int vps, const std::vector<double>& l0, const std::vector<double>& mass,
           const std::vector<double>& nodes, const std::vector<double>& weights, double payload,
           const Eigen::VectorXd& q, const Eigen::VectorXd* qd, Work<T>& w, Visit&& visit) {
  const int n = segments * vps;
  w.jbv.assign(n, V3<T>{});
  w.jbw.assign(n, V3<T>{});
  w.jv.resize(n);
  w.jw.resize(n);
  M3<T> Rb;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) Rb[r][c] = T{} + (r == c ? 1.0 : 0.0);
  V3<T> pb = {T{}, T{}, T{}};
  ArcPoint<T> ap;
  auto seed = [&](int idx) {
    T x{};
    if constexpr (std::is_same_v<T, Dual>) {
      x = Dual{q[idx], qd ? (*qd)[idx] : 0.0};
    } else {
      x = q[idx];
    }
    return x;
  };
  const int nq = static_cast<int>(nodes.size());
  for (int s = 0; s < segments; ++s) {
    const int off = s * vps;
    const int ncols = off + vps;
    const T eps = seed(off);
    const T kx = seed(off + 1);
    const T ky = (vps == 3) ? seed(off + 2) : T{};
    // Points: quadrature nodes, then the tip (sigma = 1) which is the next base.
    // The last segment's tip is only needed for a payload.
    const int last = (s == segments - 1 && payload <= 0.0) ? nq - 1 : nq;
    for (int g = 0; g <= last; ++g) {
      const double sigma = (g < nq) ? nodes[g] : 1.0;
      const bool tip = g == nq;
      arc_point(sigma, l0[s], eps, kx, ky, ap, tip);
      // Tangent (local) = R_loc e_z.
      const V3<T> tz = {ap.R[0][2], ap.R[1][2], ap.R[2][2]};
      V3<T> p, t;
      if (s == 0) {
        // The base frame is the identity at rest: nothing to rotate or add.
        p = ap.p;
        t = tz;
        for (int c = 0; c < vps; ++c) {
          w.jv[c] = ap.jp[c];
          w.jw[c] = ap.jw[c];
        }
      } else {
        const V3<T> r = mul(Rb, ap.p);
        p = {pb[0] + r[0], pb[1] + r[1], pb[2] + r[2]};
        for (int j = 0; j < off; ++j) {
          const V3<T> wr = cross(w.jbw[j], r);
          w.jv[j] = {w.jbv[j][0] + wr[0], w.jbv[j][1] + wr[1], w.jbv[j][2] + wr[2]};
          w.jw[j] = w.jbw[j];
        }
        for (int c = 0; c < vps; ++c) {
          w.jv[off + c] = mul(Rb, ap.jp[c]);
          w.jw[off + c] = mul(Rb, ap.jw[c]);
        }
        t = mul(Rb, tz);
      }
      if (g < nq) {
        visit(mass[s] * weights[g], p, t, w.jv, w.jw, ncols, false);
      } else {
        if (s == segments - 1 && payload > 0.0) visit(payload, p, t, w.jv, w.jw, ncols, true);
        // Advance the base.
        for (int j = 0; j < ncols; ++j) {
          w.jbv[j] = w.jv[j];
          w.jbw[j] = w.jw[j];
        }
        pb = p;
        Rb = (s == 0) ? ap.R : mul(Rb, ap.R);
      }
    }
  }
}

}  // namespace

void PccDynamics::evaluate_parts(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                 unsigned parts, DynamicsTerms& out) const {
  SOFTIK_CHECK_SIZE(q.size(), n_);
  const int n = n_;
  const bool want_m = (parts & kMass) != 0;
  const bool want_c = (parts & kCoriolisMatrix) != 0;
  const bool want_f = (parts & kCoriolisForce) != 0;
  const bool want_p = (parts & kMomentum) != 0;
  const bool rates = want_c || want_f;
  if (want_p) SOFTIK_CHECK_SIZE(qd.size(), n_);
  if (rates) SOFTIK_CHECK_SIZE(qd.size(), n_);
  if (out.M.rows() != n) {
    out.M.resize(n, n);
    out.C.resize(n, n);
    out.Cqd.resize(n);
    out.Mqd.resize(n);
    out.G.resize(n);
    out.K.resize(n);
  }
  if (want_m) out.M.setZero();
  out.G.setZero();
  if (want_c) out.C.setZero();
  if (want_f) out.Cqd.setZero();
  if (want_p) out.Mqd.setZero();
  double vg = 0.0;
  const double c_rot = 0.25 * params_.radius_m * params_.radius_m;
  const Eigen::Vector3d& g = gravity_local_;
  // Column scratch (values).
  thread_local std::vector<std::array<double, 6>> cols;  // Jv, Jw values
  thread_local std::vector<std::array<double, 12>> dcol; // Jvdot, Jwdot, b, a
  thread_local std::vector<double> tw;
  cols.resize(n);
  dcol.resize(n);
  tw.resize(n);

  auto accumulate = [&](double dm, const auto& p, const auto& t, const auto& jv, const auto& jw,
                        int ncols, bool point_mass) {
    const double tv[3] = {val(t[0]), val(t[1]), val(t[2])};
    vg -= dm * (g[0] * val(p[0]) + g[1] * val(p[1]) + g[2] * val(p[2]));
    const double rot = point_mass ? 0.0 : c_rot;
    for (int j = 0; j < ncols; ++j) {
      auto& cj = cols[j];
      for (int r = 0; r < 3; ++r) {
        cj[r] = val(jv[j][r]);
        cj[3 + r] = val(jw[j][r]);
      }
      tw[j] = tv[0] * cj[3] + tv[1] * cj[4] + tv[2] * cj[5];
      out.G[j] -= dm * (g[0] * cj[0] + g[1] * cj[1] + g[2] * cj[2]);
    }
    if (want_m) {
      for (int j = 0; j < ncols; ++j) {
        const auto& cj = cols[j];
        for (int k = 0; k <= j; ++k) {
          const auto& ck = cols[k];
          const double vv = cj[0] * ck[0] + cj[1] * ck[1] + cj[2] * ck[2];
          const double ww = cj[3] * ck[3] + cj[4] * ck[4] + cj[5] * ck[5];
          out.M(j, k) += dm * (vv + rot * (ww + tw[j] * tw[k]));
        }
      }
    }
    if (want_f || want_p) {
      // Velocities v = Jv qd, w = Jw qd of the slice.
      double v[3] = {0, 0, 0}, om[3] = {0, 0, 0};
      for (int j = 0; j < ncols; ++j) {
        const auto& cj = cols[j];
        for (int r = 0; r < 3; ++r) {
          v[r] += cj[r] * qd[j];
          om[r] += cj[3 + r] * qd[j];
        }
      }
      const double tom = tv[0] * om[0] + tv[1] * om[1] + tv[2] * om[2];
      if (want_p) {
        // (M qd)_j = dm [Jv_j . v + rot (Jw_j . w + tw_j (t . w))].
        for (int j = 0; j < ncols; ++j) {
          const auto& cj = cols[j];
          const double vv = cj[0] * v[0] + cj[1] * v[1] + cj[2] * v[2];
          const double ww = cj[3] * om[0] + cj[4] * om[1] + cj[5] * om[2];
          out.Mqd[j] += dm * (vv + rot * (ww + tw[j] * tom));
        }
      }
      if (want_f) {
        // C^T qd: with C(j, k) = dm [Jv_j . dJv_k + (I Jw_j) . dJw_k - (w x Jw_j) . (I Jw_k)],
        // sum_j qd_j C(j, k) = dm [v . dJv_k + (I w) . dJw_k] (the last term sums to w x w = 0).
        const double L[3] = {rot * (om[0] + tv[0] * tom), rot * (om[1] + tv[1] * tom),
                             rot * (om[2] + tv[2] * tom)};
        for (int k = 0; k < ncols; ++k) {
          double acc = 0.0;
          for (int r = 0; r < 3; ++r) acc += v[r] * der(jv[k][r]) + L[r] * der(jw[k][r]);
          out.Cqd[k] += dm * acc;
        }
      }
    }
    if (want_c) {
      // omega = Jw qd (values).
      double om[3] = {0, 0, 0};
      for (int j = 0; j < ncols; ++j)
        for (int r = 0; r < 3; ++r) om[r] += cols[j][3 + r] * qd[j];
      for (int j = 0; j < ncols; ++j) {
        auto& dj = dcol[j];
        const auto& cj = cols[j];
        for (int r = 0; r < 3; ++r) {
          dj[r] = der(jv[j][r]);
          dj[3 + r] = der(jw[j][r]);
          dj[6 + r] = rot * (cj[3 + r] + tv[r] * tw[j]);  // b = I Jw
        }
        // a = omega x Jw
        dj[9] = om[1] * cj[5] - om[2] * cj[4];
        dj[10] = om[2] * cj[3] - om[0] * cj[5];
        dj[11] = om[0] * cj[4] - om[1] * cj[3];
      }
      for (int j = 0; j < ncols; ++j) {
        const auto& cj = cols[j];
        const auto& dj = dcol[j];
        for (int k = 0; k < ncols; ++k) {
          const auto& dk = dcol[k];
          const double vv = cj[0] * dk[0] + cj[1] * dk[1] + cj[2] * dk[2];
          const double bw = dj[6] * dk[3] + dj[7] * dk[4] + dj[8] * dk[5];
          const double ab = dj[9] * dk[6] + dj[10] * dk[7] + dj[11] * dk[8];
          out.C(j, k) += dm * (vv + bw - ab);
        }
      }
    }
  };

  if (rates) {
    thread_local Work<Dual> w;
    sweep<Dual>(segments_, vps_, l0_, mass_, nodes_, weights_, params_.payload_kg, q, &qd, w,
                accumulate);
  } else {
    thread_local Work<double> w;
    sweep<double>(segments_, vps_, l0_, mass_, nodes_, weights_, params_.payload_kg, q, nullptr, w,
                  accumulate);
  }
  if (want_m) {
    for (int j = 0; j < n; ++j)
      for (int k = j + 1; k < n; ++k) out.M(j, k) = out.M(k, j);
  }
  out.gravity_energy = vg;
  elastic(q, out.K, &out.elastic_energy);
  if (want_m) out.kinetic = (qd.size() == n) ? 0.5 * qd.dot(out.M * qd) : 0.0;
}

void PccDynamics::elastic_segment(int s, double eps, double kx, double ky, double* K,
                                  double& energy) const {
  const double c = params_.asymmetry;
  const int m = params_.asymmetry_lobes;
  const double l0 = l0_[s];
  // Elongation: x = l0 eps (m), K_eps = l0 x k_e(x).
  double ue, ke;
  const double x = l0 * eps;
  stiffness_integral(x, params_.elongation, ue, ke);
  K[0] = l0 * x * ke;
  // Bending: beta = l0 |kappa|, U = A(beta, phi) I(beta).
  const double r = std::sqrt(kx * kx + ky * ky);
  const double beta = l0 * r;
  double ib, kb;
  stiffness_integral(beta, params_.bending, ib, kb);
  double sin_m = 0.0, cos_m = 0.0, cphi = 1.0, sphi = 0.0;
  if (r > 0.0) {
    cphi = kx / r;
    sphi = ky / r;
    // sin(m phi), cos(m phi) from (cos phi + i sin phi)^m: no atan2, sin or cos.
    double cr = 1.0, ci = 0.0;
    for (int i = 0; i < (m < 0 ? -m : m); ++i) {
      const double nr = cr * cphi - ci * sphi;
      ci = cr * sphi + ci * cphi;
      cr = nr;
    }
    cos_m = cr;
    sin_m = (m < 0) ? -ci : ci;
  }
  const double A = 1.0 + c * beta * (1.0 + sin_m);
  double dAx = 0.0, dAy = 0.0;
  if (r > 0.0) {
    dAx = c * l0 * ((1.0 + sin_m) * cphi - m * cos_m * sphi);
    dAy = c * l0 * ((1.0 + sin_m) * sphi + m * cos_m * cphi);
  }
  K[1] = A * l0 * l0 * kb * kx + ib * dAx;
  if (vps_ == 3) K[2] = A * l0 * l0 * kb * ky + ib * dAy;
  energy = ue + A * ib;
}

void PccDynamics::elastic(const Eigen::VectorXd& q, Eigen::VectorXd& K, double* energy) const {
  SOFTIK_CHECK_SIZE(q.size(), n_);
  if (K.size() != n_) K.resize(n_);
  double u_total = 0.0;
  for (int s = 0; s < segments_; ++s) {
    const int off = s * vps_;
    double u;
    elastic_segment(s, q[off], q[off + 1], (vps_ == 3) ? q[off + 2] : 0.0, K.data() + off, u);
    u_total += u;
  }
  if (energy) *energy = u_total;
}

void PccDynamics::elastic_jacobian(const Eigen::VectorXd& q, Eigen::MatrixXd& dK,
                                   const Eigen::VectorXd* K_at_q) const {
  dK.setZero(n_, n_);
  double u;
  for (int s = 0; s < segments_; ++s) {
    const int off = s * vps_;
    double x[3] = {q[off], q[off + 1], (vps_ == 3) ? q[off + 2] : 0.0};
    for (int c = 0; c < vps_; ++c) {
      const int j = off + c;
      double kp[3] = {0, 0, 0}, km[3] = {0, 0, 0};
      if (K_at_q) {
        // Forward differences from the given K(q).
        const double h = 1e-7 * (1.0 + std::abs(q[j]));
        x[c] = q[j] + h;
        elastic_segment(s, x[0], x[1], x[2], kp, u);
        x[c] = q[j];
        for (int r = 0; r < vps_; ++r) dK(off + r, j) = (kp[r] - (*K_at_q)[off + r]) / h;
        continue;
      }
      const double h = 1e-6 * (1.0 + std::abs(q[j]));
      x[c] = q[j] + h;
      elastic_segment(s, x[0], x[1], x[2], kp, u);
      x[c] = q[j] - h;
      elastic_segment(s, x[0], x[1], x[2], km, u);
      x[c] = q[j];
      for (int r = 0; r < vps_; ++r) dK(off + r, j) = (kp[r] - km[r]) / (2.0 * h);
    }
  }
}

Eigen::Vector3d PccDynamics::tip_position_m(const Eigen::VectorXd& q) const {
  SOFTIK_CHECK_SIZE(q.size(), n_);
  Work<double> w;
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();
  // Reuse the sweep with a zero-mass payload visit at the tip only.
  std::vector<double> none_n, none_w;
  sweep<double>(segments_, vps_, l0_, mass_, none_n, none_w, 1.0, q, nullptr, w,
                [&](double, const auto& p, const auto&, const auto&, const auto&, int, bool) {
                  tip = Eigen::Vector3d(p[0], p[1], p[2]);
                });
  return base_ * tip;
}

}  // namespace softik::core
