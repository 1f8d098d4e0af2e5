// PCC dynamics: backbone kinematics with time derivatives (dual numbers), mass quadrature, closed-
// form hyperelastic forces. See dynamics.hpp for the model and conventions.
#include "core/dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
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

// The arc functions a sweep needs at u, lifted to the scalar type: E1, E2, E3 and E1', E2'
// (values; with their time derivatives for Dual, which need E1'', E2'' and E3').
template <class T>
struct ArcE {
  T E1, E2, E3, E1p, E2p;
};

inline void arc_series_values(double u, bool second, double e[3][3]);

inline void arc_lift(double u, ArcE<double>& e) {
  double v[3][3];
  arc_series_values(u, false, v);
  e = {v[0][0], v[1][0], v[2][0], v[0][1], v[1][1]};
}
inline void arc_lift(Dual u, ArcE<Dual>& e) {
  double v[3][3];
  arc_series_values(u.v, true, v);
  e.E1 = {v[0][0], v[0][1] * u.d};
  e.E2 = {v[1][0], v[1][1] * u.d};
  e.E3 = {v[2][0], v[2][1] * u.d};
  e.E1p = {v[0][1], v[0][2] * u.d};
  e.E2p = {v[1][1], v[1][2] * u.d};
}

// One point of a segment's arc in the segment's base frame: position, tangent t = R e_z, the
// Jacobian columns (position and spatial angular velocity) for (eps, kx, ky), and at the tip
// the rotation. Closed forms of R = I + E1 [v]x + E2 [v]x^2 and of the left Jacobian
// J_l x = x + E2 v x x + E3 (v (v.x) - u x) for v = a (-ky, kx, 0), u = |v|^2:
//   R = [[1 - b kx^2, -b kx ky, s kx], [-b kx ky, 1 - b ky^2, s ky], [-s kx, -s ky, 1 - E2 u]],
//   b = a^2 E2, s = a E1;  dv/deps = v / (1 + eps) so Jw_eps = dv/deps (J_l v = v);
//   Jw_kx = J_l (0, a, 0) = (-f kx ky, a - f ky^2, -b ky), Jw_ky = J_l (-a, 0, 0) =
//   (f kx^2 - a, f kx ky, b kx), f = a^3 E3.
// The rotational parts (t, Jw) only when with_w, R only at the tip.
template <class T>
struct ArcPoint {
  V3<T> p, t;
  M3<T> R;
  V3<T> jp[3], jw[3];
};

template <class T>
void arc_point(double sigma, double l0, const T& eps, const T& kx, const T& ky, ArcPoint<T>& out,
               bool with_w, bool tip) {
  const double dadeps = sigma * l0;
  const T a = dadeps * (1.0 + eps);
  const T a2 = a * a;
  const T kxx = kx * kx, kyy = ky * ky, kxy = kx * ky;
  const T u = a2 * (kxx + kyy);
  ArcE<T> e;
  arc_lift(u, e);
  const T b = a2 * e.E2;
  const T a3 = a2 * a;
  // Position and its partials: p = (kx b, ky b, a E1);
  // dp/deps = dadeps (2 a kx s2, 2 a ky s2, E1 + 2 u E1'), s2 = E2 + u E2';
  // dp/dkx = (b + d kx^2, d kx ky, g kx), dp/dky = (d kx ky, b + d ky^2, g ky), d = 2 a^4 E2',
  // g = 2 a^3 E1'.
  out.p = {kx * b, ky * b, a * e.E1};
  const T c0 = (2.0 * dadeps) * a * (e.E2 + u * e.E2p);
  out.jp[0] = {c0 * kx, c0 * ky, dadeps * (e.E1 + 2.0 * u * e.E1p)};
  const T d = 2.0 * (a2 * a2) * e.E2p;
  const T dxy = d * kxy;
  const T gk = 2.0 * a3 * e.E1p;
  out.jp[1] = {b + d * kxx, dxy, gk * kx};
  out.jp[2] = {dxy, b + d * kyy, gk * ky};
  if (!with_w && !tip) return;
  const T s = a * e.E1;
  const T cz = 1.0 - e.E2 * u;
  out.t = {s * kx, s * ky, cz};
  const T f = a3 * e.E3;
  const T fxy = f * kxy;
  out.jw[0] = {-(dadeps * ky), dadeps * kx, T{}};
  out.jw[1] = {-fxy, a - f * kyy, -(b * ky)};
  out.jw[2] = {f * kxx - a, fxy, b * kx};
  if (!tip) return;
  const T bxy = b * kxy;
  out.R = {V3<T>{1.0 - b * kxx, -bxy, out.t[0]}, V3<T>{-bxy, 1.0 - b * kyy, out.t[1]},
           V3<T>{-out.t[0], -out.t[1], cz}};
}

// The same arc for planar robots (ky = 0): everything lies in the local x-z plane and turns
// about y. p, t and the position columns are (x, z) pairs, Jw is the y component; R (tip) acts
// on (x, z). Same operations as arc_point with ky = 0, so the two agree to rounding.
template <class T>
using V2 = std::array<T, 2>;

template <class T>
struct ArcPoint2 {
  V2<T> p, t;
  std::array<V2<T>, 2> R;  // R[r][c], rows/columns (x, z)
  V2<T> jp[2];
  T jw[2];
};

template <class T>
void arc_point2(double sigma, double l0, const T& eps, const T& k, ArcPoint2<T>& out, bool tip) {
  const double dadeps = sigma * l0;
  const T a = dadeps * (1.0 + eps);
  const T a2 = a * a;
  const T kk = k * k;
  const T u = a2 * kk;
  ArcE<T> e;
  arc_lift(u, e);
  const T b = a2 * e.E2;
  const T a3 = a2 * a;
  out.p = {k * b, a * e.E1};
  const T c0 = (2.0 * dadeps) * a * (e.E2 + u * e.E2p);
  out.jp[0] = {c0 * k, dadeps * (e.E1 + 2.0 * u * e.E1p)};
  const T d = 2.0 * (a2 * a2) * e.E2p;
  const T gk = 2.0 * a3 * e.E1p;
  out.jp[1] = {b + d * kk, gk * k};
  const T s = a * e.E1;
  const T cz = 1.0 - e.E2 * u;
  out.t = {s * k, cz};
  out.jw[0] = dadeps * k;
  out.jw[1] = a;
  if (tip) out.R = {V2<T>{1.0 - b * kk, out.t[0]}, V2<T>{-out.t[0], cz}};
}

// int_0^x (c0 + c1 (tanh^2(c2 s) - 1)) s ds (when energy is given), the integrand's stiffness
// k(x) = c0 + c1 (tanh^2(c2 x) - 1) and, when dk is given, k'(x) = 2 c1 c2 tanh (1 - tanh^2).
// tanh and ln cosh (overflow-free) share one expm1.
void stiffness_integral(double x, const std::array<double, 3>& c, double* energy, double& k,
                        double* dk = nullptr) {
  const double y = c[2] * x;
  const double ay = std::abs(y);
  const double em = std::expm1(-2.0 * ay);  // e^(-2|y|) - 1
  const double tha = -em / (2.0 + em);       // tanh |y|
  const double th = (y < 0.0) ? -tha : tha;
  k = c[0] + c[1] * (th * th - 1.0);
  if (dk) *dk = 2.0 * c[1] * c[2] * th * (1.0 - th * th);
  if (!energy) return;
  // B(x) = x tanh(c x)/c - ln cosh(c x)/c^2 = x^2 (1/2 - y^2/4 + y^4/9 - 17 y^6/360
  // + 31 y^8/1575 - 7601 y^10/935550 + ...), y = c x (the y^2n coefficient of y tanh y times
  // 1 - 1/(2n)). The closed form cancels for small |y| (ln cosh y ~ y^2/2 from |y| + ln(...) -
  // ln 2: relative error ~1e-16/y^2), so the series is used below |y| = 0.1, where its remainder
  // is below 7e-15 relative.
  double b;
  if (ay < 0.1) {
    const double y2 = y * y;
    b = x * x *
        (0.5 + y2 * (-0.25 + y2 * (1.0 / 9.0 + y2 * (-17.0 / 360.0 +
                                                     y2 * (31.0 / 1575.0 - y2 * (7601.0 / 935550.0))))));
  } else {
    // ln cosh y = |y| + ln(1 + e^(-2|y|)) - ln 2, the log of 2 + em in [1, 2] (no log1p needed).
    const double log_cosh = ay + std::log(2.0 + em) - std::numbers::ln2;
    b = x * th / c[2] - log_cosh / (c[2] * c[2]);
  }
  *energy = 0.5 * c[0] * x * x - c[1] * b;
}

template <class T>
struct Work {
  std::vector<V3<T>> jbv, jbw;  // base frame Jacobian columns of the current segment
  std::vector<V3<T>> jv, jw;    // point Jacobian columns
};

// Planar robots: (x, z) position columns and the y angular column.
template <class T>
struct Work2 {
  std::vector<V2<T>> jbv, jv;
  std::vector<T> jbw, jw;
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

// Horner on coefficients c[0..Top] at u, fully unrolled (Top is a constant).
template <int Top, int Low>
inline double horner(const double* c, double u) {
  double f = c[Top];
  for (int j = Top - 1; j >= Low; --j) f = f * u + c[j];
  return f;
}

// E2, E3 and their derivatives by series; E1 = 1 - u E3 (sin x / x = 1 - (x - sin x)/x), so
// E1' = -(E3 + u E3'), E1'' = -(2 E3' + u E3''): two fewer series, no cancellation (u E3 <= 1/6).
template <int Top>
inline void arc_series_fixed(double u, bool second, double e[3][3]) {
  for (int k = 1; k < 3; ++k) {
    e[k][0] = horner<Top, 0>(kArcSeries.f[k], u);
    e[k][1] = horner<Top, 1>(kArcSeries.fp[k], u);
  }
  e[0][0] = 1.0 - u * e[2][0];
  e[0][1] = -(e[2][0] + u * e[2][1]);
  if (second) {
    e[1][2] = horner<Top, 2>(kArcSeries.fpp[1], u);
    const double e3pp = horner<Top, 2>(kArcSeries.fpp[2], u);
    e[0][2] = -(2.0 * e[2][1] + u * e3pp);
  }
}

// E_k and E_k' (k = 1, 2, 3) and, when second, E1'' and E2'' (E3'' is never needed): the part of
// arc_functions a sweep uses, same series and closed forms.
inline void arc_series_values(double u, bool second, double e[3][3]) {
  if (u < 0.25) {
    arc_series_fixed<8>(u, second, e);
  } else if (u < 1.0) {
    arc_series_fixed<12>(u, second, e);
  } else {
    std::array<std::array<double, 3>, 3> full;
    arc_functions(u, full);
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) e[k][i] = full[k][i];
  }
}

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
  c_rot_ = 0.25 * params.radius_m * params.radius_m;
  if (segments_ == 1 && vps_ == 3) {
    // The one-segment kernel's lanes: the quadrature points, the payload's tip, zero padding.
    for (std::size_t g = 0; g < nodes_.size(); ++g) {
      lane_sg_.push_back(nodes_[g] * l0_[0]);
      lane_dm_.push_back(mass_[0] * weights_[g]);
      lane_rot_.push_back(c_rot_);
    }
    if (params.payload_kg > 0.0) {
      lane_sg_.push_back(l0_[0]);
      lane_dm_.push_back(params.payload_kg);
      lane_rot_.push_back(0.0);
    }
    for (double x : lane_sg_) lane_sg_max_ = std::max(lane_sg_max_, x);
    while (lane_sg_.size() % 4 != 0) {
      lane_sg_.push_back(0.0);
      lane_dm_.push_back(0.0);
      lane_rot_.push_back(0.0);
    }
  }
  damping_.resize(n_);
  for (int i = 0; i < segments_; ++i) {
    damping_[i * vps_] = params.damping_elongation;
    for (int c = 1; c < vps_; ++c) damping_[i * vps_ + c] = params.damping_bending;
  }
}


namespace {

// Coordinate idx of q as the sweep's scalar: a value, or (Dual) the value with its rate qd[idx]
// (0 without qd).
template <class T>
T seed_value(const Eigen::VectorXd& q, const Eigen::VectorXd* qd, int idx) {
  if constexpr (std::is_same_v<T, Dual>) {
    return Dual{q[idx], qd ? (*qd)[idx] : 0.0};
  } else {
    return q[idx];
  }
}

// The shared kinematic sweep of 3D segments (planar robots with the Coriolis matrix too): calls
// visit(weight_mass, point, tangent, Jv, Jw, ncols, point_mass) for every quadrature point and,
// with the payload, the tip. T = double (values) or Dual (with rates along qd). The tangent and
// Jw are only computed when with_w (rotational inertia); tips always have them (the next base).
// kCols > 0: one segment of kCols variables, so that the column loops (here and in visit, which
// gets ncols as a compile-time constant) have constant trip counts and unroll.
template <class T, int kCols = 0, class Visit>
void sweep(int segments, int vps, const std::vector<double>& l0, const std::vector<double>& mass,
           const std::vector<double>& nodes, const std::vector<double>& weights, double payload,
           const Eigen::VectorXd& q, const Eigen::VectorXd* qd, bool with_w, Work<T>& w,
           Visit&& visit) {
  const int n = segments * vps;
  w.jbv.resize(n);
  w.jbw.resize(n);
  w.jv.resize(n);
  w.jw.resize(n);
  M3<T> Rb;
  V3<T> pb = {T{}, T{}, T{}};
  ArcPoint<T> ap;
  auto seed = [&](int idx) { return seed_value<T>(q, qd, idx); };
  const int nq = static_cast<int>(nodes.size());
  if constexpr (kCols > 0) {
    segments = 1;
    vps = kCols;
  }
  auto cols_arg = [](int ncols) {
    if constexpr (kCols > 0) {
      return std::integral_constant<int, kCols>{};
    } else {
      return ncols;
    }
  };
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
      const bool rot = with_w || tip;
      arc_point(sigma, l0[s], eps, kx, ky, ap, with_w, tip);
      if (s == 0 && g < nq) {
        // The base frame is the identity at rest: the arc point is the point (no copies).
        visit(mass[s] * weights[g], ap.p, ap.t, ap.jp, ap.jw, cols_arg(ncols), false);
        continue;
      }
      V3<T> p{}, t{};
      if (s == 0) {
        p = ap.p;
        t = ap.t;
        for (int c = 0; c < vps; ++c) {
          w.jv[c] = ap.jp[c];
          if (rot) w.jw[c] = ap.jw[c];
        }
      } else {
        // p = pb + Rb p_loc; earlier columns Jv_j = Jvb_j + Jwb_j x (Rb p_loc), Jw_j = Jwb_j;
        // own columns rotated into the robot's base frame.
        const V3<T> r = mul(Rb, ap.p);
        p = {pb[0] + r[0], pb[1] + r[1], pb[2] + r[2]};
        for (int j = 0; j < off; ++j) {
          const V3<T> wr = cross(w.jbw[j], r);
          w.jv[j] = {w.jbv[j][0] + wr[0], w.jbv[j][1] + wr[1], w.jbv[j][2] + wr[2]};
          if (rot) w.jw[j] = w.jbw[j];
        }
        for (int c = 0; c < vps; ++c) {
          w.jv[off + c] = mul(Rb, ap.jp[c]);
          if (rot) w.jw[off + c] = mul(Rb, ap.jw[c]);
        }
        if (rot) t = mul(Rb, ap.t);
      }
      if (g < nq) {
        visit(mass[s] * weights[g], p, t, w.jv, w.jw, cols_arg(ncols), false);
      } else {
        if (s == segments - 1 && payload > 0.0)
          visit(payload, p, t, w.jv, w.jw, cols_arg(ncols), true);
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

// The sweep of planar robots in their bending plane: 2D positions (x, z), rotations about y.
// With ky = 0 the 3D sweep's y position, x/z angular components and the tangent's y vanish
// exactly, so this is the same computation without them (Jv_j = Jvb_j + Jwb_j (rz, -rx)).
// visit(weight_mass, point, tangent, Jv, Jw, ncols, point_mass).
template <class T, class Visit>
void sweep2(int segments, const std::vector<double>& l0, const std::vector<double>& mass,
            const std::vector<double>& nodes, const std::vector<double>& weights, double payload,
            const Eigen::VectorXd& q, const Eigen::VectorXd* qd, Work2<T>& w, Visit&& visit) {
  const int n = segments * 2;
  w.jbv.resize(n);
  w.jbw.resize(n);
  w.jv.resize(n);
  w.jw.resize(n);
  std::array<V2<T>, 2> Rb{};  // set at the first segment's tip before any use
  V2<T> pb = {T{}, T{}};
  ArcPoint2<T> ap{};
  auto seed = [&](int idx) { return seed_value<T>(q, qd, idx); };
  auto rotate = [&](const V2<T>& x) -> V2<T> {
    return {Rb[0][0] * x[0] + Rb[0][1] * x[1], Rb[1][0] * x[0] + Rb[1][1] * x[1]};
  };
  const int nq = static_cast<int>(nodes.size());
  for (int s = 0; s < segments; ++s) {
    const int off = s * 2;
    const int ncols = off + 2;
    const T eps = seed(off);
    const T k = seed(off + 1);
    const int last = (s == segments - 1 && payload <= 0.0) ? nq - 1 : nq;
    for (int g = 0; g <= last; ++g) {
      const double sigma = (g < nq) ? nodes[g] : 1.0;
      const bool tip = g == nq;
      arc_point2(sigma, l0[s], eps, k, ap, tip);
      V2<T> p, t;
      if (s == 0) {
        p = ap.p;
        t = ap.t;
        for (int c = 0; c < 2; ++c) {
          w.jv[c] = ap.jp[c];
          w.jw[c] = ap.jw[c];
        }
      } else {
        const V2<T> r = rotate(ap.p);
        p = {pb[0] + r[0], pb[1] + r[1]};
        for (int j = 0; j < off; ++j) {
          w.jv[j] = {w.jbv[j][0] + w.jbw[j] * r[1], w.jbv[j][1] - w.jbw[j] * r[0]};
          w.jw[j] = w.jbw[j];
        }
        for (int c = 0; c < 2; ++c) {
          w.jv[off + c] = rotate(ap.jp[c]);
          w.jw[off + c] = ap.jw[c];
        }
        t = rotate(ap.t);
      }
      if (g < nq) {
        visit(mass[s] * weights[g], p, t, w.jv, w.jw, ncols, false);
      } else {
        if (s == segments - 1 && payload > 0.0) visit(payload, p, t, w.jv, w.jw, ncols, true);
        for (int j = 0; j < ncols; ++j) {
          w.jbv[j] = w.jv[j];
          w.jbw[j] = w.jw[j];
        }
        pb = p;
        if (s == 0) {
          Rb = ap.R;
        } else {
          const auto R0 = Rb;
          for (int r = 0; r < 2; ++r)
            for (int c = 0; c < 2; ++c) Rb[r][c] = R0[r][0] * ap.R[0][c] + R0[r][1] * ap.R[1][c];
        }
      }
    }
  }
}

}  // namespace

namespace {

// ---- one 3D segment, four points at a time ---------------------------------------------------
// The single-segment robot (one bellow actuator) is the common case and its simulation's hot
// loop. Its quadrature points (and the payload's tip) are independent given q, so they are
// evaluated four at a time as the lanes of a GCC/Clang vector (two SSE2 operations each on
// baseline x86-64, one where AVX is enabled), with arc_point's formulas and the sweep's
// accumulation written out for one segment (base frame = identity) and their time derivatives
// along qd by hand instead of Dual numbers. Each lane keeps its own sums, added in lane order at
// the end: deterministic, and equal to the generic sweep to rounding
// (PccDynamics.OneSegmentKernelMatchesTheGenericSweep).
typedef double V4 __attribute__((vector_size(32)));
#define SOFTIK_KERNEL __attribute__((always_inline)) inline
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__AVX2__)
#define SOFTIK_HAVE_AVX2_DISPATCH 1
#else
#define SOFTIK_HAVE_AVX2_DISPATCH 0
#endif

// Everything here is internal and inlined, so GCC's note that passing a V4 by value has a
// different ABI with and without AVX does not apply.
// (Its templates are instantiated at the end of the file, hence no pop.)
#pragma GCC diagnostic ignored "-Wpsabi"

SOFTIK_KERNEL void load4(const double* p, V4& v) { __builtin_memcpy(&v, p, sizeof v); }
SOFTIK_KERNEL double lane_sum(const V4& v) { return ((v[0] + v[1]) + v[2]) + v[3]; }

template <int Top, int Low>
SOFTIK_KERNEL void horner4(const double* c, const V4& u, V4& f) {
  f = V4{} + c[Top];
  for (int j = Top - 1; j >= Low; --j) f = f * u + c[j];
}

// The arc functions of four lanes: E1, E2, E3, E1', E2', E3' and, when Second, E1'', E2''
// (arc_series_fixed's series; Top = 0: lane by lane through arc_series_values, closed forms
// for u >= 1).
struct ArcE4 {
  V4 E1, E2, E3, E1p, E2p, E3p, E1pp, E2pp;
};

// sum_{j=Low}^{8} c[j] u^(j-Low) by Estrin's scheme (u2 = u^2, u4 = u^4, u8 = u^8): a chain of
// ~6 operations instead of Horner's 16 (the series are latency-bound in the serial Newton loop).
template <int Low>
SOFTIK_KERNEL void estrin8(const double* c, const V4& u, const V4& u2, const V4& u4, const V4& u8,
                           V4& f) {
  const double* d = c + Low;  // d[0 .. 8 - Low]
  const V4 p01 = d[0] + d[1] * u, p23 = d[2] + d[3] * u;
  const V4 lo = p01 + p23 * u2;
  if constexpr (Low == 0) {  // degree 8
    const V4 hi = (d[4] + d[5] * u) + (d[6] + d[7] * u) * u2;
    f = (lo + hi * u4) + d[8] * u8;
  } else if constexpr (Low == 1) {  // degree 7
    const V4 hi = (d[4] + d[5] * u) + (d[6] + d[7] * u) * u2;
    f = lo + hi * u4;
  } else {  // degree 6
    const V4 hi = (d[4] + d[5] * u) + d[6] * u2;
    f = lo + hi * u4;
  }
}

template <int Top, bool Second>
SOFTIK_KERNEL void arc_series4(const V4& u, ArcE4& e) {
  if constexpr (Top == 8) {
    const V4 u2 = u * u, u4 = u2 * u2, u8 = u4 * u4;
    estrin8<0>(kArcSeries.f[1], u, u2, u4, u8, e.E2);
    estrin8<1>(kArcSeries.fp[1], u, u2, u4, u8, e.E2p);
    estrin8<0>(kArcSeries.f[2], u, u2, u4, u8, e.E3);
    estrin8<1>(kArcSeries.fp[2], u, u2, u4, u8, e.E3p);
    e.E1 = 1.0 - u * e.E3;
    e.E1p = -(e.E3 + u * e.E3p);
    if constexpr (Second) {
      V4 E3pp;
      estrin8<2>(kArcSeries.fpp[1], u, u2, u4, u8, e.E2pp);
      estrin8<2>(kArcSeries.fpp[2], u, u2, u4, u8, E3pp);
      e.E1pp = -(2.0 * e.E3p + u * E3pp);
    }
  } else if constexpr (Top > 0) {
    horner4<Top, 0>(kArcSeries.f[1], u, e.E2);
    horner4<Top, 1>(kArcSeries.fp[1], u, e.E2p);
    horner4<Top, 0>(kArcSeries.f[2], u, e.E3);
    horner4<Top, 1>(kArcSeries.fp[2], u, e.E3p);
    e.E1 = 1.0 - u * e.E3;
    e.E1p = -(e.E3 + u * e.E3p);
    if constexpr (Second) {
      V4 E3pp;
      horner4<Top, 2>(kArcSeries.fpp[1], u, e.E2pp);
      horner4<Top, 2>(kArcSeries.fpp[2], u, E3pp);
      e.E1pp = -(2.0 * e.E3p + u * E3pp);
    }
  } else {
    for (int l = 0; l < 4; ++l) {
      std::array<std::array<double, 3>, 3> f;
      if (u[l] < 1.0) {
        double v[3][3] = {};
        arc_series_values(u[l], Second, v);
        for (int k = 0; k < 3; ++k)
          for (int i = 0; i < 3; ++i) f[k][i] = v[k][i];
      } else {
        arc_functions(u[l], f);
      }
      e.E1[l] = f[0][0];
      e.E2[l] = f[1][0];
      e.E3[l] = f[2][0];
      e.E1p[l] = f[0][1];
      e.E2p[l] = f[1][1];
      e.E3p[l] = f[2][1];
      e.E1pp[l] = f[0][2];
      e.E2pp[l] = f[1][2];
    }
  }
}

// Per-lane sums of one segment's points: V_g, G, M's lower triangle (00 10 20 11 21 22), M qd,
// C^T qd.
struct OneSums {
  V4 vg, G[3], M[6], Mqd[3], Cqd[3];
};

SOFTIK_KERNEL V4 dot3(const V4* x, const V4* y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; }

// One chunk of four lanes: arc positions sg = sigma l0, masses dm and rotational factors rot
// (0 for the payload's point mass; dm = 0 pads). q = (eps, kx, ky) and qd its rate. Rates: M qd
// and C^T qd (the Dual parts); WithW: the rotational terms; WantM: the mass matrix.
template <int Top, bool Rates, bool WithW, bool WantM>
SOFTIK_KERNEL void one_segment_chunk(const V4& sg, const V4& dm, const V4& rot, const double* q,
                              const double* qd, const double* g, OneSums& S) {
  const double eps = q[0], kx = q[1], ky = q[2];
  const double kxx = kx * kx, kyy = ky * ky, kxy = kx * ky, k2 = kxx + kyy;
  const V4 a = sg * (1.0 + eps);
  const V4 a2 = a * a;
  const V4 u = a2 * k2;
  ArcE4 e;
  arc_series4<Top, Rates>(u, e);
  const V4 b = a2 * e.E2;
  const V4 a3 = a2 * a;
  const V4 a4 = a2 * a2;
  // Position p = (kx b, ky b, a E1) and its columns (arc_point).
  const V4 p[3] = {kx * b, ky * b, a * e.E1};
  const V4 s2 = e.E2 + u * e.E2p;
  const V4 c0 = (2.0 * sg) * a * s2;
  const V4 e1s = e.E1 + 2.0 * u * e.E1p;
  const V4 d = 2.0 * a4 * e.E2p;
  const V4 dxy = d * kxy;
  const V4 gk = 2.0 * a3 * e.E1p;
  const V4 jv[3][3] = {{c0 * kx, c0 * ky, sg * e1s},
                       {b + d * kxx, dxy, gk * kx},
                       {dxy, b + d * kyy, gk * ky}};
  S.vg -= dm * (g[0] * p[0] + g[1] * p[1] + g[2] * p[2]);
  for (int j = 0; j < 3; ++j)
    S.G[j] -= dm * (g[0] * jv[j][0] + g[1] * jv[j][1] + g[2] * jv[j][2]);
  if constexpr (WithW) {
    // Tangent and angular columns.
    const V4 s = a * e.E1;
    const V4 cz = 1.0 - e.E2 * u;
    const V4 t[3] = {s * kx, s * ky, cz};
    const V4 f = a3 * e.E3;
    const V4 fxy = f * kxy;
    const V4 jw[3][3] = {{-(sg * ky), sg * kx, V4{}},
                         {-fxy, a - f * kyy, -(b * ky)},
                         {f * kxx - a, fxy, b * kx}};
    V4 tw[3];
    for (int j = 0; j < 3; ++j) tw[j] = dot3(t, jw[j]);
    if constexpr (WantM) {
      int idx = 0;
      for (int k = 0; k < 3; ++k) {
        const V4 twk = rot * tw[k];
        for (int j = k; j < 3; ++j, ++idx) {
          const V4 vv = dot3(jv[j], jv[k]);
          const V4 ww = dot3(jw[j], jw[k]);
          S.M[idx] += dm * (vv + (rot * ww + tw[j] * twk));
        }
      }
    }
    if constexpr (Rates) {
      // Time derivatives along qd of everything above (what the Dual sweep carries).
      const double de = qd[0], dkx = qd[1], dky = qd[2];
      const double dkxx = 2.0 * kx * dkx, dkyy = 2.0 * ky * dky, dkxy = dkx * ky + kx * dky;
      const double dk2 = dkxx + dkyy;
      const V4 da = sg * de;
      const V4 da2 = 2.0 * a * da;
      const V4 du = da2 * k2 + a2 * dk2;
      const V4 dE1 = e.E1p * du, dE2 = e.E2p * du, dE3 = e.E3p * du;
      const V4 dE1p = e.E1pp * du, dE2p = e.E2pp * du;
      const V4 db = da2 * e.E2 + a2 * dE2;
      const V4 da3 = da2 * a + a2 * da;
      const V4 da4 = 2.0 * a2 * da2;
      // v = dp/dt.
      const V4 v[3] = {dkx * b + kx * db, dky * b + ky * db, da * e.E1 + a * dE1};
      const V4 ds2 = dE2 + du * e.E2p + u * dE2p;
      const V4 dc0 = (2.0 * sg) * (da * s2 + a * ds2);
      const V4 de1s = dE1 + 2.0 * (du * e.E1p + u * dE1p);
      const V4 dd = 2.0 * (da4 * e.E2p + a4 * dE2p);
      const V4 ddxy = dd * kxy + d * dkxy;
      const V4 dgk = 2.0 * (da3 * e.E1p + a3 * dE1p);
      const V4 djv[3][3] = {{dc0 * kx + c0 * dkx, dc0 * ky + c0 * dky, sg * de1s},
                            {db + dd * kxx + d * dkxx, ddxy, dgk * kx + gk * dkx},
                            {ddxy, db + dd * kyy + d * dkyy, dgk * ky + gk * dky}};
      const V4 df = da3 * e.E3 + a3 * dE3;
      const V4 dfxy = df * kxy + f * dkxy;
      const V4 djw[3][3] = {{-(sg * dky), sg * dkx, V4{}},
                            {-dfxy, da - (df * kyy + f * dkyy), -(db * ky + b * dky)},
                            {df * kxx + f * dkxx - da, dfxy, db * kx + b * dkx}};
      // Angular velocity w = Jw qd, angular momentum per unit mass L = rot (w + t (t . w)).
      V4 om[3];
      for (int r = 0; r < 3; ++r) om[r] = jw[0][r] * de + jw[1][r] * dkx + jw[2][r] * dky;
      const V4 tom = dot3(t, om);
      const V4 L[3] = {rot * (om[0] + t[0] * tom), rot * (om[1] + t[1] * tom),
                       rot * (om[2] + t[2] * tom)};
      for (int j = 0; j < 3; ++j) {
        S.Mqd[j] += dm * (dot3(jv[j], v) + dot3(jw[j], L));
        S.Cqd[j] += dm * (dot3(v, djv[j]) + dot3(L, djw[j]));
      }
    }
  }
}

// All lanes of a one-segment robot; Top picked from the largest u.
template <int Top, bool Rates, bool WithW, bool WantM>
SOFTIK_KERNEL void one_segment_lanes(const std::vector<double>& sg, const std::vector<double>& dm,
                       const std::vector<double>& rot, const double* q, const double* qd,
                       const double* g, OneSums& S) {
  for (std::size_t c = 0; c < sg.size(); c += 4) {
    V4 sg4, dm4, rot4;
    load4(&sg[c], sg4);
    load4(&dm[c], dm4);
    load4(&rot[c], rot4);
    one_segment_chunk<Top, Rates, WithW, WantM>(sg4, dm4, rot4, q, qd, g, S);
  }
}

template <bool Rates, bool WithW, bool WantM>
SOFTIK_KERNEL void one_segment_series(double u_max, const std::vector<double>& sg,
                          const std::vector<double>& dm, const std::vector<double>& rot,
                          const double* q, const double* qd, const double* g, OneSums& S) {
  if (u_max < 0.25) {
    one_segment_lanes<8, Rates, WithW, WantM>(sg, dm, rot, q, qd, g, S);
  } else if (u_max < 1.0) {
    one_segment_lanes<12, Rates, WithW, WantM>(sg, dm, rot, q, qd, g, S);
  } else {
    one_segment_lanes<0, Rates, WithW, WantM>(sg, dm, rot, q, qd, g, S);
  }
}

// The kernel compiled twice: for the baseline (SSE2) and, picked at run time where the CPU has
// it, for AVX2 (one instruction per V4 operation instead of two). AVX2 alone, without FMA, does
// the same IEEE multiplications and additions in the same order: both give the same bits.
template <bool Rates, bool WithW, bool WantM>
void one_segment_baseline(double u_max, const std::vector<double>& sg,
                          const std::vector<double>& dm, const std::vector<double>& rot,
                          const double* q, const double* qd, const double* g, OneSums& S) {
  one_segment_series<Rates, WithW, WantM>(u_max, sg, dm, rot, q, qd, g, S);
}

#if SOFTIK_HAVE_AVX2_DISPATCH
template <bool Rates, bool WithW, bool WantM>
__attribute__((target("avx2"))) void one_segment_avx2(double u_max, const std::vector<double>& sg,
                                                      const std::vector<double>& dm,
                                                      const std::vector<double>& rot,
                                                      const double* q, const double* qd,
                                                      const double* g, OneSums& S) {
  one_segment_series<Rates, WithW, WantM>(u_max, sg, dm, rot, q, qd, g, S);
}
#endif

template <bool Rates, bool WithW, bool WantM>
void one_segment_dispatch(double u_max, const std::vector<double>& sg,
                          const std::vector<double>& dm, const std::vector<double>& rot,
                          const double* q, const double* qd, const double* g, OneSums& S) {
#if SOFTIK_HAVE_AVX2_DISPATCH
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) {
    one_segment_avx2<Rates, WithW, WantM>(u_max, sg, dm, rot, q, qd, g, S);
    return;
  }
#endif
  one_segment_baseline<Rates, WithW, WantM>(u_max, sg, dm, rot, q, qd, g, S);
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
  const bool energies = (parts & kForcesOnly) == 0;
  // Rates (the Dual sweep) for C, C^T qd and M qd: the slice velocity v = Jv qd is then the
  // rate of its position.
  const bool rates = want_c || want_f || want_p;
  const bool with_w = want_m || rates;  // rotational inertia terms
  if (rates) SOFTIK_CHECK_SIZE(qd.size(), n_);
  if (out.M.rows() != n) {
    out.M.resize(n, n);
    out.C.resize(n, n);
    out.Cqd.resize(n);
    out.Mqd.resize(n);
    out.G.resize(n);
    out.K.resize(n);
  }
  const bool one_segment = !lane_sg_.empty() && !want_c;  // the kernel writes what it fills
  if (!one_segment) {
    if (want_m) out.M.setZero();
    out.G.setZero();
    if (want_c) out.C.setZero();
    if (want_f) out.Cqd.setZero();
    if (want_p) out.Mqd.setZero();
  }
  double vg = 0.0;
  const double c_rot = c_rot_;
  const Eigen::Vector3d& g = gravity_local_;
  double* M = out.M.data();  // column-major n x n: M(j, k) = M[j + n k]
  double* G = out.G.data();

  if (one_segment) {
    // One 3D segment: four points at a time (one_segment_chunk).
    const double qv[3] = {q[0], q[1], q[2]};
    const double qdv[3] = {rates ? qd[0] : 0.0, rates ? qd[1] : 0.0, rates ? qd[2] : 0.0};
    const double gv[3] = {g[0], g[1], g[2]};
    const double reach = lane_sg_max_ * (1.0 + q[0]);
    const double u_max = reach * reach * (q[1] * q[1] + q[2] * q[2]);
    OneSums S;  // only the sums asked for are zeroed (and read)
    S.vg = V4{};
    for (int j = 0; j < 3; ++j) S.G[j] = V4{};
    if (want_m)
      for (int i = 0; i < 6; ++i) S.M[i] = V4{};
    if (rates)
      for (int j = 0; j < 3; ++j) S.Mqd[j] = S.Cqd[j] = V4{};
    if (rates && want_m) {
      one_segment_dispatch<true, true, true>(u_max, lane_sg_, lane_dm_, lane_rot_, qv, qdv, gv, S);
    } else if (rates) {
      one_segment_dispatch<true, true, false>(u_max, lane_sg_, lane_dm_, lane_rot_, qv, qdv, gv, S);
    } else if (want_m) {
      one_segment_dispatch<false, true, true>(u_max, lane_sg_, lane_dm_, lane_rot_, qv, qdv, gv, S);
    } else {
      one_segment_dispatch<false, false, false>(u_max, lane_sg_, lane_dm_, lane_rot_, qv, qdv, gv, S);
    }
    vg = lane_sum(S.vg);
    for (int j = 0; j < 3; ++j) G[j] = lane_sum(S.G[j]);
    if (want_m) {
      const int lower[6][2] = {{0, 0}, {1, 0}, {2, 0}, {1, 1}, {2, 1}, {2, 2}};
      for (int i = 0; i < 6; ++i) out.M(lower[i][0], lower[i][1]) = lane_sum(S.M[i]);
    }
    if (want_p)
      for (int j = 0; j < 3; ++j) out.Mqd[j] = lane_sum(S.Mqd[j]);
    if (want_f)
      for (int j = 0; j < 3; ++j) out.Cqd[j] = lane_sum(S.Cqd[j]);
  } else if (planar_ && !want_c) {
    // Planar robots: the 2D sweep. Only the in-plane gravity (local x, z) acts.
    const double gx = g[0], gz = g[2];
    const bool in_plane_gravity = gx != 0.0 || gz != 0.0;  // else G = 0, V_g = 0 exactly
    if (!with_w && !in_plane_gravity) {
      // G = 0 and V_g = 0 exactly (gravity normal to the plane): no sweep needed.
    } else {
      auto accumulate2 = [&](double dm, const auto& p, const auto& t, const auto& jv,
                             const auto& jw, int ncols, bool point_mass) {
        (void)t;  // the tangent is normal to the angular velocity: no t t^T term
        if (in_plane_gravity) {
          vg -= dm * (gx * val(p[0]) + gz * val(p[1]));
          for (int j = 0; j < ncols; ++j)
            G[j] -= dm * (gx * val(jv[j][0]) + gz * val(jv[j][1]));
        }
        const double rot = point_mass ? 0.0 : c_rot;
        if (want_m) {
          for (int k = 0; k < ncols; ++k) {
            const double xk = val(jv[k][0]), zk = val(jv[k][1]), wk = rot * val(jw[k]);
            double* Mk = M + static_cast<std::ptrdiff_t>(n) * k;
            for (int j = k; j < ncols; ++j)
              Mk[j] += dm * (val(jv[j][0]) * xk + val(jv[j][1]) * zk + val(jw[j]) * wk);
          }
        }
        if constexpr (std::is_same_v<std::decay_t<decltype(p[0])>, Dual>) {
          const double vx = p[0].d, vz = p[1].d;
          double om = 0.0;
          for (int j = 0; j < ncols; ++j) om += jw[j].v * qd[j];
          const double L = rot * om;
          for (int j = 0; j < ncols; ++j) {
            if (want_p) out.Mqd[j] += dm * (jv[j][0].v * vx + jv[j][1].v * vz + jw[j].v * L);
            if (want_f) out.Cqd[j] += dm * (vx * jv[j][0].d + vz * jv[j][1].d + L * jw[j].d);
          }
        }
      };
      if (rates) {
        thread_local Work2<Dual> w;
        sweep2<Dual>(segments_, l0_, mass_, nodes_, weights_, params_.payload_kg, q, &qd, w,
                     accumulate2);
      } else {
        thread_local Work2<double> w;
        sweep2<double>(segments_, l0_, mass_, nodes_, weights_, params_.payload_kg, q, nullptr, w,
                       accumulate2);
      }
    }
  } else {
    // Column scratch (values).
    thread_local std::vector<std::array<double, 6>> cols;  // Jv, Jw values
    thread_local std::vector<std::array<double, 12>> dcol; // Jvdot, Jwdot, b, a
    thread_local std::vector<double> tw;
    cols.resize(n);
    dcol.resize(n);
    tw.resize(n);

    auto accumulate = [&](double dm, const auto& p, const auto& t, const auto& jv, const auto& jw,
                          auto ncols, bool point_mass) {
      vg -= dm * (g[0] * val(p[0]) + g[1] * val(p[1]) + g[2] * val(p[2]));
      if (!with_w) {
        for (int j = 0; j < ncols; ++j)
          G[j] -= dm * (g[0] * val(jv[j][0]) + g[1] * val(jv[j][1]) + g[2] * val(jv[j][2]));
        return;
      }
      const double tv[3] = {val(t[0]), val(t[1]), val(t[2])};
      const double rot = point_mass ? 0.0 : c_rot;
      for (int j = 0; j < ncols; ++j) {
        auto& cj = cols[j];
        for (int r = 0; r < 3; ++r) {
          cj[r] = val(jv[j][r]);
          cj[3 + r] = val(jw[j][r]);
        }
        tw[j] = tv[0] * cj[3] + tv[1] * cj[4] + tv[2] * cj[5];
        G[j] -= dm * (g[0] * cj[0] + g[1] * cj[1] + g[2] * cj[2]);
      }
      if (want_m) {
        for (int k = 0; k < ncols; ++k) {
          const auto& ck = cols[k];
          const double twk = rot * tw[k];
          double* Mk = M + static_cast<std::ptrdiff_t>(n) * k;
          for (int j = k; j < ncols; ++j) {
            const auto& cj = cols[j];
            const double vv = cj[0] * ck[0] + cj[1] * ck[1] + cj[2] * ck[2];
            const double ww = cj[3] * ck[3] + cj[4] * ck[4] + cj[5] * ck[5];
            Mk[j] += dm * (vv + (rot * ww + tw[j] * twk));
          }
        }
      }
      if constexpr (std::is_same_v<std::decay_t<decltype(p[0])>, Dual>) {
        // Slice velocity v = Jv qd (the rate of p) and angular velocity w = Jw qd.
        const double v[3] = {p[0].d, p[1].d, p[2].d};
        double om[3] = {0, 0, 0};
        for (int j = 0; j < ncols; ++j)
          for (int r = 0; r < 3; ++r) om[r] += cols[j][3 + r] * qd[j];
        const double tom = tv[0] * om[0] + tv[1] * om[1] + tv[2] * om[2];
        // Angular momentum per unit mass L = I w = rot (w + t (t . w)).
        const double L[3] = {rot * (om[0] + tv[0] * tom), rot * (om[1] + tv[1] * tom),
                             rot * (om[2] + tv[2] * tom)};
        if (want_p) {
          // (M qd)_j = dm [Jv_j . v + Jw_j . L].
          for (int j = 0; j < ncols; ++j) {
            const auto& cj = cols[j];
            out.Mqd[j] += dm * (cj[0] * v[0] + cj[1] * v[1] + cj[2] * v[2] +
                                (cj[3] * L[0] + cj[4] * L[1] + cj[5] * L[2]));
          }
        }
        if (want_f) {
          // C^T qd: with C(j, k) = dm [Jv_j . dJv_k + (I Jw_j) . dJw_k - (w x Jw_j) . (I Jw_k)],
          // sum_j qd_j C(j, k) = dm [v . dJv_k + (I w) . dJw_k] (the last term sums to w x w = 0).
          for (int k = 0; k < ncols; ++k) {
            double acc = 0.0;
            for (int r = 0; r < 3; ++r) acc += v[r] * jv[k][r].d + L[r] * jw[k][r].d;
            out.Cqd[k] += dm * acc;
          }
        }
        if (want_c) {
          for (int j = 0; j < ncols; ++j) {
            auto& dj = dcol[j];
            const auto& cj = cols[j];
            for (int r = 0; r < 3; ++r) {
              dj[r] = jv[j][r].d;
              dj[3 + r] = jw[j][r].d;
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
      }
    };

    // One 3D segment (the common single-bellow robot): the column count is a constant.
    const bool one3 = segments_ == 1 && vps_ == 3;
    if (rates) {
      thread_local Work<Dual> w;
      if (one3) {
        sweep<Dual, 3>(segments_, vps_, l0_, mass_, nodes_, weights_, params_.payload_kg, q, &qd,
                       with_w, w, accumulate);
      } else {
        sweep<Dual>(segments_, vps_, l0_, mass_, nodes_, weights_, params_.payload_kg, q, &qd,
                    with_w, w, accumulate);
      }
    } else {
      thread_local Work<double> w;
      if (one3) {
        sweep<double, 3>(segments_, vps_, l0_, mass_, nodes_, weights_, params_.payload_kg, q,
                         nullptr, with_w, w, accumulate);
      } else {
        sweep<double>(segments_, vps_, l0_, mass_, nodes_, weights_, params_.payload_kg, q,
                      nullptr, with_w, w, accumulate);
      }
    }
  }
  if (want_m) {
    for (int k = 0; k < n; ++k)
      for (int j = k + 1; j < n; ++j) out.M(k, j) = out.M(j, k);
  }
  out.gravity_energy = energies ? vg : std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd* dK = (parts & kElasticHessian) ? &out.dK : nullptr;
  if (parts & kNoElastic) {
    // K (and dK, U_e) left to the caller.
  } else if (energies) {
    elastic(q, out.K, &out.elastic_energy, dK);
  } else {
    elastic(q, out.K, nullptr, dK);
    out.elastic_energy = std::numeric_limits<double>::quiet_NaN();
  }
  if (want_m) {
    // 1/2 qd^T M qd without a temporary.
    double T = 0.0;
    if (qd.size() == n)
      for (int k = 0; k < n; ++k) T += qd[k] * out.M.col(k).dot(qd);
    out.kinetic = 0.5 * T;
  }
}

void PccDynamics::elastic_segment(int s, double eps, double kx, double ky, double* K,
                                  double* energy, double* H) const {
  // U = U_e(x) + A(beta, phi) I(beta), x = l0 eps, beta = l0 r, r = |kappa|,
  // A = 1 + c beta (1 + sin(m phi)).
  const double c = params_.asymmetry;
  const int m = params_.asymmetry_lobes;
  const double l0 = l0_[s];
  const int v = vps_;
  // Elongation: K_eps = l0 x k_e(x), dK_eps/deps = l0^2 (k_e + x k_e').
  double ue, ke, dke;
  const double x = l0 * eps;
  stiffness_integral(x, params_.elongation, energy ? &ue : nullptr, ke, H ? &dke : nullptr);
  K[0] = l0 * x * ke;
  // Bending: beta = l0 |kappa|, U = A(beta, phi) I(beta).
  const double r = std::sqrt(kx * kx + ky * ky);
  const double beta = l0 * r;
  double ib, kb, dkb;
  stiffness_integral(beta, params_.bending, &ib, kb, H ? &dkb : nullptr);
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
  // grad A = c l0 [(1 + sin m phi) e_r + m cos(m phi) e_phi], e_r = (cphi, sphi),
  // e_phi = (-sphi, cphi).
  double dAx = 0.0, dAy = 0.0;
  if (r > 0.0) {
    dAx = c * l0 * ((1.0 + sin_m) * cphi - m * cos_m * sphi);
    dAy = c * l0 * ((1.0 + sin_m) * sphi + m * cos_m * cphi);
  }
  K[1] = A * l0 * l0 * kb * kx + ib * dAx;
  if (v == 3) K[2] = A * l0 * l0 * kb * ky + ib * dAy;
  if (energy) *energy = ue + A * ib;
  if (!H) return;
  // Hessian (row-major v x v), with K_b = l0^2 A k_b kappa + I grad A, grad I = l0^2 k_b kappa,
  // grad k_b = l0 k_b' kappa / r:
  //   dK_b/dkappa = l0^2 A k_b 1 + l0^2 k_b (kappa grad A^T + grad A kappa^T)
  //                 + l0^3 A k_b' kappa kappa^T / r + I hess A,
  //   hess A = c l0 (1 + (1 - m^2) sin(m phi)) e_phi e_phi^T / r.
  // At r = 0 only the first term remains (the others vanish with r).
  for (int i = 0; i < v * v; ++i) H[i] = 0.0;
  H[0] = l0 * l0 * (ke + x * dke);
  const double kap[2] = {kx, ky}, dA[2] = {dAx, dAy}, ephi[2] = {-sphi, cphi};
  const double base = l0 * l0 * A * kb;
  const double radial = (r > 0.0) ? l0 * l0 * l0 * A * dkb / r : 0.0;
  const double hess_a = (r > 0.0) ? ib * c * l0 * (1.0 + (1.0 - m * m) * sin_m) / r : 0.0;
  const int nb = v - 1;
  for (int i = 0; i < nb; ++i) {
    for (int j = 0; j < nb; ++j) {
      double h = (i == j) ? base : 0.0;
      h += l0 * l0 * kb * (kap[i] * dA[j] + dA[i] * kap[j]);
      h += radial * kap[i] * kap[j];
      h += hess_a * ephi[i] * ephi[j];
      H[(1 + i) * v + 1 + j] = h;
    }
  }
}

void PccDynamics::elastic(const Eigen::VectorXd& q, Eigen::VectorXd& K, double* energy,
                          Eigen::MatrixXd* dK) const {
  SOFTIK_CHECK_SIZE(q.size(), n_);
  if (K.size() != n_) K.resize(n_);
  if (dK) dK->setZero(n_, n_);
  double u_total = 0.0, H[9];
  for (int s = 0; s < segments_; ++s) {
    const int off = s * vps_;
    double u = 0.0;
    elastic_segment(s, q[off], q[off + 1], (vps_ == 3) ? q[off + 2] : 0.0, K.data() + off,
                    energy ? &u : nullptr, dK ? H : nullptr);
    u_total += u;
    if (dK)
      for (int r = 0; r < vps_; ++r)
        for (int c = 0; c < vps_; ++c) (*dK)(off + r, off + c) = H[r * vps_ + c];
  }
  if (energy) *energy = u_total;
}

void PccDynamics::elastic_jacobian(const Eigen::VectorXd& q, Eigen::MatrixXd& dK) const {
  thread_local Eigen::VectorXd K;
  elastic(q, K, nullptr, &dK);
}

Eigen::Vector3d PccDynamics::tip_position_m(const Eigen::VectorXd& q) const {
  SOFTIK_CHECK_SIZE(q.size(), n_);
  Work<double> w;
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();
  // Reuse the sweep with a zero-mass payload visit at the tip only.
  std::vector<double> none_n, none_w;
  sweep<double>(segments_, vps_, l0_, mass_, none_n, none_w, 1.0, q, nullptr, false, w,
                [&](double, const auto& p, const auto&, const auto&, const auto&, int, bool) {
                  tip = Eigen::Vector3d(p[0], p[1], p[2]);
                });
  return base_ * tip;
}

}  // namespace softik::core
