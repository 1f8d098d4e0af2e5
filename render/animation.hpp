#pragma once
// From a run's data to per-frame draw lists (no GL). The heavy, frame-independent work (bounds,
// cameras, the plot panel's figure, the views' grids and label layout for still cameras) is done
// once in the constructor; frame(i) adds the robot, trails, shadows and markers (and, for moving
// cameras, lays the view's labels out again).
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "render/draw_list.hpp"
#include "render/render_settings.hpp"
#include "render/run_data.hpp"
#include "render/run_plots.hpp"

namespace softik::render {

// Layout of a frame (pixels): title strip on top, 3D views on the left, plot panel on the right
// (panel_w = 0 without one), and the text sizes all three use.
struct FrameLayout {
  int title_h = 0;
  int views_w = 0;
  int panel_x = 0, panel_w = 0;
  float text_px = 13;   // tick labels, legends, captions
  float title_px = 20;  // the frame's title
};
FrameLayout frame_layout(const RenderConfig& settings);

class Animation {
 public:
  // settings must be valid (validate()). Cameras are framed on the whole run's workspace.
  Animation(AnimationInput input, const RenderConfig& settings);

  int frame_count() const { return frames_; }
  double frame_time(int frame) const;  // s
  double duration_s() const { return t1_ - t0_; }
  // The draw list of one frame (0 <= frame < frame_count()).
  FrameDrawList frame(int frame) const;
  // The plots for plots/ and the report, in figure pixels (plot_width x plot_height).
  struct Still {
    std::string stem;
    std::shared_ptr<const Figure> figure;
  };
  const std::vector<Still>& stills() const { return stills_; }
  // A still as a frame of plot_width * plot_scale x plot_height * plot_scale pixels.
  FrameDrawList still_frame(const Still& still) const;
  // The views with their cameras at frame 0 (for tests projecting points).
  const std::vector<View>& views() const { return views0_; }
  // Posture drawn at a frame: the simulated one when there is a simulation, else the IK's.
  core::Configuration posture(int frame) const;
  // Link nodes used for drawing that posture (mm).
  std::vector<Eigen::Vector3d> nodes(int frame) const;
  std::vector<Eigen::Vector3d> nodes_of(const core::Configuration& q) const;
  const AnimationInput& input() const { return in_; }
  // Radius of the drawn links (mm); joints are 1.3x, the base disc 2.6x this.
  float link_radius_mm() const { return link_radius_; }
  // What the frames leave out and why (e.g. a frame too small for the whole plot panel), one line
  // each.
  const std::vector<std::string>& notes() const { return notes_; }
  const Theme& theme() const { return *theme_; }
  ~Animation();

 private:
  struct ViewState;
  void add_robot(SceneDrawList& scene, const core::Configuration& q, float alpha) const;
  // The obstacles, shaded and translucent (the same in every view and frame).
  void add_obstacles(SceneDrawList& scene) const;
  void add_shadow(SceneDrawList& scene, const std::vector<Eigen::Vector3d>& nodes,
                  const Camera& cam) const;
  // The grid, axes, tick and axis labels, caption and legend of a view seen by `cam`, avoiding
  // `robot` (the robot's screen region, frame pixels).
  void decorate(ViewState& vs, const Camera& cam, const CoverageMask& robot) const;
  Camera camera_at(const ViewState& vs, int frame) const;
  CoverageMask robot_mask(const View& v, const Camera& cam, int first_frame, int last_frame) const;
  // The ground grid (mm): lines every `step` over [x0, x1] x [y0, y1] at height z; walls up to
  // z_top.
  struct GridSpec {
    double step = 10, x0 = 0, x1 = 0, y0 = 0, y1 = 0, z = 0, z_top = 0, z_step = 10;
  };
  GridSpec grid_spec() const;

  AnimationInput in_;
  RenderConfig settings_;
  const Theme* theme_ = nullptr;
  Color background_;
  FrameLayout layout_;
  double t0_ = 0, t1_ = 0;
  int frames_ = 1;
  float link_radius_ = 3;
  Bounds bounds_;
  double floor_z_ = 0;  // the workspace's lowest z when below the base (0 otherwise)
  GridSpec grid_;
  std::vector<std::unique_ptr<ViewState>> views_;
  std::vector<View> views0_;
  std::vector<Eigen::Vector3d> follow_target_;  // per frame, with [render.camera] follow
  std::vector<Polyline> outline_;  // the workspace's outline and the targets outside it
  std::vector<PlotSpec> plots_;
  std::shared_ptr<const Figure> panel_;
  std::vector<Still> stills_;
  TextItem title_;
  Rect time_box_;  // where the time text goes (right-aligned), as wide as the widest one
  float time_px_ = 13;
  bool time_with_name_ = true;
  std::vector<std::string> notes_;
};

// Index of the sample nearest to t in sorted times (0 when empty).
std::size_t nearest_index(const std::vector<double>& t_s, double t);

}  // namespace softik::render
