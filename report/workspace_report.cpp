// workspace.csv, workspace.json and the workspace report page.
#include "report/workspace_report.hpp"

#include <kainjow/mustache.hpp>

#include <charconv>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "assets/assets.hpp"
#include "report/html_report.hpp"
#include "report/metrics.hpp"

namespace softik::report {
namespace fs = std::filesystem;
using kainjow::mustache::data;
using kainjow::mustache::mustache;

namespace {

void append_number(std::string& out, double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

Status write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) return runtime_error(file.string() + ": cannot write");
  out << text;
  if (!out) return runtime_error(file.string() + ": write failed");
  return Status::success();
}

nlohmann::ordered_json distribution_json(const core::Distribution& d) {
  return {{"min", d.min}, {"p05", d.p05}, {"median", d.median},
          {"p95", d.p95}, {"max", d.max}, {"mean", d.mean}};
}

nlohmann::ordered_json measure_json(const core::CellMeasure& m, const char* unit) {
  return {{std::string("corrected_") + unit, m.corrected},
          {std::string("uncorrected_") + unit, m.raw},
          {"occupied_cells", m.occupied},
          {"boundary_cells", m.boundary},
          {"interior_cells", m.interior},
          {"samples_per_interior_cell", m.mean_interior_count}};
}

std::string robot_text(const core::RobotModel& m) {
  std::ostringstream os;
  os << m.segment_count() << (m.segment_count() == 1 ? " segment, " : " segments, ")
     << (m.planar() ? "planar" : "3D") << ", " << m.links << " links per segment, "
     << (m.convention == core::Convention::Paper ? "paper" : "PCC")
     << " chaining, drift compensation " << (m.compensate_drift ? "on" : "off");
  return os.str();
}

std::string method_text(const core::Workspace& ws) {
  std::ostringstream os;
  os << ws.samples
     << " configurations of a scrambled Halton sequence inside the bounds (phi over a full "
     << "turn), each through the IK's forward kinematics and its position Jacobian. ";
  if (ws.planar())
    os << "Area: the occupied " << ws.options.voxel_mm
       << " mm cells of the X-Y plane, boundary cells weighed by "
       << "their sample count over the local density.";
  else
    os << "Volume: the (r, z) profile (the workspace is symmetric about the base axis) in "
       << ws.options.voxel_mm
       << " mm cells, boundary cells weighed by their sample count over the local density, revolved about z; "
       << "the 3D voxel occupancy at the same size is the cross-check.";
  return os.str();
}

data row(std::initializer_list<std::pair<const char*, std::string>> cells) {
  data d;
  for (const auto& [k, v] : cells) d.set(k, v);
  return d;
}

}  // namespace

std::vector<std::string> workspace_csv_columns(int segments) {
  std::vector<std::string> c = {"x", "y", "z", "manipulability", "condition"};
  for (int k = 1; k <= segments; ++k)
    for (const char* name : {"dL", "theta", "phi"}) {
      std::ostringstream col;
      col << 's' << k << '_' << name;
      c.push_back(col.str());
    }
  return c;
}

std::string workspace_csv(const core::Workspace& ws) {
  const int segments = ws.robot.segment_count();
  std::string out;
  const auto columns = workspace_csv_columns(segments);
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (i) out += ',';
    out += columns[i];
  }
  out += '\n';
  out.reserve(out.size() + ws.rows.size() * static_cast<std::size_t>(5 + 3 * segments) * 20);
  for (const core::WorkspaceRow& r : ws.rows) {
    const Eigen::Vector3d& p = r.sample.tip_mm;
    append_number(out, p.x());
    for (double v : {p.y(), ws.planar() ? 0.0 : p.z(), r.sample.dexterity.manipulability,
                     r.sample.dexterity.inverse_condition}) {
      out += ',';
      append_number(out, v);
    }
    for (int k = 0; k < segments; ++k)
      for (int j = 0; j < core::kVarsPerSegment; ++j) {
        out += ',';
        append_number(out, ws.planar() && j == 2 ? 0.0 : r.q[core::kVarsPerSegment * k + j]);
      }
    out += '\n';
  }
  return out;
}

std::string workspace_json(const WorkspaceReportInput& in) {
  const core::Workspace& ws = *in.workspace;
  nlohmann::ordered_json j;
  j["scene"] = {{"name", in.name}, {"title", in.title}};
  const core::RobotModel& m = ws.robot;
  j["robot"] = {{"dimension", m.dimension},
                {"segments", m.segment_count()},
                {"links", m.links},
                {"convention", m.convention == core::Convention::Paper ? "paper" : "pcc"},
                {"compensate_drift", m.compensate_drift}};
  j["samples"] = ws.samples;
  j["sequence"] = "Halton, digits permuted per base (fixed permutations)";
  j["threads"] = ws.threads;
  j["bounding_box_mm"] = {{"min", {ws.box_lo.x(), ws.box_lo.y(), ws.box_lo.z()}},
                          {"max", {ws.box_hi.x(), ws.box_hi.y(), ws.box_hi.z()}}};
  j["voxel_mm"] = ws.options.voxel_mm;
  if (ws.planar()) {
    j["area_mm2"] = ws.area_mm2;
    j["area"] = measure_json(ws.region_measure, "mm2");
  } else {
    j["volume_mm3"] = ws.volume_mm3;
    j["volume_method"] = "revolved (r, z) profile, boundary-corrected";
    j["volume"] = measure_json(ws.region_measure, "mm3");
    j["profile_area_mm2"] = ws.area_mm2;
    j["voxel_check"] =
        ws.voxel_measure ? measure_json(*ws.voxel_measure, "mm3") : nlohmann::ordered_json(nullptr);
    // The voxels see about 1/(cells across the profile) of the profile's density: many-segment
    // robots leave them too sparse to mean anything (their volume then only bounds from below)
    if (ws.voxel_measure)
      j["voxel_check"]["reliable"] = ws.voxel_measure->mean_interior_count >= 4.0;
    j["slices_mm"] = ws.slice_heights_mm;
  }
  j["manipulability"] = distribution_json(ws.manipulability);
  j["manipulability"]["definition"] =
      "sqrt(det(J J^T)), J the position Jacobian in mm per (mm, rad, rad)";
  j["inverse_condition"] = distribution_json(ws.inverse_condition);
  j["inverse_condition"]["definition"] = "sigma_min / sigma_max of the position Jacobian";
  j["csv_rows"] = ws.rows.size();
  j["csv_rows_are"] = "the first samples of the sequence";
  j["time_s"] = in.total_seconds;
  j["sampling_s"] = ws.sampling_s;
  j["samples_per_second"] = ws.samples_per_second;
  nlohmann::ordered_json stages = nlohmann::ordered_json::object();
  for (const auto& [name, s] : in.stage_seconds) stages[name] = s;
  j["stage_seconds"] = stages;
  j["warnings"] = ws.warnings;
  j["versions"] = {{"softik", in.version}, {"git_revision", in.revision}};
  return j.dump(2) + "\n";
}

Result<std::string> render_workspace_report(const WorkspaceReportInput& in) {
  const auto tmpl_text = assets::find("assets/templates/workspace.mustache");
  if (!tmpl_text)
    return runtime_error("report template assets/templates/workspace.mustache is not embedded");
  mustache tmpl{std::string(*tmpl_text)};
  if (!tmpl.is_valid()) return runtime_error("workspace.mustache: " + tmpl.error_message());
  const core::Workspace& ws = *in.workspace;
  const auto fmt = [](double v) { return format_number(v); };
  data d;
  d.set("title", in.title.empty() ? in.name : in.title);
  d.set("name", in.name);
  d.set("description", in.description);
  d.set("has_description", !in.description.empty());
  d.set("source", in.source);
  d.set("date", in.date_utc);
  d.set("version", in.version);
  d.set("revision", in.revision);
  d.set("robot", robot_text(ws.robot));
  d.set("clean", ws.warnings.empty());
  d.set("badge", ws.warnings.empty() ? "SAMPLED" : "UNDERSAMPLED");
  data warnings(data::type::list);
  for (const auto& w : ws.warnings) warnings.push_back(row({{"text", w}}));
  d.set("warnings", warnings);
  data reach(data::type::list);
  const auto add = [&](const char* id, const std::string& k, const std::string& v) {
    reach.push_back(row({{"id", id}, {"k", k}, {"v", v}}));
  };
  add("samples", "samples", std::to_string(ws.samples));
  if (ws.planar()) {
    add("area", "area (mm²)", fmt(ws.area_mm2));
    add("area-raw", "uncorrected occupancy (mm²)", fmt(ws.region_measure.raw));
  } else {
    add("volume", "volume (mm³)", fmt(ws.volume_mm3));
    add("volume-raw", "uncorrected occupancy (mm³)", fmt(ws.region_measure.raw));
    if (ws.voxel_measure)
      add("volume-voxels", "3D voxel cross-check (mm³)",
          fmt(ws.voxel_measure->corrected) +
              (ws.voxel_measure->mean_interior_count >= 4.0
                   ? std::string()
                   : " (undersampled: " + fmt(ws.voxel_measure->mean_interior_count) +
                         " samples per voxel)"));
  }
  add("cell", "cell size (mm)", fmt(ws.options.voxel_mm));
  add("density", "samples per interior cell", fmt(ws.region_measure.mean_interior_count));
  const auto box = [&](int a) { return "[" + fmt(ws.box_lo[a]) + ", " + fmt(ws.box_hi[a]) + "]"; };
  add("box-x", "x range (mm)", box(0));
  add("box-y", "y range (mm)", box(1));
  if (!ws.planar()) add("box-z", "z range (mm)", box(2));
  add("rate", "samples per second",
      fmt(ws.samples_per_second) + " (" + std::to_string(ws.threads) + " threads)");
  d.set("reach_rows", reach);
  data dex(data::type::list);
  for (const auto& [k, dist] :
       {std::pair<std::string, const core::Distribution*>{"manipulability", &ws.manipulability},
        {"inverse condition", &ws.inverse_condition}})
    dex.push_back(row({{"k", k},
                       {"min", fmt(dist->min)},
                       {"p05", fmt(dist->p05)},
                       {"median", fmt(dist->median)},
                       {"p95", fmt(dist->p95)},
                       {"max", fmt(dist->max)}}));
  d.set("dexterity_rows", dex);
  data stages(data::type::list);
  for (const auto& [name, s] : in.stage_seconds)
    stages.push_back(row({{"stage", name}, {"seconds", fmt(s)}}));
  d.set("stages", stages);
  d.set("total_seconds", fmt(in.total_seconds));
  d.set("method", method_text(ws));
  const bool cloud = is_safe_relative_path(in.cloud.file);
  d.set("has_cloud", cloud);
  d.set("cloud", in.cloud.file);
  d.set("cloud_caption", in.cloud.caption);
  data slices(data::type::list);
  for (const auto& s : in.slices)
    if (is_safe_relative_path(s.file)) slices.push_back(row({{"src", s.file}, {"alt", s.caption}}));
  d.set("slices", slices);
  data files(data::type::list);
  files.push_back(row({{"href", "workspace.json"}}));
  if (!ws.rows.empty()) files.push_back(row({{"href", "workspace.csv"}}));
  d.set("files", files);
  d.set("resolved_toml", in.resolved_toml);
  std::string html = tmpl.render(d);
  if (!tmpl.is_valid()) return runtime_error("workspace.mustache: " + tmpl.error_message());
  return html;
}

Status write_workspace_report(const WorkspaceReportInput& in_arg, const fs::path& dir) {
  WorkspaceReportInput in = in_arg;
  std::error_code ec;
  const auto exists = [&](const std::string& rel) {
    return is_safe_relative_path(rel) && fs::is_regular_file(dir / rel, ec);
  };
  if (!exists(in.cloud.file)) in.cloud.file.clear();
  std::erase_if(in.slices, [&](const WorkspaceFigure& f) { return !exists(f.file); });
  if (auto s = write_text(dir / "workspace.json", workspace_json(in)); !s.ok()) return s;
  if (auto s = write_text(dir / "report.css", report_stylesheet()); !s.ok()) return s;
  auto html = render_workspace_report(in);
  if (!html.ok()) return html.error();
  return write_text(dir / "index.html", html.value());
}

}  // namespace softik::report
