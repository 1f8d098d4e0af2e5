#pragma once
// Golden-frame folders: a folder of reference PNGs plus provenance.json, which records where the
// frames were made (renderer, Mesa, CPU, MSAA, size, softik version) so that a failing comparison
// can tell a machine change from a regression.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/status.hpp"

namespace softik::report {

inline constexpr const char* kProvenanceFile = "provenance.json";

struct Provenance {
  std::string renderer;        // GL_RENDERER (and GL_VERSION) string, "" when unknown
  std::string mesa_version;    // e.g. "22.3.6", parsed from the renderer string, "" when unknown
  std::string cpu_model;       // "model name" of /proc/cpuinfo, "" when unknown
  int msaa = 0;                // samples per pixel (0 = unknown)
  int width = 0, height = 0;   // frame size in pixels (0 = unknown)
  std::string softik_version;  // "0.1.0 (abcdef012345)"
};

// The first "model name" (x86) / "Model" / "Hardware" / "uarch" value of /proc/cpuinfo text, or "".
std::string cpu_model_from_cpuinfo(std::string_view cpuinfo);

// The Mesa version in a GL_VERSION / GL_RENDERER string ("4.5 (Core Profile) Mesa 22.3.6" ->
// "22.3.6"), or "" when it names none.
std::string mesa_version_from(std::string_view gl_string);

// What this machine and binary say: CPU model (read from /proc/cpuinfo) and softik version; the
// renderer fields are filled from `renderer` (may be ""), with the size and MSAA given.
Provenance machine_provenance(std::string renderer = "", int msaa = 0, int width = 0,
                              int height = 0);

// provenance.json text (pretty, one key per line) and back. InvalidInput names the file and key.
std::string provenance_json(const Provenance& p);
Result<Provenance> parse_provenance(std::string_view json_text, const std::string& file_name);

// Reads DIR/provenance.json; nullopt when the file does not exist, InvalidInput when it is broken.
Result<std::optional<Provenance>> read_provenance(const std::filesystem::path& dir);
// Writes DIR/provenance.json (via a temporary sibling and rename).
Status write_provenance(const std::filesystem::path& dir, const Provenance& p);

// One line per field that differs, "field: expected  !=  actual" ("unknown" for an empty side),
// so a machine change stands out; equal fields are left out.
std::vector<std::string> compare_provenance(const Provenance& expected, const Provenance& actual);

}  // namespace softik::report
