// The frame's text cannot collide: every camera at five frame sizes, checked on the texts the GL
// pass really drew (the extent of their glyph quads, recorded by FrameRenderer) against each other
// and against the robot's screen region, which the test computes itself from the link nodes and
// the view's camera (links as capsules of the joints' radius, the base disc).
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <sstream>

#include "render/animation.hpp"
#include "render/frame_renderer.hpp"
#include "test_scene.hpp"

namespace softik::render {
namespace {

struct Box {
  float x0, y0, x1, y1;
};

// Overlap of more than half a pixel in both directions (touching glyph extents do not count).
bool overlap(const Box& a, const Box& b) {
  return std::min(a.x1, b.x1) - std::max(a.x0, b.x0) > 0.5f && std::min(a.y1, b.y1) - std::max(a.y0, b.y0) > 0.5f;
}

Box box_of(const DrawnText& t) { return {t.x0, t.y0, t.x1, t.y1}; }

// Screen boxes (frame pixels) of the robot drawn in `view` with link nodes `nodes`: each link the
// box around its ends' projections grown by the joint radius in pixels there, and the base disc.
std::vector<Box> robot_boxes(const View& view, const std::vector<Eigen::Vector3d>& nodes, double link_radius_mm,
                             bool planar) {
  const Camera& cam = view.camera;
  const Eigen::Vector3d right = (cam.target - cam.eye).cross(cam.up).normalized();
  auto px = [&](const Eigen::Vector3d& p, double r_mm) {
    const Eigen::Vector3d c = cam.project(p), e = cam.project(p + right * r_mm);
    return std::pair{c, (e - c).head<2>().norm()};
  };
  std::vector<Box> out;
  auto add = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r_mm) {
    const auto [pa, ra] = px(a, r_mm);
    const auto [pb, rb] = px(b, r_mm);
    out.push_back({static_cast<float>(view.x + std::min(pa.x() - ra, pb.x() - rb)),
                   static_cast<float>(view.y + std::min(pa.y() - ra, pb.y() - rb)),
                   static_cast<float>(view.x + std::max(pa.x() + ra, pb.x() + rb)),
                   static_cast<float>(view.y + std::max(pa.y() + ra, pb.y() + rb))});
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

std::vector<Case> cases() {
  return {
      {"3d-ik", testing::test_input(2.0), {"auto", "iso", "top", "front", "side", "plane"}},
      {"3d-sim", testing::test_input_with_sim(2.0), {"iso", "front"}},
      {"planar-sim", testing::planar_input(2.0), {"auto", "plane", "iso", "front"}},
  };
}

const std::pair<int, int> kSizes[] = {{480, 270}, {640, 360}, {1280, 720}, {1920, 1080}, {3840, 2160}};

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
        RenderSettings s;
        s.width = w;
        s.height = h;
        s.fps = 5;
        s.msaa = 1;
        s.camera = camera;
        const Animation anim(c.input, s);
        const std::string where = std::string(c.name) + " " + camera + " " + std::to_string(w) + "x" + std::to_string(h);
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
                fail("\"" + texts[i].text + "\" (" + texts[i].kind + ") overlaps \"" + texts[j].text + "\" (" +
                     texts[j].kind + ")");
          // No axis or tick label on the robot (the drawn posture, and the IK ghost with a simulation).
          std::vector<std::vector<Eigen::Vector3d>> postures{anim.nodes(frame)};
          if (c.input.has_sim() && !c.input.ik_q.empty())
            postures.push_back(anim.nodes_of(c.input.ik_q[nearest_index(c.input.ik_t_s, anim.frame_time(frame))]));
          for (const View& v : anim.frame(frame).views)
            for (const auto& nodes : postures)
              for (const Box& rb : robot_boxes(v, nodes, anim.link_radius_mm(), c.input.robot.planar()))
                for (const DrawnText& t : texts)
                  if (t.kind == "view label" && overlap(box_of(t), rb)) fail("label \"" + t.text + "\" lies on the robot");
          // The panel is there, or a note says why not.
          bool panel = false;
          for (const DrawnText& t : texts) panel = panel || t.kind == "panel";
          if (s.plots && !panel && anim.notes().empty()) fail("the plot panel is missing and no note says why");
        }
      }
    }
    per_size << " " << w << "x" << h << ": " << problems - problems_before;
  }
  EXPECT_GT(checked, 100);
  EXPECT_EQ(problems, 0) << problems << " problems (per size:" << per_size.str() << "), the first 40:\n"
                         << failures.str();
}

}  // namespace
}  // namespace softik::render
