// Sections: [helpers] [comparison] [approve] [json] [junit] [html page] [html fragment] [text]
// [writing]
#include "report/diff_report.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include <kainjow/mustache.hpp>

#include "assets/assets.hpp"
#include "render/media/file_writer.hpp"
#include "render/media/png.hpp"
#include "report/junit.hpp"
#include "report/svg_plot.hpp"

namespace softik::report {
namespace fs = std::filesystem;

// [helpers] -------------------------------------------------------------------------------------
namespace {

bool has_png_extension(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".png";
}

std::string stem_of(const std::string& name) { return fs::path(name).stem().string(); }

// Percent-encodes a relative path for use in src/href (keeps '/' and unreserved characters).
std::string url_path(std::string_view path) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : path) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~' || c == '/') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

std::string fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

std::string psnr_text(double psnr) { return std::isinf(psnr) ? "inf" : fmt("%.2f", psnr); }

std::string limits_text(const DiffLimits& l) {
  std::string s;
  if (l.max_diff_pixels) s += "at most " + std::to_string(*l.max_diff_pixels) + " differing pixels";
  if (l.max_diff_ratio) {
    if (!s.empty()) s += " and ";
    s += "a differing-pixel ratio of at most " + fmt("%g", *l.max_diff_ratio);
  }
  return s.empty() ? "0 differing pixels" : s;
}

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// Copies a file, replacing an earlier copy. Runtime error naming both files.
Status copy_into(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::create_directories(to.parent_path(), ec);
  fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
  if (ec)
    return runtime_error("cannot copy " + from.string() + " to " + to.string() + ": " +
                         ec.message());
  return Status::success();
}

Result<std::vector<std::string>> list_pngs(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_regular_file(ec) && has_png_extension(it->path()))
      names.push_back(it->path().filename().string());
  }
  if (ec) return invalid_input(dir.string() + ": cannot list the folder: " + ec.message());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::Pass:
      return "pass";
    case Verdict::Fail:
      return "fail";
    case Verdict::SizeMismatch:
      return "size-mismatch";
    case Verdict::Missing:
      return "missing";
    case Verdict::Extra:
      return "extra";
  }
  return "?";
}

int DiffReport::count(Verdict v) const {
  return static_cast<int>(std::count_if(images.begin(), images.end(),
                                        [v](const ImageEntry& e) { return e.verdict == v; }));
}

bool DiffReport::passed() const { return count(Verdict::Pass) == static_cast<int>(images.size()); }

bool within_limits(const ImageDiffStats& s, const DiffLimits& l) {
  if (!l.max_diff_pixels && !l.max_diff_ratio) return s.diff_pixels == 0;
  if (l.max_diff_pixels && s.diff_pixels > *l.max_diff_pixels) return false;
  if (l.max_diff_ratio && s.diff_ratio > *l.max_diff_ratio) return false;
  return true;
}

// [comparison] ----------------------------------------------------------------------------------
namespace {

// Compares one matched pair and writes the failing evidence into out_dir.
Result<ImageEntry> compare_pair(const std::string& name, const fs::path& expected_file,
                                const fs::path& actual_file, const DiffOptions& options,
                                const DiffLimits& limits, const fs::path& out_dir) {
  ImageEntry e;
  e.name = name;
  Result<media::Image> a = media::read_png(expected_file);
  if (!a.ok()) return a.error();
  Result<media::Image> b = media::read_png(actual_file);
  if (!b.ok()) return b.error();
  e.expected_width = a.value().width, e.expected_height = a.value().height;
  e.actual_width = b.value().width, e.actual_height = b.value().height;

  if (e.expected_width != e.actual_width || e.expected_height != e.actual_height) {
    e.verdict = Verdict::SizeMismatch;
    e.message = "sizes differ: expected " + size_text(e.expected_width, e.expected_height) +
                ", actual " + size_text(e.actual_width, e.actual_height);
  } else {
    // Anti-aliasing detection may stop once the image fails whatever the rest is
    DiffOptions o = options;
    const std::int64_t pixels = static_cast<std::int64_t>(e.expected_width) * e.expected_height;
    std::int64_t limit = 0;
    if (limits.max_diff_pixels) limit = *limits.max_diff_pixels;
    if (limits.max_diff_ratio)
      limit = static_cast<std::int64_t>(*limits.max_diff_ratio * static_cast<double>(pixels));
    if (o.aa_stop_after < 0) o.aa_stop_after = aa_stop_for_limit(limit, pixels);
    e.stats = diff_images(a.value(), b.value(), o);
    e.verdict = within_limits(e.stats, limits) ? Verdict::Pass : Verdict::Fail;
    if (e.verdict == Verdict::Fail) {
      e.message = std::to_string(e.stats.diff_pixels) + " differing pixels (" +
                  fmt("%.4f", 100.0 * e.stats.diff_ratio) + " %), over the limit of " +
                  limits_text(limits);
      if (e.stats.aa_stopped)
        e.message += "; anti-aliasing detection stopped after " + std::to_string(o.aa_stop_after) +
                     " differing pixels, so " + std::to_string(e.stats.untested_pixels) +
                     " of them were not tested for anti-aliasing";
    }
  }
  if (e.verdict == Verdict::Pass || out_dir.empty()) return e;

  // Evidence of a failure: the two PNGs and, for equal sizes, the diff picture.
  e.expected_copy = "expected/" + name;
  e.actual_copy = "actual/" + name;
  if (Status s = copy_into(expected_file, out_dir / e.expected_copy); !s.ok()) return s.error();
  if (Status s = copy_into(actual_file, out_dir / e.actual_copy); !s.ok()) return s.error();
  if (e.verdict == Verdict::Fail) {
    media::Image diff;
    DiffOptions o = options;
    o.aa_stop_after = -1;  // the picture marks every pixel as it is (yellow or red)
    diff_images(a.value(), b.value(), o, &diff);
    e.regions = diff_regions(diff);
    e.diff_png = stem_of(name) + ".diff.png";
    if (Status s = media::write_png(out_dir / e.diff_png, diff); !s.ok()) return s.error();
  }
  return e;
}

}  // namespace

Result<DiffReport> compare_images(const fs::path& expected, const fs::path& actual,
                                  const DiffOptions& options, const DiffLimits& limits,
                                  const fs::path& out_dir) {
  const auto t0 = std::chrono::steady_clock::now();
  DiffReport r;
  r.expected_path = expected.string(), r.actual_path = actual.string();
  r.options = options, r.limits = limits;

  // Both paths exist and are of one kind.
  std::error_code ec;
  for (const fs::path& p : {expected, actual})
    if (!fs::exists(p, ec)) return invalid_input(p.string() + ": no such file or folder");
  const bool dir_a = fs::is_directory(expected, ec), dir_b = fs::is_directory(actual, ec);
  if (dir_a != dir_b)
    return invalid_input("cannot compare a file with a folder: " + expected.string() + " is a " +
                         (dir_a ? "folder" : "file") + ", " + actual.string() + " is a " +
                         (dir_b ? "folder" : "file"));
  r.folders = dir_a;

  // Provenance of the folders (or of the folders holding the two files).
  const fs::path prov_a = r.folders ? expected : expected.parent_path();
  const fs::path prov_b = r.folders ? actual : actual.parent_path();
  auto pa = read_provenance(prov_a.empty() ? fs::path(".") : prov_a);
  if (!pa.ok()) return pa.error();
  auto pb = read_provenance(prov_b.empty() ? fs::path(".") : prov_b);
  if (!pb.ok()) return pb.error();
  r.expected_provenance = pa.value(), r.actual_provenance = pb.value();

  if (!r.folders) {
    // Two files: named after the expected one.
    auto e = compare_pair(expected.filename().string(), expected, actual, options, limits, out_dir);
    if (!e.ok()) return e.error();
    r.images.push_back(std::move(e).value());
  } else {
    // Two folders: match by name; missing and extra files are failures.
    auto names_a = list_pngs(expected);
    if (!names_a.ok()) return names_a.error();
    auto names_b = list_pngs(actual);
    if (!names_b.ok()) return names_b.error();
    const std::set<std::string> set_a(names_a.value().begin(), names_a.value().end());
    const std::set<std::string> set_b(names_b.value().begin(), names_b.value().end());
    std::set<std::string> all = set_a;
    all.insert(set_b.begin(), set_b.end());
    for (const std::string& name : all) {
      const bool in_a = set_a.count(name) > 0, in_b = set_b.count(name) > 0;
      if (in_a && in_b) {
        auto e = compare_pair(name, expected / name, actual / name, options, limits, out_dir);
        if (!e.ok()) return e.error();
        r.images.push_back(std::move(e).value());
        continue;
      }
      ImageEntry e;
      e.name = name;
      e.verdict = in_a ? Verdict::Missing : Verdict::Extra;
      e.message = in_a ? "in expected, missing from actual" : "in actual, not in expected";
      // The one PNG there is goes into the evidence too.
      if (!out_dir.empty()) {
        const std::string side = in_a ? "expected/" : "actual/";
        (in_a ? e.expected_copy : e.actual_copy) = side + name;
        if (Status s = copy_into((in_a ? expected : actual) / name, out_dir / side / name); !s.ok())
          return s.error();
      }
      r.images.push_back(std::move(e));
    }
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.approve_command = approve_command(r);
  return r;
}

// [approve] -------------------------------------------------------------------------------------
namespace {

// A word for a POSIX shell: single-quoted unless it is plain.
std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of(
                        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-./,=:+") ==
                        std::string::npos)
    return s;
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string absolute_text(const std::string& p) {
  std::error_code ec;
  const fs::path a = fs::absolute(p, ec);
  return ec ? p : a.lexically_normal().string();
}

bool is_failing(Verdict v) {
  return v == Verdict::Fail || v == Verdict::SizeMismatch || v == Verdict::Extra;
}

}  // namespace

std::string approve_command(const DiffReport& r) {
  std::string c = "softik diff " + shell_quote(absolute_text(r.expected_path)) + " " +
                  shell_quote(absolute_text(r.actual_path)) + " --approve";
  if (r.options.threshold != DiffOptions{}.threshold)
    c += " --threshold " + fmt("%g", r.options.threshold);
  if (r.limits.max_diff_pixels)
    c += " --max-diff-pixels " + std::to_string(*r.limits.max_diff_pixels);
  if (r.limits.max_diff_ratio) c += " --max-diff-ratio " + fmt("%g", *r.limits.max_diff_ratio);
  if (r.options.include_aa) c += " --include-aa";
  for (const auto& m : r.options.masks)
    c += " --mask " + std::to_string(m.x) + "," + std::to_string(m.y) + "," + std::to_string(m.w) +
         "," + std::to_string(m.h);
  return c;
}

Result<std::vector<std::string>> approve_failing(const DiffReport& r) {
  std::vector<std::string> copied;
  for (const ImageEntry& e : r.images) {
    if (!is_failing(e.verdict)) continue;
    const fs::path from = r.folders ? fs::path(r.actual_path) / e.name : fs::path(r.actual_path);
    const fs::path to = r.folders ? fs::path(r.expected_path) / e.name : fs::path(r.expected_path);
    const fs::path tmp = to.string() + ".approve-" + std::to_string(::getpid());
    std::error_code ec;
    fs::copy_file(from, tmp, fs::copy_options::overwrite_existing, ec);
    if (!ec) fs::rename(tmp, to, ec);
    if (ec) {
      fs::remove(tmp, ec);
      return runtime_error("--approve: cannot copy " + from.string() + " over " + to.string() +
                           ": " + ec.message());
    }
    copied.push_back(e.name);
  }
  return copied;
}

// [json] ----------------------------------------------------------------------------------------
namespace {
nlohmann::ordered_json provenance_to_json(const std::optional<Provenance>& p) {
  if (!p) return nullptr;
  return nlohmann::ordered_json::parse(provenance_json(*p));
}
}  // namespace

std::string diff_report_json(const DiffReport& r) {
  using J = nlohmann::ordered_json;
  J j;
  j["expected"] = r.expected_path;
  j["actual"] = r.actual_path;
  j["folders"] = r.folders;
  j["passed"] = r.passed();
  j["options"] = {{"threshold", r.options.threshold},
                  {"include_aa", r.options.include_aa},
                  {"alpha", r.options.alpha}};
  J masks = J::array();
  for (const auto& m : r.options.masks) masks.push_back({m.x, m.y, m.w, m.h});
  j["masks"] = masks;
  J lim = J::object();
  lim["max_diff_pixels"] = r.limits.max_diff_pixels ? J(*r.limits.max_diff_pixels) : J(nullptr);
  lim["max_diff_ratio"] = r.limits.max_diff_ratio ? J(*r.limits.max_diff_ratio) : J(nullptr);
  lim["rule"] = limits_text(r.limits);
  j["limits"] = lim;
  j["totals"] = {{"images", r.images.size()},
                 {"pass", r.count(Verdict::Pass)},
                 {"fail", r.count(Verdict::Fail)},
                 {"size_mismatch", r.count(Verdict::SizeMismatch)},
                 {"missing", r.count(Verdict::Missing)},
                 {"extra", r.count(Verdict::Extra)}};
  j["seconds"] = r.seconds;
  j["expected_provenance"] = provenance_to_json(r.expected_provenance);
  j["actual_provenance"] = provenance_to_json(r.actual_provenance);
  j["approve_command"] = r.passed() ? J(nullptr) : J(r.approve_command);
  J images = J::array();
  for (const ImageEntry& e : r.images) {
    J im;
    im["name"] = e.name;
    im["verdict"] = verdict_name(e.verdict);
    im["message"] = e.message;
    im["expected_size"] = {e.expected_width, e.expected_height};
    im["actual_size"] = {e.actual_width, e.actual_height};
    if (e.verdict == Verdict::Pass || e.verdict == Verdict::Fail) {
      const ImageDiffStats& s = e.stats;
      im["identical"] = s.identical;
      im["pixels"] = s.pixels;
      im["diff_pixels"] = s.diff_pixels;
      im["diff_ratio"] = s.diff_ratio;
      im["aa_pixels"] = s.aa_pixels;
      im["masked_pixels"] = s.masked_pixels;
      im["aa_stopped"] = s.aa_stopped;
      im["untested_pixels"] = s.untested_pixels;
      im["max_channel_delta"] = s.max_channel_delta;
      im["rmse"] = s.rmse;
      im["psnr_db"] = std::isinf(s.psnr_db) ? J(nullptr) : J(s.psnr_db);
      im["diff_bbox"] =
          s.diff_pixels ? J({s.bbox_x0, s.bbox_y0, s.bbox_x1, s.bbox_y1}) : J(nullptr);
    }
    J regions = J::array();
    for (const auto& g : e.regions)
      regions.push_back({{"box", {g.x0, g.y0, g.x1, g.y1}}, {"pixels", g.pixels}});
    im["regions"] = regions;
    im["files"] = {{"expected", e.expected_copy}, {"actual", e.actual_copy}, {"diff", e.diff_png}};
    images.push_back(std::move(im));
  }
  j["images"] = std::move(images);
  return j.dump(2) + "\n";
}

// [junit] ---------------------------------------------------------------------------------------

std::string diff_report_junit(const DiffReport& r) {
  JunitSuite suite;
  suite.name = "softik diff " + r.expected_path + " vs " + r.actual_path;
  suite.seconds = r.seconds;
  for (const ImageEntry& e : r.images) {
    JunitCase c;
    c.name = e.name;
    c.classname = "softik.diff";
    c.seconds = r.images.empty() ? 0.0 : r.seconds / static_cast<double>(r.images.size());
    if (e.verdict != Verdict::Pass) {
      c.outcome = JunitCase::Outcome::Failure;
      c.type = verdict_name(e.verdict);
      c.message = e.message;
      c.details = e.diff_png.empty() ? "" : "diff picture: " + e.diff_png + "\n";
    }
    if (e.verdict == Verdict::Pass || e.verdict == Verdict::Fail)
      c.system_out = "differing pixels: " + std::to_string(e.stats.diff_pixels) +
                     "\nanti-aliased: " + std::to_string(e.stats.aa_pixels) +
                     "\nmax channel delta: " + std::to_string(e.stats.max_channel_delta) +
                     "\nPSNR dB: " + psnr_text(e.stats.psnr_db) + "\n";
    suite.cases.push_back(std::move(c));
  }
  return junit_xml(suite);
}

// [html page] -----------------------------------------------------------------------------------
namespace {
using kainjow::mustache::data;
using kainjow::mustache::mustache;

data list() { return data(data::type::list); }

std::string render_template(const char* path, const data& d) {
  const auto text = assets::find(path);
  if (!text) return std::string("<!-- ") + path + " is not embedded -->";
  mustache tmpl{std::string(*text)};
  std::string html = tmpl.render(d);
  if (!tmpl.is_valid())
    return std::string("<!-- ") + path + ": " + xml_escape(tmpl.error_message()) + " -->";
  return html;
}

// Provenance rows: only when both sides have one, only the fields that differ.
data provenance_rows(const DiffReport& r) {
  data rows = list();
  if (!r.expected_provenance || !r.actual_provenance) return rows;
  for (const std::string& line : compare_provenance(*r.expected_provenance, *r.actual_provenance)) {
    const auto colon = line.find(": "), ne = line.find("  !=  ");
    data row;
    row.set("field", line.substr(0, colon));
    row.set("expected", line.substr(colon + 2, ne - colon - 2));
    row.set("actual", line.substr(ne + 6));
    rows.push_back(row);
  }
  return rows;
}

// A magnified crop of one region of an image: a box of the padded region's size times `zoom`
// holding the whole image scaled by `zoom`, shifted so that the region shows.
data crop(const std::string& src, const std::string& label, const DiffRegion& g, int w, int h) {
  const int pad = 6;
  const int x0 = std::max(0, g.x0 - pad), y0 = std::max(0, g.y0 - pad);
  const int x1 = std::min(w - 1, g.x1 + pad), y1 = std::min(h - 1, g.y1 + pad);
  const int cw = x1 - x0 + 1, ch = y1 - y0 + 1;
  const int zoom = std::clamp(220 / std::max(cw, ch), 1, 12);
  data c;
  c.set("src", url_path(src));
  c.set("label", label);
  c.set("box_style",
        "width:" + std::to_string(cw * zoom) + "px;height:" + std::to_string(ch * zoom) + "px");
  c.set("img_style", "width:" + std::to_string(w * zoom) + "px;height:" + std::to_string(h * zoom) +
                         "px;left:-" + std::to_string(x0 * zoom) + "px;top:-" +
                         std::to_string(y0 * zoom) + "px");
  return c;
}

data image_data(const ImageEntry& e, std::size_t index) {
  data d;
  const bool stats = e.verdict == Verdict::Pass || e.verdict == Verdict::Fail;
  d.set("index", std::to_string(index));
  d.set("name", e.name);
  d.set("verdict", verdict_name(e.verdict));
  d.set("failing", e.verdict != Verdict::Pass);
  d.set("message", e.message);
  d.set("size", e.verdict == Verdict::SizeMismatch
                    ? size_text(e.expected_width, e.expected_height) + " vs " +
                          size_text(e.actual_width, e.actual_height)
                : stats ? size_text(e.stats.width, e.stats.height)
                        : std::string());
  d.set("has_stats", stats);
  d.set("diff_pixels", std::to_string(e.stats.diff_pixels));
  d.set("ratio", fmt("%.4f", 100.0 * e.stats.diff_ratio));
  d.set("aa_pixels", std::to_string(e.stats.aa_pixels));
  d.set("masked_pixels", std::to_string(e.stats.masked_pixels));
  d.set("max_channel_delta", std::to_string(e.stats.max_channel_delta));
  d.set("rmse", fmt("%.3f", e.stats.rmse));
  d.set("psnr", psnr_text(e.stats.psnr_db));
  d.set("bbox", e.stats.diff_pixels
                    ? "x " + std::to_string(e.stats.bbox_x0) + ".." +
                          std::to_string(e.stats.bbox_x1) + ", y " +
                          std::to_string(e.stats.bbox_y0) + ".." + std::to_string(e.stats.bbox_y1)
                    : std::string("none"));
  const int w = e.expected_width, h = e.expected_height;
  d.set("width", std::to_string(w > 0 ? w : e.actual_width));
  d.set("height", std::to_string(h > 0 ? h : e.actual_height));
  d.set("aw", std::to_string(e.actual_width));
  d.set("ah", std::to_string(e.actual_height));
  d.set("has_expected", !e.expected_copy.empty());
  d.set("expected", url_path(e.expected_copy));
  d.set("has_actual", !e.actual_copy.empty());
  d.set("actual", url_path(e.actual_copy));
  d.set("has_diff", !e.diff_png.empty());
  d.set("diff", url_path(e.diff_png));
  d.set("can_compare",
        e.verdict == Verdict::Fail && !e.expected_copy.empty() && !e.actual_copy.empty());
  data regions = list();
  for (std::size_t i = 0; i < e.regions.size(); ++i) {
    const DiffRegion& g = e.regions[i];
    data rg;
    rg.set("n", std::to_string(i + 1));
    rg.set("box", "x " + std::to_string(g.x0) + ".." + std::to_string(g.x1) + ", y " +
                      std::to_string(g.y0) + ".." + std::to_string(g.y1));
    rg.set("pixels", std::to_string(g.pixels));
    data crops = list();
    if (!e.expected_copy.empty()) crops.push_back(crop(e.expected_copy, "expected", g, w, h));
    if (!e.actual_copy.empty()) crops.push_back(crop(e.actual_copy, "actual", g, w, h));
    if (!e.diff_png.empty()) crops.push_back(crop(e.diff_png, "diff", g, w, h));
    rg.set("crops", crops);
    regions.push_back(rg);
  }
  d.set("regions", regions);
  d.set("has_regions", !e.regions.empty());
  return d;
}

data report_data(const DiffReport& r) {
  data d;
  d.set("passed", r.passed());
  d.set("badge", r.passed() ? "PASS" : "FAIL");
  d.set("expected_path", r.expected_path);
  d.set("actual_path", r.actual_path);
  d.set("images_count", std::to_string(r.images.size()));
  d.set("pass_count", std::to_string(r.count(Verdict::Pass)));
  d.set("fail_count", std::to_string(r.count(Verdict::Fail)));
  d.set("size_count", std::to_string(r.count(Verdict::SizeMismatch)));
  d.set("missing_count", std::to_string(r.count(Verdict::Missing)));
  d.set("extra_count", std::to_string(r.count(Verdict::Extra)));
  d.set("failing_count",
        std::to_string(static_cast<int>(r.images.size()) - r.count(Verdict::Pass)));
  d.set("threshold", fmt("%g", r.options.threshold));
  d.set("aa_rule",
        r.options.include_aa ? "anti-aliased pixels counted" : "anti-aliased pixels not counted");
  d.set("limit", limits_text(r.limits));
  data masks = list();
  for (const auto& m : r.options.masks) {
    data x;
    x.set("text", std::to_string(m.x) + "," + std::to_string(m.y) + "," + std::to_string(m.w) +
                      "," + std::to_string(m.h));
    masks.push_back(x);
  }
  d.set("masks", masks);
  d.set("has_masks", !r.options.masks.empty());
  d.set("approvable_count", std::to_string(r.count(Verdict::Fail) + r.count(Verdict::SizeMismatch) +
                                           r.count(Verdict::Extra)));
  d.set("approve_command", r.approve_command);
  d.set("has_approve", !r.passed() && !r.approve_command.empty());
  d.set("seconds", fmt("%.3f", r.seconds));
  const data prov = provenance_rows(r);
  d.set("provenance", prov);
  d.set("has_provenance", !prov.list_value().empty());
  data images = list();
  for (std::size_t i = 0; i < r.images.size(); ++i) images.push_back(image_data(r.images[i], i));
  d.set("images", images);
  return d;
}

}  // namespace

std::string diff_report_html(const DiffReport& r) {
  data d = report_data(r);
  const auto css = assets::find("assets/diff.css");
  d.set("css", css ? std::string(*css) : std::string());
  return render_template("assets/templates/diff.mustache", d);
}

// [html fragment] -------------------------------------------------------------------------------
std::string visual_regression_html(const DiffReport& r, const std::string& link_prefix,
                                   const std::string& frames_prefix) {
  data d = report_data(r);
  d.set("page", url_path(link_prefix + "index.html"));
  data strip = list();
  for (std::size_t i = 0; i < r.images.size(); ++i) {
    const ImageEntry& e = r.images[i];
    data f;
    f.set("name", e.name);
    f.set("verdict", verdict_name(e.verdict));
    f.set("failing", e.verdict != Verdict::Pass);
    // A failing frame as its diff picture (or its actual copy), a passing one as the frame
    std::string src;
    if (!e.diff_png.empty())
      src = link_prefix + e.diff_png;
    else if (!e.actual_copy.empty())
      src = link_prefix + e.actual_copy;
    else if (!e.expected_copy.empty())
      src = link_prefix + e.expected_copy;
    else if (!frames_prefix.empty())
      src = frames_prefix + e.name;
    f.set("has_src", !src.empty());
    f.set("src", url_path(src));
    f.set("href", url_path(link_prefix + "index.html") + "#img" + std::to_string(i));
    f.set("width", std::to_string(e.actual_width > 0 ? e.actual_width : e.expected_width));
    f.set("height", std::to_string(e.actual_height > 0 ? e.actual_height : e.expected_height));
    strip.push_back(f);
  }
  d.set("strip", strip);
  return render_template("assets/templates/visual_regression.mustache", d);
}

// [text] ----------------------------------------------------------------------------------------
std::string diff_report_text(const DiffReport& r) {
  std::ostringstream t;
  for (const ImageEntry& e : r.images) {
    if (e.verdict == Verdict::Pass) continue;
    std::string tag = verdict_name(e.verdict);
    std::transform(tag.begin(), tag.end(), tag.begin(),
                   [](unsigned char c) { return std::toupper(c); });
    t << tag << " " << e.name << ": " << e.message;
    if (e.verdict == Verdict::Fail)
      t << "; max channel delta " << e.stats.max_channel_delta << ", PSNR "
        << psnr_text(e.stats.psnr_db) << " dB, " << e.stats.aa_pixels << " anti-aliased";
    t << "\n";
  }
  t << (r.passed() ? "pass" : "FAIL") << ": " << r.images.size() << " images, "
    << r.count(Verdict::Pass) << " pass, " << r.count(Verdict::Fail) << " fail, "
    << r.count(Verdict::SizeMismatch) << " size mismatch, " << r.count(Verdict::Missing)
    << " missing, " << r.count(Verdict::Extra) << " extra\n";
  if (!r.passed() && r.expected_provenance && r.actual_provenance) {
    const auto lines = compare_provenance(*r.expected_provenance, *r.actual_provenance);
    if (!lines.empty()) t << "provenance (expected vs actual):\n";
    for (const std::string& line : lines) t << "  " << line << "\n";
  }
  return t.str();
}

// [writing] -------------------------------------------------------------------------------------
Status write_diff_report(const DiffReport& r, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return runtime_error(dir.string() + ": cannot create: " + ec.message());
  if (Status s = media::write_file_atomic(dir / "diff.json", diff_report_json(r)); !s.ok())
    return s;
  return media::write_file_atomic(dir / "index.html", diff_report_html(r));
}

}  // namespace softik::report
