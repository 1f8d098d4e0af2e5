// Scene tables owned by the report: [checks] (pass/fail thresholds) and [published] (the paper's
// numbers, shown beside ours; never used for pass/fail). Every key is optional.
#include <optional>
#include <string>

#include "app/scene_sections.hpp"

namespace softik::app {
namespace {

// An optional number: absent stays nullopt, present must lie in `range`.
void read_optional(TomlSection& s, const char* key, std::optional<double>& out, Range range) {
  if (s.has(key)) out = s.number_required(key, range);
}

void write_optional(toml::table& t, const char* key, const std::optional<double>& v) {
  if (v) t.insert_or_assign(key, *v);
}

}  // namespace

void load_checks_section(TomlSection& root, Scene& scene) {
  report::Checks& c = scene.checks;
  // [checks]
  TomlSection checks = root.section("checks");
  if (checks.present()) {
    read_optional(checks, "max_ik_error_mm", c.max_ik_error_mm, Range::non_negative());
    read_optional(checks, "mean_ik_error_mm", c.mean_ik_error_mm, Range::non_negative());
    read_optional(checks, "min_converged_pct", c.min_converged_pct, Range::closed(0.0, 100.0));
    read_optional(checks, "max_tracking_error_pct", c.max_tracking_error_pct, Range::non_negative());
    read_optional(checks, "max_tracking_error_mm", c.max_tracking_error_mm, Range::non_negative());
    read_optional(checks, "max_steady_tracking_error_pct", c.max_steady_tracking_error_pct, Range::non_negative());
    read_optional(checks, "max_steady_path_error_mm", c.max_steady_path_error_mm, Range::non_negative());
    read_optional(checks, "min_secondary_met_pct", c.min_secondary_met_pct, Range::closed(0.0, 100.0));
    read_optional(checks, "max_saturation_pct", c.max_saturation_pct, Range::closed(0.0, 100.0));
    read_optional(checks, "max_ms_per_point", c.max_ms_per_point, Range::positive());
    read_optional(checks, "max_rms_error_vs_measured", c.max_rms_error_vs_measured, Range::non_negative());
  }
  // [published]
  TomlSection pub = root.section("published");
  if (pub.present()) {
    c.published.source = pub.string("source", "");
    read_optional(pub, "mean_ik_error_mm", c.published.mean_ik_error_mm, Range::non_negative());
    read_optional(pub, "mean_ik_error_pct", c.published.mean_ik_error_pct, Range::non_negative());
    read_optional(pub, "ms_per_point", c.published.ms_per_point, Range::non_negative());
    read_optional(pub, "max_tracking_error_pct", c.published.max_tracking_error_pct, Range::non_negative());
    read_optional(pub, "max_tracking_error_mm", c.published.max_tracking_error_mm, Range::non_negative());
    read_optional(pub, "max_path_error_mm", c.published.max_path_error_mm, Range::non_negative());
    read_optional(pub, "rms_error_vs_measured", c.published.rms_error_vs_measured, Range::non_negative());
  }
}

void write_checks_section(const Scene& scene, toml::table& root) {
  const report::Checks& c = scene.checks;
  toml::table checks;
  write_optional(checks, "max_ik_error_mm", c.max_ik_error_mm);
  write_optional(checks, "mean_ik_error_mm", c.mean_ik_error_mm);
  write_optional(checks, "min_converged_pct", c.min_converged_pct);
  write_optional(checks, "max_tracking_error_pct", c.max_tracking_error_pct);
  write_optional(checks, "max_tracking_error_mm", c.max_tracking_error_mm);
  write_optional(checks, "max_steady_tracking_error_pct", c.max_steady_tracking_error_pct);
  write_optional(checks, "max_steady_path_error_mm", c.max_steady_path_error_mm);
  write_optional(checks, "min_secondary_met_pct", c.min_secondary_met_pct);
  write_optional(checks, "max_saturation_pct", c.max_saturation_pct);
  write_optional(checks, "max_ms_per_point", c.max_ms_per_point);
  write_optional(checks, "max_rms_error_vs_measured", c.max_rms_error_vs_measured);
  if (!checks.empty()) root.insert_or_assign("checks", std::move(checks));
  if (c.published.any() || !c.published.source.empty()) {
    toml::table pub;
    if (!c.published.source.empty()) pub.insert_or_assign("source", c.published.source);
    write_optional(pub, "mean_ik_error_mm", c.published.mean_ik_error_mm);
    write_optional(pub, "mean_ik_error_pct", c.published.mean_ik_error_pct);
    write_optional(pub, "ms_per_point", c.published.ms_per_point);
    write_optional(pub, "max_tracking_error_pct", c.published.max_tracking_error_pct);
    write_optional(pub, "max_tracking_error_mm", c.published.max_tracking_error_mm);
    write_optional(pub, "max_path_error_mm", c.published.max_path_error_mm);
    write_optional(pub, "rms_error_vs_measured", c.published.rms_error_vs_measured);
    root.insert_or_assign("published", std::move(pub));
  }
}

}  // namespace softik::app
