// Simulation stage (placeholder until the dynamics issue lands).
#include "app/pipeline.hpp"

namespace softik::app {

Status stage_simulate(const Scene&, RunArtifacts&) { return Status::success(); }
Status write_sim_outputs(const Scene&, const RunArtifacts&, const std::filesystem::path&) {
  return Status::success();
}

}  // namespace softik::app
