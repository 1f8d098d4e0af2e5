#pragma once
// Progress on stderr, drawn only when stderr is a terminal (isatty), so logs, pipes and tests see
// nothing: a one-line ProgressBar, and TerminalProgress, the pipeline's progress callback of
// every command (one bar per stage):
//   Result<RunResult> run = run_with_progress(scene, options);
#include <chrono>
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

#include "app/pipeline.hpp"

namespace softik::app {

class ProgressBar {
 public:
  // `label` is shown before the bar; `total` is the number of work items (0: nothing drawn).
  ProgressBar(std::string label, std::size_t total);
  ~ProgressBar();  // finish()
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // Reports that `done` of `total` items are finished. Redraws at most every 50 ms (and at the
  // end), so calling it once per item is cheap.
  void update(std::size_t done);
  // Draws the final state and ends the line. Idempotent.
  void finish();

  // Whether this bar draws at all (stderr is a terminal).
  bool enabled() const { return enabled_; }

 private:
  void draw(std::size_t done);

  std::string label_;
  std::size_t total_;
  std::size_t last_done_ = 0;
  bool enabled_;
  bool drawn_ = false;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

// A pipeline ProgressFn (app/pipeline.hpp): a bar per stage, ended when the stage reports
// done == total or the next stage starts.
class TerminalProgress {
 public:
  void operator()(std::string_view stage, std::size_t done, std::size_t total);

 private:
  std::string stage_;
  std::unique_ptr<ProgressBar> bar_;
};

// run_pipeline with a TerminalProgress as options.progress: what every pipeline command runs.
Result<RunResult> run_with_progress(const Scene& scene, PipelineOptions options);

}  // namespace softik::app
