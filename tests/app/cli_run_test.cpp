// softik run end to end: the report agrees with the CSVs, references only files that exist,
// escapes scene text, survives a killed run, and loads in headless Chromium with valid HTML.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "app/cli_support.hpp"

namespace {
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) { return softik::test::scratch_dir("h-report", name); }
std::string read(const fs::path& f) { return softik::test::read_file(f); }

struct Cmd {
  int code = -1;
  std::string out;
};

// Runs a shell command, stdout captured, stderr to `err_file`.
Cmd sh(const std::string& command) {
  Cmd r;
  FILE* p = ::popen(command.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

// A tiny 1-segment scene: `points` flower points, a 160x120 video at 10 fps.
std::string tiny_scene(const std::string& name, const std::string& title, int points,
                       const std::string& extra = "") {
  std::ostringstream s;
  s << "name = \"" << name << "\"\n"
    << "title = '" << title << "'\n"
    << "description = \"tiny & quick\"\n"
    << "[robot]\ndimension = 3\nlinks = 6\n"
    << "[[robot.segments]]\nlength_mm = 64.4\nextension_mm = [-6.44, 6.44]\nbending_deg = [0.0, 140.0]\n"
    << "[trajectory]\nkind = \"flower\"\npoints = " << points << "\nduration_s = 1.0\n"
    << "[render]\nwidth = 160\nheight = 120\nfps = 10\nmsaa = 1\n"
    << "[checks]\nmax_ik_error_mm = 1e-3\n"
    << extra;
  return s.str();
}

fs::path write_scene(const fs::path& dir, const std::string& file, const std::string& text) {
  std::ofstream(dir / file) << text;
  return dir / file;
}

// Every href / src / poster value of a page.
std::set<std::string> references(const std::string& html) {
  std::set<std::string> out;
  const std::regex attr(R"re((?:href|src|poster)="([^"]*)")re");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), attr); it != std::sregex_iterator();
       ++it)
    out.insert((*it)[1]);
  return out;
}

// The number in the report's metrics row `label` (e.g. "mean error" -> 1.2e-10).
double row_number(const std::string& html, const std::string& table_id, const std::string& label) {
  const auto t = html.find("id=\"" + table_id + "\"");
  if (t == std::string::npos) return NAN;
  const std::string key = "<th scope=\"row\">" + label + "</th><td class=\"num\">";
  const auto p = html.find(key, t);
  if (p == std::string::npos) return NAN;
  return std::strtod(html.c_str() + p + key.size(), nullptr);
}

// ik.csv columns by name.
std::map<std::string, std::vector<double>> read_csv(const fs::path& file) {
  std::map<std::string, std::vector<double>> cols;
  std::istringstream in(read(file));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream h(line);
  for (std::string c; std::getline(h, c, ',');) names.push_back(c);
  while (std::getline(in, line)) {
    std::stringstream r(line);
    std::size_t i = 0;
    for (std::string c; std::getline(r, c, ',') && i < names.size(); ++i)
      cols[names[i]].push_back(std::strtod(c.c_str(), nullptr));
  }
  return cols;
}

// A paper scene made small: fewer points, tiny video.
std::string shrunk_paper_scene(const std::string& file, int points) {
  std::string text = read(fs::path(SOFTIK_SOURCE_DIR) / "scenes/paper" / file);
  text = std::regex_replace(text, std::regex(R"(\npoints = \d+)"),
                            "\npoints = " + std::to_string(points));
  if (text.find("[render]") == std::string::npos)
    text += "\n[render]\nwidth = 160\nheight = 120\nfps = 10\nmsaa = 1\n";
  return text;
}

TEST(CliRun, PaperSceneReportShowsTheMetricsItsCsvHolds) {
  const fs::path dir = scratch("run-fig4");
  const fs::path scene =
      write_scene(dir, "fig4.toml", shrunk_paper_scene("fig4-flower-1seg.toml", 40));
  const Cmd r = sh(std::string(SOFTIK_BINARY) + " run " + q(scene) + " -o " + q(dir / "out") +
                   " 2>" + q(dir / "err.txt"));
  ASSERT_TRUE(r.code == 0 || r.code == 1) << read(dir / "err.txt");
  EXPECT_EQ(r.out, (dir / "out" / "index.html").string() + "\n");
  const std::string html = read(dir / "out/index.html");
  auto cols = read_csv(dir / "out/ik.csv");
  const auto& err = cols["error_mm"];
  ASSERT_EQ(err.size(), 40u);
  double sum = 0, mx = 0, conv = 0, us = 0;
  for (std::size_t i = 0; i < err.size(); ++i) {
    sum += err[i];
    mx = std::max(mx, err[i]);
    conv += cols["converged"][i];
    us += cols["solve_us"][i];
  }
  const double mean = sum / err.size();
  // The page shows 3 significant digits; summary.json the exact values
  EXPECT_NEAR(row_number(html, "ik-metrics", "points"), 40.0, 0.0);
  EXPECT_NEAR(row_number(html, "ik-metrics", "mean error"), mean, 0.006 * mean + 1e-300);
  EXPECT_NEAR(row_number(html, "ik-metrics", "max error"), mx, 0.006 * mx + 1e-300);
  EXPECT_NEAR(row_number(html, "ik-metrics", "converged"), conv, 0.0);
  const auto summary = nlohmann::json::parse(read(dir / "out/summary.json"));
  EXPECT_NEAR(summary["ik"]["mean_error_mm"].get<double>(), mean, 1e-12 * mean + 1e-300);
  EXPECT_NEAR(summary["ik"]["mean_solve_ms"].get<double>(), us / 40e3, 1e-9);
  // The published number is shown beside ours
  EXPECT_NE(html.find("8.41e-06 mm"), std::string::npos);
  // Every stage is timed
  for (const char* stage : {">ik<", ">write ik<", ">render<"})
    EXPECT_NE(html.find(stage), std::string::npos) << stage;
}

TEST(CliRun, EveryLinkAndMediaFileOfTheReportExists) {
  const fs::path dir = scratch("run-links");
  const fs::path scene = write_scene(dir, "s.toml", tiny_scene("links", "Links", 15));
  const Cmd r = sh(std::string(SOFTIK_BINARY) + " run " + q(scene) + " -o " + q(dir / "out") +
                   " 2>" + q(dir / "err.txt"));
  ASSERT_EQ(r.code, 0) << read(dir / "err.txt");
  const std::string html = read(dir / "out/index.html");
  const auto refs = references(html);
  for (const char* must : {"ik.csv", "ik.json", "summary.json", "report.css", "video.mp4"})
    EXPECT_TRUE(refs.count(must)) << must;
  for (const auto& ref : refs) {
    EXPECT_EQ(ref.find(".."), std::string::npos) << ref;
    EXPECT_NE(ref.front(), '/') << ref;
    EXPECT_TRUE(fs::is_regular_file(dir / "out" / ref)) << ref;
    EXPECT_GT(fs::file_size(dir / "out" / ref), 0u) << ref;
  }
  EXPECT_NE(html.find("<video"), std::string::npos);
}

TEST(CliRun, ScriptInTitleAndDescriptionRendersAsText) {
  const fs::path dir = scratch("run-xss");
  const std::string extra = "";
  std::string text = tiny_scene("xss", "<script>alert(1)</script>", 10);
  text = std::regex_replace(text, std::regex("description = \"tiny & quick\""),
                            "description = \"<img src=x onerror=alert(2)>\"");
  const fs::path scene = write_scene(dir, "s.toml", text);
  const Cmd r = sh(std::string(SOFTIK_BINARY) + " run " + q(scene) + " --no-render -o " +
                   q(dir / "out") + " 2>" + q(dir / "err.txt"));
  ASSERT_EQ(r.code, 0) << read(dir / "err.txt");
  const std::string html = read(dir / "out/index.html");
  EXPECT_EQ(html.find("<script>alert"), std::string::npos);
  EXPECT_EQ(html.find("<img src=x"), std::string::npos);
  EXPECT_NE(html.find("<h1 id=\"scene-title\">&lt;script&gt;alert(1)&lt;/script&gt;</h1>"),
            std::string::npos);
}

TEST(CliRun, FailingCheckExits1AndStillWritesAFailReport) {
  const fs::path dir = scratch("run-fail");
  const fs::path scene =
      write_scene(dir, "s.toml", tiny_scene("fail", "Fail", 10) + "max_ms_per_point = 1e-9\n");
  const Cmd r = sh(std::string(SOFTIK_BINARY) + " run " + q(scene) + " --no-render -o " +
                   q(dir / "out") + " 2>" + q(dir / "err.txt"));
  EXPECT_EQ(r.code, 1) << read(dir / "err.txt");
  const std::string html = read(dir / "out/index.html");
  EXPECT_NE(html.find("class=\"badge fail\" id=\"badge\">FAIL"), std::string::npos);
  // The console line names the failing check, its key, value and rule (issue 13)
  const std::string err = read(dir / "err.txt");
  EXPECT_NE(err.find("softik: run fail: checks failed: "), std::string::npos) << err;
  EXPECT_NE(err.find("(max_ms_per_point)"), std::string::npos) << err;
  EXPECT_NE(err.find("expected <= 1e-09 ms"), std::string::npos) << err;
}

TEST(CliRun, BadSceneExits2AndCreatesNothing) {
  const fs::path dir = scratch("run-bad");
  const fs::path scene =
      write_scene(dir, "s.toml", tiny_scene("bad", "Bad", 10) + "no_such_key = 1\n");
  const Cmd r = sh(std::string(SOFTIK_BINARY) + " run " + q(scene) + " -o " + q(dir / "out") +
                   " 2>" + q(dir / "err.txt"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(read(dir / "err.txt").find("no_such_key"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(CliRun, KilledRunLeavesThePreviousReportIntact) {
  const fs::path dir = scratch("run-kill");
  const fs::path out = dir / "out";
  const fs::path quick = write_scene(dir, "quick.toml", tiny_scene("quick", "Quick", 10));
  ASSERT_EQ(sh(std::string(SOFTIK_BINARY) + " run " + q(quick) + " --no-render -o " + q(out) +
               " 2>/dev/null")
                .code,
            0);
  const std::string before = read(out / "index.html");
  ASSERT_FALSE(before.empty());
  // A longer run into the same folder, killed once its staging folder exists
  const fs::path slow = write_scene(dir, "slow.toml", tiny_scene("slow", "Slow", 3000));
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    ::execl(SOFTIK_BINARY, "softik", "run", slow.c_str(), "-o", out.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const fs::path staging = dir / ("out.partial-" + std::to_string(pid));
  for (int i = 0; i < 2000 && !fs::exists(staging); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it could be killed";
  EXPECT_EQ(read(out / "index.html"), before);
  EXPECT_NE(read(out / "summary.json").find("\"scene\": \"quick\""), std::string::npos);
  // The next run cleans the dead run's staging folder
  ASSERT_EQ(sh(std::string(SOFTIK_BINARY) + " run " + q(quick) + " --no-render -o " + q(out) +
               " 2>/dev/null")
                .code,
            0);
  EXPECT_FALSE(fs::exists(staging));
}

// [browser] Real headless Chromium and the Nu HTML checker. Skips only when chromium, java, node
// or npm are missing, or npm cannot install the pinned packages.
bool have(const std::string& tool) {
  return sh("command -v " + tool + " >/dev/null 2>&1").code == 0;
}

TEST(CliRunBrowser, ReportPlaysVideoWithoutConsoleErrorsAndValidates) {
  for (const char* tool : {"chromium", "java", "node", "npm"})
    if (!have(tool))
      GTEST_SKIP()
          << tool << " is not installed (.ci/packages.txt lists chromium and default-jre-headless)";
  // npm packages (puppeteer-core, vnu-jar) into a cached scratch folder
  const fs::path deps = fs::path(SOFTIK_TEST_TMP) / "h-report-browser-deps";
  const fs::path src = fs::path(SOFTIK_SOURCE_DIR) / "tests/browser";
  fs::create_directories(deps);
  for (const char* f : {"package.json", "package-lock.json", "check_report.mjs"})
    fs::copy_file(src / f, deps / f, fs::copy_options::overwrite_existing);
  const fs::path vnu = deps / "node_modules/vnu-jar/build/dist/vnu.jar";
  if (!fs::exists(vnu) || !fs::exists(deps / "node_modules/puppeteer-core")) {
    const Cmd npm = sh("cd " + q(deps) +
                       " && PUPPETEER_SKIP_DOWNLOAD=1 npm ci --no-audit --no-fund >npm.log 2>&1");
    if (npm.code != 0) GTEST_SKIP() << "npm ci failed (no registry?): see " << (deps / "npm.log");
  }
  // A tiny report with a real video
  const fs::path dir = scratch("run-browser");
  const fs::path scene = write_scene(dir, "s.toml", tiny_scene("browser", "Browser <check>", 20));
  ASSERT_EQ(sh(std::string(SOFTIK_BINARY) + " run " + q(scene) + " -o " + q(dir / "out") + " 2>" +
               q(dir / "err.txt"))
                .code,
            0)
      << read(dir / "err.txt");
  // Chromium: duration, console errors, failed requests, screenshot
  const fs::path shot = dir / "screenshot.png";
  const Cmd page = sh("node " + q(deps / "check_report.mjs") + " " + q(dir / "out/index.html") +
                      " " + q(shot) + " 2>&1");
  EXPECT_EQ(page.code, 0) << page.out;
  const auto result = nlohmann::json::parse(page.out.substr(page.out.find('{')), nullptr, false);
  ASSERT_FALSE(result.is_discarded()) << page.out;
  ASSERT_TRUE(result["duration"].is_number()) << page.out;
  // The browser's duration agrees with ffprobe's view of the file
  const Cmd probe =
      sh("ffprobe -v error -show_entries format=duration -of csv=p=0 " + q(dir / "out/video.mp4"));
  ASSERT_EQ(probe.code, 0);
  EXPECT_GT(result["duration"].get<double>(), 0.0);
  EXPECT_NEAR(result["duration"].get<double>(), std::strtod(probe.out.c_str(), nullptr), 0.05);
  EXPECT_TRUE(result["console_errors"].empty()) << page.out;
  EXPECT_TRUE(fs::exists(shot) && fs::file_size(shot) > 1000);
  // Nu checker: zero errors
  const Cmd v = sh("java -jar " + q(vnu) + " --errors-only " + q(dir / "out/index.html") + " 2>&1");
  EXPECT_EQ(v.code, 0) << v.out;
  EXPECT_EQ(v.out, "");
}

}  // namespace

// --update-golden writes the key frames and provenance; --golden against them passes, and a
// planted change in one golden frame fails the run (exit 1) with a visual-regression section, a
// "golden" check row and the diff page; a missing golden folder is exit 2 before anything runs.
TEST(CliRunGolden, UpdateThenCompareThenCatchAPlantedChange) {
  const fs::path dir = scratch("run-golden");
  const fs::path scene = write_scene(dir, "s.toml", tiny_scene("golden", "Golden", 12));
  const fs::path golden = dir / "golden";
  const std::string base =
      std::string(SOFTIK_BINARY) + " run " + q(scene) + " --golden " + q(golden);

  Cmd r = sh(base + " --update-golden -o " + q(dir / "a") + " 2>" + q(dir / "err-a.txt"));
  ASSERT_EQ(r.code, 0) << read(dir / "err-a.txt");
  ASSERT_TRUE(fs::exists(golden / "provenance.json"));
  int frames = 0;
  for (const auto& e : fs::directory_iterator(golden)) frames += e.path().extension() == ".png";
  EXPECT_EQ(frames, 4);  // the key frames (render.key_frames defaults to 4)

  r = sh(base + " -o " + q(dir / "b") + " 2>" + q(dir / "err-b.txt"));
  ASSERT_EQ(r.code, 0) << read(dir / "err-b.txt");
  std::string html = read(dir / "b/index.html");
  EXPECT_NE(html.find("id=\"visual-regression\""), std::string::npos);
  EXPECT_NE(html.find("<code>golden</code>"), std::string::npos);

  // Plant a 6x6 black square into the first golden frame
  fs::path first;
  for (const auto& e : fs::directory_iterator(golden))
    if (e.path().extension() == ".png" && (first.empty() || e.path() < first)) first = e.path();
  ASSERT_EQ(
      std::system(("convert " + q(first) + " -fill black -draw 'rectangle 20,20 25,25' " + q(first))
                      .c_str()),
      0);
  r = sh(base + " -o " + q(dir / "c") + " 2>" + q(dir / "err-c.txt"));
  EXPECT_EQ(r.code, 1) << read(dir / "err-c.txt");
  html = read(dir / "c/index.html");
  EXPECT_NE(html.find("id=\"badge\">FAIL"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "c/golden-diff/index.html"));
  EXPECT_NE(read(dir / "err-c.txt")
                .find("golden diff page: " + (dir / "c/golden-diff/index.html").string()),
            std::string::npos);

  // No such golden folder: exit 2, nothing written
  r = sh(std::string(SOFTIK_BINARY) + " run " + q(scene) + " --golden " + q(dir / "nope") + " -o " +
         q(dir / "d") + " 2>" + q(dir / "err-d.txt"));
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(dir / "d"));
  EXPECT_NE(read(dir / "err-d.txt").find("--golden"), std::string::npos);
}
