#pragma once
// What the scene loader tests share: loading scene text that must fail (its message) or load.
#include <gtest/gtest.h>

#include <string>

#include "app/scene_loader.hpp"

namespace softik::test {
using app::load_scene_text;
using app::Scene;

// A minimal valid 3D scene; tests append lines (its five lines come first, so an appended key's
// error is at line 6 and later).
inline const std::string kBase3d =
    "name = \"base-3d\"\n"  // line 1
    "[robot]\n"             // line 2
    "dimension = 3\n"       // line 3
    "[[robot.segments]]\n"  // line 4
    "length_mm = 64.4\n";   // line 5

// Loads text that must fail as InvalidInput; returns the message ("" when it loaded).
inline std::string load_error(const std::string& text) {
  Result<Scene> r = load_scene_text(text, "t.toml");
  EXPECT_FALSE(r.ok()) << "expected an error for:\n" << text;
  if (r.ok()) return "";
  EXPECT_EQ(r.error().kind, ErrorKind::InvalidInput);
  return r.error().message;
}

inline Scene load_ok(const std::string& text) {
  Result<Scene> r = load_scene_text(text, "t.toml");
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? r.value() : Scene{};
}

inline bool starts_with(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

}  // namespace softik::test
