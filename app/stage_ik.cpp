// IK stage (placeholder).
#include "app/pipeline.hpp"
namespace softik::app {
Status stage_ik(const Scene&, RunArtifacts&) { return runtime_error("not implemented"); }
Status write_ik_outputs(const Scene&, const RunArtifacts&, const std::filesystem::path&) {
  return runtime_error("not implemented");
}
ExitCode ik_exit_code(const RunArtifacts&) { return ExitCode::Ok; }
}  // namespace softik::app
