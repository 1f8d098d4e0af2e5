#pragma once
// What a scene's run costs (trajectory points, simulation steps, video frames, memory) against
// the documented limits (docs/limits.md), checked when the scene is loaded and again when the
// command line changes the cost (--fps, `simulate` on a scene without [dynamics]), so that an
// oversized run is refused with exit 2 before any work, naming the keys, instead of overflowing
// a frame count or dying in std::bad_alloc. Counts are 64-bit, computed from doubles and capped
// before any conversion.
//
// The memory model (measured, docs/limits.md: peak RSS of `softik run` against the counts):
//   bytes ~ kBaseBytes + points * (kPointBytes + kPointBytesPerSegment * segments)
//                      + steps * (kStepBytes + kStepBytesPerSegment * segments + 8 * bellows)
// The budget is kDefaultMemoryBudgetBytes (4 GiB), or SOFTIK_MEMORY_BUDGET_MIB from the
// environment (for machines with more memory).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/golden_options.hpp"
#include "app/scene.hpp"
#include "app/toml_reader.hpp"
#include "core/status.hpp"

namespace softik::app {

inline constexpr std::int64_t kMaxFrames = 216000;  // 2 hours of video at 30 fps
inline constexpr std::uint64_t kDefaultMemoryBudgetBytes = std::uint64_t{4} << 30;

// Per-item memory of a run (bytes): peak RSS of `softik run` measured against the counts
// (docs/limits.md: 1 segment 330 B per point and 710 B per step, 4 segments 613 and 1977 B),
// rounded up by about 10 %.
inline constexpr double kBaseBytes = 300e6;  // libraries, GL context, frame buffers, encoder
inline constexpr double kPointBytes = 280.0;
inline constexpr double kPointBytesPerSegment = 110.0;
inline constexpr double kStepBytes = 350.0;
inline constexpr double kStepBytesPerSegment = 420.0;  // plus 8 bytes per bellow

// The counts and memory of a run of `scene`, with or without the simulation and the render.
struct RunCost {
  double span_s = 0.0;        // simulated / rendered time: duration_s (+ hold_s with dynamics)
  double points = 0.0;        // trajectory samples
  double steps = 0.0;         // simulation rows (0 without simulation)
  double frames = 0.0;        // video frames (0 without render)
  double memory_bytes = 0.0;  // estimated peak
};
RunCost estimate_run_cost(const Scene& scene, bool simulate, bool render);

// The memory budget (bytes): SOFTIK_MEMORY_BUDGET_MIB when set to a positive integer, else 4 GiB.
std::uint64_t memory_budget_bytes();

// Checks a scene's run against the limits (after the command line changed it): InvalidInput
// naming the scene file and the keys (and `option`, e.g. "--fps 60", when the command line made
// the difference).
Status check_run_cost(const Scene& scene, bool simulate, bool render,
                      const std::string& option = "");

// The same at load time, for the run the scene describes (simulation when it has [dynamics],
// render): throws SceneError at the place of the key that decides (file:line:col).
void check_run_cost_at_load(TomlSection& root, const Scene& scene);

// Checks, before any work, that this machine's renderer supports the scene's [render] msaa (the
// driver's GL_MAX_SAMPLES is known only from a GL context: llvmpipe's is 4): InvalidInput naming
// the scene file, line and key. Runtime error when no GL context can be created.
Status check_render_support(const Scene& scene);

// "file:line:col" of a key path ("render.msaa") in the scene's source (re-read; "<default>" is
// the built-in scene), or just the file when the key is not written there.
std::string scene_key_place(const std::string& scene_source, const std::string& key_path);

// "--fps N" when the command line set the frame rate, else "" (for check_run_cost's messages).
std::string fps_option(const std::optional<int>& fps);

// The files and folders a run of `scene` reads: the scene file (unless built in) and the
// waypoint CSV. For check_output_target: none of them may lie inside the output folder.
std::vector<std::filesystem::path> scene_input_paths(const Scene& scene);

// A waypoint file named in a scene, resolved: relative to the scene file's folder (to the
// current folder for the built-in scene).
std::filesystem::path resolve_scene_path(const std::string& scene_source, const std::string& file);

// scene_input_paths() plus the --golden folder (compared, or replaced by --update-golden: either
// way it must not lie inside the run's output folder).
std::vector<std::filesystem::path> run_input_paths(const Scene& scene, const GoldenOptions& golden);

// check_output_target(target, inputs), and with --update-golden, that the output folder does not
// lie inside the golden folder the update replaces.
Status check_run_output(const std::filesystem::path& target,
                        const std::vector<std::filesystem::path>& inputs,
                        const GoldenOptions& golden);

}  // namespace softik::app
