// The render's own check of its files (item 1 of issue 15: a 262-byte video.mp4 with no frames,
// no poster and no key frames was reported as PASS). verify_movie_outputs must refuse every
// broken variant and accept a good render; probe_video's frame count agrees with ffprobe's.
#include "render/video_probe.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "render/media/png.hpp"
#include "render/video_encoder.hpp"
#include "test_scene.hpp"

namespace softik::render {
namespace {
namespace fs = std::filesystem;
using media::write_png;

// A render's summary and its files, as the test varies them.
struct MovieOutputs {
  int frames = 0, width = 0, height = 0, fps = 0;
  std::string video, poster;
  std::vector<std::string> key_frames;
};

Status verify(const fs::path& dir, const MovieOutputs& o) {
  media::RenderSummary summary;
  summary.frames = o.frames, summary.width = o.width, summary.height = o.height,
  summary.fps = o.fps;
  media::Manifest files;
  files.add(o.video, media::FileKind::Video);
  if (!o.poster.empty()) files.add(o.poster, media::FileKind::Poster);
  for (const std::string& k : o.key_frames) files.add(k, media::FileKind::KeyFrame);
  return verify_movie_outputs(dir, summary, files);
}

void write_video(const fs::path& file, int frames, int w = 160, int h = 90) {
  VideoOptions o;
  o.width = w, o.height = h, o.fps = 10;
  auto enc = VideoEncoder::open(file, o);
  ASSERT_TRUE(enc.ok()) << enc.error().message;
  std::vector<std::uint8_t> px(4 * static_cast<std::size_t>(w) * h, 200);
  for (int i = 0; i < frames; ++i) {
    px[static_cast<std::size_t>(i) % px.size()] = static_cast<std::uint8_t>(i);
    ASSERT_TRUE(enc.value()->add_frame(px.data()).ok());
  }
  ASSERT_TRUE(enc.value()->finish().ok());
}

void write_image(const fs::path& file, int w, int h) {
  fs::create_directories(file.parent_path());
  std::vector<std::uint8_t> px(4 * static_cast<std::size_t>(w) * h, 255);
  ASSERT_TRUE(write_png(file, px.data(), w, h).ok());
}

// A complete render folder of `frames` frames (video, poster, two key frames) at 160x90.
MovieOutputs good_render(const fs::path& dir, int frames) {
  write_video(dir / "video.mp4", frames);
  write_image(dir / "poster.png", 160, 90);
  write_image(dir / "keyframes" / "frame_00000.png", 160, 90);
  write_image(dir / "keyframes" / "frame_00004.png", 160, 90);
  MovieOutputs out;
  out.frames = frames, out.width = 160, out.height = 90, out.fps = 10;
  out.video = "video.mp4", out.poster = "poster.png";
  out.key_frames = {"keyframes/frame_00000.png", "keyframes/frame_00004.png"};
  return out;
}

TEST(VerifyMovieOutputs, AcceptsACompleteRender) {
  const fs::path dir = testing::scratch("video_probe_good");
  const MovieOutputs out = good_render(dir, 5);
  const Status s = verify(dir, out);
  EXPECT_TRUE(s.ok()) << s.error().message;
}

TEST(VerifyMovieOutputs, RefusesTheBrokenVariants) {
  const fs::path dir = testing::scratch("video_probe_bad");
  const MovieOutputs good = good_render(dir, 5);
  const auto refused = [&](const MovieOutputs& out, const std::string& fragment) {
    const Status s = verify(dir, out);
    ASSERT_FALSE(s.ok()) << fragment;
    EXPECT_EQ(s.error().kind, ErrorKind::Runtime);
    EXPECT_NE(s.error().message.find(fragment), std::string::npos) << s.error().message;
  };
  // The file: an MP4 with a header and no frames (what 0 or a negative frame count made).
  write_video(dir / "empty.mp4", 0);
  MovieOutputs empty = good;
  empty.video = "empty.mp4";
  refused(empty, "empty.mp4");
  EXPECT_LT(fs::file_size(dir / "empty.mp4"), 1000u);
  // A frame count that is not what was drawn (the "-2147483647 frames" case included).
  MovieOutputs more = good;
  more.frames = 6;
  refused(more, "holds 5 frames of 160x90 (expected 6 frames of 160x90)");
  more.frames = -2147483647;
  refused(more, "holds 5 frames");
  // Not a video at all, a truncated one, a missing one.
  std::ofstream(dir / "text.mp4") << "not a video";
  MovieOutputs text = good;
  text.video = "text.mp4";
  refused(text, "text.mp4 has no readable video stream");
  {
    std::ifstream in(dir / "video.mp4", std::ios::binary);
    std::vector<char> head(600);
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    std::ofstream(dir / "cut.mp4", std::ios::binary).write(head.data(), in.gcount());
  }
  MovieOutputs cut = good;
  cut.video = "cut.mp4";
  refused(cut, "cut.mp4");
  MovieOutputs missing = good;
  missing.video = "none.mp4";
  refused(missing, "none.mp4 has no readable video stream");
  // The stills: missing, or of another size.
  MovieOutputs no_poster = good;
  no_poster.poster = "nope.png";
  refused(no_poster, "nope.png is missing or not a PNG");
  write_image(dir / "small.png", 80, 45);
  MovieOutputs small_key = good;
  small_key.key_frames.push_back("small.png");
  refused(small_key, "small.png is 80x45, expected 160x90");
}

TEST(ProbeVideo, FrameCountAgreesWithFfprobe) {
  if (std::system("ffprobe -version > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "ffprobe not installed";
  const fs::path dir = testing::scratch("video_probe_ffprobe");
  write_video(dir / "v.mp4", 7);
  const VideoProbe p = probe_video(dir / "v.mp4");
  const std::string cmd =
      "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
      "stream=nb_read_frames -of default=noprint_wrappers=1:nokey=1 '" +
      (dir / "v.mp4").string() + "'";
  std::FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  char buf[64] = {};
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, pipe);
  pclose(pipe);
  EXPECT_EQ(std::stoll(std::string(buf, n)), p.packets);
  EXPECT_EQ(p.packets, 7);
  EXPECT_EQ(p.codec, "h264");
  EXPECT_EQ(p.width, 160);
}

}  // namespace
}  // namespace softik::render
