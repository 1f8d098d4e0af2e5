// Run cost of a scene against the documented limits (frames, memory), and the run's input paths.
#include "app/scene_budget.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>

#include "app/output_dir.hpp"
#include "app/toml_prescan.hpp"
#include "assets/assets.hpp"
#include "render/gl_context.hpp"
#include "render/media/input_file.hpp"

namespace softik::app {
namespace fs = std::filesystem;
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string count(double v) {
  if (!std::isfinite(v) || v >= 1e18) return number(v);
  return std::to_string(static_cast<long long>(v));
}

std::string gib(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g GiB", bytes / double(std::uint64_t{1} << 30));
  return buf;
}

// One exceeded limit: the key that decides, what is wrong, what is expected.
struct Problem {
  std::string key;  // "trajectory.duration_s"
  std::string what;
  std::string expected;
};

double step_bytes(const Scene& scene) {
  const int bellows = scene.simulation.actuator.kind == core::ActuationKind::Bellows
                          ? scene.simulation.actuator.bellows * scene.robot.segment_count()
                          : 0;
  return kStepBytes + kStepBytesPerSegment * scene.robot.segment_count() + 8.0 * bellows;
}

double point_bytes(const Scene& scene) {
  return kPointBytes + kPointBytesPerSegment * scene.robot.segment_count();
}

std::optional<Problem> first_problem(const Scene& scene, bool simulate, bool render,
                                     const std::string& option) {
  const RunCost c = estimate_run_cost(scene, simulate, render);
  const core::TrajectoryConfig& t = scene.trajectory;
  const std::string hold = simulate && scene.simulation.hold_s > 0
                               ? " + dynamics.hold_s = " + number(scene.simulation.hold_s) + " s"
                               : "";
  const std::string by = option.empty() ? "" : " (with " + option + ")";
  if (render && !(c.frames <= static_cast<double>(kMaxFrames))) {
    const int fps = scene.render.fps;
    return Problem{"trajectory.duration_s",
                   "is " + number(t.duration_s) + " s" + hold + ": " + count(c.frames) +
                       " video frames at " + std::to_string(fps) + " fps" + by,
                   "at most " + std::to_string(kMaxFrames) + " frames, " +
                       number(static_cast<double>(kMaxFrames) / fps) + " s at " +
                       std::to_string(fps) + " fps; lower duration_s" +
                       (simulate ? ", hold_s" : "") + " or [render] fps (docs/limits.md)"};
  }
  const double budget = static_cast<double>(memory_budget_bytes());
  if (!(c.memory_bytes <= budget)) {
    const double steps_part = c.steps * step_bytes(scene),
                 points_part = c.points * point_bytes(scene);
    const std::string expected =
        "a run within the " + gib(budget) +
        " memory budget (docs/limits.md; SOFTIK_MEMORY_BUDGET_MIB sets it)";
    if (steps_part >= points_part)
      return Problem{
          "dynamics.rate_hz",
          "is " + number(scene.simulation.rate_hz) +
              " Hz over trajectory.duration_s = " + number(t.duration_s) + " s" + hold + ": " +
              count(c.steps) + " simulation steps" + by + ", about " + gib(c.memory_bytes),
          expected + ": at most " +
              count(std::floor((budget - kBaseBytes - points_part) / step_bytes(scene))) +
              " steps for this robot; lower rate_hz, duration_s or hold_s"};
    return Problem{"trajectory.points",
                   "is " + count(c.points) + " points" + by + ", about " + gib(c.memory_bytes),
                   expected + ": at most " +
                       count(std::floor((budget - kBaseBytes - steps_part) / point_bytes(scene))) +
                       " points for this robot"};
  }
  return std::nullopt;
}

// "1, 2 or 4": the sample counts [render] msaa allows up to `max`.
std::string allowed_samples(int max) {
  std::string out = "1";
  for (int n = 2; n <= std::min(max, 8); n *= 2)
    out += (2 * n > std::min(max, 8) ? " or " : ", ") + std::to_string(n);
  return out;
}

}  // namespace

RunCost estimate_run_cost(const Scene& scene, bool simulate, bool render) {
  RunCost c;
  const core::TrajectoryConfig& t = scene.trajectory;
  const bool keep_waypoints =
      t.kind == core::TrajectoryKind::Waypoints &&
      (t.points <= 0 || t.points == static_cast<int>(t.waypoints_mm.size()));
  c.points = keep_waypoints ? static_cast<double>(t.waypoints_mm.size()) : std::max(1, t.points);
  c.span_s = t.duration_s + (simulate ? scene.simulation.hold_s : 0.0);
  if (simulate) c.steps = std::round(c.span_s * scene.simulation.rate_hz) + 1.0;
  if (render) c.frames = 1.0 + std::floor(c.span_s * scene.render.fps + 1e-9);
  c.memory_bytes = kBaseBytes + c.points * point_bytes(scene) + c.steps * step_bytes(scene);
  return c;
}

std::uint64_t memory_budget_bytes() {
  if (const char* env = std::getenv("SOFTIK_MEMORY_BUDGET_MIB")) {
    char* end = nullptr;
    const unsigned long long mib = std::strtoull(env, &end, 10);
    if (end != env && *end == '\0' && mib > 0 && mib < (std::uint64_t{1} << 40))
      return static_cast<std::uint64_t>(mib) << 20;
  }
  return kDefaultMemoryBudgetBytes;
}

Status check_run_cost(const Scene& scene, bool simulate, bool render, const std::string& option) {
  const std::optional<Problem> p = first_problem(scene, simulate, render, option);
  if (!p) return Status::success();
  return invalid_input(scene_key_place(scene.source, p->key) + ": " + p->key + ": " + p->what +
                       " (expected " + p->expected + ")");
}

std::string scene_key_place(const std::string& scene_source, const std::string& key_path) {
  std::string text;
  if (scene_source == "<default>") {
    const auto asset = assets::find("scenes/default.toml");
    if (!asset) return scene_source;
    text = std::string(*asset);
  } else {
    Result<std::string> read =
        media::read_input_file(scene_source, media::kMaxSceneFileBytes, {"scene file", "a scene"});
    if (!read.ok()) return scene_source;
    text = std::move(read).value();
  }
  if (!prescan_toml(text, scene_source).ok()) return scene_source;
  try {
    const toml::table doc = toml::parse(text, scene_source);
    const toml::node* node = doc.at_path(key_path).node();
    if (!node || node->source().begin.line == 0) return scene_source;
    return scene_source + ":" + std::to_string(node->source().begin.line) + ":" +
           std::to_string(node->source().begin.column);
  } catch (const toml::parse_error&) {
    return scene_source;
  }
}

Status check_render_support(const Scene& scene) {
  const int msaa = scene.render.msaa;
  if (msaa <= 1) return Status::success();
  Result<std::unique_ptr<render::GlContext>> gl = render::GlContext::create();
  if (!gl.ok()) return gl.error();
  const int max = gl.value()->max_samples();
  if (msaa <= max) return Status::success();
  return invalid_input(scene_key_place(scene.source, "render.msaa") + ": render.msaa: is " +
                       std::to_string(msaa) + ", over this renderer's maximum of " +
                       std::to_string(max) + " samples (expected " + allowed_samples(max) + " on " +
                       gl.value()->description() + ")");
}

void check_run_cost_at_load(TomlSection& root, const Scene& scene) {
  const std::optional<Problem> p = first_problem(scene, scene.has_dynamics, true, "");
  if (!p) return;
  const std::size_t dot = p->key.find('.');
  TomlSection table = root.section(p->key.substr(0, dot));
  table.fail(p->key.substr(dot + 1), p->what, p->expected);
}

fs::path resolve_scene_path(const std::string& scene_source, const std::string& file) {
  fs::path path(file);
  if (path.is_relative()) {
    const bool embedded = scene_source.empty() || scene_source.front() == '<';
    std::error_code ec;
    path = (embedded ? fs::current_path(ec) : fs::path(scene_source).parent_path()) / path;
  }
  return path;
}

std::string fps_option(const std::optional<int>& fps) {
  return fps ? "--fps " + std::to_string(*fps) : std::string();
}

std::vector<fs::path> run_input_paths(const Scene& scene, const GoldenOptions& golden) {
  std::vector<fs::path> paths = scene_input_paths(scene);
  if (golden.enabled()) paths.emplace_back(golden.dir);
  return paths;
}

Status check_run_output(const fs::path& target, const std::vector<fs::path>& inputs,
                        const GoldenOptions& golden) {
  if (Status s = check_output_target(target, inputs); !s.ok()) return s;
  if (golden.enabled() && golden.update && path_is_inside(target, golden.dir))
    return invalid_input("output folder " + target.string() + " lies inside the golden folder " +
                         golden.dir + ", which --update-golden replaces; choose another -o folder");
  return Status::success();
}

std::vector<fs::path> scene_input_paths(const Scene& scene) {
  std::vector<fs::path> paths;
  if (!scene.source.empty() && scene.source.front() != '<') paths.emplace_back(scene.source);
  if (scene.trajectory.kind == core::TrajectoryKind::Waypoints &&
      !scene.trajectory.waypoints_file.empty())
    paths.push_back(resolve_scene_path(scene.source, scene.trajectory.waypoints_file));
  if (!scene.pressures_file.empty())
    paths.push_back(resolve_scene_path(scene.source, scene.pressures_file));
  if (scene.compare.present && !scene.compare.file.empty())
    paths.push_back(resolve_scene_path(scene.source, scene.compare.file));
  return paths;
}

}  // namespace softik::app
