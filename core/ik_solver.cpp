// IK (placeholder).
#include "core/ik_solver.hpp"
namespace softik::core {
IkTrack solve_track(const RobotModel&, const IkOptions& o, const Trajectory&, const Configuration&) {
  IkTrack t; t.solver = o.solver; return t;
}
const char* to_string(IkSolverKind k) {
  switch (k) { case IkSolverKind::Sqp: return "sqp"; case IkSolverKind::Dls: return "dls"; default: return "analytic"; }
}
}  // namespace softik::core
