#pragma once
// The plots of a run, built once from its AnimationInput for all three uses: the frames' plot
// panel, plots/*.svg and *.png, and the report's figures (one generator, one look). Angles as
// researchers read them: phi unwrapped continuously with a gap where theta ~ 0 (phi undefined
// there); errors on log axes; the simulation (when there is one) solid, the IK it tracks dashed.
#include <vector>

#include <memory>
#include <string>
#include <utility>

#include "render/figure.hpp"
#include "render/render_settings.hpp"
#include "render/run_data.hpp"

namespace softik::render {

// In the panel's order of priority (the panel leaves plots out from the end): theta, phi (3D), tip
// error, secondary error (with a task), clearance (with obstacles), arc length, pressure (with
// bellows); then the plots only in
// plots/ and the report: tip angle (planar), the tip path in x-y and, for 3D robots, x-z.
std::vector<PlotSpec> run_plots(const AnimationInput& in, const Theme& theme);

// Every plot of run_plots laid out standalone at settings.plot_width x plot_height (figure pixels)
// in settings' theme: (stem, figure), what plots/*.svg hold and the report shows.
std::vector<std::pair<std::string, std::shared_ptr<const Figure>>> plot_figures(
    const AnimationInput& in, const RenderConfig& settings);

// The theme and background of settings: the theme's colour, or the #rrggbb given; `transparent`
// for background = "transparent".
Color background_of(const RenderConfig& settings, bool* transparent = nullptr);

// phi per sample (rad in, deg out) unwrapped continuously (jumps by multiples of 360 deg removed),
// NaN where phi is undefined: |theta| below 0.25 deg (or 0.2 % of the largest |theta|), and at the
// sample with the smaller |theta| across a jump of more than 60 deg where |theta| < 5 deg (the
// bending plane flips as the segment passes through straight). After a gap phi goes on from the
// 360 deg multiple nearest to the last value shown; when a flip by ~180 deg makes two about as
// near (within 20 deg), from the one nearer to the first value shown (the curve stays in range).
std::vector<double> unwrapped_phi_deg(const std::vector<double>& phi_rad,
                                      const std::vector<double>& theta_rad);

// Shifts y (deg, sampled at t) by the whole number of turns (360 deg) that brings its first finite
// value nearest to the reference series (ref_y at ref_t, the first finite sample at or after that
// time), so two angle curves unwrapped separately (the tracked and the IK phi) share one branch.
// Unchanged when either has no finite value.
void align_turns_deg(std::vector<double>& y, const std::vector<double>& t,
                     const std::vector<double>& ref_y, const std::vector<double>& ref_t);

}  // namespace softik::render
