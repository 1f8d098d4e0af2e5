#include "app/progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <functional>

namespace softik::app {
namespace {
constexpr int kBarWidth = 30;
constexpr auto kRedrawInterval = std::chrono::milliseconds(50);
}  // namespace

ProgressBar::ProgressBar(std::string label, std::size_t total)
    : label_(std::move(label)),
      total_(total),
      enabled_(total > 0 && ::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_ - kRedrawInterval) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(std::size_t done) {
  if (!enabled_ || finished_) return;
  last_done_ = done;
  const auto now = std::chrono::steady_clock::now();
  if (done < total_ && now - last_draw_ < kRedrawInterval) return;
  last_draw_ = now;
  draw(done);
}

void ProgressBar::draw(std::size_t done) {
  if (done > total_) done = total_;
  const double fraction = static_cast<double>(done) / static_cast<double>(total_);
  const int filled = static_cast<int>(fraction * kBarWidth);
  char bar[kBarWidth + 1];
  for (int i = 0; i < kBarWidth; ++i) bar[i] = i < filled ? '#' : '.';
  bar[kBarWidth] = '\0';
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  // \r returns to the line start; \033[K clears what a longer earlier line left behind.
  std::fprintf(stderr, "\r%s [%s] %3d%% %zu/%zu %.1fs\033[K", label_.c_str(), bar,
               static_cast<int>(fraction * 100.0), done, total_, seconds);
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressBar::finish() {
  if (finished_) return;
  finished_ = true;
  if (!enabled_) return;
  if (!drawn_ || last_done_ < total_) draw(last_done_);
  std::fputc('\n', stderr);
  std::fflush(stderr);
}

void TerminalProgress::operator()(std::string_view stage, std::size_t done, std::size_t total) {
  if (!bar_ || stage != stage_) {
    bar_ = std::make_unique<ProgressBar>(std::string(stage), total);
    stage_ = stage;
  }
  bar_->update(done);
  if (done >= total) bar_.reset();  // finish(): the final state and a new line
}

Result<RunResult> run_with_progress(const Scene& scene, PipelineOptions options) {
  TerminalProgress progress;
  options.progress = std::ref(progress);
  return run_pipeline(scene, options);
}

}  // namespace softik::app
