// Arc functions E1..E3 (series and closed forms) and Gauss-Legendre nodes (see dynamics_arc.hpp).
#include "core/dynamics_arc.hpp"

#include <cmath>
#include <numbers>

#include "core/status.hpp"

namespace softik::core {

void arc_functions(double u, std::array<std::array<double, 3>, 3>& e) {
  if (u < 1.0) {
    // Series E_k = sum_j (-1)^j u^j / (2j + k)!, terms to j = 12 (error < 1e-26), and its
    // term-wise derivatives (no division by u); Horner on the precomputed coefficients.
    for (int k = 0; k < 3; ++k) {
      const double* c = arc_detail::kArcSeries.f[k];
      const double* cp = arc_detail::kArcSeries.fp[k];
      const double* cpp = arc_detail::kArcSeries.fpp[k];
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

}  // namespace softik::core
