// Report stage (placeholder until the report issue lands).
#include "app/pipeline.hpp"

namespace softik::app {

Status stage_report(const Scene&, const RunArtifacts&, const std::filesystem::path&) {
  return runtime_error("reports are not implemented yet");
}

}  // namespace softik::app
