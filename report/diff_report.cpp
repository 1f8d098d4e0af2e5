// Sections: [helpers] [comparison] [json] [html page] [html fragment] [text] [writing]
#include "report/diff_report.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "render/media/file_writer.hpp"
#include "render/media/png.hpp"

namespace softik::report {
namespace fs = std::filesystem;

// [helpers] -------------------------------------------------------------------------------------
namespace {

bool has_png_extension(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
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
  if (ec) return runtime_error("cannot copy " + from.string() + " to " + to.string() + ": " + ec.message());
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
    case Verdict::Pass: return "pass";
    case Verdict::Fail: return "fail";
    case Verdict::SizeMismatch: return "size-mismatch";
    case Verdict::Missing: return "missing";
    case Verdict::Extra: return "extra";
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
    e.stats = diff_images(a.value(), b.value(), options);
    e.verdict = within_limits(e.stats, limits) ? Verdict::Pass : Verdict::Fail;
    if (e.verdict == Verdict::Fail)
      e.message = std::to_string(e.stats.diff_pixels) + " differing pixels (" +
                  fmt("%.4f", 100.0 * e.stats.diff_ratio) + " %), over the limit of " +
                  limits_text(limits);
  }
  if (e.verdict == Verdict::Pass || out_dir.empty()) return e;

  // Evidence of a failure: the two PNGs and, for equal sizes, the diff picture.
  e.expected_copy = "expected/" + name;
  e.actual_copy = "actual/" + name;
  if (Status s = copy_into(expected_file, out_dir / e.expected_copy); !s.ok()) return s.error();
  if (Status s = copy_into(actual_file, out_dir / e.actual_copy); !s.ok()) return s.error();
  if (e.verdict == Verdict::Fail) {
    media::Image diff;
    diff_images(a.value(), b.value(), options, &diff);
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
  return r;
}

// [json] ----------------------------------------------------------------------------------------
namespace {
nlohmann::ordered_json provenance_to_json(const std::optional<Provenance>& p) {
  if (!p) return nullptr;
  return nlohmann::ordered_json::parse(provenance_json(*p));
}
}  // namespace

std::string diff_report_json(const DiffReport& r) {
  nlohmann::ordered_json j;
  j["expected"] = r.expected_path;
  j["actual"] = r.actual_path;
  j["folders"] = r.folders;
  j["passed"] = r.passed();
  j["options"] = {{"threshold", r.options.threshold},
                  {"include_aa", r.options.include_aa},
                  {"alpha", r.options.alpha}};
  nlohmann::ordered_json lim = nlohmann::ordered_json::object();
  lim["max_diff_pixels"] = r.limits.max_diff_pixels ? nlohmann::ordered_json(*r.limits.max_diff_pixels)
                                                    : nlohmann::ordered_json(nullptr);
  lim["max_diff_ratio"] = r.limits.max_diff_ratio ? nlohmann::ordered_json(*r.limits.max_diff_ratio)
                                                  : nlohmann::ordered_json(nullptr);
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
  nlohmann::ordered_json images = nlohmann::ordered_json::array();
  for (const ImageEntry& e : r.images) {
    nlohmann::ordered_json im;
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
      im["max_channel_delta"] = s.max_channel_delta;
      im["rmse"] = s.rmse;
      im["psnr_db"] = std::isinf(s.psnr_db) ? nlohmann::ordered_json(nullptr)
                                            : nlohmann::ordered_json(s.psnr_db);
      im["diff_bbox"] = s.diff_pixels ? nlohmann::ordered_json({s.bbox_x0, s.bbox_y0, s.bbox_x1, s.bbox_y1})
                                      : nlohmann::ordered_json(nullptr);
    }
    im["files"] = {{"expected", e.expected_copy}, {"actual", e.actual_copy}, {"diff", e.diff_png}};
    images.push_back(std::move(im));
  }
  j["images"] = std::move(images);
  return j.dump(2) + "\n";
}

// [html page] -----------------------------------------------------------------------------------
std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

const char* kCss = R"css(
body{font-family:system-ui,sans-serif;margin:1.5em;color:#222;background:#fafafa}
h1{font-size:1.4em}h2{font-size:1.15em;margin-top:1.6em}
table{border-collapse:collapse;margin:.5em 0}
td,th{border:1px solid #ccc;padding:.25em .6em;text-align:right;font-variant-numeric:tabular-nums}
th{background:#eee}td.l,th.l{text-align:left}
.pass{color:#186a1e;font-weight:600}.fail,.size-mismatch,.missing,.extra{color:#b00020;font-weight:600}
.trio{display:flex;gap:1em;flex-wrap:wrap;align-items:flex-start}
.trio figure{margin:0}.trio figcaption{font-size:.85em;color:#555}
img.px{image-rendering:pixelated;border:1px solid #999;max-width:100%}
.swipe{position:relative;display:inline-block;border:1px solid #999;line-height:0}
.swipe img{image-rendering:pixelated;display:block;max-width:100%}
.swipe img.over{position:absolute;left:0;top:0;clip-path:inset(0 0 0 50%)}
.swipe input{position:absolute;left:0;bottom:-1.8em;width:100%;margin:0}
.swipewrap{margin-bottom:2.5em}.note{color:#555;font-size:.9em}
)css";

std::string td(const std::string& text, bool left = false) {
  return std::string(left ? "<td class=\"l\">" : "<td>") + html_escape(text) + "</td>";
}

// An <img>; `width` > 0 sets its displayed width in CSS pixels.
std::string img(const std::string& src, const std::string& alt, const char* cls = "px", int width = 0) {
  return "<img class=\"" + std::string(cls) + "\" src=\"" + html_escape(url_path(src)) +
         "\" alt=\"" + html_escape(alt) + "\"" +
         (width > 0 ? " width=\"" + std::to_string(width) + "\"" : std::string()) + ">";
}

// Small frames (golden 320x180) are shown enlarged, pixelated, so single pixels can be seen.
int display_width(int w) { return w <= 0 ? 0 : (w < 480 ? 2 * w : w); }

std::string summary_table(const DiffReport& r, const std::string& link_prefix, bool anchors) {
  std::ostringstream h;
  h << "<table><tr><th class=\"l\">image</th><th class=\"l\">verdict</th><th>size</th>"
       "<th>differing pixels</th><th>ratio %</th><th>anti-aliased</th><th>max channel delta</th>"
       "<th>RMSE</th><th>PSNR dB</th></tr>\n";
  for (std::size_t i = 0; i < r.images.size(); ++i) {
    const ImageEntry& e = r.images[i];
    const bool stats = e.verdict == Verdict::Pass || e.verdict == Verdict::Fail;
    h << "<tr>";
    if (anchors && e.verdict != Verdict::Pass)
      h << "<td class=\"l\"><a href=\"" << html_escape(link_prefix) << "#img" << i << "\">"
        << html_escape(e.name) << "</a></td>";
    else
      h << td(e.name, true);
    h << "<td class=\"l " << verdict_name(e.verdict) << "\">" << verdict_name(e.verdict) << "</td>";
    if (e.verdict == Verdict::SizeMismatch)
      h << td(size_text(e.expected_width, e.expected_height) + " vs " +
              size_text(e.actual_width, e.actual_height));
    else
      h << td(stats ? size_text(e.stats.width, e.stats.height) : "");
    if (stats) {
      h << td(std::to_string(e.stats.diff_pixels)) << td(fmt("%.4f", 100.0 * e.stats.diff_ratio))
        << td(std::to_string(e.stats.aa_pixels)) << td(std::to_string(e.stats.max_channel_delta))
        << td(fmt("%.3f", e.stats.rmse)) << td(psnr_text(e.stats.psnr_db));
    } else {
      h << "<td colspan=\"6\" class=\"l\">" << html_escape(e.message) << "</td>";
    }
    h << "</tr>\n";
  }
  h << "</table>\n";
  return h.str();
}

std::string provenance_table(const DiffReport& r) {
  if (!r.expected_provenance && !r.actual_provenance) return "";
  const Provenance none;
  std::ostringstream h;
  h << "<h2>Provenance</h2><p class=\"note\">Where each side was made: a differing machine "
       "(renderer, Mesa, CPU) explains small differences that are not regressions.</p>"
       "<table><tr><th class=\"l\">field</th><th class=\"l\">expected</th><th class=\"l\">actual</th></tr>\n";
  auto row = [&](const char* field, const std::string& a, const std::string& b) {
    const bool differ = a != b;
    h << "<tr><td class=\"l\">" << field << "</td><td class=\"l\">" << html_escape(a.empty() ? "unknown" : a)
      << "</td><td class=\"l" << (differ ? " fail" : "") << "\">" << html_escape(b.empty() ? "unknown" : b)
      << "</td></tr>\n";
  };
  const Provenance& a = r.expected_provenance ? *r.expected_provenance : none;
  const Provenance& b = r.actual_provenance ? *r.actual_provenance : none;
  auto num = [](int v) { return v ? std::to_string(v) : std::string(); };
  row("renderer", a.renderer, b.renderer);
  row("Mesa", a.mesa_version, b.mesa_version);
  row("CPU", a.cpu_model, b.cpu_model);
  row("MSAA", num(a.msaa), num(b.msaa));
  row("size", a.width ? size_text(a.width, a.height) : "", b.width ? size_text(b.width, b.height) : "");
  row("softik", a.softik_version, b.softik_version);
  h << "</table>\n";
  return h.str();
}

// One failing image: the numbers, expected / actual / diff side by side, and the swipe slider.
std::string image_section(const ImageEntry& e, std::size_t index) {
  std::ostringstream h;
  h << "<h2 id=\"img" << index << "\">" << html_escape(e.name) << " <span class=\""
    << verdict_name(e.verdict) << "\">" << verdict_name(e.verdict) << "</span></h2>\n";
  h << "<p>" << html_escape(e.message) << "</p>\n";
  if (e.verdict == Verdict::Fail) {
    const ImageDiffStats& s = e.stats;
    h << "<table><tr><th class=\"l\">differing pixels</th>" << td(std::to_string(s.diff_pixels))
      << "</tr><tr><th class=\"l\">ratio</th>" << td(fmt("%.4f %%", 100.0 * s.diff_ratio))
      << "</tr><tr><th class=\"l\">anti-aliased (not counted)</th>" << td(std::to_string(s.aa_pixels))
      << "</tr><tr><th class=\"l\">max channel delta</th>" << td(std::to_string(s.max_channel_delta))
      << "</tr><tr><th class=\"l\">RMSE</th>" << td(fmt("%.3f", s.rmse))
      << "</tr><tr><th class=\"l\">PSNR</th>" << td(psnr_text(s.psnr_db) + " dB")
      << "</tr><tr><th class=\"l\">differences within</th>"
      << td("x " + std::to_string(s.bbox_x0) + ".." + std::to_string(s.bbox_x1) + ", y " +
            std::to_string(s.bbox_y0) + ".." + std::to_string(s.bbox_y1))
      << "</tr></table>\n";
  }
  const int we = display_width(e.expected_width), wa = display_width(e.actual_width);
  h << "<div class=\"trio\">";
  if (!e.expected_copy.empty())
    h << "<figure>" << img(e.expected_copy, "expected " + e.name, "px", we) << "<figcaption>expected</figcaption></figure>";
  if (!e.actual_copy.empty())
    h << "<figure>" << img(e.actual_copy, "actual " + e.name, "px", wa) << "<figcaption>actual</figcaption></figure>";
  if (!e.diff_png.empty())
    h << "<figure>" << img(e.diff_png, "diff " + e.name, "px", we)
      << "<figcaption>diff: red = different, yellow = anti-aliasing</figcaption></figure>";
  h << "</div>\n";
  if (e.verdict == Verdict::Fail && !e.expected_copy.empty() && !e.actual_copy.empty()) {
    h << "<p class=\"note\">Swipe: expected on the left of the handle, actual on the right.</p>"
         "<div class=\"swipewrap\"><div class=\"swipe\">"
      << img(e.expected_copy, "expected " + e.name, "under", we)
      << img(e.actual_copy, "actual " + e.name, "over", we)
      << "<input type=\"range\" min=\"0\" max=\"100\" value=\"50\" aria-label=\"swipe\" "
         "oninput=\"this.previousElementSibling.style.clipPath='inset(0 0 0 '+this.value+'%)'\">"
         "</div></div>\n";
  }
  return h.str();
}

}  // namespace

std::string diff_report_html(const DiffReport& r) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
       "<meta name=\"viewport\" content=\"width=device-width,initial-scale=1\">"
       "<title>softik diff: "
    << (r.passed() ? "pass" : "FAIL") << "</title><style>" << kCss << "</style></head><body>\n";
  h << "<h1>softik diff: <span class=\"" << (r.passed() ? "pass\">pass" : "fail\">FAIL")
    << "</span></h1>\n";
  h << "<p>expected <code>" << html_escape(r.expected_path) << "</code>, actual <code>"
    << html_escape(r.actual_path) << "</code></p>\n";
  h << "<p>" << r.images.size() << " images: " << r.count(Verdict::Pass) << " pass, "
    << r.count(Verdict::Fail) << " fail, " << r.count(Verdict::SizeMismatch) << " size mismatch, "
    << r.count(Verdict::Missing) << " missing, " << r.count(Verdict::Extra) << " extra. "
    << "Threshold " << html_escape(fmt("%g", r.options.threshold)) << " (YIQ, as pixelmatch), "
    << (r.options.include_aa ? "anti-aliased pixels counted" : "anti-aliased pixels not counted")
    << "; an image passes with " << html_escape(limits_text(r.limits)) << ".</p>\n";
  h << "<h2>Summary</h2>" << summary_table(r, "", true);
  h << provenance_table(r);
  for (std::size_t i = 0; i < r.images.size(); ++i)
    if (r.images[i].verdict != Verdict::Pass) h << image_section(r.images[i], i);
  h << "<p class=\"note\">diff.json holds every figure. Compared in "
    << html_escape(fmt("%.3f", r.seconds)) << " s.</p>\n</body></html>\n";
  return h.str();
}

// [html fragment] -------------------------------------------------------------------------------
std::string visual_regression_html(const DiffReport& r, const std::string& link_prefix) {
  std::ostringstream h;
  const int bad = static_cast<int>(r.images.size()) - r.count(Verdict::Pass);
  h << "<section class=\"visual-regression\" id=\"visual-regression\"><h2>Visual regression</h2>\n<p>Golden frames <code>"
    << html_escape(r.expected_path) << "</code>: <span class=\""
    << (r.passed() ? "pass\">pass" : "fail\">FAIL") << "</span>, " << r.images.size()
    << " frames, " << bad << " failing (an image passes with " << html_escape(limits_text(r.limits))
    << "; threshold " << html_escape(fmt("%g", r.options.threshold)) << "). <a href=\""
    << html_escape(url_path(link_prefix + "index.html")) << "\">Full diff page</a>.</p>\n";
  h << summary_table(r, url_path(link_prefix + "index.html"), true);
  for (const ImageEntry& e : r.images) {
    if (e.verdict == Verdict::Pass) continue;
    h << "<div class=\"trio\">";
    for (const auto& [file, label] : {std::pair{e.expected_copy, "expected"},
                                      std::pair{e.actual_copy, "actual"}, std::pair{e.diff_png, "diff"}}) {
      if (file.empty()) continue;
      h << "<figure>" << img(link_prefix + file, std::string(label) + " " + e.name)
        << "<figcaption>" << html_escape(e.name) << ": " << label << "</figcaption></figure>";
    }
    h << "</div>\n";
  }
  if (!r.passed() && (r.expected_provenance || r.actual_provenance)) {
    const Provenance none;
    h << "<pre>";
    for (const std::string& line : compare_provenance(r.expected_provenance.value_or(none),
                                                      r.actual_provenance.value_or(none)))
      h << html_escape(line) << "\n";
    h << "</pre>\n";
  }
  h << "</section>\n";
  return h.str();
}

// [text] ----------------------------------------------------------------------------------------
std::string diff_report_text(const DiffReport& r) {
  std::ostringstream t;
  for (const ImageEntry& e : r.images) {
    if (e.verdict == Verdict::Pass) continue;
    std::string tag = verdict_name(e.verdict);
    std::transform(tag.begin(), tag.end(), tag.begin(), [](unsigned char c) { return std::toupper(c); });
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
  if (!r.passed() && (r.expected_provenance || r.actual_provenance)) {
    const Provenance none;
    t << "provenance (expected vs actual):\n";
    for (const std::string& line : compare_provenance(r.expected_provenance.value_or(none),
                                                      r.actual_provenance.value_or(none)))
      t << "  " << line << "\n";
  }
  return t.str();
}

// [writing] -------------------------------------------------------------------------------------
Status write_diff_report(const DiffReport& r, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return runtime_error(dir.string() + ": cannot create: " + ec.message());
  if (Status s = media::write_file_atomic(dir / "diff.json", diff_report_json(r)); !s.ok()) return s;
  return media::write_file_atomic(dir / "index.html", diff_report_html(r));
}

}  // namespace softik::report
