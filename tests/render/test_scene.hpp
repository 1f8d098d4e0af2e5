#pragma once
// Synthetic inputs for the renderer tests: a two-segment robot whose link nodes are given by a
// closed form in the test (independent of core's kinematics), so pixel checks know the answer.
#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <string>

#include "render/animation.hpp"

namespace softik::render::testing {

// Segment k (of 2, 4 links each, 40 mm) is a straight chain: segment 1 straight up +z from the
// base, segment 2 tilted by q[4] (rad) about the y axis from the top of segment 1.
inline std::vector<Eigen::Vector3d> test_nodes(const core::Configuration& q) {
  std::vector<Eigen::Vector3d> nodes;
  nodes.push_back(Eigen::Vector3d::Zero());
  for (int j = 1; j <= 4; ++j) nodes.push_back(Eigen::Vector3d(0, 0, 10.0 * j));
  const double a = q.size() > 4 ? q[4] : 0.0;
  for (int j = 1; j <= 4; ++j) nodes.push_back(Eigen::Vector3d(10.0 * j * std::sin(a), 0, 40 + 10.0 * j * std::cos(a)));
  return nodes;
}

// An animation input of `seconds` with IK points every 0.1 s, the second segment swinging.
inline AnimationInput test_input(double seconds = 1.0) {
  AnimationInput in;
  in.scene_name = "render-test";
  in.title = "renderer test";
  in.robot.dimension = 3;
  in.robot.links = 4;
  in.robot.segments.resize(2);
  for (auto& s : in.robot.segments) s.length_mm = 40;
  for (int i = 0; i * 0.1 <= seconds + 1e-9; ++i) {
    const double t = i * 0.1;
    core::Configuration q = core::Configuration::Zero(6);
    q[4] = 0.9 * std::sin(t * 2.0);
    in.ik_t_s.push_back(t);
    in.ik_q.push_back(q);
    in.ik_tip_mm.push_back(test_nodes(q).back());
    in.ik_error_mm.push_back(0.01 * i);
    in.path_t_s.push_back(t);
    in.path_mm.push_back(test_nodes(q).back());
  }
  in.link_nodes = test_nodes;
  in.backbone = test_nodes;
  return in;
}

inline RenderSettings small_settings() {
  RenderSettings s;
  s.width = 320;
  s.height = 180;
  s.fps = 10;
  s.key_frames = 2;
  s.plot_width = 320;
  s.plot_height = 160;
  return s;
}

inline std::filesystem::path scratch(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(SOFTIK_TEST_TMP) / "render" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline bool sanitized() { return std::getenv("SOFTIK_SANITIZED") != nullptr; }

}  // namespace softik::render::testing
