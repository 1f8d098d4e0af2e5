#pragma once
// Numeric CSV files a scene points at ([controller] file, [compare] file): a header of column
// names, then rows of finite numbers. Paths are relative to the scene file (the working folder
// for the built-in scene). Errors throw SceneError naming the CSV file and line, or the scene key.
#include <filesystem>
#include <string>
#include <vector>

#include "app/toml_reader.hpp"

namespace softik::app {

struct NumericCsv {
  std::filesystem::path path;
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;  // each of header.size() values
  // Index of a column by name; fails at the scene's `key` naming what the header has.
  std::size_t column(TomlSection& t, std::string_view key, const std::string& name) const;
};

// The comma-separated cells of one line, trimmed of blanks (a trailing comma adds an empty cell).
std::vector<std::string> split_csv_line(const std::string& line);

// Reads the file named by string key `key` of t (required).
NumericCsv read_numeric_csv(TomlSection& t, std::string_view key, const std::string& scene_source);

}  // namespace softik::app
