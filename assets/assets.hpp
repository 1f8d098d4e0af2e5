#pragma once
// Files embedded at build time (assets/**, scenes/default.toml), keyed by their path relative to
// the repository root, e.g. "assets/DejaVuSans.ttf", "scenes/default.toml".
#include <map>
#include <optional>
#include <string_view>

namespace softik::assets {

// All embedded files.
const std::map<std::string_view, std::string_view>& embedded_files();

// The bytes of one embedded file, or nullopt when there is no such file.
std::optional<std::string_view> find(std::string_view path);

}  // namespace softik::assets
