#pragma once
// Strict reading of TOML scene tables: every read names its key, checks type, finiteness and
// range, and remembers the key as known; check_unknown_keys() then rejects everything not read.
// Failures throw SceneError whose message is `file:line:col: key.path: what (expected)`;
// load_scene() turns it into an InvalidInput Error (exit code 2).
#include <Eigen/Core>
#include <array>
#include <limits>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

namespace softik::app {

class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Closed interval [min, max] unless an end is open. Infinite ends mean "unbounded".
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range non_negative() {
    return {0.0, std::numeric_limits<double>::infinity(), false, false};
  }
  bool contains(double v) const;
  std::string describe() const;  // e.g. "a number in [1, 1000]", "a number > 0"
};

struct TomlContext {
  std::string file;             // shown in messages
  std::set<std::string> known;  // full key paths that were read (tables and values)
};

// A view of one table (possibly absent) at a key path such as "robot.segments[1]".
class TomlSection {
 public:
  TomlSection(std::shared_ptr<TomlContext> ctx, const toml::table* table, std::string path,
              toml::source_region where);

  bool present() const { return table_ != nullptr; }
  bool has(std::string_view key) const;
  bool is_table(std::string_view key) const;  // present and a table
  const std::string& path() const { return path_; }
  const std::string& file() const { return ctx_->file; }
  std::string key_path(std::string_view key) const;

  // Scalars. `def` is returned when the key is absent. Integers are accepted for numbers.
  double number(std::string_view key, double def, Range range = {});
  double number_required(std::string_view key, Range range = {});
  long long integer(std::string_view key, long long def, long long min, long long max);
  bool boolean(std::string_view key, bool def);
  std::string string(std::string_view key, const std::string& def);
  std::string string_required(std::string_view key);
  // One of `options`; message lists them.
  std::string choice(std::string_view key, const std::string& def,
                     const std::vector<std::string>& options);

  // [lo, hi] with lo <= hi, both in `range`.
  std::array<double, 2> interval(std::string_view key, std::array<double, 2> def, Range range = {});
  // A fixed-length numeric array (e.g. a point [x, y, z]); a shorter array of length `min_len`
  // is accepted and padded with zeros (planar points [x, y]).
  Eigen::VectorXd vector(std::string_view key, const Eigen::VectorXd& def, int length,
                         int min_len = -1, Range range = {});
  std::vector<double> numbers(std::string_view key, const std::vector<double>& def,
                              std::size_t min_count, std::size_t max_count, Range range = {});
  // An array of up to max_rows arrays of exactly row_length numbers each ([[x, y, w, h], ...]).
  std::vector<std::vector<double>> number_rows(std::string_view key, std::size_t row_length,
                                               std::size_t max_rows, Range range = {});

  // Sub-tables. An absent table gives a section with present() == false (reads return defaults).
  TomlSection section(std::string_view key);
  // Array of tables ([[robot.segments]]); absent -> empty.
  std::vector<TomlSection> sections(std::string_view key);

  // Throws SceneError at the key's place (or the table's when the key is absent).
  [[noreturn]] void fail(std::string_view key, const std::string& what,
                         const std::string& expected) const;
  [[noreturn]] void fail_at(const toml::source_region& where, const std::string& key_path,
                            const std::string& what, const std::string& expected) const;
  // The source place of a key (or of the table).
  toml::source_region where(std::string_view key) const;

 private:
  const toml::node* get(std::string_view key) const;
  void mark(std::string_view key);

  std::shared_ptr<TomlContext> ctx_;
  const toml::table* table_;
  std::string path_;
  toml::source_region where_;
};

// Parses text as TOML; syntax errors become SceneError naming file:line:col.
toml::table parse_toml(std::string_view text, const std::string& file);

// `root` as TOML text (toml++'s formatter) with every float written as the shortest text that
// reads back to the same double: 64.4, not 64.400000000000006.
std::string format_toml(const toml::table& root);

// Root section of a parsed document.
TomlSection root_section(std::shared_ptr<TomlContext> ctx, const toml::table& root);

// Rejects the first key (in document order) that no reader asked for: "unknown key".
void check_unknown_keys(const TomlContext& ctx, const toml::table& root);

}  // namespace softik::app
