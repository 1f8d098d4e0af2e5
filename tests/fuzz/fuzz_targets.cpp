// The fuzz targets (see fuzz_targets.hpp). Sections: [scene] [waypoints] [expression] [png] [diff]
#include "tests/fuzz/fuzz_targets.hpp"

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "app/scene_loader.hpp"
#include "core/trajectory.hpp"
#include "render/media/png.hpp"
#include "report/image_diff.hpp"

namespace softik::fuzz {
namespace {

std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace

// [scene] ----------------------------------------------------------------------------------------

const char* scene_target(const std::uint8_t* data, std::size_t size) {
  const Result<app::Scene> scene = app::load_scene_text(as_text(data, size), "fuzz.toml");
  if (!scene.ok()) {
    if (scene.error().kind != ErrorKind::InvalidInput)
      return "a scene error that is not InvalidInput";
    return nullptr;
  }
  const std::string resolved = app::resolved_scene_toml(scene.value());
  const Result<app::Scene> again = app::load_scene_text(resolved, "fuzz.toml");
  if (!again.ok()) return "the resolved scene does not load";
  if (app::resolved_scene_toml(again.value()) != resolved)
    return "the resolved scene is not a fixed point";
  return nullptr;
}

// [waypoints] ------------------------------------------------------------------------------------

const char* waypoints_target(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return nullptr;
  const bool planar = data[0] & 1;
  static const std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("softik-fuzz-waypoints-" + std::to_string(::getpid()) + ".csv");
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  const std::string scene =
      std::string("name = \"w\"\n[robot]\ndimension = ") + (planar ? "2" : "3") +
      "\n[[robot.segments]]\nlength_mm = 64.4\n[trajectory]\nkind = \"waypoints\"\n"
      "file = \"" +
      file.string() + "\"\n";
  const Result<app::Scene> r = app::load_scene_text(scene, "fuzz.toml");
  if (!r.ok()) return r.error().kind == ErrorKind::InvalidInput ? nullptr : "not InvalidInput";
  const auto& w = r.value().trajectory.waypoints_mm;
  if (w.empty()) return "a waypoint file loaded with no waypoints";
  for (const Eigen::Vector3d& p : w) {
    if (!p.allFinite()) return "a non-finite waypoint was accepted";
    if (planar && p.z() != 0.0) return "a planar waypoint with z != 0";
  }
  return nullptr;
}

// [expression] -----------------------------------------------------------------------------------

const char* expression_target(const std::uint8_t* data, std::size_t size) {
  if (size < 3) return nullptr;
  core::TrajectoryConfig spec;
  spec.kind = core::TrajectoryKind::Expression;
  spec.points = 1 + data[0] % 64;
  spec.t_min = static_cast<double>(static_cast<std::int8_t>(data[1]));
  spec.t_max = spec.t_min + data[2] / 8.0;
  std::string exprs[3];
  int k = 0;
  for (std::size_t i = 3; i < size; ++i) {
    if (data[i] == '\n' && k < 2)
      ++k;
    else
      exprs[k] += static_cast<char>(data[i]);
  }
  spec.x_expr = exprs[0], spec.y_expr = exprs[1], spec.z_expr = exprs[2];
  bool accepted = true;
  for (const std::string& e : exprs)
    accepted =
        accepted && core::check_expression_samples(e, spec.t_min, spec.t_max, spec.points).ok();
  const Result<core::Trajectory> t = core::sample_trajectory(spec);
  if (accepted && !t.ok())
    return "check_expression_samples accepted what sample_trajectory refuses";
  if (t.ok()) {
    if (t.value().size() != static_cast<std::size_t>(spec.points)) return "wrong sample count";
    for (const Eigen::Vector3d& p : t.value().p_mm)
      if (!p.allFinite()) return "a non-finite sample";
  }
  return nullptr;
}

// [png] ------------------------------------------------------------------------------------------

const char* png_target(const std::uint8_t* data, std::size_t size) {
  const Result<media::Image> image = media::decode_png(data, size, "fuzz.png");
  if (!image.ok())
    return image.error().kind == ErrorKind::InvalidInput ? nullptr : "not InvalidInput";
  const media::Image& im = image.value();
  const std::int64_t pixels = static_cast<std::int64_t>(im.width) * im.height;
  if (im.width <= 0 || im.height <= 0 || pixels > media::kMaxImagePixels)
    return "an image size over the limits";
  if (im.rgba.size() != static_cast<std::size_t>(4 * pixels)) return "rgba size != 4 w h";
  if (pixels <= 256 * 256) {
    const std::vector<std::uint8_t> png = media::encode_png(im.rgba.data(), im.width, im.height);
    const Result<media::Image> back = media::decode_png(png.data(), png.size(), "again.png");
    if (!back.ok() || back.value().rgba != im.rgba) return "encode + decode changed the pixels";
  }
  return nullptr;
}

// [diff] -----------------------------------------------------------------------------------------

const char* image_diff_target(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return nullptr;
  media::Image a, b;
  a.width = b.width = 1 + data[0] % 48;
  a.height = b.height = 1 + data[1] % 48;
  report::DiffOptions options;
  options.threshold = data[2] / 255.0;
  options.include_aa = data[3] & 1;
  const std::size_t bytes = static_cast<std::size_t>(a.width) * a.height * 4;
  a.rgba.resize(bytes);
  b.rgba.resize(bytes);
  // The rest of the input fills a, then b (repeated when short; b may copy a with a few edits).
  const std::uint8_t* rest = data + 4;
  const std::size_t n = size - 4;
  for (std::size_t i = 0; i < bytes; ++i) a.rgba[i] = n ? rest[i % n] : 0;
  b.rgba = a.rgba;
  for (std::size_t i = bytes; i < n; i += 5) {
    const std::size_t at =
        (static_cast<std::size_t>(rest[i]) << 8 | (i + 1 < n ? rest[i + 1] : 0)) % bytes;
    b.rgba[at] = i + 2 < n ? rest[i + 2] : 0;
  }
  media::Image picture;
  const report::ImageDiffStats s = report::diff_images(a, b, options, &picture);
  const std::int64_t pixels = static_cast<std::int64_t>(a.width) * a.height;
  if (s.pixels != pixels) return "pixels != w h";
  if (s.diff_pixels < 0 || s.aa_pixels < 0 || s.diff_pixels + s.aa_pixels > pixels)
    return "counts out of range";
  if (s.max_channel_delta < 0 || s.max_channel_delta > 255) return "channel delta out of range";
  if (!(s.rmse >= 0.0 && s.rmse <= 255.0)) return "rmse out of range";
  if (picture.width != a.width || picture.height != a.height || picture.rgba.size() != bytes)
    return "the diff image has the wrong size";
  if (a.rgba == b.rgba && (s.diff_pixels != 0 || !s.identical)) return "identical images differ";
  const report::ImageDiffStats self = report::diff_images(b, b, options);
  if (self.diff_pixels != 0 || self.aa_pixels != 0) return "an image differs from itself";
  return nullptr;
}

}  // namespace softik::fuzz
