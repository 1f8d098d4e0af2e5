// libavformat's view of a written video, and the render stage's check of its own files.
#include "render/video_probe.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}

#include <algorithm>
#include <array>
#include <fstream>
#include <memory>

namespace softik::render {
namespace {

struct InputDel {
  void operator()(AVFormatContext* f) const { avformat_close_input(&f); }
};
struct PacketDel {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};

// Width and height from a PNG's IHDR chunk (bytes 16..23, big-endian), or {0, 0}.
std::array<std::uint32_t, 2> png_header_size(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::array<unsigned char, 24> h{};
  if (!in.read(reinterpret_cast<char*>(h.data()), h.size())) return {0, 0};
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!std::equal(kSignature, kSignature + 8, h.begin())) return {0, 0};
  const auto be32 = [&](int at) {
    return (std::uint32_t{h[at]} << 24) | (std::uint32_t{h[at + 1]} << 16) |
           (std::uint32_t{h[at + 2]} << 8) | std::uint32_t{h[at + 3]};
  };
  return {be32(16), be32(20)};
}

Status check_png(const std::filesystem::path& file, int width, int height) {
  const auto size = png_header_size(file);
  if (size[0] == 0)
    return runtime_error("render check: " + file.string() + " is missing or not a PNG");
  if (size[0] != static_cast<std::uint32_t>(width) || size[1] != static_cast<std::uint32_t>(height))
    return runtime_error("render check: " + file.string() + " is " + std::to_string(size[0]) + "x" +
                         std::to_string(size[1]) + ", expected " + std::to_string(width) + "x" +
                         std::to_string(height));
  return Status::success();
}

}  // namespace

VideoProbe probe_video(const std::filesystem::path& file) {
  VideoProbe p;
  AVFormatContext* raw = nullptr;
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  if (const int rc = avformat_open_input(&raw, file.c_str(), nullptr, nullptr); rc < 0) {
    av_strerror(rc, buf, sizeof buf);
    p.error = buf;
    return p;
  }
  std::unique_ptr<AVFormatContext, InputDel> fmt(raw);
  p.opened = true;
  if (const int rc = avformat_find_stream_info(fmt.get(), nullptr); rc < 0) {
    av_strerror(rc, buf, sizeof buf);
    p.error = buf;
    return p;
  }
  const int vs = av_find_best_stream(fmt.get(), AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (vs < 0) {
    p.error = "no video stream";
    return p;
  }
  p.has_video = true;
  const AVCodecParameters* par = fmt->streams[vs]->codecpar;
  p.codec = avcodec_get_name(par->codec_id);
  p.width = par->width;
  p.height = par->height;
  if (fmt->duration > 0) p.duration_s = fmt->duration / static_cast<double>(AV_TIME_BASE);
  std::unique_ptr<AVPacket, PacketDel> pkt(av_packet_alloc());
  while (av_read_frame(fmt.get(), pkt.get()) >= 0) {
    if (pkt->stream_index == vs) ++p.packets;
    av_packet_unref(pkt.get());
  }
  return p;
}

Status verify_movie_outputs(const std::filesystem::path& dir, const media::RenderSummary& out,
                            const media::Manifest& files) {
  const std::filesystem::path video = dir / files.first(media::FileKind::Video);
  const VideoProbe p = probe_video(video);
  const std::string expected = std::to_string(out.frames) + " frames of " +
                               std::to_string(out.width) + "x" + std::to_string(out.height);
  if (!p.has_video)
    return runtime_error("render check: " + video.string() + " has no readable video stream (" +
                         p.error + "; expected " + expected + ")");
  if (p.width != out.width || p.height != out.height || p.packets != out.frames || out.frames <= 0)
    return runtime_error("render check: " + video.string() + " holds " + std::to_string(p.packets) +
                         " frames of " + std::to_string(p.width) + "x" + std::to_string(p.height) +
                         " (expected " + expected + ")");
  if (const std::string poster = files.first(media::FileKind::Poster); !poster.empty())
    if (Status s = check_png(dir / poster, out.width, out.height); !s.ok()) return s;
  for (const std::string& k : files.paths(media::FileKind::KeyFrame))
    if (Status s = check_png(dir / k, out.width, out.height); !s.ok()) return s;
  return Status::success();
}

}  // namespace softik::render
