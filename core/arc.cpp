// Arc building blocks of one segment: shape functions, drift factor, local transform.
#include "core/arc.hpp"

#include <cmath>

namespace softik::core {

double drift_factor(double theta_rad, int links) {
  // c = x / sin x with x = theta / (2n): the sine form of (theta/n) / sqrt(2 - 2 cos(theta/n))
  const double x = theta_rad / (2.0 * links);
  if (std::abs(x) < 1e-4) {
    const double x2 = x * x;
    return 1.0 + x2 * (1.0 / 6 + x2 * 7.0 / 360);
  }
  return x / std::sin(x);
}

ArcShape arc_shape(double t) {
  ArcShape s;
  const double t2 = t * t;
  if (std::abs(t) < 1e-2) {
    // Taylor series: g = sum (-1)^(k+1) t^(2k-1)/(2k)!, h = sum (-1)^k t^(2k)/(2k+1)!
    s.g = t * (0.5 - t2 * (1.0 / 24 - t2 * (1.0 / 720 - t2 * (1.0 / 40320 - t2 / 3628800))));
    s.dg = 0.5 - t2 * (1.0 / 8 - t2 * (1.0 / 144 - t2 * (1.0 / 5760 - t2 / 403200)));
    s.h = 1.0 - t2 * (1.0 / 6 - t2 * (1.0 / 120 - t2 * (1.0 / 5040 - t2 / 362880)));
    s.dh = -t * (1.0 / 3 - t2 * (1.0 / 30 - t2 * (1.0 / 840 - t2 / 45360)));
    return s;
  }
  const double st = std::sin(t), ct = std::cos(t), sh = std::sin(0.5 * t);
  // 1 - cos t = 2 sin^2(t/2): no cancellation
  const double one_minus_cos = 2.0 * sh * sh;
  s.g = one_minus_cos / t;
  s.h = st / t;
  s.dg = (t * st - one_minus_cos) / t2;
  s.dh = (t * ct - st) / t2;
  return s;
}

double drift_factor_derivative(double theta, int links) {
  // c = x / sin x with x = theta / (2n); dc/dtheta = (1/(2n)) (sin x - x cos x) / sin^2 x
  const double x = theta / (2.0 * links);
  double dc_dx;
  if (std::abs(x) < 1e-3) {
    const double x2 = x * x;
    dc_dx = x * (1.0 / 3 + x2 * (7.0 / 90 + x2 * 31.0 / 2520));
  } else {
    const double sx = std::sin(x);
    dc_dx = (sx - x * std::cos(x)) / (sx * sx);
  }
  return dc_dx / (2.0 * links);
}

void segment_local(const RobotModel& model, int segment, double dL, double theta, double phi,
                   bool with_derivatives, SegmentLocal* out) {
  const SegmentSpec& spec = model.segments[static_cast<std::size_t>(segment)];
  const double cp = std::cos(phi), sp = std::sin(phi);
  const double ct = std::cos(theta), st = std::sin(theta);
  const double sh = std::sin(0.5 * theta);
  const double v = 2.0 * sh * sh;  // 1 - cos theta
  const ArcShape a = arc_shape(theta);

  // Arc length: with compensation dL extends the arc; without, L + dL is the chord sum
  const double chord_or_arc = spec.length_mm + dL;
  double l, dl_ddL, dl_dtheta;
  if (model.compensate_drift) {
    l = chord_or_arc;
    dl_ddL = 1.0;
    dl_dtheta = 0.0;
  } else {
    const double c = drift_factor(theta, model.links);
    l = chord_or_arc * c;
    dl_ddL = c;
    dl_dtheta = chord_or_arc * drift_factor_derivative(theta, model.links);
  }
  out->arc_length_mm = l;
  out->dl_ddL = dl_ddL;
  out->dl_dtheta = dl_dtheta;
  out->p << l * cp * a.g, l * sp * a.g, l * a.h;

  // Local rotation
  if (model.convention == Convention::Pcc) {
    out->R << 1.0 - cp * cp * v, -cp * sp * v, cp * st,  //
        -cp * sp * v, 1.0 - sp * sp * v, sp * st,        //
        -cp * st, -sp * st, ct;
  } else {
    out->R << cp * ct, -sp, cp * st,  //
        sp * ct, cp, sp * st,         //
        -st, 0.0, ct;
  }
  if (!with_derivatives) return;

  out->dp_ddL << dl_ddL * cp * a.g, dl_ddL * sp * a.g, dl_ddL * a.h;
  out->dp_dtheta << dl_dtheta * cp * a.g + l * cp * a.dg, dl_dtheta * sp * a.g + l * sp * a.dg,
      dl_dtheta * a.h + l * a.dh;
  out->dp_dphi << -l * sp * a.g, l * cp * a.g, 0.0;
  if (model.convention == Convention::Pcc) {
    const double c2s = cp * cp - sp * sp, cs = cp * sp;
    out->dR_dtheta << -cp * cp * st, -cs * st, cp * ct,  //
        -cs * st, -sp * sp * st, sp * ct,                //
        -cp * ct, -sp * ct, -st;
    out->dR_dphi << 2.0 * cs * v, -c2s * v, -sp * st,  //
        -c2s * v, -2.0 * cs * v, cp * st,              //
        sp * st, -cp * st, 0.0;
  } else {
    out->dR_dtheta << -cp * st, 0.0, cp * ct,  //
        -sp * st, 0.0, sp * ct,                //
        -ct, 0.0, -st;
    out->dR_dphi << -sp * ct, -cp, -sp * st,  //
        cp * ct, -sp, cp * st,                //
        0.0, 0.0, 0.0;
  }
}

Eigen::Matrix3d planar_frame() {
  Eigen::Matrix3d m;
  m << 0, 0, 1,  //
      1, 0, 0,   //
      0, 1, 0;
  return m;
}

}  // namespace softik::core
