#pragma once
// The nightly history: an append-only JSON Lines file (OUT/history.jsonl), one line per run per
// night: {"night": ..., "scene": ..., "status": "pass"|"fail"|"error", "revision": ...,
// "metrics": {"ik_mean_error_mm": ..., ...}}. Lines are appended with one write() each night,
// so a killed nightly leaves at most one partial last line, which reading skips.
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.hpp"

namespace softik::report {

struct HistoryEntry {
  std::string night;     // night id (ISO 8601 UTC start time of the nightly, or --night LABEL)
  std::string scene;     // scene name
  std::string status;    // "pass" | "fail" | "error"
  std::string revision;  // softik git revision
  std::map<std::string, double> metrics;  // key metrics (nightly.hpp key_metric_names())
};

// One JSON line (no newline).
std::string history_line(const HistoryEntry& entry);

// Parses history text; lines that are not valid entries (e.g. a partial last line) are skipped
// and counted in *skipped when given.
std::vector<HistoryEntry> parse_history(std::string_view text, int* skipped = nullptr);

// Reads a history file; a missing file is an empty history.
std::vector<HistoryEntry> read_history(const std::filesystem::path& file, int* skipped = nullptr);

// Appends entries to the file (created when missing) with a single write(2) of all lines.
Status append_history(const std::filesystem::path& file, const std::vector<HistoryEntry>& entries);

}  // namespace softik::report
