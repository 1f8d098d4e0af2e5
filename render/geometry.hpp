#pragma once
// The renderer's CPU geometry, apart from GL so tests can check it without a context: meshes of the
// unit cylinder and sphere in levels of detail, instance frames, the pixel box a view's geometry
// can touch, and polylines as screen-space ribbons (thinned, mitred joins, dashes) in NDC
// triangles.
#include <Eigen/Core>
#include <vector>

#include "render/draw_list.hpp"

namespace softik::render {

// [meshes] -------------------------------------------------------------------------------------
struct MeshVertex {
  float p[3];
  float n[3];
};

// The levels of detail: sides around (spheres: as many slices, half as many stacks).
inline constexpr int kMeshLevels[] = {8, 10, 12, 16, 20, 24, 32, 48, 64};
inline constexpr int kMeshLevelCount =
    static_cast<int>(sizeof(kMeshLevels) / sizeof(kMeshLevels[0]));

// The polygon's vertices sit at 2 / (1 + cos(pi / sides)) of the radius, so that the outline
// straddles the circle: its largest deviation from the round shape is then
// r (1 - cos(pi / sides)) / (1 + cos(pi / sides)), half that of an inscribed polygon.
float straddle_scale(int sides);
// The index of the coarsest level whose outline deviates by at most `tol_px` from a circle of
// radius r_px pixels (the finest when none does).
int mesh_level(float r_px, float tol_px = 0.15f);
// Unit cylinder along +z from z = 0 to 1, radius 1 (straddled), capped; triangles wound
// counter-clockwise seen from outside.
std::vector<MeshVertex> cylinder_mesh(int sides);
// Unit sphere (latitude-longitude, straddled), slices / 2 stacks.
std::vector<MeshVertex> sphere_mesh(int slices);

// Unit cube [-1, 1]^3 with face normals (12 triangles).
std::vector<MeshVertex> box_mesh();

// Per-instance data: rotation columns, scale, offset, colour.
struct Instance {
  float ax[3], ay[3], az[3], scale[3], offset[3], color[4];
};
Instance make_instance(const Eigen::Matrix3f& r, const Eigen::Vector3f& s, const Eigen::Vector3f& o,
                       const Color& c);
// A rotation whose z column is `axis` (unit).
Eigen::Matrix3f frame_from_axis(const Eigen::Vector3f& axis);

// [pixel boxes] --------------------------------------------------------------------------------
// [x0, x1) x [y0, y1) in pixels.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
};
bool intersect(const PixelRect& a, const PixelRect& b);

// Pixels a view's geometry can touch, conservatively, in the view's own GL window coordinates
// (origin bottom-left); the whole view when anything is behind the eye.
PixelRect geometry_rect(const View& v);

// [strokes] ------------------------------------------------------------------------------------
struct LineVertex {
  float p[3];  // NDC, depth biased
  float c[4];
};

// A polyline point in pixels from the view's centre (y up) with its NDC depth.
struct ScreenPoint {
  Eigen::Vector2f s;
  float z;
};

// Drops points within `tol` px of the chord between the last kept point and a later one, whose
// depth also stays within `ztol` (NDC) of the chord's, and coincident points. Greedy from the
// start, so the thinned prefix of a trail that grows from frame to frame stays the same; chords
// span at most 64 points (bounded work).
void thin_polyline(std::vector<ScreenPoint>& pts, float tol, float ztol);

// One ribbon of half width hw (px) along pts as triangles in NDC of a W x H view: butt ends,
// mitred joins (neighbouring segments' quads share their edge: no gaps, no overlaps), bevelled
// where the mitre would be longer than 2 hw (turns sharper than 120 degrees). `bias` is
// subtracted from depth.
void emit_polyline(const std::vector<ScreenPoint>& pts, float hw, float W, float H,
                   const float rgba[4], float bias, std::vector<LineVertex>& verts);

// Every polyline of the view (projected, thinned, dashed, in order) as triangles, depth biased to
// win against the surface a line lies on.
void stroke_view_lines(const View& v, std::vector<LineVertex>& verts);

}  // namespace softik::render
