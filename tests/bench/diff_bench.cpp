// Image diff speed. Goal: two 1920x1080 frames in <= 15 ms (the identical fast path far less), and
// a 300-frame folder (320x180 frames, PNG decoding included).
//   build/release/tests/bench/diff_bench --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include "render/media/png.hpp"
#include "report/diff_report.hpp"
#include "report/image_diff.hpp"

namespace {
namespace fs = std::filesystem;
using softik::media::Image;

// A render-like frame: light background, a few thick anti-aliased bars (exact coverage), offset
// horizontally by `dx` pixels (sub-pixel allowed).
Image frame(int w, int h, double dx) {
  Image im;
  im.width = w, im.height = h;
  im.rgba.resize(static_cast<std::size_t>(w) * h * 4);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = &im.rgba[(static_cast<std::size_t>(y) * w + x) * 4];
      double v = 235.0;
      for (int k = 0; k < 6; ++k) {
        const double left = w * (0.1 + 0.13 * k) + dx, right = left + w * 0.04;
        const double top = h * (0.1 + 0.05 * k), bottom = h * (0.9 - 0.04 * k);
        const double cx =
            std::clamp(std::min(x + 1.0, right) - std::max<double>(x, left), 0.0, 1.0);
        const double cy =
            std::clamp(std::min(y + 1.0, bottom) - std::max<double>(y, top), 0.0, 1.0);
        v = v + (40.0 + 20 * k - v) * cx * cy;
      }
      p[0] = p[1] = static_cast<std::uint8_t>(std::lround(v));
      p[2] = static_cast<std::uint8_t>(std::lround(std::min(255.0, v + 10)));
      p[3] = 255;
    }
  }
  return im;
}

void BM_Diff1080pIdentical(benchmark::State& state) {
  const Image a = frame(1920, 1080, 0.0), b = a;
  for (auto _ : state) benchmark::DoNotOptimize(softik::report::diff_images(a, b, {}).identical);
}
BENCHMARK(BM_Diff1080pIdentical)->Unit(benchmark::kMillisecond);

// The bars re-rasterised 0.4 px to the right (anti-aliasing) plus a link moved by 3 px.
void BM_Diff1080pSubPixelShift(benchmark::State& state) {
  const Image a = frame(1920, 1080, 0.0);
  Image b = frame(1920, 1080, 0.4);
  for (int y = 500; y < 540; ++y)
    for (int x = 900; x < 903; ++x) b.rgba[(static_cast<std::size_t>(y) * 1920 + x) * 4] = 0;
  std::int64_t aa = 0;
  for (auto _ : state) aa = softik::report::diff_images(a, b, {}).aa_pixels;
  state.counters["aa_pixels"] = static_cast<double>(aa);
}
BENCHMARK(BM_Diff1080pSubPixelShift)->Unit(benchmark::kMillisecond);

// Same pair, also drawing the diff picture.
void BM_Diff1080pWithDiffImage(benchmark::State& state) {
  const Image a = frame(1920, 1080, 0.0), b = frame(1920, 1080, 0.4);
  Image diff;
  for (auto _ : state)
    benchmark::DoNotOptimize(softik::report::diff_images(a, b, {}, &diff).diff_pixels);
}
BENCHMARK(BM_Diff1080pWithDiffImage)->Unit(benchmark::kMillisecond);

// Worst case: every pixel differs (seeded noise), with the options `softik diff` and --golden use
// (pass limit 0 differing pixels): anti-aliasing detection stops after 1 % of the pixels.
void BM_Diff1080pAllPixelsDiffer(benchmark::State& state) {
  Image a = frame(1920, 1080, 0.0), b = a;
  std::mt19937 rng(7);
  for (auto& v : b.rgba) v = static_cast<std::uint8_t>(rng());
  for (std::size_t k = 3; k < b.rgba.size(); k += 4) b.rgba[k] = 255;
  softik::report::DiffOptions o;
  o.aa_stop_after = softik::report::aa_stop_for_limit(0, 1920 * 1080);
  std::int64_t n = 0, untested = 0;
  for (auto _ : state) {
    const auto s = softik::report::diff_images(a, b, o);
    n = s.diff_pixels, untested = s.untested_pixels;
  }
  state.counters["diff_pixels"] = static_cast<double>(n);
  state.counters["untested"] = static_cast<double>(untested);
}
BENCHMARK(BM_Diff1080pAllPixelsDiffer)->Unit(benchmark::kMillisecond);

// The same with every over-threshold pixel through the anti-aliasing test (aa_stop_after < 0).
void BM_Diff1080pAllPixelsDifferEveryPixelTested(benchmark::State& state) {
  Image a = frame(1920, 1080, 0.0), b = a;
  std::mt19937 rng(7);
  for (auto& v : b.rgba) v = static_cast<std::uint8_t>(rng());
  for (std::size_t k = 3; k < b.rgba.size(); k += 4) b.rgba[k] = 255;
  std::int64_t n = 0;
  for (auto _ : state) n = softik::report::diff_images(a, b, {}).diff_pixels;
  state.counters["diff_pixels"] = static_cast<double>(n);
}
BENCHMARK(BM_Diff1080pAllPixelsDifferEveryPixelTested)->Unit(benchmark::kMillisecond);

// Worst case without anti-aliasing detection (--include-aa).
void BM_Diff1080pAllPixelsDifferIncludeAA(benchmark::State& state) {
  Image a = frame(1920, 1080, 0.0), b = a;
  std::mt19937 rng(7);
  for (auto& v : b.rgba) v = static_cast<std::uint8_t>(rng());
  for (std::size_t k = 3; k < b.rgba.size(); k += 4) b.rgba[k] = 255;
  softik::report::DiffOptions o;
  o.include_aa = true;
  for (auto _ : state) benchmark::DoNotOptimize(softik::report::diff_images(a, b, o).diff_pixels);
}
BENCHMARK(BM_Diff1080pAllPixelsDifferIncludeAA)->Unit(benchmark::kMillisecond);

// 300 pairs of 320x180 PNG frames in two folders (every 10th actual frame has a bar moved by 3 px),
// no evidence written: decoding 600 PNGs and diffing them.
void BM_DiffFolder300Frames320x180(benchmark::State& state) {
  const fs::path dir = fs::temp_directory_path() / "softik_diff_bench";
  const fs::path e = dir / "expected", a = dir / "actual";
  if (!fs::exists(a / "frame_00299.png")) {
    fs::create_directories(e), fs::create_directories(a);
    for (int i = 0; i < 300; ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05d.png", i);
      const Image f = frame(320, 180, 0.01 * i);
      const Image g = i % 10 == 0 ? frame(320, 180, 0.01 * i + 3.0) : f;
      if (!softik::media::write_png(e / name, f).ok() ||
          !softik::media::write_png(a / name, g).ok()) {
        state.SkipWithError("cannot write the frames");
        return;
      }
    }
  }
  int failing = 0;
  for (auto _ : state) {
    auto r = softik::report::compare_images(e, a, {}, {}, {});
    if (!r.ok()) {
      state.SkipWithError(r.error().message.c_str());
      return;
    }
    failing = r.value().count(softik::report::Verdict::Fail);
  }
  state.counters["failing"] = failing;
  state.counters["frames"] = 300;
}
BENCHMARK(BM_DiffFolder300Frames320x180)->Unit(benchmark::kMillisecond);

}  // namespace
