#pragma once
// Reading the files softik takes as input (scenes, waypoint CSVs, PNGs) with the same guards
// everywhere: only regular files (a folder, a FIFO, a socket or a device such as /dev/zero is
// refused before anything is read: a FIFO is opened non-blocking, so it never waits for a
// writer), and at most a documented number of bytes (docs/limits.md), so a hostile or mistaken
// path can neither hang softik nor fill its memory. Every refusal is InvalidInput (exit 2) and
// names the file.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "core/status.hpp"

namespace softik::render {

// Size limits of input files, bytes (docs/limits.md). A scene is a few KB; a waypoint CSV of the
// 10^7 points a trajectory may have is ~300 MB of text, more than a run's memory budget allows
// for anyway; a PNG of the largest image the diff accepts (kMaxImagePixels) is at most ~135 MB.
inline constexpr std::uint64_t kMaxSceneFileBytes = std::uint64_t{1} << 20;      // 1 MiB
inline constexpr std::uint64_t kMaxWaypointFileBytes = std::uint64_t{64} << 20;  // 64 MiB
inline constexpr std::uint64_t kMaxPngFileBytes = std::uint64_t{256} << 20;      // 256 MiB

// What a file is for in messages, e.g. {"scene file", "a .toml scene file"}.
struct InputKind {
  std::string_view name;      // "scene file"
  std::string_view expected;  // "a .toml scene file, or \"default\" for the built-in scene"
};

// The whole content of `file`, or InvalidInput: "<file>: <what is wrong> (expected <expected>)"
// when it does not exist, is not a regular file, cannot be read or holds more than max_bytes.
// Symbolic links are followed.
Result<std::string> read_input_file(const std::filesystem::path& file, std::uint64_t max_bytes,
                                    const InputKind& kind);

// `text` without a leading UTF-8 byte-order mark (EF BB BF), as spreadsheets write CSVs.
std::string_view strip_utf8_bom(std::string_view text);

// A byte count for messages: "1 MiB", "64 MiB", "1536 bytes".
std::string describe_bytes(std::uint64_t bytes);

}  // namespace softik::render
