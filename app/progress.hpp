#pragma once
// A one-line progress bar on stderr, drawn only when stderr is a terminal (isatty), so logs,
// pipes and tests see nothing. Reusable by every command:
//   ProgressBar bar("ik", points);  ... bar.update(done); ...  bar.finish();
#include <chrono>
#include <cstddef>
#include <string>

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

}  // namespace softik::app
