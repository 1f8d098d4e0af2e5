// The non-template part of the scene schema: conversions, README value texts, table entries.
#include "app/scene_schema.hpp"

#include <charconv>
#include <cmath>
#include <numbers>
#include <sstream>

namespace softik::app {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// Degrees for output: the shortest decimal (up to 17 digits) that converts back to the same
// radians, so 140 deg is written as 140 and not as 140.00000000000003.
double degrees_for_output(double rad) {
  const double deg = rad / kDegToRad;
  for (int digits = 12; digits <= 17; ++digits) {
    std::ostringstream os;
    os.precision(digits);
    os << deg;
    const double back = std::stod(os.str());
    if (back * kDegToRad == rad) return back;
  }
  return deg;
}

// The parent path and last key of a dotted path ("ik.secondary" -> "ik", "secondary").
std::pair<std::string, std::string> split_path(const std::string& path) {
  const auto dot = path.rfind('.');
  if (dot == std::string::npos) return {std::string(), path};
  return {path.substr(0, dot), path.substr(dot + 1)};
}

}  // namespace

double from_file(Conversion c, double v) {
  switch (c) {
    case Conversion::Degrees:
      return v * kDegToRad;
    case Conversion::Kilo:
      return v * 1e3;
    case Conversion::None:
      break;
  }
  return v;
}

double to_file(Conversion c, double v) {
  switch (c) {
    case Conversion::Degrees:
      return degrees_for_output(v);
    case Conversion::Kilo:
      return v * 1e-3;
    case Conversion::None:
      break;
  }
  return v;
}

std::string show_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  // 1e-09 -> 1e-9, 1e+06 -> 1e6
  const auto e = s.find('e');
  if (e != std::string::npos) {
    std::string exponent = s.substr(e + 1);
    const bool negative = !exponent.empty() && exponent[0] == '-';
    if (!exponent.empty() && (exponent[0] == '-' || exponent[0] == '+')) exponent.erase(0, 1);
    while (exponent.size() > 1 && exponent[0] == '0') exponent.erase(0, 1);
    s = s.substr(0, e) + "e" + (negative ? "-" : "") + exponent;
  }
  return s;
}

std::string show_numbers(std::span<const double> v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + show_number(v[i]);
  return out + "]";
}

namespace schema_detail {

TomlSection section_at(TomlSection& root, const std::string& path) {
  if (path.empty()) return root;
  const auto [parent, key] = split_path(path);
  TomlSection owner = section_at(root, parent);
  return owner.section(key);
}

toml::table& table_at(toml::table& root, const std::string& path) {
  if (path.empty()) return root;
  const auto [parent, key] = split_path(path);
  toml::table& owner = table_at(root, parent);
  if (toml::table* existing = owner[key].as_table()) return *existing;
  return *owner.insert_or_assign(key, toml::table{}).first->second.as_table();
}

std::string describe_range(const Range& r) {
  const bool lo = std::isfinite(r.min), hi = std::isfinite(r.max);
  if (lo && hi)
    return std::string(r.min_open ? "(" : "[") + show_number(r.min) + ", " + show_number(r.max) +
           (r.max_open ? ")" : "]");
  if (lo) return std::string(r.min_open ? "> " : ">= ") + show_number(r.min);
  if (hi) return std::string(r.max_open ? "< " : "<= ") + show_number(r.max);
  return "finite";
}

std::string describe_integers(long long min, long long max) {
  return std::to_string(min) + ".." + std::to_string(max);
}

toml::array array_of(std::span<const double> values) {
  toml::array a;
  for (double v : values) a.push_back(v);
  return a;
}

}  // namespace schema_detail

SceneTable table_entry(const TableSchema<Scene>& table, TableOptions o) {
  SceneTable t;
  t.path = table.path();
  const TableSchema<Scene>* schema = &table;
  // Named copies, not a structured binding: Debian 12's clang 14 (the fuzz build) cannot capture
  // one.
  const auto parts = split_path(t.path);
  const auto parent = parts.first;
  const auto key = parts.second;
  t.read = [schema, o, parent, key](TomlSection& root, Scene& scene) {
    if (schema->path().empty()) {
      schema->read(root, scene, scene);
      return;
    }
    TomlSection owner = schema_detail::section_at(root, parent);
    const bool plain = o.shorthand && owner.has(key) && !owner.is_table(key);
    TomlSection section =
        plain ? TomlSection(std::make_shared<TomlContext>(), nullptr, owner.key_path(key), {})
              : owner.section(key);
    if (o.required && !section.present()) owner.fail(key, "is missing", o.missing);
    if (o.on_present) o.on_present(scene, section.present());
    schema->read(section, scene, scene);
  };
  t.write = [schema, o, parent, key](const Scene& scene, toml::table& root) {
    if (o.written && !o.written(scene)) return;
    if (schema->path().empty()) {
      schema->write(scene, scene, root);
      return;
    }
    toml::table out;
    schema->write(scene, scene, out);
    if (o.omit_if_empty && out.empty()) return;
    schema_detail::table_at(root, parent).insert_or_assign(key, std::move(out));
  };
  t.doc = [schema](const Scene& context) {
    Scene defaults = context;
    TomlSection empty(std::make_shared<TomlContext>(), nullptr, schema->path(), {});
    schema->read(empty, defaults, defaults, /*doc_only=*/true);
    return schema->doc(defaults, defaults);
  };
  return t;
}

}  // namespace softik::app
