#include "report/golden.hpp"

#include <cctype>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "render/media/file_writer.hpp"
#include "softik/version.hpp"

namespace softik::report {
namespace fs = std::filesystem;
namespace {

std::string trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return std::string(s.substr(b, e - b));
}

std::string or_unknown(const std::string& s) { return s.empty() ? "unknown" : s; }

}  // namespace

std::string cpu_model_from_cpuinfo(std::string_view cpuinfo) {
  // Keys in order of preference: x86 "model name", then what ARM / RISC-V kernels print.
  for (const std::string_view wanted : {"model name", "Model", "Hardware", "uarch"}) {
    std::size_t pos = 0;
    while (pos < cpuinfo.size()) {
      std::size_t end = cpuinfo.find('\n', pos);
      if (end == std::string_view::npos) end = cpuinfo.size();
      const std::string_view line = cpuinfo.substr(pos, end - pos);
      pos = end + 1;
      const std::size_t colon = line.find(':');
      if (colon == std::string_view::npos) continue;
      if (trim(line.substr(0, colon)) != wanted) continue;
      const std::string value = trim(line.substr(colon + 1));
      if (!value.empty()) return value;
    }
  }
  return "";
}

std::string mesa_version_from(std::string_view gl_string) {
  const std::size_t at = gl_string.find("Mesa ");
  if (at == std::string_view::npos) return "";
  std::size_t b = at + 5, e = b;
  while (e < gl_string.size() &&
         (std::isdigit(static_cast<unsigned char>(gl_string[e])) || gl_string[e] == '.' ||
          std::isalnum(static_cast<unsigned char>(gl_string[e])) || gl_string[e] == '-'))
    ++e;
  if (e == b || !std::isdigit(static_cast<unsigned char>(gl_string[b]))) return "";
  return std::string(gl_string.substr(b, e - b));
}

Provenance machine_provenance(std::string renderer, int msaa, int width, int height) {
  Provenance p;
  std::ifstream in("/proc/cpuinfo");
  std::stringstream text;
  text << in.rdbuf();
  p.cpu_model = cpu_model_from_cpuinfo(text.str());
  p.mesa_version = mesa_version_from(renderer);
  p.renderer = std::move(renderer);
  p.msaa = msaa;
  p.width = width, p.height = height;
  p.softik_version = std::string(kVersion) + " (" + kGitRevision + ")";
  return p;
}

std::string provenance_json(const Provenance& p) {
  nlohmann::ordered_json j;
  j["renderer"] = p.renderer;
  j["mesa_version"] = p.mesa_version;
  j["cpu_model"] = p.cpu_model;
  j["msaa"] = p.msaa;
  j["width"] = p.width;
  j["height"] = p.height;
  j["softik_version"] = p.softik_version;
  return j.dump(2) + "\n";
}

Result<Provenance> parse_provenance(std::string_view json_text, const std::string& file_name) {
  const nlohmann::json j = nlohmann::json::parse(json_text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return invalid_input(file_name + ": not a JSON object");
  Provenance p;
  // Every key is optional (older or hand-made files); a present key must have the right type.
  auto text = [&](const char* key, std::string& out) -> Status {
    if (!j.contains(key)) return Status::success();
    if (!j[key].is_string()) return invalid_input(file_name + ": " + key + ": expected a string");
    out = j[key].get<std::string>();
    return Status::success();
  };
  auto number = [&](const char* key, int& out) -> Status {
    if (!j.contains(key)) return Status::success();
    if (!j[key].is_number_integer())
      return invalid_input(file_name + ": " + key + ": expected an integer");
    out = j[key].get<int>();
    return Status::success();
  };
  for (Status s : {text("renderer", p.renderer), text("mesa_version", p.mesa_version),
                   text("cpu_model", p.cpu_model), number("msaa", p.msaa), number("width", p.width),
                   number("height", p.height), text("softik_version", p.softik_version)})
    if (!s.ok()) return s.error();
  return p;
}

Result<std::optional<Provenance>> read_provenance(const fs::path& dir) {
  const fs::path file = dir / kProvenanceFile;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return std::optional<Provenance>{};
  std::ifstream in(file, std::ios::binary);
  if (!in) return invalid_input(file.string() + ": cannot read");
  std::stringstream text;
  text << in.rdbuf();
  Result<Provenance> p = parse_provenance(text.str(), file.string());
  if (!p.ok()) return p.error();
  return std::optional<Provenance>(std::move(p).value());
}

Status write_provenance(const fs::path& dir, const Provenance& p) {
  return media::write_file_atomic(dir / kProvenanceFile, provenance_json(p));
}

std::vector<std::string> compare_provenance(const Provenance& e, const Provenance& a) {
  std::vector<std::string> lines;
  auto row = [&](const char* field, const std::string& x, const std::string& y) {
    if (x == y) return;
    lines.push_back(std::string(field) + ": " + or_unknown(x) + "  !=  " + or_unknown(y));
  };
  auto num = [](int v) { return v == 0 ? std::string() : std::to_string(v); };
  row("renderer", e.renderer, a.renderer);
  row("mesa_version", e.mesa_version, a.mesa_version);
  row("cpu_model", e.cpu_model, a.cpu_model);
  row("msaa", num(e.msaa), num(a.msaa));
  row("size", e.width ? std::to_string(e.width) + "x" + std::to_string(e.height) : "",
      a.width ? std::to_string(a.width) + "x" + std::to_string(a.height) : "");
  row("softik_version", e.softik_version, a.softik_version);
  return lines;
}

}  // namespace softik::report
