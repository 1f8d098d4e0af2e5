// Render stage (placeholder until the renderer issue lands).
#include "app/pipeline.hpp"

namespace softik::app {

Status stage_render(const Scene&, RunArtifacts&, const std::filesystem::path&) {
  return runtime_error("rendering is not implemented yet");
}

}  // namespace softik::app
