// The authors' secant elastic force (see elastic.hpp).
#include "core/elastic.hpp"

#include <cmath>
#include <numbers>

namespace softik::core {

// int_0^x (c0 + c1 (tanh^2(c2 s) - 1)) s ds (when energy is given), the integrand's stiffness
// k(x) = c0 + c1 (tanh^2(c2 x) - 1) and, when dk is given, k'(x) = 2 c1 c2 tanh (1 - tanh^2).
// tanh and ln cosh (overflow-free) share one expm1.
void tanh_stiffness(double x, const std::array<double, 3>& c, double& k, double* dk,
                    double* energy) {
  const double y = c[2] * x;
  const double ay = std::abs(y);
  const double em = std::expm1(-2.0 * ay);  // e^(-2|y|) - 1
  const double tha = -em / (2.0 + em);      // tanh |y|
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
        (0.5 +
         y2 * (-0.25 + y2 * (1.0 / 9.0 + y2 * (-17.0 / 360.0 +
                                               y2 * (31.0 / 1575.0 - y2 * (7601.0 / 935550.0))))));
  } else {
    // ln cosh y = |y| + ln(1 + e^(-2|y|)) - ln 2, the log of 2 + em in [1, 2] (no log1p needed).
    const double log_cosh = ay + std::log(2.0 + em) - std::numbers::ln2;
    b = x * th / c[2] - log_cosh / (c[2] * c[2]);
  }
  *energy = 0.5 * c[0] * x * x - c[1] * b;
}

void secant_elastic_force(const DynamicsConfig& p, double l0, double eps, double kx, double ky,
                          int vps, double* F, double* energy, double* jacobian) {
  if (vps == 2) ky = 0.0;
  // Elongation: F_eps = k_e(e) eps, e = l0 eps; dF_eps/deps = k_e + l0 eps k_e'(e).
  double ke = 0.0, dke = 0.0, ie = 0.0;
  const double e = l0 * eps;
  tanh_stiffness(e, p.elongation, ke, jacobian ? &dke : nullptr, energy ? &ie : nullptr);
  F[0] = ke * eps;
  // Bending: F_kappa = l0 A k_b0(beta) kappa, beta = l0 r, r = |kappa|.
  const double r = std::sqrt(kx * kx + ky * ky);
  const double beta = l0 * r;
  double kb0 = 0.0, dkb0 = 0.0, ib = 0.0;
  tanh_stiffness(beta, p.bending, kb0, jacobian ? &dkb0 : nullptr, energy ? &ib : nullptr);
  const int m = p.asymmetry_lobes;
  const double c = p.asymmetry;
  double sin_m = 0.0, cos_m = 1.0, cphi = 1.0, sphi = 0.0;
  if (r > 0.0) {
    const double inv_r = 1.0 / r;
    cphi = kx * inv_r;
    sphi = ky * inv_r;
    if (m == 3) {  // three bellows: the triple-angle formulas
      sin_m = sphi * (3.0 - 4.0 * sphi * sphi);
      cos_m = cphi * (4.0 * cphi * cphi - 3.0);
    } else {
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
  }
  const double A = 1.0 + c * beta * (1.0 + sin_m);
  const double kb_l0 = l0 * A * kb0;  // the secant stiffness l0 k_b
  F[1] = kb_l0 * kx;
  if (vps == 3) F[2] = kb_l0 * ky;
  if (energy) *energy = ie / (l0 * l0) + A * ib / l0;
  if (!jacobian) return;
  // dF_kappa/dkappa = l0 A k_b0 1 + l0 kappa grad(A k_b0)^T,
  // grad(A k_b0) = k_b0 grad A + A k_b0' l0 kappa / r,
  // grad A = c l0 [(1 + sin m phi) e_r + m cos(m phi) e_phi], e_r = (cphi, sphi),
  // e_phi = (-sphi, cphi). At r = 0 the second term vanishes with kappa.
  double* J = jacobian;
  for (int i = 0; i < vps * vps; ++i) J[i] = 0.0;
  J[0] = ke + e * dke;
  const double kap[2] = {kx, ky};
  double grad[2] = {0.0, 0.0};
  if (r > 0.0) {
    const double dAx = c * l0 * ((1.0 + sin_m) * cphi - m * cos_m * sphi);
    const double dAy = c * l0 * ((1.0 + sin_m) * sphi + m * cos_m * cphi);
    const double radial = A * dkb0 * beta / (r * r);  // A k_b0' l0 / r
    grad[0] = kb0 * dAx + radial * kx;
    grad[1] = kb0 * dAy + radial * ky;
  }
  const int nb = vps - 1;
  for (int i = 0; i < nb; ++i)
    for (int j = 0; j < nb; ++j)
      J[(1 + i) * vps + 1 + j] = (i == j ? kb_l0 : 0.0) + l0 * kap[i] * grad[j];
}

}  // namespace softik::core
