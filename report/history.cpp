// Append-only nightly history in JSON Lines.
#include "report/history.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace softik::report {

std::string history_line(const HistoryEntry& e) {
  nlohmann::json j;
  j["night"] = e.night;
  j["scene"] = e.scene;
  j["status"] = e.status;
  j["revision"] = e.revision;
  nlohmann::json m = nlohmann::json::object();
  for (const auto& [k, v] : e.metrics) m[k] = v;  // non-finite values become null
  j["metrics"] = m;
  return j.dump();
}

std::vector<HistoryEntry> parse_history(std::string_view text, int* skipped) {
  std::vector<HistoryEntry> out;
  int bad = 0;
  std::istringstream lines{std::string(text)};
  std::string line;
  while (std::getline(lines, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      const auto j = nlohmann::json::parse(line);
      HistoryEntry e;
      e.night = j.at("night").get<std::string>();
      e.scene = j.at("scene").get<std::string>();
      e.status = j.at("status").get<std::string>();
      e.revision = j.value("revision", "");
      for (const auto& [k, v] : j.at("metrics").items())
        if (v.is_number()) e.metrics[k] = v.get<double>();
      out.push_back(std::move(e));
    } catch (const std::exception&) {
      ++bad;
    }
  }
  if (skipped) *skipped = bad;
  return out;
}

std::vector<HistoryEntry> read_history(const std::filesystem::path& file, int* skipped) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    if (skipped) *skipped = 0;
    return {};
  }
  std::stringstream text;
  text << in.rdbuf();
  return parse_history(text.str(), skipped);
}

Status append_history(const std::filesystem::path& file, const std::vector<HistoryEntry>& entries) {
  if (entries.empty()) return Status::success();
  std::string text;
  for (const auto& e : entries) text += history_line(e) + "\n";
  const int fd = ::open(file.c_str(), O_RDWR | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    return runtime_error(file.string() + ": cannot open for appending: " + std::strerror(errno));
  // A partial line left by an earlier kill would glue onto ours: start on a fresh line
  const off_t size = ::lseek(fd, 0, SEEK_END);
  if (size > 0) {
    char last = '\n';
    if (::pread(fd, &last, 1, size - 1) == 1 && last != '\n') text.insert(text.begin(), '\n');
  }
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      ::close(fd);
      return runtime_error(file.string() + ": append failed: " + why);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) return runtime_error(file.string() + ": close failed");
  return Status::success();
}

}  // namespace softik::report
