// The frame's text cannot collide: every camera at five frame sizes, checked on the texts the GL
// pass really drew (the extent of their glyph quads, recorded by FrameRenderer) against each other
// and against the robot's screen region, which the test computes itself from the link nodes and
// the view's camera (links as capsules of the joints' radius, the base disc).
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "render/animation.hpp"
#include "render/frame_renderer.hpp"
#include "render/run_data.hpp"
#include "test_scene.hpp"

namespace softik::render {
namespace {

struct Box {
  float x0, y0, x1, y1;
};

// Overlap of more than half a pixel in both directions (touching glyph extents do not count).
bool overlap(const Box& a, const Box& b) {
  return std::min(a.x1, b.x1) - std::max(a.x0, b.x0) > 0.5f &&
         std::min(a.y1, b.y1) - std::max(a.y0, b.y0) > 0.5f;
}

Box box_of(const DrawnText& t) { return {t.x0, t.y0, t.x1, t.y1}; }

// A link on screen: the segment between its ends' projections swept by the joint radius (px).
struct Capsule {
  Eigen::Vector2d a, b;
  double r;
};

double point_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double u =
      d.squaredNorm() > 0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - a - u * d).norm();
}

// Whether a capsule reaches into a box by more than half a pixel: the segment's distance to the
// (shrunk) box below the radius (0 when it crosses the box).
bool capsule_hits(const Capsule& c, const Box& box) {
  const double x0 = box.x0 + 0.5, y0 = box.y0 + 0.5, x1 = box.x1 - 0.5, y1 = box.y1 - 0.5;
  if (x1 <= x0 || y1 <= y0) return false;
  auto inside = [&](const Eigen::Vector2d& p) {
    return p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1;
  };
  if (inside(c.a) || inside(c.b)) return true;
  const Eigen::Vector2d corners[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  double d = 1e300;
  for (int k = 0; k < 4; ++k) {
    d = std::min(d, point_segment(corners[k], c.a, c.b));
    d = std::min(d, point_segment(c.a, corners[k], corners[(k + 1) % 4]));
    d = std::min(d, point_segment(c.b, corners[k], corners[(k + 1) % 4]));
    // The segment crossing an edge.
    const Eigen::Vector2d p = corners[k], q = corners[(k + 1) % 4];
    auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
      return u.x() * v.y() - u.y() * v.x();
    };
    const double d1 = cross(q - p, c.a - p), d2 = cross(q - p, c.b - p),
                 d3 = cross(c.b - c.a, p - c.a), d4 = cross(c.b - c.a, q - c.a);
    if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  }
  return d < c.r;
}

// The robot drawn in `view` with link nodes `nodes`, in frame pixels: each link a capsule of the
// joint radius (1.3 r) in pixels at its ends, and the base disc (2.6 r).
std::vector<Capsule> robot_capsules(const View& view, const std::vector<Eigen::Vector3d>& nodes,
                                    double link_radius_mm, bool planar) {
  const Camera& cam = view.camera;
  const Eigen::Vector3d right = (cam.target - cam.eye).cross(cam.up).normalized();
  const Eigen::Vector2d offset(view.x, view.y);
  std::vector<Capsule> out;
  auto add = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r_mm) {
    const Eigen::Vector3d pa = cam.project(a), pb = cam.project(b);
    const double ra = (cam.project(a + right * r_mm) - pa).head<2>().norm();
    const double rb = (cam.project(b + right * r_mm) - pb).head<2>().norm();
    out.push_back({pa.head<2>() + offset, pb.head<2>() + offset, std::max(ra, rb)});
  };
  for (std::size_t i = 1; i < nodes.size(); ++i) add(nodes[i - 1], nodes[i], 1.3 * link_radius_mm);
  // The base disc (radius 2.6 r, 0.8 r thick, behind the first node along the base tangent).
  const Eigen::Vector3d axis = planar ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
  add(-axis * 0.8 * link_radius_mm, Eigen::Vector3d::Zero(), 2.6 * link_radius_mm);
  return out;
}

struct Case {
  const char* name;
  AnimationInput input;
  std::vector<std::string> cameras;
};

// [render] workspace = true: the sampled workspace's outline (of the input's robot model) in the
// views, which it widens, and the manipulability in the panel.
AnimationInput with_workspace(AnimationInput in) {
  core::WorkspaceOptions o;
  o.samples = 40000;
  o.voxel_mm = 2.0;
  o.rows = 0;
  o.max_voxels = 0;
  in.workspace.outline = workspace_outline(core::compute_workspace(in.robot, o));
  for (std::size_t i = 0; i < in.ik_t_s.size(); ++i) {
    in.workspace.manipulability.push_back(1000.0 + 100.0 * std::sin(static_cast<double>(i)));
    in.workspace.inverse_condition.push_back(0.3 + 0.2 * std::sin(static_cast<double>(i)));
  }
  in.workspace.min_condition = 0.2;
  in.workspace.in_panel = true;
  return in;
}

std::vector<Case> cases() {
  return {
      {"3d-ik", testing::test_input(2.0), {"auto", "iso", "top", "front", "side", "plane"}},
      {"3d-sim", testing::test_input_with_sim(2.0), {"iso", "front"}},
      {"planar-sim", testing::planar_input(2.0), {"auto", "plane", "iso", "front"}},
      {"3d-workspace", with_workspace(testing::test_input_with_sim(2.0)), {"iso", "top", "front"}},
      {"planar-workspace", with_workspace(testing::planar_input(2.0)), {"plane", "iso"}},
  };
}

const std::pair<int, int> kSizes[] = {
    {480, 270}, {640, 360}, {1280, 720}, {1920, 1080}, {3840, 2160}};

TEST(FrameLayout, NoTextOverlapsAnotherOrTheRobotAtAnySizeAndCamera) {
  std::ostringstream failures, per_size;
  int checked = 0, problems = 0;
  for (const auto& [w, h] : kSizes) {
    const int problems_before = problems;
    auto r = FrameRenderer::create(1, h);
    ASSERT_TRUE(r.ok()) << r.error().message;
    FrameRenderer& gl = *r.value();
    gl.set_record_text(true);
    for (const Case& c : cases()) {
      for (const std::string& camera : c.cameras) {
        RenderConfig s;
        s.width = w;
        s.height = h;
        s.fps = 5;
        s.msaa = 1;
        s.camera = camera;
        const Animation anim(c.input, s);
        const std::string where =
            std::string(c.name) + " " + camera + " " + std::to_string(w) + "x" + std::to_string(h);
        for (int frame : {0, anim.frame_count() / 2, anim.frame_count() - 1}) {
          Image img;
          ASSERT_TRUE(gl.render(anim.frame(frame), img).ok());
          const std::vector<DrawnText>& texts = gl.drawn_text();
          ++checked;
          auto fail = [&](const std::string& what) {
            if (++problems <= 40) failures << where << " frame " << frame << ": " << what << "\n";
          };
          // No text cut by its view or the frame.
          for (const DrawnText& t : texts)
            if (t.cut) fail("\"" + t.text + "\" (" + t.kind + ") is cut off");
          // No two texts overlap.
          for (std::size_t i = 0; i < texts.size(); ++i)
            for (std::size_t j = i + 1; j < texts.size(); ++j)
              if (overlap(box_of(texts[i]), box_of(texts[j])))
                fail("\"" + texts[i].text + "\" (" + texts[i].kind + ") overlaps \"" +
                     texts[j].text + "\" (" + texts[j].kind + ")");
          // No axis or tick label on the robot (the drawn posture, and the IK ghost with a
          // simulation).
          std::vector<std::vector<Eigen::Vector3d>> postures{anim.nodes(frame)};
          if (c.input.has_sim() && !c.input.ik_q.empty())
            postures.push_back(
                anim.nodes_of(c.input.ik_q[nearest_index(c.input.ik_t_s, anim.frame_time(frame))]));
          for (const View& v : anim.frame(frame).views)
            for (const auto& nodes : postures)
              for (const Capsule& cap :
                   robot_capsules(v, nodes, anim.link_radius_mm(), c.input.robot.planar()))
                for (const DrawnText& t : texts)
                  if (t.kind != "title" && t.kind != "time" && t.kind != "plot title" &&
                      capsule_hits(cap, box_of(t)))
                    fail(t.kind + " \"" + t.text + "\" lies on the robot");
          // The panel is there, or a note says why not.
          bool panel = false;
          for (const DrawnText& t : texts) panel = panel || t.kind == "plot title";
          if (s.plots && !panel && anim.notes().empty())
            fail("the plot panel is missing and no note says why");
          // What matters is kept: from 640x360 on the panel, and in every view an axis label and
          // tick labels.
          if (w >= 640 && !panel) fail("no plot panel");
          int axis = 0, ticks = 0;
          for (const DrawnText& t : texts) {
            axis += t.kind == "axis label";
            ticks += t.kind == "tick label";
          }
          if (axis < 2) fail("fewer than two axis labels");
          if (ticks < 6) fail("fewer than six tick labels");
        }
      }
    }
    per_size << " " << w << "x" << h << ": " << problems - problems_before;
  }
  EXPECT_GT(checked, 100);
  EXPECT_EQ(problems, 0) << problems << " problems (per size:" << per_size.str()
                         << "), the first 40:\n"
                         << failures.str();
}

}  // namespace
}  // namespace softik::render
