// libav boundary: H.264 MP4 encoding with RAII handles and av_strerror messages.
#include "render/video_encoder.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
}

namespace softik::render {

std::string av_error_text(int code) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, buf, sizeof buf);
  return buf;
}

namespace {
struct CodecCtxDel {
  void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct FrameDel {
  void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketDel {
  void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct FormatDel {
  void operator()(AVFormatContext* f) const {
    if (f->pb && !(f->oformat->flags & AVFMT_NOFILE)) avio_closep(&f->pb);
    avformat_free_context(f);
  }
};
Error av_fail(const std::string& what, int code) {
  return runtime_error(what + ": " + av_error_text(code));
}

// RGBA8 (full range) -> YUV420P, BT.709 limited range (Y 16..235, Cb/Cr 16..240), chroma the mean
// of each 2x2 block. Fixed point with 16 fractional bits; one pass over two rows at a time (what
// swscale did here, at a fraction of its cost). Width and height are even.
constexpr int q16(double v) { return static_cast<int>(v * 65536.0 + (v < 0 ? -0.5 : 0.5)); }
struct Bt709 {
  static constexpr double kr = 0.2126, kb = 0.0722, kg = 1.0 - kr - kb;
  static constexpr double ys = 219.0 / 255.0, cs = 224.0 / 255.0;
  static constexpr auto q = q16;
  static constexpr int yr = q(ys * kr), yg = q(ys * kg), yb = q(ys * kb);
  static constexpr int ur = q(-cs * kr / (2 * (1 - kb))), ug = q(-cs * kg / (2 * (1 - kb))),
                       ub = q(cs * 0.5);
  static constexpr int vr = q(cs * 0.5), vg = q(-cs * kg / (2 * (1 - kr))),
                       vb = q(-cs * kb / (2 * (1 - kr)));
};

inline std::uint8_t luma(const std::uint8_t* p) {
  using C = Bt709;
  return static_cast<std::uint8_t>(
      ((16 << 16) + C::yr * p[0] + C::yg * p[1] + C::yb * p[2] + (1 << 15)) >> 16);
}

void rgba_to_yuv420p(const std::uint8_t* rgba, int stride, int w, int h, AVFrame* f) {
  using C = Bt709;
  for (int y = 0; y < h; y += 2) {
    const std::uint8_t* r0 = rgba + static_cast<std::ptrdiff_t>(y) * stride;
    const std::uint8_t* r1 = r0 + stride;
    std::uint8_t* y0 = f->data[0] + static_cast<std::ptrdiff_t>(y) * f->linesize[0];
    std::uint8_t* y1 = y0 + f->linesize[0];
    std::uint8_t* u = f->data[1] + static_cast<std::ptrdiff_t>(y / 2) * f->linesize[1];
    std::uint8_t* v = f->data[2] + static_cast<std::ptrdiff_t>(y / 2) * f->linesize[2];
    for (int x = 0; x < w; x += 2) {
      const std::uint8_t* a = r0 + 4 * x;
      const std::uint8_t* b = r1 + 4 * x;
      y0[x] = luma(a);
      y0[x + 1] = luma(a + 4);
      y1[x] = luma(b);
      y1[x + 1] = luma(b + 4);
      const int R = a[0] + a[4] + b[0] + b[4], G = a[1] + a[5] + b[1] + b[5],
                B = a[2] + a[6] + b[2] + b[6];
      // Sums of four: 2 more fractional bits.
      u[x / 2] = static_cast<std::uint8_t>(
          ((128 << 18) + C::ur * R + C::ug * G + C::ub * B + (1 << 17)) >> 18);
      v[x / 2] = static_cast<std::uint8_t>(
          ((128 << 18) + C::vr * R + C::vg * G + C::vb * B + (1 << 17)) >> 18);
    }
  }
}
}  // namespace

struct VideoEncoder::Impl {
  std::unique_ptr<AVFormatContext, FormatDel> fmt;
  std::unique_ptr<AVCodecContext, CodecCtxDel> codec;
  std::unique_ptr<AVFrame, FrameDel> frame;
  std::unique_ptr<AVPacket, PacketDel> packet;
  AVStream* stream = nullptr;
  int width = 0, height = 0, count = 0;
  bool header_written = false, finished = false;
  std::string file;

  // Sends a frame (or nullptr to drain) and writes every packet that comes out.
  Status send(AVFrame* f) {
    int rc = avcodec_send_frame(codec.get(), f);
    if (rc < 0) return av_fail("encoding a frame of " + file, rc);
    for (;;) {
      rc = avcodec_receive_packet(codec.get(), packet.get());
      if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return Status::success();
      if (rc < 0) return av_fail("encoding " + file, rc);
      av_packet_rescale_ts(packet.get(), codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      rc = av_interleaved_write_frame(fmt.get(), packet.get());
      if (rc < 0) return av_fail("writing " + file, rc);
    }
  }
};

VideoEncoder::VideoEncoder() : impl_(std::make_unique<Impl>()) {}

VideoEncoder::~VideoEncoder() {
  if (impl_ && impl_->header_written && !impl_->finished) (void)finish();
}

int VideoEncoder::frames() const { return impl_->count; }

Result<std::unique_ptr<VideoEncoder>> VideoEncoder::open(const std::filesystem::path& path,
                                                         const VideoOptions& o) {
  if (o.width <= 0 || o.height <= 0 || o.width % 2 || o.height % 2)
    return invalid_input("video size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                         " must be even and positive for yuv420p H.264");
  if (o.fps <= 0) return invalid_input("video fps must be positive");
  // libav reports through av_log; keep only errors (results come back as Status).
  av_log_set_level(AV_LOG_ERROR);
  std::unique_ptr<VideoEncoder> enc(new VideoEncoder());
  Impl& m = *enc->impl_;
  m.file = path.string();
  m.width = o.width;
  m.height = o.height;

  // The encoder: libx264 only (browsers need H.264; no silent fallback).
  const AVCodec* codec = avcodec_find_encoder_by_name(o.encoder.c_str());
  if (!codec)
    return runtime_error(
        o.encoder +
        " encoder not available in this libavcodec build (install libavcodec with x264 support: Debian's libavcodec59 has it)");

  // Container.
  AVFormatContext* fmt_raw = nullptr;
  int rc = avformat_alloc_output_context2(&fmt_raw, nullptr, "mp4", m.file.c_str());
  if (rc < 0 || !fmt_raw) return av_fail("creating the MP4 container for " + m.file, rc);
  m.fmt.reset(fmt_raw);
  m.stream = avformat_new_stream(m.fmt.get(), nullptr);
  if (!m.stream) return runtime_error("cannot add a video stream to " + m.file);

  // Codec settings: yuv420p explicitly, time base 1/fps, BT.709 tags, limited range.
  m.codec.reset(avcodec_alloc_context3(codec));
  if (!m.codec) return runtime_error("cannot allocate the H.264 encoder");
  AVCodecContext* c = m.codec.get();
  c->width = o.width;
  c->height = o.height;
  c->pix_fmt = AV_PIX_FMT_YUV420P;
  c->time_base = AVRational{1, o.fps};
  c->framerate = AVRational{o.fps, 1};
  c->gop_size = o.fps * 2;
  c->max_b_frames = 2;
  c->color_primaries = AVCOL_PRI_BT709;
  c->color_trc = AVCOL_TRC_BT709;
  c->colorspace = AVCOL_SPC_BT709;
  c->color_range = AVCOL_RANGE_MPEG;
  c->thread_count = o.threads;
  if (m.fmt->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  av_opt_set(c->priv_data, "preset", o.preset.c_str(), 0);
  av_opt_set(c->priv_data, "crf", std::to_string(o.crf).c_str(), 0);
  av_opt_set(c->priv_data, "profile", "high", 0);
  rc = avcodec_open2(c, codec, nullptr);
  if (rc < 0) return av_fail("opening libx264", rc);
  rc = avcodec_parameters_from_context(m.stream->codecpar, c);
  if (rc < 0) return av_fail("copying codec parameters", rc);
  m.stream->time_base = c->time_base;
  m.stream->avg_frame_rate = c->framerate;

  // Frame buffers (RGBA -> YUV420 BT.709 is rgba_to_yuv420p).
  m.frame.reset(av_frame_alloc());
  m.packet.reset(av_packet_alloc());
  if (!m.frame || !m.packet) return runtime_error("out of memory allocating video frames");
  m.frame->format = AV_PIX_FMT_YUV420P;
  m.frame->width = o.width;
  m.frame->height = o.height;
  rc = av_frame_get_buffer(m.frame.get(), 0);
  if (rc < 0) return av_fail("allocating a video frame", rc);

  // File and header (+faststart moves the index to the front at the trailer).
  rc = avio_open(&m.fmt->pb, m.file.c_str(), AVIO_FLAG_WRITE);
  if (rc < 0) return av_fail("cannot create " + m.file, rc);
  AVDictionary* opts = nullptr;
  av_dict_set(&opts, "movflags", "+faststart", 0);
  rc = avformat_write_header(m.fmt.get(), &opts);
  av_dict_free(&opts);
  if (rc < 0) return av_fail("writing the MP4 header of " + m.file, rc);
  m.header_written = true;
  return enc;
}

Status VideoEncoder::add_frame(const std::uint8_t* rgba, int stride) {
  Impl& m = *impl_;
  if (m.finished) return runtime_error("add_frame after finish");
  int rc = av_frame_make_writable(m.frame.get());
  if (rc < 0) return av_fail("video frame not writable", rc);
  rgba_to_yuv420p(rgba, stride > 0 ? stride : 4 * m.width, m.width, m.height, m.frame.get());
  m.frame->pts = m.count++;
  return m.send(m.frame.get());
}

Status VideoEncoder::finish() {
  Impl& m = *impl_;
  if (m.finished) return Status::success();
  m.finished = true;
  // Drain (else the last frames are lost), then always write the trailer.
  Status drained = m.send(nullptr);
  const int rc = av_write_trailer(m.fmt.get());
  if (!drained.ok()) return drained;
  if (rc < 0) return av_fail("writing the MP4 trailer of " + m.file, rc);
  if (m.fmt->pb) avio_closep(&m.fmt->pb);
  return Status::success();
}

}  // namespace softik::render
