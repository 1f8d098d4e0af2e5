// One 3D segment, four quadrature points at a time: PccDynamics::evaluate for the single-segment
// robot (one bellows actuator), the common case and its simulation's hot loop.
// Its points (and the payload's tip) are independent given q, so they are evaluated as the four
// lanes of a GCC/Clang vector (two SSE2 operations each on baseline x86-64, one with AVX), with
// arc_point's formulas (core/dynamics_arc.hpp) and the generic sweep's accumulation
// (dynamics_sweep.cpp) written out for one segment (base frame = identity) and their time
// derivatives along qd by hand instead of Dual numbers. Each lane keeps its own sums, added in lane
// order at the end: deterministic, and equal to the generic sweep to rounding
// (PccDynamics.OneSegmentKernelMatchesTheGenericSweep).
// In the code's coordinates the arc's angle s |kappa| does not depend on the strain: u, the arc
// functions, the rotation and the angular columns are functions of the curvature alone, and the
// position scales by 1 + eps.
#include <array>
#include <cstddef>

#include "core/dynamics.hpp"

namespace softik::core {

namespace {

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

using arc_detail::kArcSeries;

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
      double v[3][3] = {};
      arc_series_values(u[l], Second, v);
      e.E1[l] = v[0][0];
      e.E2[l] = v[1][0];
      e.E3[l] = v[2][0];
      e.E1p[l] = v[0][1];
      e.E2p[l] = v[1][1];
      e.E3p[l] = v[2][1];
      e.E1pp[l] = v[0][2];
      e.E2pp[l] = v[1][2];
    }
  }
}

// Per-lane sums of one segment's points: V_g, G, M's lower triangle (00 10 20 11 21 22), M w,
// C qd.
struct OneSums {
  V4 vg, G[3], M[6], Mw[3], Cqd[3];
};

// What a chunk computes besides V_g and G: C qd (Rates) and the mass matrix (Mass = kMatrix) or
// its product with a vector w (Mass = kTimes, O(1) per column instead of O(n)).
constexpr int kNoMass = 0, kMatrix = 1, kTimes = 2;

SOFTIK_KERNEL V4 dot3(const V4* x, const V4* y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; }

// One chunk of four lanes: rest arc positions s, masses dm and slice inertia factors rot (0 for
// the payload's point mass; dm = 0 pads), already scaled by the mass convention.
// q = (eps, kx, ky), qd its rate, w the vector M multiplies (Mass = kTimes).
template <int Top, bool Rates, int Mass>
SOFTIK_KERNEL void one_segment_chunk(const V4& s, const V4& dm, const V4& rot, const double* q,
                                     const double* qd, const double* w, const double* g,
                                     OneSums& S) {
  constexpr bool WithW = Rates || Mass != kNoMass;  // the rotational terms
  const double stretch = 1.0 + q[0], kx = q[1], ky = q[2];
  const double kxx = kx * kx, kyy = ky * ky, kxy = kx * ky, k2 = kxx + kyy;
  const V4 s2 = s * s;
  const V4 s3 = s2 * s;
  const V4 s4 = s2 * s2;
  const V4 u = s2 * k2;
  ArcE4 e;
  arc_series4<Top, Rates>(u, e);
  const V4 b = s2 * e.E2;
  const V4 c = s * e.E1;
  // ph = p / (1 + eps) and its curvature columns jh (arc_point): p = (1 + eps) ph,
  // jv = (ph, (1 + eps) jh_x, (1 + eps) jh_y).
  const V4 ph[3] = {kx * b, ky * b, c};
  const V4 d = 2.0 * s4 * e.E2p;
  const V4 dxy = d * kxy;
  const V4 gk = 2.0 * s3 * e.E1p;
  const V4 jh[2][3] = {{b + d * kxx, dxy, gk * kx}, {dxy, b + d * kyy, gk * ky}};
  const V4 jv[3][3] = {{ph[0], ph[1], ph[2]},
                       {stretch * jh[0][0], stretch * jh[0][1], stretch * jh[0][2]},
                       {stretch * jh[1][0], stretch * jh[1][1], stretch * jh[1][2]}};
  S.vg -= dm * (stretch * (g[0] * ph[0] + g[1] * ph[1] + g[2] * ph[2]));
  for (int j = 0; j < 3; ++j) S.G[j] -= dm * (g[0] * jv[j][0] + g[1] * jv[j][1] + g[2] * jv[j][2]);
  if constexpr (WithW) {
    // Tangent and angular columns (jw_eps = 0).
    const V4 t[3] = {c * kx, c * ky, 1.0 - e.E2 * u};
    const V4 f = s3 * e.E3;
    const V4 fxy = f * kxy;
    const V4 jw[2][3] = {{-fxy, s - f * kyy, -(b * ky)}, {f * kxx - s, fxy, b * kx}};
    const V4 tw[2] = {dot3(t, jw[0]), dot3(t, jw[1])};
    if constexpr (Mass == kTimes) {
      // M w = dm [Jv^T (Jv w) + Jw^T I (Jw w)], I x = rot (x + t (t . x)).
      V4 a[3], b[3];
      for (int r = 0; r < 3; ++r) {
        a[r] = (jv[0][r] * w[0] + jv[1][r] * w[1]) + jv[2][r] * w[2];
        b[r] = jw[0][r] * w[1] + jw[1][r] * w[2];
      }
      const V4 tb = dot3(t, b);
      const V4 ib[3] = {rot * (b[0] + t[0] * tb), rot * (b[1] + t[1] * tb),
                        rot * (b[2] + t[2] * tb)};
      S.Mw[0] += dm * dot3(jv[0], a);
      for (int j = 1; j < 3; ++j) S.Mw[j] += dm * (dot3(jv[j], a) + dot3(jw[j - 1], ib));
    }
    if constexpr (Mass == kMatrix) {
      int idx = 0;
      for (int k = 0; k < 3; ++k) {
        for (int j = k; j < 3; ++j, ++idx) {
          const V4 vv = dot3(jv[j], jv[k]);
          if (k == 0) {
            S.M[idx] += dm * vv;  // no rotation with eps
          } else {
            const V4 ww = dot3(jw[j - 1], jw[k - 1]);
            S.M[idx] += dm * (vv + rot * (ww + tw[j - 1] * tw[k - 1]));
          }
        }
      }
    }
    if constexpr (Rates) {
      // Rates along qd: alpha = dJv/dt qd (the position's acceleration at qdd = 0),
      // beta = dJw/dt qd, w = Jw qd.
      const double de = qd[0], dkx = qd[1], dky = qd[2];
      const double dkxx = 2.0 * kx * dkx, dkyy = 2.0 * ky * dky, dkxy = dkx * ky + kx * dky;
      const V4 du = s2 * (dkxx + dkyy);
      const V4 dE1 = e.E1p * du, dE2 = e.E2p * du, dE3 = e.E3p * du;
      const V4 dE1p = e.E1pp * du, dE2p = e.E2pp * du;
      const V4 db = s2 * dE2;
      // dph = jh kdot; alpha = 2 de dph + (1 + eps) (d jh/dt) kdot.
      const V4 dph[3] = {dkx * b + kx * db, dky * b + ky * db, s * dE1};
      const V4 dd = 2.0 * s4 * dE2p;
      const V4 ddxy = dd * kxy + d * dkxy;
      const V4 dgk = 2.0 * s3 * dE1p;
      const V4 djh[2][3] = {{db + dd * kxx + d * dkxx, ddxy, dgk * kx + gk * dkx},
                            {ddxy, db + dd * kyy + d * dkyy, dgk * ky + gk * dky}};
      V4 al[3];
      for (int r = 0; r < 3; ++r)
        al[r] = (2.0 * de) * dph[r] + stretch * (djh[0][r] * dkx + djh[1][r] * dky);
      const V4 df = s3 * dE3;
      const V4 dfxy = df * kxy + f * dkxy;
      const V4 djw[2][3] = {{-dfxy, -(df * kyy + f * dkyy), -(db * ky + b * dky)},
                            {df * kxx + f * dkxx, dfxy, db * kx + b * dkx}};
      V4 om[3], be[3];
      for (int r = 0; r < 3; ++r) {
        om[r] = jw[0][r] * dkx + jw[1][r] * dky;
        be[r] = djw[0][r] * dkx + djw[1][r] * dky;
      }
      // I x = rot (x + t (t . x)); A = I beta + w x I w.
      const V4 tom = dot3(t, om), tbe = dot3(t, be);
      const V4 L[3] = {rot * (om[0] + t[0] * tom), rot * (om[1] + t[1] * tom),
                       rot * (om[2] + t[2] * tom)};
      const V4 A[3] = {rot * (be[0] + t[0] * tbe) + (om[1] * L[2] - om[2] * L[1]),
                       rot * (be[1] + t[1] * tbe) + (om[2] * L[0] - om[0] * L[2]),
                       rot * (be[2] + t[2] * tbe) + (om[0] * L[1] - om[1] * L[0])};
      S.Cqd[0] += dm * dot3(jv[0], al);
      for (int j = 1; j < 3; ++j) S.Cqd[j] += dm * (dot3(jv[j], al) + dot3(jw[j - 1], A));
    }
  }
}

// The lanes' inputs: rest arc positions, body masses (0 for the payload and padding), point
// masses (the payload's), slice inertia factors; and the mass convention's scales of the body
// (mass and inertia factor) at this strain.
struct OneLanes {
  std::size_t count;
  const double *s, *dm_body, *dm_point, *rot;
  double mass_scale, rot_scale;
  const double* w;  // the vector M multiplies (kTimes)
};

// The lane sums, added in lane order: V_g, G, M's lower triangle, M w, C qd.
struct OneResult {
  double vg, G[3], M[6], Mw[3], Cqd[3];
};

// All lanes of a one-segment robot; Top picked from the largest u.
template <int Top, bool Rates, int Mass>
SOFTIK_KERNEL void one_segment_lanes(const OneLanes& in, const double* q, const double* qd,
                                     const double* g, OneSums& S) {
  for (std::size_t c = 0; c < in.count; c += 4) {
    V4 s4, body4, point4, rot4;
    load4(in.s + c, s4);
    load4(in.dm_body + c, body4);
    load4(in.dm_point + c, point4);
    load4(in.rot + c, rot4);
    const V4 dm4 = body4 * in.mass_scale + point4;
    rot4 = rot4 * in.rot_scale;
    one_segment_chunk<Top, Rates, Mass>(s4, dm4, rot4, q, qd, in.w, g, S);
  }
}

template <bool Rates, int Mass>
SOFTIK_KERNEL void one_segment_series(double u_max, const OneLanes& in, const double* q,
                                      const double* qd, const double* g, OneResult& out) {
  OneSums S;  // only the sums asked for are zeroed (and read)
  S.vg = V4{};
  for (int j = 0; j < 3; ++j) S.G[j] = V4{};
  if constexpr (Mass == kMatrix)
    for (int i = 0; i < 6; ++i) S.M[i] = V4{};
  if constexpr (Mass == kTimes)
    for (int j = 0; j < 3; ++j) S.Mw[j] = V4{};
  if constexpr (Rates)
    for (int j = 0; j < 3; ++j) S.Cqd[j] = V4{};
  if (u_max < 0.25) {
    one_segment_lanes<8, Rates, Mass>(in, q, qd, g, S);
  } else if (u_max < 1.0) {
    one_segment_lanes<12, Rates, Mass>(in, q, qd, g, S);
  } else {
    one_segment_lanes<0, Rates, Mass>(in, q, qd, g, S);
  }
  out.vg = lane_sum(S.vg);
  for (int j = 0; j < 3; ++j) out.G[j] = lane_sum(S.G[j]);
  if constexpr (Mass == kMatrix)
    for (int i = 0; i < 6; ++i) out.M[i] = lane_sum(S.M[i]);
  if constexpr (Mass == kTimes)
    for (int j = 0; j < 3; ++j) out.Mw[j] = lane_sum(S.Mw[j]);
  if constexpr (Rates)
    for (int j = 0; j < 3; ++j) out.Cqd[j] = lane_sum(S.Cqd[j]);
}

// The kernel compiled twice: for the baseline (SSE2) and, picked at run time where the CPU has
// it, for AVX2 (one instruction per V4 operation instead of two). AVX2 alone, without FMA, does
// the same IEEE multiplications and additions in the same order: both give the same bits.
template <bool Rates, int Mass>
void one_segment_baseline(double u_max, const OneLanes& in, const double* q, const double* qd,
                          const double* g, OneResult& out) {
  one_segment_series<Rates, Mass>(u_max, in, q, qd, g, out);
}

#if SOFTIK_HAVE_AVX2_DISPATCH
template <bool Rates, int Mass>
__attribute__((target("avx2"))) void one_segment_avx2(double u_max, const OneLanes& in,
                                                      const double* q, const double* qd,
                                                      const double* g, OneResult& out) {
  one_segment_series<Rates, Mass>(u_max, in, q, qd, g, out);
}
#endif

template <bool Rates, int Mass>
void one_segment_dispatch(double u_max, const OneLanes& in, const double* q, const double* qd,
                          const double* g, OneResult& out) {
#if SOFTIK_HAVE_AVX2_DISPATCH
  static const bool avx2 = __builtin_cpu_supports("avx2");
  if (avx2) {
    one_segment_avx2<Rates, Mass>(u_max, in, q, qd, g, out);
    return;
  }
#endif
  one_segment_baseline<Rates, Mass>(u_max, in, q, qd, g, out);
}

}  // namespace

void PccDynamics::sweep_one_segment(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                    const Eigen::VectorXd* w, unsigned parts,
                                    DynamicsData& data) const {
  const bool want_m = (parts & kMass) != 0;
  const bool want_mw = (parts & kMassTimes) != 0;
  const bool rates = (parts & kCoriolis) != 0;
  const double qv[3] = {q[0], q[1], q[2]};
  const double qdv[3] = {rates ? qd[0] : 0.0, rates ? qd[1] : 0.0, rates ? qd[2] : 0.0};
  const double wv[3] = {want_mw ? (*w)[0] : 0.0, want_mw ? (*w)[1] : 0.0, want_mw ? (*w)[2] : 0.0};
  const double gv[3] = {gravity_local_[0], gravity_local_[1], gravity_local_[2]};
  const double u_max = lane_s_max_ * lane_s_max_ * (q[1] * q[1] + q[2] * q[2]);
  const OneLanes in{lane_s_.size(),   lane_s_.data(),   lane_dm_.data(),    lane_point_.data(),
                    lane_rot_.data(), mass_scale(q[0]), rot_scale(0, q[0]), wv};
  OneResult r;
  // M w alone in the lanes; with M asked for too, M times w afterwards.
  const int mass = want_m ? kMatrix : (want_mw ? kTimes : kNoMass);
  if (rates) {
    if (mass == kMatrix) {
      one_segment_dispatch<true, kMatrix>(u_max, in, qv, qdv, gv, r);
    } else if (mass == kTimes) {
      one_segment_dispatch<true, kTimes>(u_max, in, qv, qdv, gv, r);
    } else {
      one_segment_dispatch<true, kNoMass>(u_max, in, qv, qdv, gv, r);
    }
  } else {
    if (mass == kMatrix) {
      one_segment_dispatch<false, kMatrix>(u_max, in, qv, qdv, gv, r);
    } else if (mass == kTimes) {
      one_segment_dispatch<false, kTimes>(u_max, in, qv, qdv, gv, r);
    } else {
      one_segment_dispatch<false, kNoMass>(u_max, in, qv, qdv, gv, r);
    }
  }
  data.gravity_energy = r.vg;
  double* G = data.G.data();
  for (int j = 0; j < 3; ++j) G[j] = r.G[j];
  if (want_m) {
    double* M = data.M.data();  // column-major 3 x 3
    M[0] = r.M[0];
    M[1] = M[3] = r.M[1];
    M[2] = M[6] = r.M[2];
    M[4] = r.M[3];
    M[5] = M[7] = r.M[4];
    M[8] = r.M[5];
    if (want_mw)
      for (int i = 0; i < 3; ++i) data.Mw[i] = (M[i] * wv[0] + M[i + 3] * wv[1]) + M[i + 6] * wv[2];
  } else if (want_mw) {
    for (int i = 0; i < 3; ++i) data.Mw[i] = r.Mw[i];
  }
  if (rates) {
    double* C = data.Cqd.data();
    for (int j = 0; j < 3; ++j) C[j] = r.Cqd[j];
  }
}

}  // namespace softik::core
