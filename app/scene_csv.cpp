// Numeric CSV files of scenes (app/scene_csv.hpp).
#include "app/scene_csv.hpp"

#include "app/scene_budget.hpp"
#include "render/media/input_file.hpp"

#include <cmath>
#include <sstream>

namespace softik::app {
namespace fs = std::filesystem;

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t"), e = cell.find_last_not_of(" \t");
    cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

std::size_t NumericCsv::column(TomlSection& t, std::string_view key,
                               const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  std::string have;
  for (std::size_t i = 0; i < header.size(); ++i) have += (i ? "," : "") + header[i];
  t.fail(key, "\"" + path.string() + "\" has no column \"" + name + "\" (its header: " + have + ")",
         "a column named \"" + name + "\"");
}

NumericCsv read_numeric_csv(TomlSection& t, std::string_view key, const std::string& scene_source) {
  NumericCsv csv;
  const std::string name = t.string_required(key);
  const fs::path file = resolve_scene_path(scene_source, name);
  csv.path = file;
  std::error_code ec;
  if (!fs::exists(file, ec))
    t.fail(key, "\"" + file.string() + "\" does not exist",
           "a CSV file relative to the scene file");
  // Regular files of bounded size only (docs/limits.md), as the waypoint reader.
  Result<std::string> text = media::read_input_file(
      file, media::kMaxWaypointFileBytes, {"CSV file", "a CSV file relative to the scene file"});
  if (!text.ok()) t.fail(key, text.error().message, "");
  std::istringstream in{std::string(media::strip_utf8_bom(text.value()))};
  const auto csv_error = [&](int line, const std::string& what) {
    throw SceneError(file.string() + ":" + std::to_string(line) + ": " + t.key_path(key) + ": " +
                     what);
  };
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::vector<std::string> cells = split_csv_line(line);
    if (csv.header.empty()) {
      for (const std::string& c : cells)
        if (c.empty()) csv_error(number, "header has an empty column name");
      csv.header = std::move(cells);
      continue;
    }
    if (cells.size() != csv.header.size())
      csv_error(number, "row has " + std::to_string(cells.size()) + " values (expected " +
                            std::to_string(csv.header.size()) + ", one per header column)");
    std::vector<double> row(cells.size());
    for (std::size_t c = 0; c < cells.size(); ++c) {
      std::size_t used = 0;
      bool ok = !cells[c].empty();
      if (ok) {
        try {
          row[c] = std::stod(cells[c], &used);
        } catch (const std::exception&) {
          ok = false;
        }
      }
      if (!ok || used != cells[c].size() || !std::isfinite(row[c]))
        csv_error(number, "value \"" + cells[c] + "\" in column " + csv.header[c] +
                              " is not a finite number");
    }
    csv.rows.push_back(std::move(row));
  }
  if (csv.header.empty()) csv_error(std::max(number, 1), "is empty (expected a header and rows)");
  if (csv.rows.empty()) csv_error(number, "has no rows");
  return csv;
}

}  // namespace softik::app
