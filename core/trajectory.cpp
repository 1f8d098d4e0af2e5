// Trajectory generators (placeholder).
#include "core/trajectory.hpp"
namespace softik::core {
Result<Trajectory> sample_trajectory(const TrajectorySpec&) { return invalid_input("not implemented"); }
}  // namespace softik::core
