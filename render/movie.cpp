// Threaded render pipeline: draw (GL thread) -> encode (encoder thread) -> PNG (writer thread).
#include "render/movie.hpp"

#include <condition_variable>
#include <cstdio>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>

#include "render/figure_svg.hpp"
#include "render/frame_renderer.hpp"
#include "render/media/file_writer.hpp"
#include "render/media/png.hpp"
#include "render/video_encoder.hpp"

namespace softik::render {

namespace {

// A bounded blocking queue; pop() returns nullopt once closed and empty.
template <class T>
class Channel {
 public:
  explicit Channel(std::size_t capacity) : cap_(capacity) {}
  // False when the channel was closed (the consumer gave up).
  bool push(T v) {
    std::unique_lock lk(mu_);
    not_full_.wait(lk, [&] { return q_.size() < cap_ || closed_; });
    if (closed_) return false;
    q_.push_back(std::move(v));
    not_empty_.notify_one();
    return true;
  }
  std::optional<T> pop() {
    std::unique_lock lk(mu_);
    not_empty_.wait(lk, [&] { return !q_.empty() || closed_; });
    if (q_.empty()) return std::nullopt;
    T v = std::move(q_.front());
    q_.pop_front();
    not_full_.notify_one();
    return v;
  }
  // Non-blocking pop (nullopt when empty).
  std::optional<T> try_pop() {
    std::lock_guard lk(mu_);
    if (q_.empty()) return std::nullopt;
    T v = std::move(q_.front());
    q_.pop_front();
    not_full_.notify_one();
    return v;
  }
  // Non-blocking push (drops the value when full or closed).
  void offer(T v) {
    std::lock_guard lk(mu_);
    if (closed_ || q_.size() >= cap_) return;
    q_.push_back(std::move(v));
    not_empty_.notify_one();
  }
  void close() {
    std::lock_guard lk(mu_);
    closed_ = true;
    not_empty_.notify_all();
    not_full_.notify_all();
  }

 private:
  std::size_t cap_;
  std::deque<T> q_;
  bool closed_ = false;
  std::mutex mu_;
  std::condition_variable not_empty_, not_full_;
};

// First error wins; shared by the threads.
class ErrorSlot {
 public:
  void set(const Error& e) {
    std::lock_guard lk(mu_);
    if (!error_) error_ = e;
  }
  std::optional<Error> get() {
    std::lock_guard lk(mu_);
    return error_;
  }

 private:
  std::mutex mu_;
  std::optional<Error> error_;
};

struct FrameJob {
  int index = 0;
  std::shared_ptr<Image> image;
  std::vector<std::string> png_names;  // where this frame also goes as PNG (relative)
  bool encode = true;
};

// Straight-alpha RGBA composited over an opaque colour (what the video shows of a transparent
// frame).
void composite_over(const Image& img, const Color& bg, std::vector<std::uint8_t>& out) {
  out.resize(img.rgba.size());
  const int b[3] = {static_cast<int>(std::lround(bg.r * 255)),
                    static_cast<int>(std::lround(bg.g * 255)),
                    static_cast<int>(std::lround(bg.b * 255))};
  for (std::size_t i = 0; i + 3 < img.rgba.size(); i += 4) {
    const int a = img.rgba[i + 3];
    for (int c = 0; c < 3; ++c)
      out[i + c] = static_cast<std::uint8_t>((img.rgba[i + c] * a + b[c] * (255 - a) + 127) / 255);
    out[i + 3] = 255;
  }
}

std::string frame_name(const char* folder, int i) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s/frame_%05d.png", folder, i);
  return buf;
}

}  // namespace

std::vector<int> key_frame_indices(int frames, int count) {
  std::vector<int> out;
  if (frames <= 0 || count <= 0) return out;
  if (count == 1 || frames == 1) return {frames / 2};
  for (int k = 0; k < count; ++k) {
    const int i = static_cast<int>((static_cast<long long>(k) * (frames - 1)) / (count - 1));
    if (out.empty() || out.back() != i) out.push_back(i);
  }
  return out;
}

int poster_frame_index(int frames) { return frames <= 1 ? 0 : (3 * (frames - 1)) / 4; }

Result<media::RenderSummary> render_movie(const Animation& anim, const RenderConfig& s,
                                          const std::filesystem::path& dir,
                                          const ProgressFn& progress, media::Manifest* files) {
  if (Status v = validate(s); !v.ok()) return v.error();
  // GL first: without a context there is nothing to encode (never a black video).
  auto renderer = FrameRenderer::create(s.msaa, s.height);
  if (!renderer.ok()) return renderer.error();
  return render_movie(*renderer.value(), anim, s, dir, progress, true, files);
}

Result<media::RenderSummary> render_movie(FrameRenderer& gl, const Animation& anim,
                                          const RenderConfig& s, const std::filesystem::path& dir,
                                          const ProgressFn& progress, bool stills,
                                          media::Manifest* files) {
  if (Status v = validate(s); !v.ok()) return v.error();

  media::RenderSummary out;
  out.renderer = gl.description();
  out.frames = anim.frame_count();
  out.width = s.width;
  out.height = s.height;
  out.fps = s.fps;
  out.msaa = gl.msaa();
  out.notes = anim.notes();
  const std::string video_file = "video.mp4", poster_file = "poster.png";
  media::Manifest written;  // handed to `files` once everything is written
  written.add(video_file, media::FileKind::Video);

  std::error_code ec;
  for (const char* sub : {"keyframes", "plots"}) std::filesystem::create_directories(dir / sub, ec);
  if (s.png_frames) std::filesystem::create_directories(dir / "frames", ec);
  if (ec) return runtime_error("cannot create folders in " + dir.string() + ": " + ec.message());

  VideoOptions vo;
  vo.width = s.width;
  vo.height = s.height;
  vo.fps = s.fps;
  vo.crf = s.crf;
  vo.preset = s.preset;
  auto encoder = VideoEncoder::open(dir / video_file, vo);
  if (!encoder.ok()) return encoder.error();
  VideoEncoder& video = *encoder.value();

  // Which frames also become PNGs.
  const int n = out.frames;
  const std::vector<int> keys = key_frame_indices(n, s.key_frames);
  const int poster = poster_frame_index(n);
  written.add(poster_file, media::FileKind::Poster);
  for (int k : keys) written.add(frame_name("keyframes", k), media::FileKind::KeyFrame);

  // Threads: encoder (frames in order) and PNG writer.
  ErrorSlot error;
  Channel<FrameJob> to_encoder(3), to_writer(6);
  Channel<std::shared_ptr<Image>> recycled(8);
  const bool transparent = s.background == "transparent";
  const Color video_background = anim.frame(0).background;
  std::thread encoder_thread([&] {
    std::vector<std::uint8_t> opaque;
    while (auto job = to_encoder.pop()) {
      if (job->encode) {
        const std::uint8_t* pixels = job->image->rgba.data();
        if (transparent) {
          composite_over(*job->image, video_background, opaque);
          pixels = opaque.data();
        }
        if (Status st = video.add_frame(pixels); !st.ok()) {
          error.set(st.error());
          to_encoder.close();
          break;
        }
      }
      if (!job->png_names.empty()) {
        if (!to_writer.push(std::move(*job))) break;
      } else {
        recycled.offer(job->image);
      }
    }
    to_writer.close();
  });
  std::thread writer_thread([&] {
    while (auto job = to_writer.pop()) {
      for (const auto& name : job->png_names) {
        if (Status st = media::write_png(dir / name, *job->image); !st.ok()) {
          error.set(st.error());
          to_writer.close();
          to_encoder.close();
          return;
        }
      }
    }
  });
  auto stop_threads = [&] {
    to_encoder.close();
    encoder_thread.join();
    writer_thread.join();
  };

  // Draw every frame on this thread.
  std::optional<Error> draw_error;
  for (int i = 0; i < n && !draw_error; ++i) {
    if (error.get()) break;
    std::shared_ptr<Image> img;
    // Reuse a buffer the encoder has finished with, when there is one ready.
    if (auto r = recycled.try_pop())
      img = std::move(*r);
    else
      img = std::make_shared<Image>();
    if (Status st = gl.render(anim.frame(i), *img); !st.ok()) {
      draw_error = st.error();
      break;
    }
    FrameJob job{i, img, {}, true};
    if (s.png_frames) {
      job.png_names.push_back(frame_name("frames", i));
      written.add(job.png_names.back(), media::FileKind::Frame);
    }
    for (int k : keys)
      if (k == i) job.png_names.push_back(frame_name("keyframes", i));
    if (i == poster) job.png_names.push_back(poster_file);
    if (!to_encoder.push(std::move(job))) break;
    if (progress) progress(i + 1, n);
  }

  // Still plots at report size (not part of the video).
  if (stills && !draw_error && !error.get()) {
    for (const Animation::Still& still : anim.stills()) {
      const std::string svg = "plots/" + still.stem + ".svg";
      if (Status st = media::write_file_atomic(dir / svg, figure_svg(*still.figure, still.stem));
          !st.ok()) {
        draw_error = st.error();
        break;
      }
      written.add(svg, media::FileKind::Plot);
      auto img = std::make_shared<Image>();
      if (Status st = gl.render(anim.still_frame(still), *img); !st.ok()) {
        draw_error = st.error();
        break;
      }
      const std::string name = "plots/" + still.stem + ".png";
      written.add(name, media::FileKind::Plot);
      if (!to_encoder.push(FrameJob{-1, img, {name}, false})) break;
    }
  }
  stop_threads();
  if (draw_error) return *draw_error;
  if (auto e = error.get()) return *e;
  if (Status st = video.finish(); !st.ok()) return st.error();
  if (files)
    for (const media::OutputFile& f : written.files()) files->add(f.path, f.kind);
  return out;
}

}  // namespace softik::render
