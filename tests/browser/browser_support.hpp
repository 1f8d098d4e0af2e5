#pragma once
// What the browser tests share: the npm packages of tests/browser (puppeteer-core, vnu-jar;
// `npm ci` from package-lock.json on first use into the build tree), and running check_pages.mjs
// and the Nu checker on pages. Tests skip (with the reason) only when chromium, java, node or npm
// is missing or the registry cannot be reached.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace softik::test {

struct BrowserRun {
  int code = -1;
  std::string out;
};

inline BrowserRun browser_sh(const std::string& cmd) {
  BrowserRun r;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) r.out += buf;
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline std::string browser_q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

// The folder with node_modules and the scripts; "" with *why set when the tests must skip.
inline std::filesystem::path browser_deps(std::string* why) {
  namespace fs = std::filesystem;
  for (const char* tool : {"chromium", "java", "node", "npm"})
    if (browser_sh(std::string("command -v ") + tool).code != 0) {
      *why = std::string(tool) +
             " is not installed (.ci/packages.txt lists chromium and default-jre-headless)";
      return {};
    }
  // Its own folder: the run report's browser test (another test executable) installs into
  // h-report-browser-deps, possibly at the same time
  const fs::path deps = fs::path(SOFTIK_TEST_TMP) / "h-report-browser-pages-deps";
  const fs::path src = fs::path(SOFTIK_SOURCE_DIR) / "tests/browser";
  fs::create_directories(deps);
  for (const char* f : {"package.json", "package-lock.json", "check_report.mjs", "check_pages.mjs"})
    fs::copy_file(src / f, deps / f, fs::copy_options::overwrite_existing);
  if (!fs::exists(deps / "node_modules/vnu-jar/build/dist/vnu.jar") ||
      !fs::exists(deps / "node_modules/puppeteer-core")) {
    // Under a lock: ctest runs tests of one executable in parallel too
    const BrowserRun npm = browser_sh(
        "cd " + browser_q(deps) +
        " && flock .npm.lock sh -c 'if [ ! -e node_modules/vnu-jar/build/dist/vnu.jar ] || "
        "[ ! -e node_modules/puppeteer-core ]; then PUPPETEER_SKIP_DOWNLOAD=1 npm ci --no-audit --no-fund >npm.log 2>&1; fi'");
    if (npm.code != 0) {
      *why = "npm ci failed (no registry?): see " + (deps / "npm.log").string();
      return {};
    }
  }
  return deps;
}

// check_pages.mjs on the pages at 1280 and 420 px (screenshots into shots/).
inline BrowserRun check_pages(const std::filesystem::path& deps, const std::filesystem::path& shots,
                              const std::vector<std::filesystem::path>& pages) {
  std::filesystem::create_directories(shots);
  std::string cmd =
      "node " + browser_q(deps / "check_pages.mjs") + " " + browser_q(shots) + " 1280,420";
  for (const auto& p : pages) cmd += " " + browser_q(p);
  return browser_sh(cmd);
}

// The Nu checker on the pages: exit 0 and no output when they are valid HTML.
inline BrowserRun nu_check(const std::filesystem::path& deps,
                           const std::vector<std::filesystem::path>& pages) {
  std::string cmd =
      "java -jar " + browser_q(deps / "node_modules/vnu-jar/build/dist/vnu.jar") + " --errors-only";
  for (const auto& p : pages) cmd += " " + browser_q(p);
  return browser_sh(cmd);
}

// What check_pages.mjs found wrong on any page, one line per problem ("" when nothing).
inline std::string page_problems(const std::string& check_pages_json) {
  const auto j = nlohmann::json::parse(
      check_pages_json.substr(std::min(check_pages_json.find('{'), check_pages_json.size())),
      nullptr, false);
  if (j.is_discarded() || !j.contains("pages"))
    return "no JSON from check_pages.mjs: " + check_pages_json;
  std::string problems;
  for (const auto& r : j["pages"]) {
    const std::string where =
        r["page"].get<std::string>() + " at " + std::to_string(r["width"].get<int>()) + " px: ";
    if (r["scrolls"].get<bool>())
      problems += where + "scrolls sideways (" + r["scroll_width"].dump() + " px)\n";
    for (const char* k : {"broken_images", "console_errors", "page_errors", "failed"})
      if (!r[k].empty()) problems += where + k + " " + r[k].dump() + "\n";
  }
  return problems;
}

}  // namespace softik::test
