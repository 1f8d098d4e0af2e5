#pragma once
// The one way softik writes an output file: into a temporary sibling, then rename(2) over the
// target, so a reader (or a crash) never sees a half-written file. Every writer of the tree goes
// through here (text files, PNGs, JSON, HTML); the MP4 is the exception, written by libav into
// the staging folder, which as a whole is swapped into place (app/output_dir.hpp).
#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>

#include "core/status.hpp"

namespace softik::media {

// Writes `bytes` to `file` atomically. Runtime error naming the file when it cannot be written
// or renamed (the temporary is removed). Thread-safe: concurrent calls use distinct temporaries.
Status write_file_atomic(const std::filesystem::path& file, std::span<const std::uint8_t> bytes);
Status write_file_atomic(const std::filesystem::path& file, std::string_view text);

}  // namespace softik::media
