// MP4 output, checked by reopening it with libavformat (codec, pixel format, size, frames,
// duration, colour tags) and by ffprobe when it is installed.
#include "render/video_encoder.hpp"

#include <gtest/gtest.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}

#include <cstdio>
#include <memory>
#include <vector>

#include "render/render_settings.hpp"
#include "test_scene.hpp"

namespace softik::render {
namespace {

struct Probe {
  std::string codec;
  AVPixelFormat pix_fmt = AV_PIX_FMT_NONE;
  int width = 0, height = 0;
  int packets = 0;
  double duration_s = 0;
  AVColorPrimaries primaries = AVCOL_PRI_UNSPECIFIED;
  AVColorSpace colorspace = AVCOL_SPC_UNSPECIFIED;
  bool moov_before_mdat = false;
};

// Opens the file with libavformat, counts the video packets.
Probe probe(const std::filesystem::path& file) {
  Probe p;
  AVFormatContext* fmt = nullptr;
  if (avformat_open_input(&fmt, file.c_str(), nullptr, nullptr) < 0) return p;
  std::unique_ptr<AVFormatContext, void (*)(AVFormatContext*)> guard(
      fmt, [](AVFormatContext* f) { avformat_close_input(&f); });
  if (avformat_find_stream_info(fmt, nullptr) < 0) return p;
  const int vs = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (vs < 0) return p;
  const AVCodecParameters* par = fmt->streams[vs]->codecpar;
  p.codec = avcodec_get_name(par->codec_id);
  p.pix_fmt = static_cast<AVPixelFormat>(par->format);
  p.width = par->width;
  p.height = par->height;
  p.primaries = par->color_primaries;
  p.colorspace = par->color_space;
  p.duration_s = fmt->duration / static_cast<double>(AV_TIME_BASE);
  AVPacket* pkt = av_packet_alloc();
  while (av_read_frame(fmt, pkt) >= 0) {
    if (pkt->stream_index == vs) ++p.packets;
    av_packet_unref(pkt);
  }
  av_packet_free(&pkt);
  // +faststart: the moov box precedes mdat.
  std::FILE* f = std::fopen(file.c_str(), "rb");
  std::vector<char> head(1 << 16);
  const std::size_t n = std::fread(head.data(), 1, head.size(), f);
  std::fclose(f);
  const std::string s(head.data(), n);
  p.moov_before_mdat = s.find("moov") != std::string::npos && s.find("moov") < s.find("mdat");
  return p;
}

// A moving gradient, so the encoder has something to do.
std::vector<std::uint8_t> test_frame(int w, int h, int i) {
  std::vector<std::uint8_t> px(4 * static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = &px[4 * (static_cast<std::size_t>(y) * w + x)];
      p[0] = static_cast<std::uint8_t>(x + 4 * i);
      p[1] = static_cast<std::uint8_t>(y);
      p[2] = 128;
      p[3] = 255;
    }
  return px;
}

TEST(VideoEncoder, ReopenedMp4IsH264Yuv420pWithTheRightSizeFramesAndDuration) {
  const auto dir = testing::scratch("video_encoder");
  const auto file = dir / "clip.mp4";
  VideoOptions o;
  o.width = 320;
  o.height = 180;
  o.fps = 24;
  auto enc = VideoEncoder::open(file, o);
  ASSERT_TRUE(enc.ok()) << enc.error().message;
  for (int i = 0; i < 12; ++i)
    ASSERT_TRUE(enc.value()->add_frame(test_frame(320, 180, i).data()).ok());
  ASSERT_TRUE(enc.value()->finish().ok());
  const Probe p = probe(file);
  EXPECT_EQ(p.codec, "h264");
  EXPECT_EQ(p.pix_fmt, AV_PIX_FMT_YUV420P);
  EXPECT_EQ(p.width, 320);
  EXPECT_EQ(p.height, 180);
  EXPECT_EQ(p.packets, 12);  // drained: no frame lost
  EXPECT_NEAR(p.duration_s, 12.0 / 24.0, 1.0 / 24.0 + 1e-6);
  EXPECT_EQ(p.primaries, AVCOL_PRI_BT709);
  EXPECT_EQ(p.colorspace, AVCOL_SPC_BT709);
  EXPECT_TRUE(p.moov_before_mdat);
}

TEST(VideoEncoder, FfprobeSeesH264Yuv420pAndTheFrameCount) {
  if (std::system("ffprobe -version > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "ffprobe not installed";
  const auto dir = testing::scratch("video_ffprobe");
  const auto file = dir / "clip.mp4";
  VideoOptions o;
  o.width = 160;
  o.height = 90;
  o.fps = 10;
  auto enc = VideoEncoder::open(file, o);
  ASSERT_TRUE(enc.ok()) << enc.error().message;
  for (int i = 0; i < 7; ++i)
    ASSERT_TRUE(enc.value()->add_frame(test_frame(160, 90, i).data()).ok());
  ASSERT_TRUE(enc.value()->finish().ok());
  const std::string cmd =
      "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
      "stream=codec_name,pix_fmt,width,height,nb_read_frames,color_primaries "
      "-of default=noprint_wrappers=1 '" +
      file.string() + "'";
  std::FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, pipe)) out += buf;
  pclose(pipe);
  EXPECT_NE(out.find("codec_name=h264"), std::string::npos) << out;
  EXPECT_NE(out.find("pix_fmt=yuv420p"), std::string::npos) << out;
  EXPECT_NE(out.find("width=160"), std::string::npos) << out;
  EXPECT_NE(out.find("height=90"), std::string::npos) << out;
  EXPECT_NE(out.find("nb_read_frames=7"), std::string::npos) << out;
  EXPECT_NE(out.find("color_primaries=bt709"), std::string::npos) << out;
}

TEST(VideoEncoder, OddSizeIsInvalidInput) {
  const auto dir = testing::scratch("video_odd");
  VideoOptions o;
  o.width = 321;
  o.height = 180;
  auto enc = VideoEncoder::open(dir / "odd.mp4", o);
  ASSERT_FALSE(enc.ok());
  EXPECT_EQ(enc.error().kind, ErrorKind::InvalidInput);
  EXPECT_NE(enc.error().message.find("even"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "odd.mp4"));
}

// No H.264 encoder: a runtime error (exit code 3) naming it, and no file, never a black or empty
// video. (An absent encoder name stands in for a libavcodec built without x264.)
TEST(VideoEncoder, MissingEncoderIsARuntimeErrorAndWritesNothing) {
  const auto dir = testing::scratch("video_no_encoder");
  VideoOptions o;
  o.width = 160;
  o.height = 90;
  o.encoder = "softik-no-such-encoder";
  auto enc = VideoEncoder::open(dir / "none.mp4", o);
  ASSERT_FALSE(enc.ok());
  EXPECT_EQ(enc.error().kind, ErrorKind::Runtime);
  EXPECT_EQ(enc.error().kind, ErrorKind::Runtime);
  EXPECT_NE(enc.error().message.find("softik-no-such-encoder encoder not available"),
            std::string::npos)
      << enc.error().message;
  EXPECT_FALSE(std::filesystem::exists(dir / "none.mp4"));
}

TEST(RenderConfig, OddZeroAndAbsurdSizesGetAClearError) {
  for (auto [w, h] : std::vector<std::pair<int, int>>{
           {321, 180}, {320, 181}, {0, 0}, {100000, 100000}, {-2, 180}}) {
    RenderConfig s;
    s.width = w;
    s.height = h;
    const Status st = validate(s);
    ASSERT_FALSE(st.ok()) << w << "x" << h;
    EXPECT_EQ(st.error().kind, ErrorKind::InvalidInput);
    EXPECT_NE(st.error().message.find(std::to_string(w) + "x" + std::to_string(h)),
              std::string::npos)
        << st.error().message;
    EXPECT_NE(st.error().message.find("even"), std::string::npos) << st.error().message;
  }
  RenderConfig ok;
  ok.width = 1920;
  ok.height = 1080;
  EXPECT_TRUE(validate(ok).ok());
}

}  // namespace
}  // namespace softik::render
