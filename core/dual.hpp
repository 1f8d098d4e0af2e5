#pragma once
// Dual numbers: a value and its time derivative along a direction (forward-mode automatic
// differentiation of first order). The dynamics' generic sweeps seed the state q with its rate qd,
// so that every quantity computed from q carries its rate along the motion: a slice's position p
// then carries its velocity, a Jacobian column J_k its rate dJ_k/dt.
namespace softik::core {

struct Dual {
  double v = 0.0;  // value
  double d = 0.0;  // derivative
};

inline Dual operator+(Dual a, Dual b) { return {a.v + b.v, a.d + b.d}; }
inline Dual operator-(Dual a, Dual b) { return {a.v - b.v, a.d - b.d}; }
inline Dual operator-(Dual a) { return {-a.v, -a.d}; }
inline Dual operator*(Dual a, Dual b) { return {a.v * b.v, a.v * b.d + a.d * b.v}; }
inline Dual operator*(double s, Dual a) { return {s * a.v, s * a.d}; }
inline Dual operator*(Dual a, double s) { return {s * a.v, s * a.d}; }
inline Dual operator+(Dual a, double s) { return {a.v + s, a.d}; }
inline Dual operator+(double s, Dual a) { return {a.v + s, a.d}; }
inline Dual operator-(Dual a, double s) { return {a.v - s, a.d}; }
inline Dual operator-(double s, Dual a) { return {s - a.v, -a.d}; }

// The value and derivative parts of a plain double (a constant) or a Dual.
inline double val(double x) { return x; }
inline double val(Dual x) { return x.v; }
inline double der(double) { return 0.0; }
inline double der(Dual x) { return x.d; }

}  // namespace softik::core
