#pragma once
// From a run's data to per-frame draw lists (no GL). The heavy, frame-independent work (bounds,
// cameras, decimated plot series) is done once in the constructor; frame(i) is cheap.
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "render/draw_list.hpp"
#include "render/render_settings.hpp"

namespace softik::render {

// What the renderer needs from a run (copied out of the app's RunArtifacts by stage_render).
struct AnimationInput {
  std::string scene_name;
  std::string title;
  core::RobotModel robot;
  // Desired tip path (mm) and its times (s).
  std::vector<double> path_t_s;
  std::vector<Eigen::Vector3d> path_mm;
  // IK track: time, posture, tip (mm), tip error (mm) per point.
  std::vector<double> ik_t_s;
  std::vector<core::Configuration> ik_q;
  std::vector<Eigen::Vector3d> ik_tip_mm;
  std::vector<double> ik_error_mm;
  // Optional simulation (empty when none): posture (already converted from the dynamics state),
  // simulated tip, desired tip at that time, bellow pressures (Pa, may be empty vectors).
  std::vector<double> sim_t_s;
  std::vector<core::Configuration> sim_q;
  std::vector<Eigen::Vector3d> sim_tip_mm;
  std::vector<Eigen::Vector3d> sim_target_mm;
  std::vector<Eigen::VectorXd> sim_pressure_pa;
  bool has_sim() const { return !sim_t_s.empty(); }
  // Geometry of a posture (mm); empty: core::link_nodes and core::backbone_points (24 samples
  // per segment). Tests and other robot models may supply their own.
  std::function<std::vector<Eigen::Vector3d>(const core::Configuration&)> link_nodes;
  std::function<std::vector<Eigen::Vector3d>(const core::Configuration&)> backbone;
};

// Layout of a frame (pixels): title strip on top, 3D views on the left, plot panel on the right.
struct FrameLayout {
  int title_h = 0;
  int views_w = 0;
  int panel_x = 0, panel_w = 0;
};
FrameLayout frame_layout(const RenderSettings& settings);

class Animation {
 public:
  // settings must be valid (validate()). Cameras are framed on the whole run's workspace.
  Animation(AnimationInput input, const RenderSettings& settings);

  int frame_count() const { return frames_; }
  double frame_time(int frame) const;      // s
  double duration_s() const { return t1_ - t0_; }
  // The draw list of one frame (0 <= frame < frame_count()).
  FrameDrawList frame(int frame) const;
  // The still plots for the report: (file stem, one-panel frame of plot_width x plot_height).
  std::vector<std::pair<std::string, FrameDrawList>> still_plots() const;
  // The cameras of the views (for tests projecting points).
  const std::vector<View>& views() const { return view_templates_; }
  // Posture drawn at a frame: the simulated one when there is a simulation, else the IK's.
  core::Configuration posture(int frame) const;
  // Link nodes used for drawing that posture (mm).
  std::vector<Eigen::Vector3d> nodes(int frame) const;
  std::vector<Eigen::Vector3d> nodes_of(const core::Configuration& q) const;
  const AnimationInput& input() const { return in_; }
  // Radius of the drawn links (mm); joints are 1.3x, the base disc 2.6x this.
  float link_radius_mm() const { return link_radius_; }
  // What the frames leave out and why (e.g. a frame too small for the plot panel), one line each.
  const std::vector<std::string>& notes() const { return notes_; }

 private:
  void add_robot(SceneDrawList& scene, const core::Configuration& q, float alpha) const;
  void add_static(SceneDrawList& scene, bool planar_view) const;
  // The ground grid (mm): lines every `step` over [x0, x1] x [y0, y1] at height z.
  struct GridSpec {
    double step = 10, x0 = 0, x1 = 0, y0 = 0, y1 = 0, z = 0;
  };
  GridSpec grid_spec() const;

  AnimationInput in_;
  RenderSettings settings_;
  double t0_ = 0, t1_ = 0;
  int frames_ = 1;
  float link_radius_ = 3;
  Bounds bounds_;
  std::vector<View> view_templates_;  // cameras and static geometry (grid, axes, desired path)
  std::vector<Plot> plots_;
  std::vector<std::string> notes_;
};

// Index of the sample nearest to t in sorted times (0 when empty).
std::size_t nearest_index(const std::vector<double>& t_s, double t);

}  // namespace softik::render
