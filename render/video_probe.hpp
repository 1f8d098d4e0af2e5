#pragma once
// A render's own check of what it wrote, at ffprobe's level: the MP4 is reopened with
// libavformat and must hold one video stream of the frame size with exactly as many packets as
// frames were drawn; the poster and key frames must be PNGs of the frame size. A render whose
// files fail this is a runtime failure (exit 3), never a PASS.
#include <cstdint>
#include <filesystem>
#include <string>

#include "core/status.hpp"
#include "render/media/manifest.hpp"
#include "render/media/render_summary.hpp"

namespace softik::render {

// What libavformat sees in a video file (opened = false: it could not be read; error says why).
struct VideoProbe {
  bool opened = false;
  std::string error;
  bool has_video = false;
  std::string codec;  // "h264"
  int width = 0, height = 0;
  std::int64_t packets = 0;  // video packets (one per frame for softik's H.264)
  double duration_s = 0.0;
};
VideoProbe probe_video(const std::filesystem::path& file);

// Checks the video, the poster and the key frames `files` lists (relative to dir) against
// out.frames, width and height. Runtime error naming the file and the mismatch.
Status verify_movie_outputs(const std::filesystem::path& dir, const media::RenderSummary& out,
                            const media::Manifest& files);

}  // namespace softik::render
