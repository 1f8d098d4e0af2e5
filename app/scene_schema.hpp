#pragma once
// The scene schema: every key of every scene table declared once, with its field, type, unit,
// range, doc string and enum names. The declaration drives
//   - the strict reader (TomlSection checks type, finiteness and range; a key not declared, or
//     declared but not applicable, e.g. `pitch_mm` of a circle, is "unknown");
//   - the resolved-scene writer (`softik check`, the report's scene listing);
//   - the tables of scenes/README.md (scene_readme.hpp, checked by a test).
// A key's default is its field's value when the key is read: the struct's in-class default, or
// what a step() of the table set just before (defaults that depend on other keys or on the
// robot, e.g. a circle's radius or a planar robot's gravity). Declared in app/scene_<table>.cpp.
//
// Sections: [conversions] [keys] [tables] [scene tables]
#include <array>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "app/scene.hpp"
#include "app/toml_reader.hpp"
#include "core/enum_names.hpp"

namespace softik::app {

// [conversions] ---------------------------------------------------------------------------------

// How a number in the file maps to its field: as is, degrees -> radians, or kilo (kPa -> Pa).
enum class Conversion { None, Degrees, Kilo };

double from_file(Conversion c, double file_value);
double to_file(Conversion c, double field_value);

// A value as the README shows it: numbers in their shortest round-trip form, strings quoted,
// arrays as [a, b, c].
std::string show_number(double v);
std::string show_numbers(std::span<const double> v);

// [keys] ----------------------------------------------------------------------------------------

// One README row of a key, for a scene like the context it was made for.
struct DocRow {
  std::string key, type, unit, default_text, range, doc;
  bool selects_case = false;  // KeySpec::selects_case
};

// One key of a table whose fields live in T (the Scene for top-level tables, a SegmentSpec for
// [[robot.segments]]). Readers and writers also see the scene read so far (the robot, for
// dimension-dependent keys).
template <class T>
struct KeySpec {
  std::string name;
  std::string type;         // README "type": number, integer, boolean, string, [lo, hi], [x, y, z]
  std::string unit;         // README "unit": mm, deg, s, Hz, ...
  std::string doc;          // README "meaning"
  std::string default_doc;  // README "default" when the generated one would mislead ("" = generate)
  std::string range_doc;    // README "range / values" when generated text is not enough
  bool required = false;
  // The key tells the README's cases apart (robot.dimension, trajectory.kind): its default is the
  // struct's, not the case's.
  bool selects_case = false;
  // Whether the key exists for this value (null: always). Not applicable = unknown when present.
  std::function<bool(const T&, const Scene&)> applies;
  // Reads the key into the field (absent: the field keeps its value, the default).
  std::function<void(TomlSection&, T&, const Scene&)> read;
  // Checks or derived fields after the read (may fail at the key's place).
  std::vector<std::function<void(TomlSection&, T&, const Scene&)>> then;
  // Adds the resolved value to the table (null when the key is never written).
  std::function<void(const T&, const Scene&, toml::table&)> write;
  // Whether write() runs (null: whenever the key applies).
  std::function<bool(const T&, const Scene&)> written;
  // The value in file units for the README's default column.
  std::function<std::string(const T&, const Scene&)> show;
  // The README's range text for this value of T and scene.
  std::function<std::string(const T&, const Scene&)> range_text;
};

// [tables] --------------------------------------------------------------------------------------

// A table's keys and steps in reading order. Built once with the chained declarations below,
// e.g. (the accessor is a generic lambda returning the field, so it serves reads and writes):
//   TableSchema<Scene> t("ik");
//   t.number("tolerance_mm", [](auto& s) -> auto& { return s.ik.tolerance_mm; }, "mm",
//            Range::positive(), "a point converges when the tip error is at most this");
template <class T>
class TableSchema {
 public:
  struct Entry {
    std::function<void(TomlSection&, T&, const Scene&)> step;  // set: a step, not a key
    KeySpec<T> key;
  };

  explicit TableSchema(std::string path) : path_(std::move(path)) {}
  const std::string& path() const { return path_; }
  const std::vector<Entry>& entries() const { return entries_; }

  // Numbers (doubles). `range` is in file units.
  template <class Get>
  TableSchema& number(const char* name, Get get, const char* unit, Range range, const char* doc,
                      Conversion c = Conversion::None);
  template <class Get>
  TableSchema& number_required(const char* name, Get get, const char* unit, Range range,
                               const char* doc);
  // An optional number: absent stays nullopt (and is not written); README default "not set".
  template <class Get>
  TableSchema& optional_number(const char* name, Get get, const char* unit, Range range,
                               const char* doc);
  // Integers in [min, max] (the field may be int or long long).
  template <class Get>
  TableSchema& integer(const char* name, Get get, long long min, long long max, const char* doc,
                       const char* unit = "");
  template <class Get>
  TableSchema& boolean(const char* name, Get get, const char* doc);
  template <class Get>
  TableSchema& string(const char* name, Get get, const char* doc);
  template <class Get>
  TableSchema& string_required(const char* name, Get get, const char* doc);
  // One of `names` (an enum table of core/enum_names.hpp, or any value type with names).
  template <class Get, class V, std::size_t N>
  TableSchema& choice(const char* name, Get get, const core::EnumName<V> (&names)[N],
                      const char* doc);
  // The same with names known at run time (their `name` strings must outlive the schema).
  template <class Get, class V>
  TableSchema& choice(const char* name, Get get, std::vector<core::EnumName<V>> names,
                      const char* doc);
  // [lo, hi] with lo <= hi into two fields.
  template <class GetLo, class GetHi>
  TableSchema& interval(const char* name, GetLo lo, GetHi hi, const char* unit, Range range,
                        const char* doc, Conversion c = Conversion::None);
  // A fixed-length array of numbers into separate fields (e.g. damping = [elongation, bending]).
  template <class... Gets>
  TableSchema& numbers(const char* name, const char* type, const char* unit, Range range,
                       const char* doc, Gets... gets);
  // An array of 3 numbers into an Eigen::Vector3d or std::array<double, 3>. With planar_xy,
  // planar robots may write [x, y] (z = 0); with write_xy also the resolved scene writes [x, y].
  template <class Get>
  TableSchema& vector3(const char* name, Get get, const char* type, const char* unit,
                       const char* doc, bool planar_xy = false, bool write_xy = false);
  // An optional [x, y, z] into a std::optional<Eigen::Vector3d>: absent stays nullopt (and is
  // not written); [x, y] is read with z = 0. README default "not set".
  template <class Get>
  TableSchema& optional_vector3(const char* name, Get get, const char* unit, const char* doc);
  // Exactly length(value, scene) numbers into a std::vector<double> or Eigen::VectorXd; absent
  // keeps the field (e.g. empty: "not set"), an empty field is not written.
  template <class Get>
  TableSchema& vector_of(const char* name, Get get, const char* type, const char* unit,
                         std::function<std::size_t(const T&, const Scene&)> length, Range range,
                         const char* doc);
  // A non-zero [x, y, z], normalised on load.
  template <class Get>
  TableSchema& direction(const char* name, Get get, const char* doc);
  // Up to max_rows rows of integers into a std::vector<std::array<int, N>> (e.g. rectangles
  // [[x, y, w, h], ...]); absent keeps the field, the resolved scene writes every row.
  template <class Get>
  TableSchema& integer_rows(const char* name, Get get, const char* type, std::size_t max_rows,
                            Range range, const char* doc, const char* unit = "");

  // Modifiers of the key declared last.
  TableSchema& when(std::function<bool(const T&, const Scene&)> applies);
  TableSchema& write_when(std::function<bool(const T&, const Scene&)> written);
  TableSchema& then(std::function<void(TomlSection&, T&, const Scene&)> fn);
  TableSchema& range_by(std::function<Range(const T&, const Scene&)> range);  // numbers, intervals
  TableSchema& integer_range_by(
      std::function<std::array<long long, 2>(const T&, const Scene&)> range);
  TableSchema& default_doc(const char* text);
  TableSchema& selects_case();
  TableSchema& range_doc(const char* text);
  // The key may instead be a table of the same name, read by its own TableSchema (e.g. `[render]
  // camera = "iso"` or a [render.camera] table): when it is a table, this key is not read here.
  TableSchema& or_table(const char* type);

  // A step between keys: sets defaults that depend on keys read before (or on the robot).
  TableSchema& step(std::function<void(TomlSection&, T&, const Scene&)> fn);

  // Reads every applicable key of `section` into `value` (steps in between). With doc_only,
  // required keys and checks are skipped: the defaults of an empty table, for the README.
  void read(TomlSection& section, T& value, const Scene& scene, bool doc_only = false) const;
  // The resolved values of every applicable key.
  void write(const T& value, const Scene& scene, toml::table& out) const;
  // The README rows of the keys that apply to `defaults` (an empty table read with doc_only).
  std::vector<DocRow> doc(const T& defaults, const Scene& scene) const;

 private:
  KeySpec<T>& add(const char* name, const char* type, const char* unit, const char* doc);
  KeySpec<T>& last() { return entries_.back().key; }

  std::string path_;
  std::vector<Entry> entries_;
  // The ranges of number and integer keys (by entry index), shared with their readers so that
  // range_by() can replace them after the declaration.
  std::vector<std::pair<std::size_t, std::shared_ptr<std::function<Range(const T&, const Scene&)>>>>
      number_ranges_;
  std::vector<
      std::pair<std::size_t,
                std::shared_ptr<std::function<std::array<long long, 2>(const T&, const Scene&)>>>>
      integer_ranges_;
};

// [scene tables] --------------------------------------------------------------------------------

// One entry of the scene format: a table at `path` ("" = the top level, "ik.secondary" a
// sub-table) or an array of tables ("robot.segments"), read into and written from a Scene.
struct SceneTable {
  std::string path;
  std::function<void(TomlSection& root, Scene& scene)> read;
  std::function<void(const Scene& scene, toml::table& root)> write;
  // The README rows for a scene like `context` (its robot and discriminating keys set).
  std::function<std::vector<DocRow>(const Scene& context)> doc;
};

struct TableOptions {
  bool required = false;  // the table must be present
  // (Members initialised with {} so that GCC 12's -Wmissing-field-initializers stays quiet about
  // designated initialisers that leave them out.)
  std::string missing{};  // then: what the message expects, e.g. "a [robot] table with ..."
  std::function<bool(const Scene&)> written{};             // null: always written
  bool omit_if_empty = false;                              // not written when no key is
  std::function<void(Scene&, bool present)> on_present{};  // told whether the table was there
  // The parent's key may instead hold a plain value (the shorthand its own key reads, see
  // TableSchema::or_table): then the table reads as absent.
  bool shorthand = false;
};

// A table of Scene fields.
SceneTable table_entry(const TableSchema<Scene>& table, TableOptions options = {});

// An array of tables ([[path]]) into a std::vector<E> of the scene, min_count..max_count
// elements. `what` names one element in messages ("[[robot.segments]] table").
template <class E, class Get>
SceneTable array_entry(const TableSchema<E>& element, Get get, int min_count, int max_count);

// Every scene table in reading order (later tables may depend on earlier ones: the robot first).
// Adding a table: declare its TableSchema in the file of its stage and list it here.
//                                                                     app/scene_loader.cpp
const std::vector<SceneTable>& scene_tables();

// The tables, each declared in the file of the stage that uses it.
const TableSchema<Scene>& top_level_table();            // app/scene_robot.cpp
const TableSchema<Scene>& robot_table();                // app/scene_robot.cpp
const TableSchema<core::SegmentSpec>& segment_table();  // app/scene_robot.cpp
const TableSchema<SceneObstacle>& obstacle_table();     // app/scene_obstacles.cpp
SceneTable obstacles_entry();          // [[obstacles]]; its README rows list every kind's keys
const TableSchema<Scene>& ik_table();  // app/scene_ik.cpp
const TableSchema<Scene>& ik_secondary_table();   // app/scene_ik.cpp
const TableSchema<Scene>& trajectory_table();     // app/scene_trajectory.cpp
const TableSchema<Scene>& dynamics_table();       // app/scene_dynamics.cpp
const TableSchema<Scene>& controller_table();     // app/scene_dynamics.cpp
const TableSchema<Scene>& actuator_table();       // app/scene_dynamics.cpp
const TableSchema<Scene>& compare_table();        // app/scene_dynamics.cpp
const TableSchema<Scene>& render_table();         // app/scene_render.cpp
const TableSchema<Scene>& render_camera_table();  // app/scene_render.cpp
bool render_camera_written(const Scene& scene);   // [render.camera] changes the preset's view
const TableSchema<Scene>& checks_table();         // app/scene_checks.cpp
const TableSchema<Scene>& published_table();      // app/scene_checks.cpp
const TableSchema<Scene>& workspace_table();      // app/scene_workspace.cpp

}  // namespace softik::app

#include "app/scene_schema_impl.hpp"
