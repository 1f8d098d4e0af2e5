// The strict TOML reader under the scene schema: typed getters with ranges (TomlSection), places
// (file:line) in every message, unknown keys with the nearest known one, and the resolved-scene
// writer's shortest round-trip floats.
// Sections: [formatting and places] [typed getters] [tables] [parse] [resolved-scene writer]
// [unknown keys]
#include "app/toml_reader.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "render/render_settings.hpp"

namespace softik::app {
namespace {

// [formatting and places]
// --------------------------------------------------------------------------

std::string format_number(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

std::string place(const std::string& file, const toml::source_region& where) {
  std::ostringstream os;
  os << file;
  if (where.begin.line > 0) os << ":" << where.begin.line << ":" << where.begin.column;
  return os.str();
}

const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    default:
      return "nothing";
  }
}

// Reads a number node (integer or float); fails on other types and on NaN / inf.
double as_number(const TomlSection& s, std::string_view key, const toml::node& n,
                 const Range& range) {
  double v = 0.0;
  if (auto i = n.as_integer()) {
    v = static_cast<double>(i->get());
  } else if (auto f = n.as_floating_point()) {
    v = f->get();
  } else {
    s.fail_at(n.source(), s.key_path(key), std::string("is ") + type_name(n), range.describe());
  }
  if (!std::isfinite(v)) s.fail_at(n.source(), s.key_path(key), "is not finite", range.describe());
  if (!range.contains(v))
    s.fail_at(n.source(), s.key_path(key), "is " + format_number(v) + ", out of range",
              range.describe());
  return v;
}

}  // namespace

bool Range::contains(double v) const {
  if (min_open ? !(v > min) : !(v >= min)) return false;
  if (max_open ? !(v < max) : !(v <= max)) return false;
  return true;
}

std::string Range::describe() const {
  const bool lo = std::isfinite(min), hi = std::isfinite(max);
  if (lo && hi)
    return std::string("a number in ") + (min_open ? "(" : "[") + format_number(min) + ", " +
           format_number(max) + (max_open ? ")" : "]");
  if (lo) return std::string("a number ") + (min_open ? "> " : ">= ") + format_number(min);
  if (hi) return std::string("a number ") + (max_open ? "< " : "<= ") + format_number(max);
  return "a finite number";
}

TomlSection::TomlSection(std::shared_ptr<TomlContext> ctx, const toml::table* table,
                         std::string path, toml::source_region where)
    : ctx_(std::move(ctx)), table_(table), path_(std::move(path)), where_(where) {
  if (table_) ctx_->known.insert(path_);
}

std::string TomlSection::key_path(std::string_view key) const {
  if (path_.empty()) return std::string(key);
  return path_ + "." + std::string(key);
}

const toml::node* TomlSection::get(std::string_view key) const {
  if (!table_) return nullptr;
  return table_->get(key);
}

bool TomlSection::has(std::string_view key) const { return get(key) != nullptr; }

bool TomlSection::is_table(std::string_view key) const {
  const toml::node* n = get(key);
  return n && n->is_table();
}

void TomlSection::mark(std::string_view key) { ctx_->known.insert(key_path(key)); }

toml::source_region TomlSection::where(std::string_view key) const {
  if (const toml::node* n = get(key)) return n->source();
  return where_;
}

void TomlSection::fail(std::string_view key, const std::string& what,
                       const std::string& expected) const {
  fail_at(where(key), key_path(key), what, expected);
}

void TomlSection::fail_at(const toml::source_region& where, const std::string& key_path,
                          const std::string& what, const std::string& expected) const {
  std::string msg = place(ctx_->file, where) + ": " + key_path + ": " + what;
  if (!expected.empty()) msg += " (expected " + expected + ")";
  throw SceneError(msg);
}

// [typed getters]
// ----------------------------------------------------------------------------------

double TomlSection::number(std::string_view key, double def, Range range) {
  mark(key);
  const toml::node* n = get(key);
  if (!n) return def;
  return as_number(*this, key, *n, range);
}

double TomlSection::number_required(std::string_view key, Range range) {
  mark(key);
  const toml::node* n = get(key);
  if (!n) fail(key, "is missing", range.describe());
  return as_number(*this, key, *n, range);
}

long long TomlSection::integer(std::string_view key, long long def, long long min, long long max) {
  mark(key);
  const toml::node* n = get(key);
  const std::string expected =
      "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (!n) return def;
  auto i = n->as_integer();
  if (!i) fail(key, std::string("is ") + type_name(*n), expected);
  const long long v = i->get();
  if (v < min || v > max) fail(key, "is " + std::to_string(v) + ", out of range", expected);
  return v;
}

bool TomlSection::boolean(std::string_view key, bool def) {
  mark(key);
  const toml::node* n = get(key);
  if (!n) return def;
  auto b = n->as_boolean();
  if (!b) fail(key, std::string("is ") + type_name(*n), "true or false");
  return b->get();
}

std::string TomlSection::string(std::string_view key, const std::string& def) {
  mark(key);
  const toml::node* n = get(key);
  if (!n) return def;
  auto s = n->as_string();
  if (!s) fail(key, std::string("is ") + type_name(*n), "a string");
  return s->get();
}

std::string TomlSection::string_required(std::string_view key) {
  mark(key);
  if (!get(key)) fail(key, "is missing", "a string");
  return string(key, "");
}

std::string TomlSection::choice(std::string_view key, const std::string& def,
                                const std::vector<std::string>& options) {
  std::string joined;
  for (const auto& o : options) joined += (joined.empty() ? "" : "|") + o;
  mark(key);
  const toml::node* n = get(key);
  if (!n) return def;
  auto s = n->as_string();
  if (!s) fail(key, std::string("is ") + type_name(*n), joined);
  for (const auto& o : options)
    if (o == s->get()) return o;
  fail(key, "unknown value \"" + s->get() + "\"", joined);
}

std::array<double, 2> TomlSection::interval(std::string_view key, std::array<double, 2> def,
                                            Range range) {
  mark(key);
  const toml::node* n = get(key);
  if (!n) return def;
  const std::string expected = "[lo, hi] with lo <= hi, each " + range.describe();
  auto a = n->as_array();
  if (!a) fail(key, std::string("is ") + type_name(*n), expected);
  if (a->size() != 2) fail(key, "has " + std::to_string(a->size()) + " elements", expected);
  std::array<double, 2> v{as_number(*this, key, *a->get(0), range),
                          as_number(*this, key, *a->get(1), range)};
  if (v[0] > v[1]) fail(key, "has lo > hi", expected);
  return v;
}

Eigen::VectorXd TomlSection::vector(std::string_view key, const Eigen::VectorXd& def, int length,
                                    int min_len, Range range) {
  if (min_len < 0) min_len = length;
  mark(key);
  const toml::node* n = get(key);
  if (!n) return def;
  const std::string expected =
      min_len == length
          ? "an array of " + std::to_string(length) + " numbers"
          : "an array of " + std::to_string(min_len) + " to " + std::to_string(length) + " numbers";
  auto a = n->as_array();
  if (!a) fail(key, std::string("is ") + type_name(*n), expected);
  const int size = static_cast<int>(a->size());
  if (size < min_len || size > length)
    fail(key, "has " + std::to_string(size) + " elements", expected);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(length);
  for (int i = 0; i < size; ++i) v[i] = as_number(*this, key, *a->get(i), range);
  return v;
}

std::vector<double> TomlSection::numbers(std::string_view key, const std::vector<double>& def,
                                         std::size_t min_count, std::size_t max_count,
                                         Range range) {
  mark(key);
  const toml::node* n = get(key);
  if (!n) return def;
  const std::string expected =
      "an array of " + std::to_string(min_count) + " to " + std::to_string(max_count) + " numbers";
  auto a = n->as_array();
  if (!a) fail(key, std::string("is ") + type_name(*n), expected);
  if (a->size() < min_count || a->size() > max_count)
    fail(key, "has " + std::to_string(a->size()) + " elements", expected);
  std::vector<double> v;
  v.reserve(a->size());
  for (const auto& e : *a) v.push_back(as_number(*this, key, e, range));
  return v;
}

std::vector<std::vector<double>> TomlSection::number_rows(std::string_view key,
                                                          std::size_t row_length,
                                                          std::size_t max_rows, Range range) {
  mark(key);
  const toml::node* n = get(key);
  if (!n) return {};
  const std::string expected = "an array of at most " + std::to_string(max_rows) + " arrays of " +
                               std::to_string(row_length) + " numbers";
  auto a = n->as_array();
  if (!a) fail(key, std::string("is ") + type_name(*n), expected);
  if (a->size() > max_rows) fail(key, "has " + std::to_string(a->size()) + " elements", expected);
  std::vector<std::vector<double>> rows;
  for (const auto& e : *a) {
    auto row = e.as_array();
    if (!row)
      fail_at(e.source(), key_path(key), std::string("has an element that is ") + type_name(e),
              expected);
    if (row->size() != row_length)
      fail_at(e.source(), key_path(key),
              "has an element of " + std::to_string(row->size()) + " numbers", expected);
    std::vector<double> v;
    for (const auto& x : *row) v.push_back(as_number(*this, key, x, range));
    rows.push_back(std::move(v));
  }
  return rows;
}

// [tables]
// -----------------------------------------------------------------------------------------

TomlSection TomlSection::section(std::string_view key) {
  const toml::node* n = get(key);
  if (n && !n->is_table()) fail(key, std::string("is ") + type_name(*n), "a table");
  if (n) mark(key);
  return TomlSection(ctx_, n ? n->as_table() : nullptr, key_path(key), n ? n->source() : where_);
}

std::vector<TomlSection> TomlSection::sections(std::string_view key) {
  std::vector<TomlSection> out;
  const toml::node* n = get(key);
  if (!n) return out;
  mark(key);
  auto a = n->as_array();
  if (!a)
    fail(key, std::string("is ") + type_name(*n), "an array of tables ([[" + key_path(key) + "]])");
  for (std::size_t i = 0; i < a->size(); ++i) {
    const toml::node& e = *a->get(i);
    const std::string p = key_path(key) + "[" + std::to_string(i) + "]";
    if (!e.is_table()) fail_at(e.source(), p, std::string("is ") + type_name(e), "a table");
    out.emplace_back(ctx_, e.as_table(), p, e.source());
  }
  return out;
}

// [parse]
// ------------------------------------------------------------------------------------------

toml::table parse_toml(std::string_view text, const std::string& file) {
  try {
    return toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << place(file, e.source()) << ": invalid TOML: " << e.description();
    throw SceneError(os.str());
  }
}

namespace {

// [resolved-scene writer]
// --------------------------------------------------------------------------

bool is_float_token(std::string_view t) {
  if (t.find_first_not_of("0123456789.eE+-") != std::string_view::npos) return false;
  return t.find_first_of(".eE") != std::string_view::npos;
}

// The shortest text that reads back to `v`, still a TOML float (a '.' or an exponent).
std::string shortest_float(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".eEin") == std::string::npos) s += ".0";
  return s;
}

}  // namespace

std::string format_toml(const toml::table& root) {
  std::ostringstream os;
  // Basic ("...") strings only: toml++ 3.3 writes a string holding a newline as a multi-line
  // literal string (three single quotes) even when it also holds three single quotes, which then
  // end it early (found by the scene fuzzer: such a title did not load back).
  constexpr auto flags = toml::toml_formatter::default_flags &
                         ~toml::format_flags::allow_literal_strings &
                         ~toml::format_flags::allow_multi_line_strings &
                         ~toml::format_flags::allow_real_tabs_in_strings;
  os << toml::toml_formatter(root, flags);
  const std::string in = os.str();
  const std::size_t n = in.size();
  std::string out;
  out.reserve(n);
  std::size_t i = 0;
  while (i < n) {
    const char c = in[i];
    if (c == '"' || c == '\'') {  // a string, copied through to its closing quote
      const bool triple = in.compare(i, 3, std::string(3, c)) == 0;
      std::size_t j = i + (triple ? 3 : 1);
      while (j < n) {
        if (c == '"' && in[j] == '\\') {
          j += 2;
          continue;
        }
        if (triple ? in.compare(j, 3, std::string(3, c)) == 0 : in[j] == c) break;
        if (!triple && in[j] == '\n') break;
        ++j;
      }
      j = std::min(n, j + (triple ? 3 : 1));
      out.append(in, i, j - i);
      i = j;
      continue;
    }
    if (c == '#') {  // a comment, to the end of its line
      const std::size_t j = std::min(n, in.find('\n', i));
      out.append(in, i, j - i);
      i = j;
      continue;
    }
    const bool starts =
        (i == 0 || std::string_view(" \t\n=[,{").find(in[i - 1]) != std::string_view::npos) &&
        (std::isdigit(static_cast<unsigned char>(c)) ||
         ((c == '-' || c == '+') && i + 1 < n &&
          std::isdigit(static_cast<unsigned char>(in[i + 1]))));
    if (starts) {
      std::size_t j = i + 1;
      while (j < n && (std::isalnum(static_cast<unsigned char>(in[j])) ||
                       std::string_view("._+-:").find(in[j]) != std::string_view::npos))
        ++j;
      const std::string_view token(in.data() + i, j - i);
      double v = 0;
      const char* first = token.data() + (token.front() == '+' ? 1 : 0);
      const auto r = std::from_chars(first, token.data() + token.size(), v);
      if (is_float_token(token) && r.ec == std::errc() && r.ptr == token.data() + token.size() &&
          std::isfinite(v))
        out += shortest_float(v);
      else
        out.append(token);
      i = j;
      continue;
    }
    out += c;
    ++i;
  }
  return out;
}

TomlSection root_section(std::shared_ptr<TomlContext> ctx, const toml::table& root) {
  return TomlSection(std::move(ctx), &root, "", root.source());
}

namespace {

// The key the readers asked for in the table at `path` that is nearest to `key` (edit distance),
// "" when none is near: for "did you mean".
// [unknown keys]
// -----------------------------------------------------------------------------------

std::string nearest_known_key(const TomlContext& ctx, const std::string& path,
                              const std::string& key) {
  const std::string prefix = path.empty() ? "" : path + ".";
  std::vector<std::string> names;
  for (const std::string& k : ctx.known) {
    if (k.size() <= prefix.size() || k.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = k.substr(prefix.size());
    if (rest.find_first_of(".[") == std::string::npos) names.push_back(rest);
  }
  return render::nearest_name(key, names);
}

void walk_unknown(const TomlContext& ctx, const toml::table& t, const std::string& path) {
  for (const auto& [k, v] : t) {
    const std::string p = path.empty() ? std::string(k.str()) : path + "." + std::string(k.str());
    if (!ctx.known.count(p)) {
      std::string msg = place(ctx.file, v.source()) + ": " + p + ": unknown key";
      if (const std::string near = nearest_known_key(ctx, path, std::string(k.str()));
          !near.empty())
        msg += " (did you mean \"" + near + "\"?)";
      throw SceneError(msg + " (see scenes/README.md for the scene format)");
    }
    if (const toml::table* sub = v.as_table()) {
      walk_unknown(ctx, *sub, p);
    } else if (const toml::array* arr = v.as_array()) {
      for (std::size_t i = 0; i < arr->size(); ++i)
        if (const toml::table* st = arr->get(i)->as_table())
          walk_unknown(ctx, *st, p + "[" + std::to_string(i) + "]");
    }
  }
}

}  // namespace

void check_unknown_keys(const TomlContext& ctx, const toml::table& root) {
  walk_unknown(ctx, root, "");
}

}  // namespace softik::app
