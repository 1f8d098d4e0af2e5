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
  for (int j = 1; j <= 4; ++j)
    nodes.push_back(Eigen::Vector3d(10.0 * j * std::sin(a), 0, 40 + 10.0 * j * std::cos(a)));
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

// test_input with a simulated run: the tracked tip lags the IK's by 0.05 s (100 samples per
// second), three bellow pressures with a start transient.
inline AnimationInput test_input_with_sim(double seconds = 2.0) {
  AnimationInput in = test_input(seconds);
  for (int i = 0; i * 0.01 <= seconds + 1e-9; ++i) {
    const double t = i * 0.01;
    core::Configuration q = core::Configuration::Zero(6);
    q[4] = 0.9 * std::sin((t - 0.05) * 2.0);
    core::Configuration qd = core::Configuration::Zero(6);
    qd[4] = 0.9 * std::sin(t * 2.0);
    in.sim_t_s.push_back(t);
    in.sim_q.push_back(q);
    in.sim_tip_mm.push_back(test_nodes(q).back());
    in.sim_error_mm.push_back((test_nodes(q).back() - test_nodes(qd).back()).norm());
    const double kick = 40e3 * std::exp(-t / 0.05);
    in.sim_pressure_pa.push_back(
        Eigen::Vector3d(2e4 + 1e4 * std::sin(t) + kick, 2e4, 2e4 - 1e4 * std::sin(t)));
  }
  return in;
}

// A planar robot of four 30 mm segments (6 links each) in the X-Y plane, base tangent +X: the
// links turn by theta_k / 6 each (heading at a link's middle), a closed form of its own.
inline std::vector<Eigen::Vector3d> planar_nodes(const core::Configuration& q) {
  std::vector<Eigen::Vector3d> nodes{Eigen::Vector3d::Zero()};
  double heading = 0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int k = 0; k < 4; ++k) {
    const double th = q.size() > 3 * k + 1 ? q[3 * k + 1] : 0.0;
    for (int j = 0; j < 6; ++j) {
      const double a = heading + th / 6 * (j + 0.5);
      p += Eigen::Vector3d(std::cos(a), std::sin(a), 0) * 5.0;
      nodes.push_back(p);
    }
    heading += th;
  }
  return nodes;
}

// The planar robot tracing a wave for `seconds`, IK every 0.02 s, a simulation every 0.01 s.
inline AnimationInput planar_input(double seconds = 2.0) {
  AnimationInput in;
  in.scene_name = "planar-test";
  in.title = "four planar segments (layout test)";
  in.robot.dimension = 2;
  in.robot.links = 6;
  in.robot.segments.resize(4);
  for (auto& s : in.robot.segments) s.length_mm = 30;
  auto q_at = [](double t) {
    core::Configuration q = core::Configuration::Zero(12);
    for (int k = 0; k < 4; ++k) q[3 * k + 1] = 0.7 * std::sin(1.5 * t + k);
    return q;
  };
  for (int i = 0; i * 0.02 <= seconds + 1e-9; ++i) {
    const double t = i * 0.02;
    in.ik_t_s.push_back(t);
    in.ik_q.push_back(q_at(t));
    in.ik_tip_mm.push_back(planar_nodes(q_at(t)).back());
    in.ik_error_mm.push_back(1e-12 * (1 + i % 7));
    in.path_t_s.push_back(t);
    in.path_mm.push_back(planar_nodes(q_at(t)).back());
  }
  for (int i = 0; i * 0.01 <= seconds + 1e-9; ++i) {
    const double t = i * 0.01;
    in.sim_t_s.push_back(t);
    in.sim_q.push_back(q_at(t - 0.04));
    in.sim_tip_mm.push_back(planar_nodes(q_at(t - 0.04)).back());
    in.sim_error_mm.push_back(
        (planar_nodes(q_at(t - 0.04)).back() - planar_nodes(q_at(t)).back()).norm());
  }
  in.link_nodes = planar_nodes;
  in.backbone = planar_nodes;
  return in;
}

inline RenderConfig small_settings() {
  RenderConfig s;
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
