#pragma once
// A linear scan of scene text before toml++ parses it, bounding what the parser (and the
// recursive walks over its tree) would otherwise take without limit: toml++ 3.3 builds a
// table per dotted-key part and destroys them recursively, so a header `[a.a.a...]` 50,000 parts
// deep overflows the stack (a segfault, no message). Limits (docs/limits.md):
//   - the text is at most render::kMaxSceneFileBytes (1 MiB);
//   - a key (a table header or a dotted key, in a table or an inline table) has at most
//     kMaxTomlKeyParts parts and kMaxTomlKeyLength characters;
//   - arrays and inline tables nest at most kMaxTomlNesting deep.
// A softik scene needs at most 3 key parts ([ik.secondary], [[robot.segments]]) and 1 level of
// nesting, so the limits only ever refuse text no scene could be; everything else (syntax
// included) is left to toml++.
#include <cstddef>
#include <string>
#include <string_view>

#include "core/status.hpp"

namespace softik::app {

inline constexpr std::size_t kMaxTomlKeyParts = 32;
inline constexpr std::size_t kMaxTomlKeyLength = 1024;
inline constexpr std::size_t kMaxTomlNesting = 32;

// Success, or InvalidInput "<file>:<line>:<col>: <what> (expected ...)".
Status prescan_toml(std::string_view text, const std::string& file);

}  // namespace softik::app
