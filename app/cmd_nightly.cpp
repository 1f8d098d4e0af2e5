// softik nightly SCENES... -o OUT [--jobs N] [--shard K/N] [--night LABEL]
// softik nightly --merge OUT SHARD_DIRS...
// Runs every scene as its own `softik run` child process (so one crashing scene never stops the
// others), up to --jobs at a time, then writes OUT/nightly.json, appends OUT/history.jsonl and
// writes OUT/index.html. Sections: [scenes] [children] [results] [merge] [command]
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "app/cli_validators.hpp"
#include "app/commands.hpp"
#include "app/output_dir.hpp"
#include "report/history.hpp"
#include "report/html_report.hpp"
#include "report/metrics.hpp"
#include "report/nightly.hpp"
#include "softik/version.hpp"

extern char** environ;

namespace softik::app {
namespace fs = std::filesystem;
namespace {

constexpr const char* kNightlyMarker = ".softik-nightly";

struct NightlyOptions {
  std::vector<std::string> paths;
  std::string out;
  int jobs = 0;
  std::string shard;
  std::string night;
  double timeout_s = 900.0;
  bool merge = false;
};

struct SceneJob {
  fs::path file;
  std::string name;
};

std::string utc_now_iso_ms() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  char out[48];
  std::snprintf(out, sizeof out, "%s.%03dZ", buf, static_cast<int>(ms));
  return out;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// [scenes] ----------------------------------------------------------------------------------

// Output name of a scene file: its stem lowered to [a-z0-9-] (never a path outside runs/).
std::string run_name(const fs::path& file) {
  std::string name;
  for (char c : file.stem().string()) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (std::isalnum(u)) name += static_cast<char>(std::tolower(u));
    else if (!name.empty() && name.back() != '-') name += '-';
  }
  while (!name.empty() && name.back() == '-') name.pop_back();
  return name.empty() ? "scene" : name;
}

// Files as given and *.toml in given folders, sorted; unique output names.
Result<std::vector<SceneJob>> collect_scenes(const std::vector<std::string>& paths) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& p : paths) {
    if (fs::is_directory(p, ec)) {
      std::vector<fs::path> in_dir;
      for (const auto& e : fs::directory_iterator(p, ec))
        if (e.is_regular_file() && e.path().extension() == ".toml") in_dir.push_back(e.path());
      if (in_dir.empty()) return invalid_input(p + ": folder holds no *.toml scene");
      files.insert(files.end(), in_dir.begin(), in_dir.end());
    } else if (fs::is_regular_file(p, ec)) {
      files.emplace_back(p);
    } else {
      return invalid_input(p + ": no such scene file or folder");
    }
  }
  if (files.empty()) return invalid_input("nightly: no scenes given");
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  std::vector<SceneJob> jobs;
  std::set<std::string> used;
  for (const auto& f : files) {
    std::string name = run_name(f);
    for (int k = 2; used.count(name); ++k) name = run_name(f) + "-" + std::to_string(k);
    used.insert(name);
    jobs.push_back({f, name});
  }
  return jobs;
}

// "K/N" with 1 <= K <= N.
bool parse_shard(const std::string& text, int* k, int* n) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) return false;
  try {
    std::size_t a = 0, b = 0;
    *k = std::stoi(text.substr(0, slash), &a);
    *n = std::stoi(text.substr(slash + 1), &b);
    return a == slash && b == text.size() - slash - 1 && *n >= 1 && *k >= 1 && *k <= *n;
  } catch (const std::exception&) {
    return false;
  }
}

// OUT must be new, empty, or an earlier nightly's folder.
Status prepare_out(const fs::path& out) {
  std::error_code ec;
  if (fs::exists(out, ec)) {
    if (!fs::is_directory(out, ec)) return invalid_input(out.string() + ": exists and is not a folder");
    if (!fs::is_empty(out, ec) && !fs::exists(out / kNightlyMarker, ec))
      return invalid_input(out.string() + ": exists, is not empty and is not a softik nightly folder (no " +
                           kNightlyMarker + "); refusing to write into it");
  }
  fs::create_directories(out / "runs", ec);
  fs::create_directories(out / "logs", ec);
  if (ec) return runtime_error(out.string() + ": cannot create: " + ec.message());
  std::ofstream(out / kNightlyMarker) << "written by softik nightly\n";
  return Status::success();
}

// [children] --------------------------------------------------------------------------------

struct Child {
  pid_t pid = -1;
  std::size_t index = 0;
  std::chrono::steady_clock::time_point start;
  bool timed_out = false;
};

// Starts `softik run SCENE -o DIR` with stdout and stderr into `log`.
Result<pid_t> spawn_run(const SceneJob& job, const fs::path& dir, const fs::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  const std::string exe = "/proc/self/exe";
  std::vector<std::string> args = {"softik", "run", job.file.string(), "-o", dir.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return runtime_error("cannot start softik run for " + job.file.string() + ": " + std::strerror(rc));
  return pid;
}

// The last non-empty line of a log (the child's error message).
std::string last_line(const fs::path& log) {
  std::istringstream in(read_text(log));
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  if (last.size() > 300) last = last.substr(0, 300) + "…";
  return last;
}

// What a finished child produced.
report::NightlyRun collect_run(const SceneJob& job, const fs::path& out, int wait_status, bool timed_out,
                               double seconds) {
  report::NightlyRun r;
  r.scene = job.name;
  r.source = job.file.string();
  r.seconds = seconds;
  r.log = "logs/" + job.name + ".log";
  if (WIFEXITED(wait_status)) {
    r.exit_code = WEXITSTATUS(wait_status);
  } else if (WIFSIGNALED(wait_status)) {
    r.exit_code = -WTERMSIG(wait_status);
  }
  // Only a run that exited 0 or 1 wrote this night's report (a failed run keeps the old one)
  if (r.exit_code == 0 || r.exit_code == 1) {
    auto summary = report::parse_run_summary(read_text(out / "runs" / job.name / "summary.json"));
    if (summary.ok()) {
      const auto& s = summary.value();
      r.title = s.title;
      r.status = s.passed ? "pass" : "fail";
      r.message = s.passed ? "" : "checks failed";
      r.report = "runs/" + job.name + "/index.html";
      if (!s.poster.empty() && report::is_safe_relative_path(s.poster)) r.poster = "runs/" + job.name + "/" + s.poster;
      r.metrics = report::key_metrics(s);
      r.paper = report::published_comparison(s);
      return r;
    }
    r.status = "error";
    r.message = "no readable summary.json: " + summary.error().message;
    return r;
  }
  r.status = "error";
  if (timed_out) r.message = "timed out after " + report::format_number(seconds) + " s";
  else if (r.exit_code < 0) r.message = std::string("killed by signal ") + std::to_string(-r.exit_code) + " (" + strsignal(-r.exit_code) + ")";
  else r.message = "exit " + std::to_string(r.exit_code) + ": " + last_line(out / r.log);
  return r;
}

// Runs every job, at most `jobs` at a time; results in job order.
Result<std::vector<report::NightlyRun>> run_all(const std::vector<SceneJob>& scenes, const fs::path& out, int jobs,
                                                double timeout_s) {
  std::vector<report::NightlyRun> results(scenes.size());
  std::vector<Child> running;
  std::size_t next = 0;
  while (next < scenes.size() || !running.empty()) {
    // Start children up to the limit
    while (next < scenes.size() && static_cast<int>(running.size()) < jobs) {
      const auto& job = scenes[next];
      auto pid = spawn_run(job, out / "runs" / job.name, out / "logs" / (job.name + ".log"));
      if (!pid.ok()) return pid.error();
      running.push_back({pid.value(), next, std::chrono::steady_clock::now(), false});
      ++next;
    }
    // Reap finished children; kill the ones over time
    bool reaped = false;
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      const pid_t done = ::waitpid(it->pid, &status, WNOHANG);
      const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->start).count();
      if (done == it->pid) {
        results[it->index] = collect_run(scenes[it->index], out, status, it->timed_out, sec);
        it = running.erase(it);
        reaped = true;
        continue;
      }
      if (!it->timed_out && sec > timeout_s) {
        ::kill(it->pid, SIGKILL);
        it->timed_out = true;
      }
      ++it;
    }
    if (!reaped) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return results;
}

// [results] ---------------------------------------------------------------------------------

// nightly.json, history.jsonl (appended), report.css and index.html into out.
Status write_nightly(const report::NightlyResult& result, const fs::path& out) {
  if (auto s = write_file_atomic(out / "nightly.json", report::nightly_json(result)); !s.ok()) return s;
  if (auto s = report::append_history(out / "history.jsonl", report::history_entries(result)); !s.ok()) return s;
  const auto history = report::read_history(out / "history.jsonl");
  auto html = report::render_nightly_index(result, history);
  if (!html.ok()) return html.error();
  if (auto s = write_file_atomic(out / "report.css", report::report_stylesheet()); !s.ok()) return s;
  return write_file_atomic(out / "index.html", html.value());
}

int finish(const report::NightlyResult& result, const fs::path& out) {
  if (auto s = write_nightly(result, out); !s.ok()) return report_error(s.error());
  for (const auto& r : result.runs)
    if (r.status != "pass") std::cerr << "softik: nightly: " << r.scene << ": " << r.status << ": " << r.message << "\n";
  std::cerr << "softik: nightly: " << (result.runs.size() - result.failed()) << " of " << result.runs.size()
            << " passed in " << report::format_number(result.seconds) << " s\n";
  std::cout << (out / "index.html").string() << std::endl;
  return result.failed() == 0 ? 0 : static_cast<int>(ExitCode::NotConverged);
}

int run_nightly(const NightlyOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  if (opt.out.empty()) return report_error(invalid_input("nightly: -o OUT is required"));
  int shard_k = 1, shard_n = 1;
  if (!opt.shard.empty() && !parse_shard(opt.shard, &shard_k, &shard_n))
    return report_error(invalid_input("--shard " + opt.shard + ": expected K/N with 1 <= K <= N"));
  auto scenes_r = collect_scenes(opt.paths);
  if (!scenes_r.ok()) return report_error(scenes_r.error());
  // This shard's slice of the sorted list
  std::vector<SceneJob> scenes;
  for (std::size_t i = 0; i < scenes_r.value().size(); ++i)
    if (static_cast<int>(i % shard_n) == shard_k - 1) scenes.push_back(scenes_r.value()[i]);
  const fs::path out = opt.out;
  if (auto s = prepare_out(out); !s.ok()) return report_error(s.error());
  const int jobs = opt.jobs > 0 ? opt.jobs : std::max(1u, std::thread::hardware_concurrency());
  report::NightlyResult result;
  result.night = opt.night.empty() ? utc_now_iso_ms() : opt.night;
  result.revision = kGitRevision;
  result.version = kVersion;
  result.shard = opt.shard;
  auto runs = run_all(scenes, out, jobs, opt.timeout_s);
  if (!runs.ok()) return report_error(runs.error());
  result.runs = std::move(runs).value();
  std::sort(result.runs.begin(), result.runs.end(), [](const auto& a, const auto& b) { return a.scene < b.scene; });
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return finish(result, out);
}

// [merge] -----------------------------------------------------------------------------------

// Copies a folder tree, replacing `to` (only when it is absent or softik-written).
Status replace_tree(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  if (fs::exists(to, ec)) {
    if (!fs::exists(to / kOutputMarker, ec)) return invalid_input(to.string() + ": exists and was not written by softik");
    fs::remove_all(to, ec);
  }
  fs::copy(from, to, fs::copy_options::recursive, ec);
  if (ec) return runtime_error("cannot copy " + from.string() + " to " + to.string() + ": " + ec.message());
  return Status::success();
}

int merge_nightly(const NightlyOptions& opt) {
  std::vector<std::string> paths = opt.paths;
  std::string out_text = opt.out;
  if (out_text.empty()) {
    if (paths.empty()) return report_error(invalid_input("nightly --merge: expected OUT SHARD_DIRS..."));
    out_text = paths.front();
    paths.erase(paths.begin());
  }
  if (paths.empty()) return report_error(invalid_input("nightly --merge: no shard folders given"));
  const fs::path out = out_text;
  // Read every shard first: bad input changes nothing
  std::vector<report::NightlyResult> shards;
  std::set<std::string> seen;
  for (const auto& p : paths) {
    const fs::path file = fs::path(p) / "nightly.json";
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) return report_error(invalid_input(file.string() + ": no such file (not a nightly folder)"));
    auto r = report::parse_nightly_json(read_text(file));
    if (!r.ok()) return report_error(invalid_input(file.string() + ": " + r.error().message));
    for (const auto& run : r.value().runs)
      if (!seen.insert(run.scene).second)
        return report_error(invalid_input(file.string() + ": scene " + run.scene + " is in more than one shard"));
    shards.push_back(std::move(r).value());
  }
  if (auto s = prepare_out(out); !s.ok()) return report_error(s.error());
  report::NightlyResult merged;
  merged.night = shards.front().night;
  merged.revision = shards.front().revision;
  merged.version = shards.front().version;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const fs::path dir = paths[i];
    merged.seconds = std::max(merged.seconds, shards[i].seconds);
    for (const auto& run : shards[i].runs) {
      std::error_code ec;
      // This night's report (only runs that wrote one) and the log
      if (!run.report.empty() && fs::is_directory(dir / "runs" / run.scene, ec))
        if (auto s = replace_tree(dir / "runs" / run.scene, out / "runs" / run.scene); !s.ok()) return report_error(s.error());
      if (!run.log.empty() && fs::is_regular_file(dir / run.log, ec))
        fs::copy_file(dir / run.log, out / run.log, fs::copy_options::overwrite_existing, ec);
      merged.runs.push_back(run);
    }
  }
  std::sort(merged.runs.begin(), merged.runs.end(), [](const auto& a, const auto& b) { return a.scene < b.scene; });
  return finish(merged, out);
}

}  // namespace

// [command] ---------------------------------------------------------------------------------

void add_nightly_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<NightlyOptions>();
  auto* cmd = app.add_subcommand(
      "nightly", "run many scenes in parallel and write a nightly index with trends "
                 "(exit 0 all pass, 1 any failed, 2 invalid input)");
  cmd->add_option("paths", opt->paths, "scene files and folders (searched for *.toml); with --merge: OUT SHARD_DIRS...");
  cmd->add_option("-o,--out,--output", opt->out, "nightly folder (runs/, logs/, index.html, history.jsonl)");
  cmd->add_option("-j,--jobs", opt->jobs, "scenes run at once (default: number of cores)")->check(CLI::Range(1, 256));
  cmd->add_option("--shard", opt->shard, "run only slice K of N of the sorted scene list (index % N == K-1)");
  cmd->add_option("--night", opt->night, "night id in the history (default: the UTC start time)");
  cmd->add_option("--timeout", opt->timeout_s, "seconds before a scene's run is killed")
      ->check(positive_number("a number of seconds"));
  cmd->add_flag("--merge", opt->merge, "combine shard folders: softik nightly --merge OUT SHARD_DIRS...");
  cmd->callback([opt, &exit_code] { exit_code = opt->merge ? merge_nightly(*opt) : run_nightly(*opt); });
}

}  // namespace softik::app
