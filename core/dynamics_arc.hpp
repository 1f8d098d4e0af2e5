#pragma once
// The constant-curvature arc of one segment in the dynamics' coordinates (MATH.md section 8, the
// authors' code's convention): state q = [eps, kx, ky], curvatures per REST length (1/m). The
// backbone at rest arc position s in [0, l0] is
//   dp/ds = R [0, 0, 1 + eps],  dR/ds = R [(-ky, kx, 0)]x,
// so with v = s (-ky, kx, 0), u = |v|^2 = (s |kappa|)^2 (the bending angle up to s, squared):
//   p = (1 + eps) [kx s^2 E2(u), ky s^2 E2(u), s E1(u)],   R = exp([v]x),
// with the entire functions E1(u) = sin(x)/x, E2(u) = (1 - cos x)/x^2, E3(u) = (x - sin x)/x^3
// (x = sqrt(u)), evaluated by series near u = 0: nothing divides by the curvature. The rotation
// does not depend on eps; the position scales with it (a stretched arc keeps its angle).
// Also: Gauss-Legendre nodes on [0, 1].
#include <array>
#include <vector>

#include "core/dual.hpp"

namespace softik::core {

// E_k(u) = sum_j (-1)^j u^j / (2j + k)!, k = 1, 2, 3, with their first and second derivatives in
// u: e[k-1] = {E_k, E_k', E_k''}. Series below u = 1, closed forms above.
void arc_functions(double u, std::array<std::array<double, 3>, 3>& e);

// Gauss-Legendre nodes and weights on [0, 1] (count 1..8).
void gauss_legendre_01(int count, std::vector<double>& nodes, std::vector<double>& weights);

namespace arc_detail {

// Series coefficients of E_k (k = 1, 2, 3) and of its first and second derivatives, computed
// once at compile time.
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

inline constexpr ArcSeries kArcSeries = make_arc_series();

// Horner on coefficients c[Low..Top] at u (Top a constant: unrolled).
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
    e[2][2] = horner<Top, 2>(kArcSeries.fpp[2], u);
    e[0][2] = -(2.0 * e[2][1] + u * e[2][2]);
  }
}

}  // namespace arc_detail

// E_k and E_k' (k = 1, 2, 3) and, when second, E_k'': the part of arc_functions a sweep uses
// (9 series terms below u = 1/4, 13 below 1, closed forms above).
inline void arc_series_values(double u, bool second, double e[3][3]) {
  if (u < 0.25) {
    arc_detail::arc_series_fixed<8>(u, second, e);
  } else if (u < 1.0) {
    arc_detail::arc_series_fixed<12>(u, second, e);
  } else {
    std::array<std::array<double, 3>, 3> full;
    arc_functions(u, full);
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) e[k][i] = full[k][i];
  }
}

// ---- one point of the arc, for values (double) or values with rates (Dual) -----------------

template <class T>
using V3 = std::array<T, 3>;
template <class T>
using M3 = std::array<V3<T>, 3>;  // row-major: m[r][c]

template <class T>
inline V3<T> cross(const V3<T>& a, const V3<T>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
template <class T>
inline T dot(const V3<T>& a, const V3<T>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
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

// E1, E2, E3, E1', E2' at u, lifted to the scalar type (for Dual: with their rates along u's,
// which need E1'', E2'' and E3').
template <class T>
struct ArcE {
  T E1, E2, E3, E1p, E2p;
};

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

// One point of a 3D segment's arc in the segment's base frame at rest arc position s (m):
// position p, tangent t = R e_z, the Jacobian columns for (eps, kx, ky) of the position (jp) and
// of the spatial angular velocity (jw), and at the tip the rotation R. Closed forms of
// R = I + E1 [v]x + E2 [v]x^2 and of the left Jacobian J_l x = x + E2 v x x + E3 (v (v.x) - u x),
// v = s (-ky, kx, 0):
//   R = [[1 - b kx^2, -b kx ky, c kx], [-b kx ky, 1 - b ky^2, c ky], [-c kx, -c ky, 1 - E2 u]],
//   b = s^2 E2, c = s E1;  p = (1 + eps) ph, ph = (kx b, ky b, s E1);
//   jp_eps = ph, jp_kx = (1 + eps) (b + d kx^2, d kx ky, g kx), jp_ky = (1 + eps) (d kx ky,
//   b + d ky^2, g ky), d = 2 s^4 E2', g = 2 s^3 E1';
//   jw_eps = 0, jw_kx = J_l (0, s, 0) = (-f kx ky, s - f ky^2, -b ky),
//   jw_ky = J_l (-s, 0, 0) = (f kx^2 - s, f kx ky, b kx), f = s^3 E3.
// The rotational parts (t, jw) only when with_w, R only at the tip.
template <class T>
struct ArcPoint {
  V3<T> p, t;
  M3<T> R;
  V3<T> jp[3], jw[3];
};

template <class T>
void arc_point(double s, const T& eps, const T& kx, const T& ky, ArcPoint<T>& out, bool with_w,
               bool tip) {
  const double s2 = s * s, s3 = s2 * s;
  const T kxx = kx * kx, kyy = ky * ky, kxy = kx * ky;
  const T u = s2 * (kxx + kyy);
  ArcE<T> e;
  arc_lift(u, e);
  const T stretch = 1.0 + eps;
  const T b = s2 * e.E2;
  const T c = s * e.E1;
  const V3<T> ph = {kx * b, ky * b, c};
  out.p = {stretch * ph[0], stretch * ph[1], stretch * ph[2]};
  out.jp[0] = ph;
  const T d = (2.0 * s2 * s2) * e.E2p;
  const T dxy = d * kxy;
  const T g = (2.0 * s3) * e.E1p;
  out.jp[1] = {stretch * (b + d * kxx), stretch * dxy, stretch * (g * kx)};
  out.jp[2] = {stretch * dxy, stretch * (b + d * kyy), stretch * (g * ky)};
  if (!with_w && !tip) return;
  const T cz = 1.0 - e.E2 * u;
  out.t = {c * kx, c * ky, cz};
  const T f = s3 * e.E3;
  const T fxy = f * kxy;
  out.jw[0] = {T{}, T{}, T{}};
  out.jw[1] = {-fxy, s - f * kyy, -(b * ky)};
  out.jw[2] = {f * kxx - s, fxy, b * kx};
  if (!tip) return;
  const T bxy = b * kxy;
  out.R = {V3<T>{1.0 - b * kxx, -bxy, out.t[0]}, V3<T>{-bxy, 1.0 - b * kyy, out.t[1]},
           V3<T>{-out.t[0], -out.t[1], cz}};
}

// The same arc for planar robots (ky = 0): everything lies in the local x-z plane and turns about
// y. p, t and the position columns are (x, z) pairs, jw is the y component (the angle s k turns
// at rate s per unit k, whatever the stretch); R (tip) acts on (x, z). Same operations as
// arc_point with ky = 0, so the two agree to rounding.
template <class T>
using V2 = std::array<T, 2>;

template <class T>
struct ArcPoint2 {
  V2<T> p, t;
  std::array<V2<T>, 2> R;  // R[r][c], rows/columns (x, z)
  V2<T> jp[2];
  double jw[2];
};

template <class T>
void arc_point2(double s, const T& eps, const T& k, ArcPoint2<T>& out, bool tip) {
  const double s2 = s * s, s3 = s2 * s;
  const T kk = k * k;
  const T u = s2 * kk;
  ArcE<T> e;
  arc_lift(u, e);
  const T stretch = 1.0 + eps;
  const T b = s2 * e.E2;
  const T c = s * e.E1;
  const V2<T> ph = {k * b, c};
  out.p = {stretch * ph[0], stretch * ph[1]};
  out.jp[0] = ph;
  const T d = (2.0 * s2 * s2) * e.E2p;
  const T g = (2.0 * s3) * e.E1p;
  out.jp[1] = {stretch * (b + d * kk), stretch * (g * k)};
  const T cz = 1.0 - e.E2 * u;
  out.t = {c * k, cz};
  out.jw[0] = 0.0;
  out.jw[1] = s;
  if (tip) out.R = {V2<T>{1.0 - b * kk, out.t[0]}, V2<T>{-out.t[0], cz}};
}

}  // namespace softik::core
