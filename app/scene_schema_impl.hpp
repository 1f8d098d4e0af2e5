#pragma once
// Template definitions of app/scene_schema.hpp (include that header, not this one).
// Sections: [helpers] [keys] [modifiers] [read, write, doc] [arrays of tables]
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <tuple>
#include <type_traits>
#include <utility>

namespace softik::app {

// [helpers] -------------------------------------------------------------------------------------

namespace schema_detail {

// The section at a dotted path below root ("ik.secondary":
// root.section("ik").section("secondary")).
TomlSection section_at(TomlSection& root, const std::string& path);
// The table at a dotted path below root, created when missing.
toml::table& table_at(toml::table& root, const std::string& path);
// The README text of a range, e.g. "> 0", "[1, 1e+06]", "finite".
std::string describe_range(const Range& r);
std::string describe_integers(long long min, long long max);
toml::array array_of(std::span<const double> values);

// A direction normalised on load, left as written when it is a unit vector to rounding (4 ulp),
// so that the resolved scene loads back to the same numbers (found by tests/fuzz: renormalising
// (0, 0.70710678118654746, 0.70710678118654746) moved both components by 1 ulp every round).
inline Eigen::Vector3d unit_direction(const Eigen::Vector3d& v) {
  const double n = v.norm();
  return std::abs(n - 1.0) <= 4 * std::numeric_limits<double>::epsilon() ? v
                                                                         : Eigen::Vector3d(v / n);
}

template <class V>
std::string names_text(const std::vector<core::EnumName<V>>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "`" : ", `") + std::string(n.name) + "`";
  return out;
}

template <class V>
const char* name_in(const std::vector<core::EnumName<V>>& names, const V& v) {
  for (const auto& n : names)
    if (n.value == v) return n.name;
  return names.empty() ? "" : names.front().name;
}

template <class T>
using RangeFn = std::function<Range(const T&, const Scene&)>;
template <class T>
using IntRangeFn = std::function<std::array<long long, 2>(const T&, const Scene&)>;

}  // namespace schema_detail

// [keys] ----------------------------------------------------------------------------------------

template <class T>
KeySpec<T>& TableSchema<T>::add(const char* name, const char* type, const char* unit,
                                const char* doc) {
  Entry e;
  e.key.name = name;
  e.key.type = type;
  e.key.unit = unit;
  e.key.doc = doc;
  entries_.push_back(std::move(e));
  return last();
}

template <class T>
template <class Get>
TableSchema<T>& TableSchema<T>::number(const char* name, Get get, const char* unit, Range range,
                                       const char* doc, Conversion c) {
  KeySpec<T>& k = add(name, "number", unit, doc);
  auto range_fn = std::make_shared<schema_detail::RangeFn<T>>(
      [range](const T&, const Scene&) { return range; });
  const std::string key = name;
  k.read = [=](TomlSection& t, T& v, const Scene& scene) {
    double& f = get(v);
    f = from_file(c, t.number(key, to_file(c, f), (*range_fn)(v, scene)));
  };
  k.write = [=](const T& v, const Scene&, toml::table& out) {
    out.insert_or_assign(key, to_file(c, get(v)));
  };
  k.show = [=](const T& v, const Scene&) { return "`" + show_number(to_file(c, get(v))) + "`"; };
  k.range_text = [=](const T& v, const Scene& scene) {
    return schema_detail::describe_range((*range_fn)(v, scene));
  };
  number_ranges_.emplace_back(entries_.size() - 1, range_fn);
  return *this;
}

template <class T>
template <class Get>
TableSchema<T>& TableSchema<T>::number_required(const char* name, Get get, const char* unit,
                                                Range range, const char* doc) {
  KeySpec<T>& k = add(name, "number", unit, doc);
  k.required = true;
  const std::string key = name;
  k.read = [=](TomlSection& t, T& v, const Scene&) { get(v) = t.number_required(key, range); };
  k.write = [=](const T& v, const Scene&, toml::table& out) { out.insert_or_assign(key, get(v)); };
  k.show = [](const T&, const Scene&) { return std::string("required"); };
  k.range_text = [=](const T&, const Scene&) { return schema_detail::describe_range(range); };
  return *this;
}

template <class T>
template <class Get>
TableSchema<T>& TableSchema<T>::optional_number(const char* name, Get get, const char* unit,
                                                Range range, const char* doc) {
  KeySpec<T>& k = add(name, "number", unit, doc);
  const std::string key = name;
  k.read = [=](TomlSection& t, T& v, const Scene&) {
    if (t.has(key)) get(v) = t.number_required(key, range);
  };
  k.write = [=](const T& v, const Scene&, toml::table& out) {
    if (get(v)) out.insert_or_assign(key, *get(v));
  };
  k.show = [=](const T& v, const Scene&) {
    return get(v) ? "`" + show_number(*get(v)) + "`" : std::string("not set");
  };
  k.range_text = [=](const T&, const Scene&) { return schema_detail::describe_range(range); };
  return *this;
}

template <class T>
template <class Get>
TableSchema<T>& TableSchema<T>::integer(const char* name, Get get, long long min, long long max,
                                        const char* doc, const char* unit) {
  KeySpec<T>& k = add(name, "integer", unit, doc);
  auto range_fn =
      std::make_shared<schema_detail::IntRangeFn<T>>([min, max](const T&, const Scene&) {
        return std::array<long long, 2>{min, max};
      });
  const std::string key = name;
  k.read = [=](TomlSection& t, T& v, const Scene& scene) {
    auto& f = get(v);
    const auto r = (*range_fn)(v, scene);
    f = static_cast<std::remove_reference_t<decltype(f)>>(t.integer(key, f, r[0], r[1]));
  };
  k.write = [=](const T& v, const Scene&, toml::table& out) {
    out.insert_or_assign(key, static_cast<long long>(get(v)));
  };
  k.show = [=](const T& v, const Scene&) { return "`" + std::to_string(get(v)) + "`"; };
  k.range_text = [=](const T& v, const Scene& scene) {
    const auto r = (*range_fn)(v, scene);
    return schema_detail::describe_integers(r[0], r[1]);
  };
  integer_ranges_.emplace_back(entries_.size() - 1, range_fn);
  return *this;
}

template <class T>
template <class Get>
TableSchema<T>& TableSchema<T>::boolean(const char* name, Get get, const char* doc) {
  KeySpec<T>& k = add(name, "boolean", "", doc);
  const std::string key = name;
  k.read = [=](TomlSection& t, T& v, const Scene&) { get(v) = t.boolean(key, get(v)); };
  k.write = [=](const T& v, const Scene&, toml::table& out) {
    out.insert_or_assign(key, static_cast<bool>(get(v)));
  };
  k.show = [=](const T& v, const Scene&) { return std::string(get(v) ? "`true`" : "`false`"); };
  k.range_text = [](const T&, const Scene&) { return std::string("`true`, `false`"); };
  return *this;
}

template <class T>
template <class Get>
TableSchema<T>& TableSchema<T>::string(const char* name, Get get, const char* doc) {
  KeySpec<T>& k = add(name, "string", "", doc);
  const std::string key = name;
  k.read = [=](TomlSection& t, T& v, const Scene&) { get(v) = t.string(key, get(v)); };
  k.write = [=](const T& v, const Scene&, toml::table& out) {
    out.insert_or_assign(key, std::string(get(v)));
  };
  k.show = [=](const T& v, const Scene&) { return "`\"" + std::string(get(v)) + "\"`"; };
  k.range_text = [](const T&, const Scene&) { return std::string("any text"); };
  return *this;
}

template <class T>
template <class Get>
TableSchema<T>& TableSchema<T>::string_required(const char* name, Get get, const char* doc) {
  string(name, get, doc);
  KeySpec<T>& k = last();
  k.required = true;
  const std::string key = name;
  k.read = [=](TomlSection& t, T& v, const Scene&) { get(v) = t.string_required(key); };
  k.show = [](const T&, const Scene&) { return std::string("required"); };
  return *this;
}

template <class T>
template <class Get, class V, std::size_t N>
TableSchema<T>& TableSchema<T>::choice(const char* name, Get get,
                                       const core::EnumName<V> (&names_in)[N], const char* doc) {
  return choice(name, get, std::vector<core::EnumName<V>>(names_in, names_in + N), doc);
}

template <class T>
template <class Get, class V>
TableSchema<T>& TableSchema<T>::choice(const char* name, Get get,
                                       std::vector<core::EnumName<V>> names, const char* doc) {
  KeySpec<T>& k = add(name, "string", "", doc);
  const std::string key = name;
  std::vector<std::string> options;
  for (const auto& n : names) options.emplace_back(n.name);
  k.read = [=](TomlSection& t, T& v, const Scene&) {
    auto& f = get(v);
    const std::string chosen = t.choice(key, schema_detail::name_in(names, V(f)), options);
    for (const auto& n : names)
      if (chosen == n.name) f = n.value;
  };
  k.write = [=](const T& v, const Scene&, toml::table& out) {
    out.insert_or_assign(key, std::string(schema_detail::name_in(names, V(get(v)))));
  };
  k.show = [=](const T& v, const Scene&) {
    return "`\"" + std::string(schema_detail::name_in(names, V(get(v)))) + "\"`";
  };
  k.range_text = [=](const T&, const Scene&) { return schema_detail::names_text(names); };
  return *this;
}

template <class T>
template <class GetLo, class GetHi>
TableSchema<T>& TableSchema<T>::interval(const char* name, GetLo lo, GetHi hi, const char* unit,
                                         Range range, const char* doc, Conversion c) {
  KeySpec<T>& k = add(name, "[lo, hi]", unit, doc);
  auto range_fn = std::make_shared<schema_detail::RangeFn<T>>(
      [range](const T&, const Scene&) { return range; });
  const std::string key = name;
  k.read = [=](TomlSection& t, T& v, const Scene& scene) {
    const auto r = t.interval(key, {to_file(c, lo(v)), to_file(c, hi(v))}, (*range_fn)(v, scene));
    lo(v) = from_file(c, r[0]);
    hi(v) = from_file(c, r[1]);
  };
  k.write = [=](const T& v, const Scene&, toml::table& out) {
    const double pair[2] = {to_file(c, lo(v)), to_file(c, hi(v))};
    out.insert_or_assign(key, schema_detail::array_of(pair));
  };
  k.show = [=](const T& v, const Scene&) {
    const double pair[2] = {to_file(c, lo(v)), to_file(c, hi(v))};
    return "`" + show_numbers(pair) + "`";
  };
  k.range_text = [=](const T& v, const Scene& scene) {
    return "lo <= hi, each " + schema_detail::describe_range((*range_fn)(v, scene));
  };
  number_ranges_.emplace_back(entries_.size() - 1, range_fn);
  return *this;
}

template <class T>
template <class... Gets>
TableSchema<T>& TableSchema<T>::numbers(const char* name, const char* type, const char* unit,
                                        Range range, const char* doc, Gets... gets) {
  KeySpec<T>& k = add(name, type, unit, doc);
  constexpr int n = sizeof...(Gets);
  const std::string key = name;
  k.read = [=](TomlSection& t, T& v, const Scene&) {
    Eigen::VectorXd def(n);
    int i = 0;
    ((def[i++] = gets(v)), ...);
    const Eigen::VectorXd r = t.vector(key, def, n, -1, range);
    i = 0;
    ((gets(v) = r[i++]), ...);
  };
  k.write = [=](const T& v, const Scene&, toml::table& out) {
    const double values[] = {gets(v)...};
    out.insert_or_assign(key, schema_detail::array_of(values));
  };
  k.show = [=](const T& v, const Scene&) {
    const double values[] = {gets(v)...};
    return "`" + show_numbers(values) + "`";
  };
  k.range_text = [=](const T&, const Scene&) { return schema_detail::describe_range(range); };
  return *this;
}

template <class T>
template <class Get>
TableSchema<T>& TableSchema<T>::vector3(const char* name, Get get, const char* type,
                                        const char* unit, const char* doc, bool planar_xy,
                                        bool write_xy) {
  KeySpec<T>& k = add(name, type, unit, doc);
  const std::string key = name;
  k.read = [=](TomlSection& t, T& v, const Scene& scene) {
    auto& f = get(v);
    const Eigen::VectorXd def = Eigen::Vector3d(f[0], f[1], f[2]);
    const Eigen::VectorXd r = t.vector(key, def, 3, planar_xy && scene.robot.planar() ? 2 : 3);
    for (int i = 0; i < 3; ++i) f[i] = r[i];
  };
  k.write = [=](const T& v, const Scene& scene, toml::table& out) {
    const auto& f = get(v);
    const double values[3] = {f[0], f[1], f[2]};
    const int count = write_xy && scene.robot.planar() ? 2 : 3;
    out.insert_or_assign(key, schema_detail::array_of(std::span<const double>(values, count)));
  };
  k.show = [=](const T& v, const Scene& scene) {
    const auto& f = get(v);
    const double values[3] = {f[0], f[1], f[2]};
    const int count = write_xy && scene.robot.planar() ? 2 : 3;
    return "`" + show_numbers(std::span<const double>(values, count)) + "`";
  };
  k.range_text = [=](const T&, const Scene&) {
    return std::string(planar_xy ? "finite; planar robots may write [x, y]" : "finite");
  };
  return *this;
}

template <class T>
template <class Get>
TableSchema<T>& TableSchema<T>::optional_vector3(const char* name, Get get, const char* unit,
                                                 const char* doc) {
  KeySpec<T>& k = add(name, "[x, y, z]", unit, doc);
  const std::string key = name;
  k.read = [=](TomlSection& t, T& v, const Scene&) {
    if (!t.has(key)) return;
    const Eigen::VectorXd r = t.vector(key, Eigen::Vector3d::Zero(), 3, 2);
    get(v) = Eigen::Vector3d(r[0], r[1], r[2]);
  };
  k.write = [=](const T& v, const Scene&, toml::table& out) {
    if (const auto& f = get(v)) {
      const double values[3] = {f->x(), f->y(), f->z()};
      out.insert_or_assign(key, schema_detail::array_of(values));
    }
  };
  k.show = [=](const T& v, const Scene&) {
    const auto& f = get(v);
    if (!f) return std::string("not set");
    const double values[3] = {f->x(), f->y(), f->z()};
    return "`" + show_numbers(values) + "`";
  };
  k.range_text = [](const T&, const Scene&) { return std::string("finite; [x, y] means z = 0"); };
  return *this;
}

template <class T>
template <class Get>
TableSchema<T>& TableSchema<T>::vector_of(const char* name, Get get, const char* type,
                                          const char* unit,
                                          std::function<std::size_t(const T&, const Scene&)> length,
                                          Range range, const char* doc) {
  KeySpec<T>& k = add(name, type, unit, doc);
  const std::string key = name;
  k.read = [=](TomlSection& t, T& v, const Scene& scene) {
    if (!t.has(key)) return;
    const std::size_t n = length(v, scene);
    const std::vector<double> r = t.numbers(key, {}, n, n, range);
    auto& f = get(v);
    f.resize(static_cast<decltype(f.size())>(r.size()));
    for (std::size_t i = 0; i < r.size(); ++i) f[static_cast<decltype(f.size())>(i)] = r[i];
  };
  k.write = [=](const T& v, const Scene&, toml::table& out) {
    const auto& f = get(v);
    if (f.size() == 0) return;
    std::vector<double> values(f.data(), f.data() + f.size());
    out.insert_or_assign(key, schema_detail::array_of(values));
  };
  k.show = [=](const T& v, const Scene&) {
    const auto& f = get(v);
    if (f.size() == 0) return std::string("not set");
    std::vector<double> values(f.data(), f.data() + f.size());
    return "`" + show_numbers(values) + "`";
  };
  k.range_text = [=](const T& v, const Scene& scene) {
    return std::to_string(length(v, scene)) + " numbers, each " +
           schema_detail::describe_range(range);
  };
  return *this;
}

template <class T>
template <class Get>
TableSchema<T>& TableSchema<T>::direction(const char* name, Get get, const char* doc) {
  vector3(name, get, "[x, y, z]", "", doc);
  KeySpec<T>& k = last();
  const std::string key = name;
  k.read = [=](TomlSection& t, T& v, const Scene&) {
    auto& f = get(v);
    const Eigen::VectorXd r = t.vector(key, Eigen::Vector3d(f), 3);
    if (!(r.norm() > 1e-12))
      t.fail(key, "is the zero vector", "a non-zero [x, y, z] (normalised on load)");
    f = schema_detail::unit_direction(Eigen::Vector3d(r[0], r[1], r[2]));
  };
  k.range_text = [](const T&, const Scene&) { return std::string("non-zero, normalised on load"); };
  return *this;
}

template <class T>
template <class Get>
TableSchema<T>& TableSchema<T>::integer_rows(const char* name, Get get, const char* type,
                                             std::size_t max_rows, Range range, const char* doc,
                                             const char* unit) {
  KeySpec<T>& k = add(name, type, unit, doc);
  const std::string key = name;
  k.read = [=](TomlSection& t, T& v, const Scene&) {
    auto& rows = get(v);
    using Row = typename std::remove_reference_t<decltype(rows)>::value_type;
    const auto read = t.number_rows(key, std::tuple_size_v<Row>, max_rows, range);
    if (!t.has(key)) return;
    rows.clear();
    for (const std::vector<double>& r : read) {
      Row row{};
      for (std::size_t i = 0; i < row.size(); ++i)
        row[i] = static_cast<typename Row::value_type>(r[i]);
      rows.push_back(row);
    }
  };
  k.write = [=](const T& v, const Scene&, toml::table& out) {
    toml::array rows;
    for (const auto& r : get(v)) {
      toml::array row;
      for (const auto x : r) row.push_back(x);
      rows.push_back(std::move(row));
    }
    out.insert_or_assign(key, std::move(rows));
  };
  k.show = [=](const T& v, const Scene&) {
    std::string out;
    for (const auto& r : get(v)) {
      std::vector<double> row(r.begin(), r.end());
      out += (out.empty() ? "" : ", ") + show_numbers(row);
    }
    return "`[" + out + "]`";
  };
  k.range_text = [=](const T&, const Scene&) {
    return "at most " + std::to_string(max_rows) + " rows, each " +
           schema_detail::describe_range(range);
  };
  return *this;
}

// [modifiers] -----------------------------------------------------------------------------------

template <class T>
TableSchema<T>& TableSchema<T>::when(std::function<bool(const T&, const Scene&)> applies) {
  last().applies = std::move(applies);
  return *this;
}

template <class T>
TableSchema<T>& TableSchema<T>::write_when(std::function<bool(const T&, const Scene&)> written) {
  last().written = std::move(written);
  return *this;
}

template <class T>
TableSchema<T>& TableSchema<T>::then(std::function<void(TomlSection&, T&, const Scene&)> fn) {
  last().then.push_back(std::move(fn));
  return *this;
}

template <class T>
TableSchema<T>& TableSchema<T>::range_by(std::function<Range(const T&, const Scene&)> range) {
  for (auto& [index, fn] : number_ranges_)
    if (index == entries_.size() - 1) *fn = std::move(range);
  return *this;
}

template <class T>
TableSchema<T>& TableSchema<T>::integer_range_by(
    std::function<std::array<long long, 2>(const T&, const Scene&)> range) {
  for (auto& [index, fn] : integer_ranges_)
    if (index == entries_.size() - 1) *fn = std::move(range);
  return *this;
}

template <class T>
TableSchema<T>& TableSchema<T>::default_doc(const char* text) {
  last().default_doc = text;
  return *this;
}

template <class T>
TableSchema<T>& TableSchema<T>::selects_case() {
  last().selects_case = true;
  return *this;
}

template <class T>
TableSchema<T>& TableSchema<T>::range_doc(const char* text) {
  last().range_doc = text;
  return *this;
}

template <class T>
TableSchema<T>& TableSchema<T>::or_table(const char* type) {
  KeySpec<T>& k = last();
  k.type = type;
  const std::string key = k.name;
  k.read = [key, read = std::move(k.read)](TomlSection& t, T& v, const Scene& scene) {
    if (!t.is_table(key)) read(t, v, scene);
  };
  return *this;
}

template <class T>
TableSchema<T>& TableSchema<T>::step(std::function<void(TomlSection&, T&, const Scene&)> fn) {
  Entry e;
  e.step = std::move(fn);
  entries_.push_back(std::move(e));
  return *this;
}

// [read, write, doc] ----------------------------------------------------------------------------

template <class T>
void TableSchema<T>::read(TomlSection& section, T& value, const Scene& scene, bool doc_only) const {
  for (const Entry& e : entries_) {
    if (e.step) {
      e.step(section, value, scene);
      continue;
    }
    const KeySpec<T>& k = e.key;
    if (k.applies && !k.applies(value, scene)) continue;
    // Required keys are required of a table that is there (an absent optional table has none).
    if ((doc_only || !section.present()) && k.required) continue;
    k.read(section, value, scene);
    if (doc_only) continue;
    for (const auto& fn : k.then) fn(section, value, scene);
  }
}

template <class T>
void TableSchema<T>::write(const T& value, const Scene& scene, toml::table& out) const {
  for (const Entry& e : entries_) {
    if (e.step || !e.key.write) continue;
    const KeySpec<T>& k = e.key;
    if (k.applies && !k.applies(value, scene)) continue;
    if (k.written && !k.written(value, scene)) continue;
    k.write(value, scene, out);
  }
}

template <class T>
std::vector<DocRow> TableSchema<T>::doc(const T& defaults, const Scene& scene) const {
  std::vector<DocRow> rows;
  for (const Entry& e : entries_) {
    if (e.step) continue;
    const KeySpec<T>& k = e.key;
    if (k.applies && !k.applies(defaults, scene)) continue;
    DocRow r;
    r.key = k.name;
    r.type = k.type;
    r.unit = k.unit;
    r.default_text = !k.default_doc.empty() ? k.default_doc : k.show(defaults, scene);
    r.range = !k.range_doc.empty() ? k.range_doc : k.range_text(defaults, scene);
    r.doc = k.doc;
    r.selects_case = k.selects_case;
    rows.push_back(std::move(r));
  }
  return rows;
}

// [arrays of tables] ----------------------------------------------------------------------------

template <class E, class Get>
SceneTable array_entry(const TableSchema<E>& element, Get get, int min_count, int max_count) {
  SceneTable t;
  t.path = element.path();
  const auto dot = t.path.rfind('.');
  const std::string parent = dot == std::string::npos ? std::string() : t.path.substr(0, dot);
  const std::string key = dot == std::string::npos ? t.path : t.path.substr(dot + 1);
  const TableSchema<E>* schema = &element;
  t.read = [=](TomlSection& root, Scene& scene) {
    TomlSection owner = schema_detail::section_at(root, parent);
    std::vector<TomlSection> sections = owner.sections(key);
    const std::string tables = "[[" + schema->path() + "]] table";
    if (static_cast<int>(sections.size()) < min_count)
      owner.fail(key, "is missing",
                 (min_count == 1 ? std::string("at least one ")
                                 : "at least " + std::to_string(min_count) + " ") +
                     tables + (min_count == 1 ? "" : "s"));
    if (static_cast<int>(sections.size()) > max_count)
      owner.fail(key, "has " + std::to_string(sections.size()) + " tables",
                 "at most " + std::to_string(max_count) + " " + tables + "s");
    auto& items = get(scene);
    items.clear();
    for (TomlSection& s : sections) {
      E item;
      schema->read(s, item, scene);
      items.push_back(std::move(item));
    }
  };
  t.write = [=](const Scene& scene, toml::table& root) {
    toml::array items;
    for (const E& item : get(scene)) {
      toml::table out;
      schema->write(item, scene, out);
      items.push_back(std::move(out));
    }
    schema_detail::table_at(root, parent).insert_or_assign(key, std::move(items));
  };
  t.doc = [=](const Scene& context) {
    E defaults;
    TomlSection empty(std::make_shared<TomlContext>(), nullptr, schema->path(), {});
    schema->read(empty, defaults, context, /*doc_only=*/true);
    return schema->doc(defaults, context);
  };
  return t;
}

}  // namespace softik::app
