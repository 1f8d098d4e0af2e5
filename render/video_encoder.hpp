#pragma once
// MP4 writer: H.264 (libx264) in yuv420p with BT.709 tags and +faststart, browser-playable.
// The only file that includes libav; AVERROR codes become messages through av_strerror.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "core/status.hpp"

namespace softik::render {

struct VideoOptions {
  int width = 1280, height = 720;  // even
  int fps = 30;
  int crf = 20;                     // x264 constant rate factor
  std::string preset = "veryfast";  // x264 preset
  // x264 threads (0: libav's choice, 1.5 per core plus a lookahead thread). 1 by default: the
  // renderer keeps the cores busy (GL thread and llvmpipe's rasteriser threads) while the encoder
  // thread, alone, needs a fraction of a frame's time; x264's frame threads only add copies, sync
  // and memory (~5% of the pipeline's CPU at 720p).
  int threads = 1;
  // The libavcodec encoder by name. Only H.264 makes browser-playable files, so this stays
  // "libx264" in the product; tests name an absent encoder to exercise the missing-x264 path.
  std::string encoder = "libx264";
};

class VideoEncoder {
 public:
  // Opens `file` for writing. Runtime error (exit code 3) when libx264 is missing or the file
  // cannot be created; InvalidInput for odd or non-positive sizes.
  static Result<std::unique_ptr<VideoEncoder>> open(const std::filesystem::path& file,
                                                    const VideoOptions& options);
  ~VideoEncoder();  // finishes the file if finish() was not called (best effort)

  // Appends one frame: RGBA8, rows top to bottom, `stride` bytes per row (4 * width when 0).
  // Frame i gets pts = i in the time base 1/fps.
  Status add_frame(const std::uint8_t* rgba, int stride = 0);
  // Drains the encoder, writes the trailer and closes the file.
  Status finish();
  int frames() const;

 private:
  VideoEncoder();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Text of an AVERROR code (av_strerror), for messages.
std::string av_error_text(int code);

}  // namespace softik::render
