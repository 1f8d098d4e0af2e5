#pragma once
// What the scene loader tests share: loading scene text that must fail (its message) or load.
#include <gtest/gtest.h>

#include <string>

#include "app/scene_loader.hpp"

namespace softik::test {
using app::load_scene_text;
using app::Scene;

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
