// The generic sweeps of PccDynamics::evaluate: every quadrature point of every segment, chained
// through the segments' tips, for 3D robots of any size and for planar robots (their bending
// plane only). T = double for values, Dual for values with rates along qd (C qd).
#include <cmath>
#include <cstddef>
#include <type_traits>

#include "core/dynamics.hpp"

namespace softik::core {

namespace {

// Coordinate idx of q as the sweep's scalar: a value, or (Dual) the value with its rate qd[idx].
template <class T>
T seed_value(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, int idx) {
  if constexpr (std::is_same_v<T, Dual>) {
    return Dual{q[idx], qd[idx]};
  } else {
    (void)qd;
    return q[idx];
  }
}

// What a sweep needs of the model.
struct SweepModel {
  int segments, vps;
  const std::vector<double>& l0;
  const std::vector<double>& mass;
  const std::vector<double>& nodes;
  const std::vector<double>& weights;
  double payload, c_rot;
};

// The 3D sweep: calls visit(dm, rot, p, t, jv, jw, ncols) for every quadrature point and, with
// the payload, the tip (rot = 0: a point mass). dm is the point's mass and rot its slice
// inertia factor (inertia dm rot (I + t t^T)), both with the mass convention's scaling at the
// segment's strain (scale(s, eps) -> {mass factor, rot factor}); jv, jw the position and angular
// velocity Jacobian columns (ncols of them; later segments' columns are zero). The tangent and
// jw are only computed when with_w; tips always have them (the next base).
template <class T, class Scale, class Visit>
void sweep3(const SweepModel& m, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, bool with_w,
            std::vector<V3<T>>& jbv, std::vector<V3<T>>& jbw, std::vector<V3<T>>& jv,
            std::vector<V3<T>>& jw, Scale&& scale, Visit&& visit) {
  M3<T> Rb{};
  V3<T> pb = {T{}, T{}, T{}};
  ArcPoint<T> ap;
  const int nq = static_cast<int>(m.nodes.size());
  for (int s = 0; s < m.segments; ++s) {
    const int off = s * m.vps;
    const int ncols = off + m.vps;
    const T eps = seed_value<T>(q, qd, off);
    const T kx = seed_value<T>(q, qd, off + 1);
    const T ky = (m.vps == 3) ? seed_value<T>(q, qd, off + 2) : T{};
    const std::array<double, 2> f = scale(s, val(eps));
    const double l0 = m.l0[s];
    // Points: quadrature nodes, then the tip (sigma = 1) which is the next base. The last
    // segment's tip is only needed for a payload.
    const int last = (s == m.segments - 1 && m.payload <= 0.0) ? nq - 1 : nq;
    for (int g = 0; g <= last; ++g) {
      const bool tip = g == nq;
      const double sg = (tip ? 1.0 : m.nodes[g]) * l0;
      const bool rot = with_w || tip;
      arc_point(sg, eps, kx, ky, ap, with_w, tip);
      V3<T> p{}, t{};
      if (s == 0) {
        p = ap.p;
        t = ap.t;
        for (int c = 0; c < m.vps; ++c) {
          jv[c] = ap.jp[c];
          if (rot) jw[c] = ap.jw[c];
        }
      } else {
        // p = pb + Rb p_loc; earlier columns Jv_j = Jvb_j + Jwb_j x (Rb p_loc), Jw_j = Jwb_j;
        // own columns rotated into the robot's base frame.
        const V3<T> r = mul(Rb, ap.p);
        p = {pb[0] + r[0], pb[1] + r[1], pb[2] + r[2]};
        for (int j = 0; j < off; ++j) {
          const V3<T> wr = cross(jbw[j], r);
          jv[j] = {jbv[j][0] + wr[0], jbv[j][1] + wr[1], jbv[j][2] + wr[2]};
          if (rot) jw[j] = jbw[j];
        }
        for (int c = 0; c < m.vps; ++c) {
          jv[off + c] = mul(Rb, ap.jp[c]);
          if (rot) jw[off + c] = mul(Rb, ap.jw[c]);
        }
        if (rot) t = mul(Rb, ap.t);
      }
      if (!tip) {
        visit(m.mass[s] * m.weights[g] * f[0], m.c_rot * f[1], p, t, jv, jw, ncols);
      } else {
        if (s == m.segments - 1 && m.payload > 0.0) visit(m.payload, 0.0, p, t, jv, jw, ncols);
        for (int j = 0; j < ncols; ++j) {
          jbv[j] = jv[j];
          jbw[j] = jw[j];
        }
        pb = p;
        Rb = (s == 0) ? ap.R : mul(Rb, ap.R);
      }
    }
  }
}

// The planar sweep in the bending plane: 2D positions (x, z), rotations about y (the angular
// Jacobian columns are constants: the angle of a point at rest position s of segment i turns at
// s per unit k_i and l0_j per unit k_j of every earlier segment). visit as sweep3's, with
// jw a vector of doubles and t, p, jv (x, z) pairs.
template <class T, class Scale, class Visit>
void sweep2(const SweepModel& m, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
            std::vector<V2<T>>& jbv, std::vector<double>& jbw, std::vector<V2<T>>& jv,
            std::vector<double>& jw, Scale&& scale, Visit&& visit) {
  std::array<V2<T>, 2> Rb{};  // set at the first segment's tip before any use
  V2<T> pb = {T{}, T{}};
  ArcPoint2<T> ap{};
  auto rotate = [&](const V2<T>& x) -> V2<T> {
    return {Rb[0][0] * x[0] + Rb[0][1] * x[1], Rb[1][0] * x[0] + Rb[1][1] * x[1]};
  };
  const int nq = static_cast<int>(m.nodes.size());
  for (int s = 0; s < m.segments; ++s) {
    const int off = s * 2;
    const int ncols = off + 2;
    const T eps = seed_value<T>(q, qd, off);
    const T k = seed_value<T>(q, qd, off + 1);
    const std::array<double, 2> f = scale(s, val(eps));
    const double l0 = m.l0[s];
    const int last = (s == m.segments - 1 && m.payload <= 0.0) ? nq - 1 : nq;
    for (int g = 0; g <= last; ++g) {
      const bool tip = g == nq;
      const double sg = (tip ? 1.0 : m.nodes[g]) * l0;
      arc_point2(sg, eps, k, ap, tip);
      V2<T> p, t;
      if (s == 0) {
        p = ap.p;
        t = ap.t;
        for (int c = 0; c < 2; ++c) {
          jv[c] = ap.jp[c];
          jw[c] = ap.jw[c];
        }
      } else {
        const V2<T> r = rotate(ap.p);
        p = {pb[0] + r[0], pb[1] + r[1]};
        for (int j = 0; j < off; ++j) {
          jv[j] = {jbv[j][0] + jbw[j] * r[1], jbv[j][1] - jbw[j] * r[0]};
          jw[j] = jbw[j];
        }
        for (int c = 0; c < 2; ++c) {
          jv[off + c] = rotate(ap.jp[c]);
          jw[off + c] = ap.jw[c];
        }
        t = rotate(ap.t);
      }
      if (!tip) {
        visit(m.mass[s] * m.weights[g] * f[0], m.c_rot * f[1], p, t, jv, jw, ncols);
      } else {
        if (s == m.segments - 1 && m.payload > 0.0) visit(m.payload, 0.0, p, t, jv, jw, ncols);
        for (int j = 0; j < ncols; ++j) {
          jbv[j] = jv[j];
          jbw[j] = jw[j];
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

void PccDynamics::sweep_spatial(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                const Eigen::VectorXd* w, unsigned parts,
                                DynamicsData& data) const {
  const int n = n_;
  const bool want_m = (parts & kMass) != 0;
  const bool want_mw = (parts & kMassTimes) != 0;
  const bool want_c = (parts & kCoriolis) != 0;
  const bool with_w = want_m || want_mw || want_c;  // rotational inertia terms
  if (want_m) data.M.setZero();
  if (want_mw) data.Mw.setZero();
  if (want_c) data.Cqd.setZero();
  data.G.setZero();
  double vg = 0.0;
  const Eigen::Vector3d& g = gravity_local_;
  double* M = data.M.data();  // column-major n x n: M(j, k) = M[j + n k]
  double* G = data.G.data();
  auto& sc = data.scratch;
  auto& cols = sc.cols;
  auto& tw = sc.tw;

  auto accumulate = [&](double dm, double rot, const auto& p, const auto& t, const auto& jv,
                        const auto& jw, int ncols) {
    vg -= dm * (g[0] * val(p[0]) + g[1] * val(p[1]) + g[2] * val(p[2]));
    if (!with_w) {
      for (int j = 0; j < ncols; ++j)
        G[j] -= dm * (g[0] * val(jv[j][0]) + g[1] * val(jv[j][1]) + g[2] * val(jv[j][2]));
      return;
    }
    const double tv[3] = {val(t[0]), val(t[1]), val(t[2])};
    for (int j = 0; j < ncols; ++j) {
      auto& cj = cols[j];
      for (int r = 0; r < 3; ++r) {
        cj[r] = val(jv[j][r]);
        cj[3 + r] = val(jw[j][r]);
      }
      tw[j] = tv[0] * cj[3] + tv[1] * cj[4] + tv[2] * cj[5];
      G[j] -= dm * (g[0] * cj[0] + g[1] * cj[1] + g[2] * cj[2]);
    }
    // I x = rot (x + t (t . x)), the slice inertia per unit mass.
    auto inertia = [&](const double x[3], double out[3]) {
      const double tx = tv[0] * x[0] + tv[1] * x[1] + tv[2] * x[2];
      for (int r = 0; r < 3; ++r) out[r] = rot * (x[r] + tv[r] * tx);
    };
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
    if (want_mw) {
      // (M w)_j = dm [Jv_j . (Jv w) + Jw_j . I (Jw w)].
      double a[3] = {0, 0, 0}, b[3] = {0, 0, 0}, ib[3];
      for (int k = 0; k < ncols; ++k)
        for (int r = 0; r < 3; ++r) {
          a[r] += cols[k][r] * (*w)[k];
          b[r] += cols[k][3 + r] * (*w)[k];
        }
      inertia(b, ib);
      for (int j = 0; j < ncols; ++j) {
        const auto& cj = cols[j];
        data.Mw[j] += dm * ((cj[0] * a[0] + cj[1] * a[1] + cj[2] * a[2]) +
                            (cj[3] * ib[0] + cj[4] * ib[1] + cj[5] * ib[2]));
      }
    }
    if constexpr (std::is_same_v<std::decay_t<decltype(p[0])>, Dual>) {
      // C qd = dm [Jv_j . alpha + Jw_j . (I beta + w x I w)], alpha = dJv/dt qd, beta = dJw/dt qd
      // (the rates the Dual columns carry), w = Jw qd.
      double al[3] = {0, 0, 0}, be[3] = {0, 0, 0}, om[3] = {0, 0, 0};
      for (int k = 0; k < ncols; ++k)
        for (int r = 0; r < 3; ++r) {
          al[r] += jv[k][r].d * qd[k];
          be[r] += jw[k][r].d * qd[k];
          om[r] += cols[k][3 + r] * qd[k];
        }
      double L[3], ibe[3];
      inertia(om, L);
      inertia(be, ibe);
      const double A[3] = {ibe[0] + (om[1] * L[2] - om[2] * L[1]),
                           ibe[1] + (om[2] * L[0] - om[0] * L[2]),
                           ibe[2] + (om[0] * L[1] - om[1] * L[0])};
      for (int j = 0; j < ncols; ++j) {
        const auto& cj = cols[j];
        data.Cqd[j] += dm * ((cj[0] * al[0] + cj[1] * al[1] + cj[2] * al[2]) +
                             (cj[3] * A[0] + cj[4] * A[1] + cj[5] * A[2]));
      }
    }
  };

  const SweepModel m{segments_, vps_, l0_, mass_, nodes_, weights_, params_.payload_kg, c_rot_};
  auto scale = [this](int s, double eps) {
    return std::array<double, 2>{mass_scale(eps), rot_scale(s, eps)};
  };
  if (want_c) {
    sweep3<Dual>(m, q, qd, with_w, sc.djbv, sc.djbw, sc.djv, sc.djw, scale, accumulate);
  } else {
    sweep3<double>(m, q, qd, with_w, sc.jbv, sc.jbw, sc.jv, sc.jw, scale, accumulate);
  }
  if (want_m)
    for (int k = 0; k < n; ++k)
      for (int j = k + 1; j < n; ++j) data.M(k, j) = data.M(j, k);
  data.gravity_energy = vg;
}

void PccDynamics::sweep_planar(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                               const Eigen::VectorXd* w, unsigned parts, DynamicsData& data) const {
  const int n = n_;
  const bool want_m = (parts & kMass) != 0;
  const bool want_mw = (parts & kMassTimes) != 0;
  const bool want_c = (parts & kCoriolis) != 0;
  if (want_m) data.M.setZero();
  if (want_mw) data.Mw.setZero();
  if (want_c) data.Cqd.setZero();
  data.G.setZero();
  // Only the in-plane gravity (local x, z) acts.
  const double gx = gravity_local_[0], gz = gravity_local_[2];
  const bool in_plane_gravity = gx != 0.0 || gz != 0.0;
  double vg = 0.0;
  if (!want_m && !want_mw && !want_c && !in_plane_gravity) {
    data.gravity_energy = 0.0;  // G = 0 and V_g = 0 exactly: no sweep needed
    return;
  }
  double* M = data.M.data();
  double* G = data.G.data();
  auto accumulate = [&](double dm, double rot, const auto& p, const auto& t, const auto& jv,
                        const std::vector<double>& jw, int ncols) {
    (void)t;  // the tangent is normal to the angular velocity: no t t^T term, I w = rot w
    if (in_plane_gravity) {
      vg -= dm * (gx * val(p[0]) + gz * val(p[1]));
      for (int j = 0; j < ncols; ++j) G[j] -= dm * (gx * val(jv[j][0]) + gz * val(jv[j][1]));
    }
    if (want_m) {
      for (int k = 0; k < ncols; ++k) {
        const double xk = val(jv[k][0]), zk = val(jv[k][1]), wk = rot * jw[k];
        double* Mk = M + static_cast<std::ptrdiff_t>(n) * k;
        for (int j = k; j < ncols; ++j)
          Mk[j] += dm * (val(jv[j][0]) * xk + val(jv[j][1]) * zk + jw[j] * wk);
      }
    }
    if (want_mw) {
      double ax = 0.0, az = 0.0, b = 0.0;
      for (int k = 0; k < ncols; ++k) {
        ax += val(jv[k][0]) * (*w)[k];
        az += val(jv[k][1]) * (*w)[k];
        b += jw[k] * (*w)[k];
      }
      for (int j = 0; j < ncols; ++j)
        data.Mw[j] += dm * (val(jv[j][0]) * ax + val(jv[j][1]) * az + jw[j] * (rot * b));
    }
    if constexpr (std::is_same_v<std::decay_t<decltype(p[0])>, Dual>) {
      // The angular columns are constant (beta = 0) and w x I w = 0 in the plane: C qd =
      // dm Jv_j . alpha.
      double ax = 0.0, az = 0.0;
      for (int k = 0; k < ncols; ++k) {
        ax += jv[k][0].d * qd[k];
        az += jv[k][1].d * qd[k];
      }
      for (int j = 0; j < ncols; ++j) data.Cqd[j] += dm * (jv[j][0].v * ax + jv[j][1].v * az);
    }
  };
  const SweepModel m{segments_, 2, l0_, mass_, nodes_, weights_, params_.payload_kg, c_rot_};
  auto scale = [this](int s, double eps) {
    return std::array<double, 2>{mass_scale(eps), rot_scale(s, eps)};
  };
  auto& sc = data.scratch;
  if (want_c) {
    sweep2<Dual>(m, q, qd, sc.dpjbv, sc.pjbw, sc.dpjv, sc.pjw, scale, accumulate);
  } else {
    sweep2<double>(m, q, qd, sc.pjbv, sc.pjbw, sc.pjv, sc.pjw, scale, accumulate);
  }
  if (want_m)
    for (int k = 0; k < n; ++k)
      for (int j = k + 1; j < n; ++j) data.M(k, j) = data.M(j, k);
  data.gravity_energy = vg;
}

}  // namespace softik::core
