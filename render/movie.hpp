#pragma once
// The whole render of a run: frames drawn on the calling thread (which owns the GL context),
// converted and encoded to MP4 on a second thread, PNGs (poster, key frames, optional every
// frame, still plots) written on a third. Bounded queues between them; every thread is joined on
// every exit path.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/status.hpp"
#include "render/animation.hpp"
#include "render/media/manifest.hpp"
#include "render/media/render_summary.hpp"
#include "render/render_settings.hpp"

namespace softik::render {

// Called on the render thread after each frame (done frames, total frames).
using ProgressFn = std::function<void(int done, int total)>;

// Renders `animation` with `settings` into `dir` (which must exist): video.mp4, poster.png,
// keyframes/, plots/ (every plot as .svg and .png) and, with settings.png_frames, frames/. With
// background = "transparent" the PNGs have alpha and the video shows the theme's background.
// When `files` is given, every file written is added to it (relative to dir, with its kind) once
// the render succeeded. Runtime error (exit 3) when no GL context can be created, libx264 is
// missing or a file cannot be written; InvalidInput for settings that fail validate().
Result<media::RenderSummary> render_movie(const Animation& animation, const RenderConfig& settings,
                                          const std::filesystem::path& dir,
                                          const ProgressFn& progress = {},
                                          media::Manifest* files = nullptr);

class FrameRenderer;
// The same with a renderer made earlier (created with settings.msaa; reused by benchmarks).
// With stills = false, no plots/ are rendered.
Result<media::RenderSummary> render_movie(FrameRenderer& renderer, const Animation& animation,
                                          const RenderConfig& settings,
                                          const std::filesystem::path& dir,
                                          const ProgressFn& progress = {}, bool stills = true,
                                          media::Manifest* files = nullptr);

// Frame indices of the key frames: `count` frames spread evenly over [0, frames), first and last
// included (fewer when there are fewer frames).
std::vector<int> key_frame_indices(int frames, int count);
// The poster's frame index (three quarters through, so the trail shows most of the path).
int poster_frame_index(int frames);

}  // namespace softik::render
