// softik nightly SCENES... -o OUT [--jobs N] [--shard K/N] [--night LABEL] [--timeout S]
//                 [--keep N] [--golden DIR] [--workspace-samples N] [--fail-on-regression]
// softik nightly --merge OUT SHARD_DIRS... [--keep N] [--fail-on-regression]
// Runs every scene as its own `softik run` child process (each in its own process group, so one
// crashing scene never stops the others and a signal to the nightly reaches every child), up to
// --jobs at a time, into OUT/nights/<night>/runs/<name>, and (unless --workspace-samples 0) a
// `softik workspace` child per scene into OUT/nights/<night>/workspace/<name>, a sibling of the
// run folder (the run swaps its folder atomically), whose outcome never changes the run's
// verdict; then writes OUT/nightly.json, OUT/junit.xml, appends OUT/history.jsonl, writes
// OUT/index.html and the per-metric history pages, and prunes nights beyond --keep.
// docs/nightly.md is the user's view.
// Sections: [options] [scenes] [children] [results] [merge] [command]
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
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
#include "app/scene_loader.hpp"
#include "render/media/png.hpp"
#include "report/history.hpp"
#include "report/html_report.hpp"
#include "report/metrics.hpp"
#include "report/nightly.hpp"
#include "report/nightly_page.hpp"
#include "report/verdict_line.hpp"
#include "softik/version.hpp"

extern char** environ;

namespace softik::app {
namespace fs = std::filesystem;
namespace {

constexpr const char* kNightlyMarker = ".softik-nightly";
constexpr const char* kNightMarker = ".softik-night";

// [options] ---------------------------------------------------------------------------------

struct NightlyOptions {
  std::vector<std::string> paths;
  std::string out;
  int jobs = 0;
  std::string shard;
  std::string night;
  double timeout_s = 900.0;
  int keep = 14;
  std::string golden;
  std::optional<std::int64_t> golden_max_diff_pixels;
  std::int64_t workspace_samples = 200'000;  // --samples of the workspace children; 0: none
  bool fail_on_regression = false;
  bool merge = false;
};

// Rows of each workspace report's workspace.csv (and points of its cloud): 20000 rows are 1.5 MB.
constexpr std::int64_t kNightlyWorkspaceRows = 20'000;

struct SceneJob {
  fs::path file;
  std::string name;        // run name (runs/<name>, the history key)
  std::string scene_name;  // the scene's `name` ("" when it does not load)
  bool has_robot = false;  // loads with at least one segment: gets a workspace report
};

std::string utc_now_iso_ms() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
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

// A name lowered to [a-z0-9-] (never a path outside runs/).
std::string run_name(const std::string& text) {
  std::string name;
  for (char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (std::isalnum(u))
      name += static_cast<char>(std::tolower(u));
    else if (!name.empty() && name.back() != '-')
      name += '-';
  }
  while (!name.empty() && name.back() == '-') name.pop_back();
  return name.empty() ? "scene" : name;
}

// Files as given and *.toml in given folders, sorted; unique run names from each scene's
// `name` (the file stem when the scene does not load: its run reports why).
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
    auto scene = load_scene_file(f);
    const std::string scene_name = scene.ok() ? scene.value().name : std::string();
    const std::string base = run_name(scene_name.empty() ? f.stem().string() : scene_name);
    std::string name = base;
    for (int k = 2; used.count(name); ++k) name = base + "-" + std::to_string(k);
    used.insert(name);
    const bool has_robot = scene.ok() && !scene.value().robot.segments.empty();
    jobs.push_back({f, name, scene_name, has_robot});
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
Status check_out(const fs::path& out) {
  std::error_code ec;
  if (fs::exists(out, ec)) {
    if (!fs::is_directory(out, ec))
      return invalid_input(out.string() + ": exists and is not a folder");
    if (!fs::is_empty(out, ec) && !fs::exists(out / kNightlyMarker, ec))
      return invalid_input(out.string() +
                           ": exists, is not empty and is not a softik nightly folder (no " +
                           kNightlyMarker + "); refusing to write into it");
  }
  return Status::success();
}

// Creates OUT and tonight's nights/<folder>/{runs,logs}.
Status prepare_out(const fs::path& out, const std::string& folder) {
  if (auto s = check_out(out); !s.ok()) return s;
  std::error_code ec;
  const fs::path night = out / "nights" / folder;
  fs::create_directories(night / "runs", ec);
  fs::create_directories(night / "logs", ec);
  if (ec) return runtime_error(out.string() + ": cannot create: " + ec.message());
  std::ofstream(out / kNightlyMarker) << "written by softik nightly\n";
  std::ofstream(night / kNightMarker) << "one night of softik nightly; pruned beyond --keep\n";
  return Status::success();
}

// [children] --------------------------------------------------------------------------------

// SIGINT / SIGTERM received while children run (0 = none).
volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int sig) { g_signal = sig; }

// Handlers for SIGINT and SIGTERM while the children run; the old ones come back on destruction.
class SignalForwarding {
 public:
  SignalForwarding() {
    g_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalForwarding() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalForwarding(const SignalForwarding&) = delete;
  SignalForwarding& operator=(const SignalForwarding&) = delete;

 private:
  struct sigaction old_int_ {
  }, old_term_{};
};

// What a child makes of its scene: the run (the verdict) or the workspace report.
enum class ChildKind { Run, Workspace };

struct Child {
  pid_t pid = -1;  // also its process group id
  std::size_t index = 0;
  ChildKind kind = ChildKind::Run;
  fs::path dir;  // its -o folder (staging folder: <dir>.partial-<pid>)
  std::chrono::steady_clock::time_point start;
  bool timed_out = false;
};

// Starts `softik run SCENE -o DIR [--golden G]` or `softik workspace SCENE -o DIR --samples N`
// in a new process group, with stdout and stderr into `log` and SIGINT / SIGTERM at their
// defaults (even when the nightly was started with them ignored).
Result<pid_t> spawn_run(const std::vector<std::string>& args, const fs::path& log,
                        const std::string& what) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setpgroup(&attr, 0);
  sigset_t defaults, none;
  sigemptyset(&defaults);
  sigaddset(&defaults, SIGINT);
  sigaddset(&defaults, SIGTERM);
  sigemptyset(&none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr,
                           POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  std::vector<std::string> argv_text = args;
  std::vector<char*> argv;
  for (auto& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, "/proc/self/exe", &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0)
    return runtime_error("cannot start softik " + args.at(1) + " for " + what + ": " +
                         std::strerror(rc));
  return pid;
}

// The staging folder a killed `softik run|workspace -o DIR` (pid) leaves: DIR.partial-<pid>
// (app/output_dir.hpp's StagedDir naming).
void remove_staging_of(const fs::path& dir, pid_t pid) {
  std::error_code ec;
  fs::remove_all(dir.string() + ".partial-" + std::to_string(pid), ec);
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

struct NightLayout {
  fs::path out;        // OUT
  std::string folder;  // nights/<folder>
  std::string rel(const std::string& tail) const { return "nights/" + folder + "/" + tail; }
  fs::path path(const std::string& tail) const { return out / rel(tail); }
  // A child's -o folder and log, relative to the night
  static std::string dir_of(ChildKind kind, const SceneJob& job) {
    return (kind == ChildKind::Run ? "runs/" : "workspace/") + job.name;
  }
  static std::string log_of(ChildKind kind, const SceneJob& job) {
    return "logs/" + job.name + (kind == ChildKind::Run ? ".log" : ".workspace.log");
  }
};

// Why a child failed: a timeout, a signal, or its exit code and the last line of its log.
std::string failure_message(int exit_code, bool timed_out, double seconds, const fs::path& log) {
  if (timed_out) return "timed out after " + report::format_number(seconds) + " s (killed)";
  if (exit_code < 0)
    return std::string("killed by signal ") + std::to_string(-exit_code) + " (" +
           strsignal(-exit_code) + ")";
  return "exit " + std::to_string(exit_code) + ": " + last_line(log);
}

int exit_code_of(int wait_status) {
  if (WIFEXITED(wait_status)) return WEXITSTATUS(wait_status);
  if (WIFSIGNALED(wait_status)) return -WTERMSIG(wait_status);
  return 0;
}

// The page's picture of a workspace report: its workspace.png shrunk to about 160 px wide, as
// nightly-thumb.png beside it (tens of KB instead of ~700 KB per row); workspace.png itself
// when that cannot be made, "" when there is none.
std::string workspace_thumbnail(const NightLayout& night, const std::string& dir) {
  constexpr int kThumbWidth = 160;
  const std::string full = night.rel(dir + "/workspace.png");
  auto image = media::read_png(night.out / full);
  if (!image.ok()) return std::string();
  const int factor = std::max(1, (image.value().width + kThumbWidth - 1) / kThumbWidth);
  const media::Image small = media::shrink(image.value(), factor);
  const std::string thumb = night.rel(dir + "/nightly-thumb.png");
  if (small.empty() || !media::write_png(night.out / thumb, small).ok()) return full;
  return thumb;
}

// What a finished workspace child produced: the report and its thumbnail, or why there is none.
report::NightlyWorkspace collect_workspace(const SceneJob& job, const NightLayout& night,
                                           int wait_status, bool timed_out, double seconds) {
  report::NightlyWorkspace w;
  const std::string dir = NightLayout::dir_of(ChildKind::Workspace, job);
  w.log = night.rel(NightLayout::log_of(ChildKind::Workspace, job));
  const int code = exit_code_of(wait_status);
  if (!timed_out && code == 0 && fs::is_regular_file(night.path(dir + "/index.html"))) {
    w.report = night.rel(dir + "/index.html");
    w.image = workspace_thumbnail(night, dir);
  } else if (!timed_out && code == 0) {
    w.error = "no index.html in " + night.rel(dir);
  } else {
    w.error = failure_message(code, timed_out, seconds, night.out / w.log);
  }
  return w;
}

// What a finished child produced.
report::NightlyRun collect_run(const SceneJob& job, const NightLayout& night, int wait_status,
                               bool timed_out, double seconds, const std::string& golden_dir) {
  report::NightlyRun r;
  r.scene = job.name;
  r.source = job.file.string();
  r.seconds = seconds;
  r.log = night.rel(NightLayout::log_of(ChildKind::Run, job));
  r.exit_code = exit_code_of(wait_status);
  const std::string run_dir = "runs/" + job.name;
  // Only a run that exited 0 or 1 wrote this night's report
  if (!timed_out && (r.exit_code == 0 || r.exit_code == 1)) {
    auto summary = report::parse_run_summary(read_text(night.path(run_dir + "/summary.json")));
    if (summary.ok()) {
      const auto& s = summary.value();
      r.title = s.title;
      r.report = night.rel(run_dir + "/index.html");
      if (!s.poster.empty() && report::is_safe_relative_path(s.poster))
        r.poster = night.rel(run_dir + "/" + s.poster);
      r.metrics = report::key_metrics(s);
      r.paper = report::published_comparison(s);
      bool other_failed = false;
      for (const auto& o : s.checks.outcomes) {
        if (o.key == "golden") {
          r.golden.compared = true;
          r.golden.failing = o.value ? static_cast<int>(*o.value) : 0;
          // The check's unit is "of N frames" (app/stage_report.cpp)
          if (std::sscanf(o.unit.c_str(), "of %d", &r.golden.images) != 1) r.golden.images = 0;
          r.golden.golden_dir = golden_dir;
          r.golden.diff_page = night.rel(run_dir + "/golden-diff/index.html");
          if (!o.passed && !fs::exists(night.path(run_dir + "/golden-diff/index.html")))
            r.golden.diff_page.clear();
        } else if (!o.passed) {
          other_failed = true;
        }
      }
      other_failed = other_failed || !s.checks.notes.empty();
      const bool visual = r.golden.compared && r.golden.failing > 0;
      if (s.passed)
        r.status = "pass";
      else if (visual && !other_failed)
        r.status = "visual";
      else
        r.status = "fail";
      if (r.status == "visual")
        r.message = std::to_string(r.golden.failing) + " of " + std::to_string(r.golden.images) +
                    " golden frames differ from " + golden_dir;
      else if (r.status == "fail") {
        // Names each failing check, the golden frames' among them
        const std::string what = report::failed_checks(s.checks);
        r.message = !what.empty() ? "checks failed: " + what
                    : visual      ? "checks failed; golden frames differ"
                                  : "checks failed";
      }
      return r;
    }
    r.status = "error";
    r.message = "no readable summary.json: " + summary.error().message;
    return r;
  }
  r.status = "error";
  r.message = failure_message(r.exit_code, timed_out, seconds, night.out / r.log);
  return r;
}

// Sends `sig` to every child's process group, waits up to `grace` for them, then SIGKILLs the
// rest; reaps all of them and removes their staging folders.
void stop_children(std::vector<Child>& running, int sig, std::chrono::milliseconds grace) {
  for (const auto& c : running) ::kill(-c.pid, sig);
  const auto deadline = std::chrono::steady_clock::now() + grace;
  while (!running.empty()) {
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      const pid_t done = ::waitpid(it->pid, &status, WNOHANG);
      if (done == it->pid || (done < 0 && errno == ECHILD)) {
        ::kill(-it->pid, SIGKILL);  // anything the child left in its group
        remove_staging_of(it->dir, it->pid);
        it = running.erase(it);
      } else {
        ++it;
      }
    }
    if (running.empty()) break;
    if (std::chrono::steady_clock::now() > deadline)
      for (const auto& c : running) ::kill(-c.pid, SIGKILL);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

// Runs every job, at most `jobs` children at a time: every scene's run, then (with
// --workspace-samples > 0) the workspace report of every scene with a robot; results in job
// order. On SIGINT / SIGTERM every child gets the signal, is reaped and its staging folder
// removed; then returns the signal number in *interrupted (results are then incomplete).
Result<std::vector<report::NightlyRun>> run_all(const std::vector<SceneJob>& scenes,
                                                const NightLayout& night, const NightlyOptions& opt,
                                                int jobs, int* interrupted) {
  std::vector<report::NightlyRun> results(scenes.size());
  std::vector<report::NightlyWorkspace> workspaces(scenes.size());
  // The children to start, in order: the runs first (they carry the verdicts and take longest)
  std::vector<std::pair<std::size_t, ChildKind>> queue;
  for (std::size_t i = 0; i < scenes.size(); ++i) queue.emplace_back(i, ChildKind::Run);
  if (opt.workspace_samples > 0)
    for (std::size_t i = 0; i < scenes.size(); ++i)
      if (scenes[i].has_robot) queue.emplace_back(i, ChildKind::Workspace);
  std::vector<Child> running;
  std::size_t next = 0;
  *interrupted = 0;
  SignalForwarding forwarding;
  while (next < queue.size() || !running.empty()) {
    if (g_signal != 0) {
      *interrupted = g_signal;
      stop_children(running, g_signal, std::chrono::milliseconds(5000));
      return results;
    }
    // Start children up to the limit
    while (next < queue.size() && static_cast<int>(running.size()) < jobs) {
      const auto [index, kind] = queue[next];
      const auto& job = scenes[index];
      const fs::path dir = night.path(NightLayout::dir_of(kind, job));
      std::vector<std::string> args = {"softik", kind == ChildKind::Run ? "run" : "workspace",
                                       job.file.string(), "-o", dir.string()};
      if (kind == ChildKind::Workspace) {
        // One thread: the child is one of --jobs (its results do not depend on the count).
        // kNightlyWorkspaceRows rows: the CSV is the report's bulk on disk, kept for --keep nights.
        args.insert(args.end(), {"--samples", std::to_string(opt.workspace_samples), "--threads",
                                 "1", "--rows", std::to_string(kNightlyWorkspaceRows)});
      } else if (!opt.golden.empty() && !job.scene_name.empty() &&
                 fs::is_directory(fs::path(opt.golden) / job.scene_name)) {
        args.insert(args.end(), {"--golden", (fs::path(opt.golden) / job.scene_name).string()});
        if (opt.golden_max_diff_pixels)
          args.insert(args.end(),
                      {"--golden-max-diff-pixels", std::to_string(*opt.golden_max_diff_pixels)});
      }
      auto pid = spawn_run(args, night.path(NightLayout::log_of(kind, job)), job.file.string());
      if (!pid.ok()) {
        stop_children(running, SIGTERM, std::chrono::milliseconds(5000));
        return pid.error();
      }
      running.push_back({pid.value(), index, kind, dir, std::chrono::steady_clock::now(), false});
      ++next;
    }
    // Reap finished children; kill the ones over time (their whole group)
    bool reaped = false;
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      const pid_t done = ::waitpid(it->pid, &status, WNOHANG);
      const double sec =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - it->start).count();
      if (done == it->pid) {
        const SceneJob& job = scenes[it->index];
        ::kill(-it->pid, SIGKILL);  // grandchildren, if any
        if (it->timed_out || !WIFEXITED(status)) remove_staging_of(it->dir, it->pid);
        if (it->kind == ChildKind::Workspace) {
          workspaces[it->index] = collect_workspace(job, night, status, it->timed_out, sec);
          it = running.erase(it);
          reaped = true;
          continue;
        }
        std::string golden;
        if (!opt.golden.empty() && !job.scene_name.empty())
          golden = (fs::path(opt.golden) / job.scene_name).string();
        results[it->index] = collect_run(job, night, status, it->timed_out, sec, golden);
        if (!opt.golden.empty() && results[it->index].status == "pass" &&
            !results[it->index].golden.compared) {
          // --golden without this scene's golden folder: a visual regression (nothing to compare)
          results[it->index].status = "visual";
          results[it->index].message =
              "no golden frames " + (golden.empty() ? opt.golden + "/<name>" : golden) +
              " (make them with softik run SCENE --golden DIR/<name> --update-golden)";
        }
        it = running.erase(it);
        reaped = true;
        continue;
      }
      if (!it->timed_out && sec > opt.timeout_s) {
        ::kill(-it->pid, SIGKILL);
        it->timed_out = true;
      }
      ++it;
    }
    if (!reaped) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (std::size_t i = 0; i < scenes.size(); ++i) results[i].workspace = workspaces[i];
  return results;
}

// [results] ---------------------------------------------------------------------------------

// Night folders to keep: the last `keep` nights of the history (in file order) plus tonight.
std::set<std::string> nights_to_keep(const std::vector<report::HistoryEntry>& history,
                                     const std::string& tonight, int keep) {
  std::vector<std::string> order;
  for (const auto& e : history)
    if (std::find(order.begin(), order.end(), e.night) == order.end()) order.push_back(e.night);
  std::erase(order, tonight);
  order.push_back(tonight);
  std::set<std::string> folders;
  for (std::size_t i = order.size() > static_cast<std::size_t>(keep) ? order.size() - keep : 0;
       i < order.size(); ++i)
    folders.insert(report::night_folder(order[i]));
  return folders;
}

// Removes nights/<folder> (only softik-written ones) not in `keep`; returns the folders left.
std::set<std::string> prune_nights(const fs::path& out, const std::set<std::string>& keep) {
  std::set<std::string> left;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out / "nights", ec)) {
    const std::string name = e.path().filename().string();
    if (!e.is_directory()) continue;
    if (!keep.count(name) && fs::exists(e.path() / kNightMarker))
      fs::remove_all(e.path(), ec);
    else
      left.insert(name);
  }
  return left;
}

// Regressions, nightly.json, junit.xml, history.jsonl (appended), the pages; prunes old nights.
Status write_nightly(report::NightlyResult& result, const fs::path& out, int keep) {
  const fs::path history_file = out / "history.jsonl";
  report::detect_regressions(result, report::read_history(history_file));
  if (auto s = write_file_atomic(out / "nightly.json", report::nightly_json(result)); !s.ok())
    return s;
  if (auto s = write_file_atomic(out / "junit.xml", report::nightly_junit(result)); !s.ok())
    return s;
  if (auto s = report::append_history(history_file, report::history_entries(result)); !s.ok())
    return s;
  const auto history = report::read_history(history_file);
  const auto kept = prune_nights(out, nights_to_keep(history, result.night, keep));
  auto html = report::render_nightly_index(result, history);
  if (!html.ok()) return html.error();
  auto pages = report::render_history_pages(result, history, kept);
  if (!pages.ok()) return pages.error();
  for (const auto& p : pages.value()) {
    std::error_code ec;
    fs::create_directories((out / p.path).parent_path(), ec);
    if (auto s = write_file_atomic(out / p.path, p.html); !s.ok()) return s;
  }
  if (auto s = write_file_atomic(out / "report.css", report::report_stylesheet()); !s.ok())
    return s;
  if (auto s = write_file_atomic(out / "nightly.css", report::nightly_stylesheet()); !s.ok())
    return s;
  return write_file_atomic(out / "index.html", html.value());
}

int finish(report::NightlyResult& result, const fs::path& out, int keep) {
  if (auto s = write_nightly(result, out, keep); !s.ok()) return report_error(s.error());
  for (const auto& r : result.runs) {
    if (r.status != "pass")
      std::cerr << "softik: nightly: " << r.scene << ": " << r.status << ": " << r.message << "\n";
    for (const auto& g : r.regressions)
      std::cerr << "softik: nightly: " << r.scene << ": regression: " << g.text << "\n";
  }
  std::cerr << "softik: nightly: " << (result.runs.size() - result.failed()) << " of "
            << result.runs.size() << " passed, " << result.regressions() << " regressions, in "
            << report::format_number(result.seconds) << " s\n";
  std::cout << (out / "index.html").string() << std::endl;
  return result.exit_code();
}

Status check_common(const NightlyOptions& opt) {
  if (opt.keep < 1)
    return invalid_input("--keep " + std::to_string(opt.keep) + ": expected at least 1 night");
  return Status::success();
}

int run_nightly(const NightlyOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  if (opt.out.empty()) return report_error(invalid_input("nightly: -o OUT is required"));
  if (auto s = check_common(opt); !s.ok()) return report_error(s.error());
  int shard_k = 1, shard_n = 1;
  if (!opt.shard.empty() && !parse_shard(opt.shard, &shard_k, &shard_n))
    return report_error(invalid_input("--shard " + opt.shard + ": expected K/N with 1 <= K <= N"));
  if (!opt.night.empty() && !report::is_valid_night_label(opt.night))
    return report_error(invalid_input("--night " + opt.night +
                                      ": expected 1..64 characters of [A-Za-z0-9._:+-], "
                                      "starting with a letter or digit"));
  if (opt.workspace_samples != 0 && (opt.workspace_samples < kMinWorkspaceSamples ||
                                     opt.workspace_samples > kMaxWorkspaceSamples))
    return report_error(invalid_input(
        "--workspace-samples " + std::to_string(opt.workspace_samples) + ": expected 0 (no " +
        "workspace reports) or " + std::to_string(kMinWorkspaceSamples) + ".." +
        std::to_string(kMaxWorkspaceSamples) + " (softik workspace --samples)"));
  std::error_code ec;
  if (!opt.golden.empty() && !fs::is_directory(opt.golden, ec))
    return report_error(invalid_input("--golden " + opt.golden +
                                      ": no such folder (it holds one folder of golden "
                                      "frames per scene name)"));
  auto scenes_r = collect_scenes(opt.paths);
  if (!scenes_r.ok()) return report_error(scenes_r.error());
  const fs::path out = opt.out;
  if (auto s = check_out(out); !s.ok()) return report_error(s.error());

  report::NightlyResult result;
  result.night = opt.night.empty() ? utc_now_iso_ms() : opt.night;
  result.folder = report::night_folder(result.night);
  result.revision = kGitRevision;
  result.version = kVersion;
  result.shard = opt.shard;
  result.fail_on_regression = opt.fail_on_regression;
  // The whole list (what --merge checks), then this shard's slice of it
  std::vector<SceneJob> scenes;
  for (std::size_t i = 0; i < scenes_r.value().size(); ++i) {
    const SceneJob& job = scenes_r.value()[i];
    result.scenes.push_back({job.file.string(), job.name});
    if (static_cast<int>(i % shard_n) == shard_k - 1) scenes.push_back(job);
  }
  if (auto s = prepare_out(out, result.folder); !s.ok()) return report_error(s.error());
  const int jobs = opt.jobs > 0 ? opt.jobs : std::max(1u, std::thread::hardware_concurrency());
  int interrupted = 0;
  auto runs = run_all(scenes, {out, result.folder}, opt, jobs, &interrupted);
  if (!runs.ok()) return report_error(runs.error());
  if (interrupted != 0) {
    // Nothing of an interrupted night is recorded; die of the same signal, as a shell expects
    std::cerr << "softik: nightly: " << strsignal(interrupted)
              << ": children stopped, night not recorded\n";
    std::signal(interrupted, SIG_DFL);
    std::raise(interrupted);
    return 128 + interrupted;
  }
  result.runs = std::move(runs).value();
  std::sort(result.runs.begin(), result.runs.end(),
            [](const auto& a, const auto& b) { return a.scene < b.scene; });
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return finish(result, out, opt.keep);
}

// [merge] -----------------------------------------------------------------------------------

// Copies a folder tree, replacing `to` (only when it is absent or softik-written).
Status replace_tree(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  if (fs::exists(to, ec)) {
    if (!fs::exists(to / kOutputMarker, ec))
      return invalid_input(to.string() + ": exists and was not written by softik");
    fs::remove_all(to, ec);
  }
  fs::create_directories(to.parent_path(), ec);
  fs::copy(from, to, fs::copy_options::recursive, ec);
  if (ec)
    return runtime_error("cannot copy " + from.string() + " to " + to.string() + ": " +
                         ec.message());
  return Status::success();
}

// Whether `inner` is `outer` or lies inside it (both made absolute and normal, symlinks resolved
// where they exist).
bool is_within(const fs::path& inner, const fs::path& outer) {
  std::error_code ec;
  const fs::path a = fs::weakly_canonical(fs::absolute(inner, ec), ec);
  const fs::path b = fs::weakly_canonical(fs::absolute(outer, ec), ec);
  auto ai = a.begin();
  for (auto bi = b.begin(); bi != b.end(); ++bi, ++ai) {
    if (bi->empty()) continue;  // a trailing separator
    if (ai == a.end() || *ai != *bi) return false;
  }
  return true;
}

int merge_nightly(const NightlyOptions& opt) {
  if (auto s = check_common(opt); !s.ok()) return report_error(s.error());
  std::vector<std::string> paths = opt.paths;
  std::string out_text = opt.out;
  if (out_text.empty()) {
    if (paths.empty())
      return report_error(invalid_input("nightly --merge: expected OUT SHARD_DIRS..."));
    out_text = paths.front();
    paths.erase(paths.begin());
  }
  if (paths.empty()) return report_error(invalid_input("nightly --merge: no shard folders given"));
  const fs::path out = out_text;
  // Inputs are only ever read: OUT may not be one of them, lie inside one or hold one
  for (std::size_t i = 0; i < paths.size(); ++i) {
    if (is_within(out, paths[i]))
      return report_error(invalid_input(
          "nightly --merge: OUT " + out_text + " is " +
          (is_within(paths[i], out) ? "the shard folder " : "inside the shard folder ") + paths[i] +
          "; merge into a folder of its own"));
    if (is_within(paths[i], out))
      return report_error(invalid_input("nightly --merge: shard folder " + paths[i] +
                                        " lies inside OUT " + out_text +
                                        "; merge into a folder of its own"));
    for (std::size_t j = 0; j < i; ++j)
      if (is_within(paths[i], paths[j]) && is_within(paths[j], paths[i]))
        return report_error(
            invalid_input("nightly --merge: shard folder " + paths[i] + " is given twice"));
  }
  // Read and check every shard first: bad input changes nothing
  std::vector<report::NightlyResult> shards;
  std::map<int, std::size_t> shard_of_k;
  int shard_n = 0;
  std::set<std::string> seen;
  for (const auto& p : paths) {
    const fs::path file = fs::path(p) / "nightly.json";
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
      return report_error(invalid_input(file.string() + ": no such file (not a nightly folder)"));
    auto r = report::parse_nightly_json(read_text(file));
    if (!r.ok()) return report_error(invalid_input(file.string() + ": " + r.error().message));
    const report::NightlyResult& s = r.value();
    if (s.scenes.empty())
      return report_error(invalid_input(
          file.string() + ": no scene list (written by an older softik); run the shards again"));
    if (!shards.empty()) {
      const report::NightlyResult& first = shards.front();
      if (s.night != first.night)
        return report_error(invalid_input(
            "nightly --merge: shards of different nights: " + first.night + " (" + paths.front() +
            ") and " + s.night + " (" + p + "); give every shard the same --night"));
      auto same_list = [](const auto& a, const auto& b) {
        return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const auto& x, const auto& y) {
          return x.source == y.source && x.name == y.name;
        });
      };
      if (!same_list(s.scenes, first.scenes))
        return report_error(
            invalid_input("nightly --merge: " + p + " was run on a different scene list (" +
                          std::to_string(s.scenes.size()) + " scenes) than " + paths.front() +
                          " (" + std::to_string(first.scenes.size()) + " scenes)"));
    }
    int k = 1, n = 1;
    if (!s.shard.empty() && !parse_shard(s.shard, &k, &n))
      return report_error(invalid_input(file.string() + ": shard \"" + s.shard + "\" is not K/N"));
    if (shard_n == 0) shard_n = n;
    if (n != shard_n)
      return report_error(invalid_input("nightly --merge: " + p + " is shard " + std::to_string(k) +
                                        "/" + std::to_string(n) + ", the others are of " +
                                        std::to_string(shard_n)));
    if (shard_of_k.count(k))
      return report_error(invalid_input("nightly --merge: " + p + " and " + paths[shard_of_k[k]] +
                                        " are both shard " + std::to_string(k) + "/" +
                                        std::to_string(n)));
    shard_of_k[k] = shards.size();
    for (const auto& run : s.runs)
      if (!seen.insert(run.scene).second)
        return report_error(
            invalid_input(file.string() + ": scene " + run.scene + " is in more than one shard"));
    shards.push_back(std::move(r).value());
  }
  const report::NightlyResult& first = shards.front();
  if (auto s = prepare_out(out, first.folder); !s.ok()) return report_error(s.error());
  report::NightlyResult merged;
  merged.night = first.night;
  merged.folder = first.folder;
  merged.revision = first.revision;
  merged.version = first.version;
  merged.scenes = first.scenes;
  merged.fail_on_regression = opt.fail_on_regression;
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const fs::path dir = paths[i];
    merged.seconds = std::max(merged.seconds, shards[i].seconds);
    if (shards[i].revision != merged.revision)
      merged.notes.push_back("shard " + shards[i].shard + " was built from revision " +
                             shards[i].revision + ", not " + merged.revision);
    for (const auto& run : shards[i].runs) {
      std::error_code ec;
      // The run folder and its sibling, the workspace report, where the shard made them
      const std::pair<const char*, bool> folders[] = {
          {"/runs/", !run.report.empty()}, {"/workspace/", !run.workspace.report.empty()}};
      for (const auto& [kind, made] : folders) {
        const std::string sub = "nights/" + shards[i].folder + kind + run.scene;
        if (made && fs::is_directory(dir / sub, ec))
          if (auto s = replace_tree(dir / sub, out / sub); !s.ok()) return report_error(s.error());
      }
      for (const std::string& log : {run.log, run.workspace.log}) {
        if (log.empty() || !report::is_safe_relative_path(log) ||
            !fs::is_regular_file(dir / log, ec))
          continue;
        fs::create_directories((out / log).parent_path(), ec);
        fs::copy_file(dir / log, out / log, fs::copy_options::overwrite_existing, ec);
      }
      merged.runs.push_back(run);
    }
  }
  // A missing shard: its scenes are errors of tonight (from the recorded scene list)
  for (int k = 1; k <= shard_n; ++k) {
    if (shard_of_k.count(k)) continue;
    const std::string label = std::to_string(k) + "/" + std::to_string(shard_n);
    merged.missing_shards.push_back(label);
    for (std::size_t i = 0; i < merged.scenes.size(); ++i) {
      if (static_cast<int>(i % shard_n) != k - 1) continue;
      report::NightlyRun run;
      run.scene = merged.scenes[i].name;
      run.source = merged.scenes[i].source;
      run.status = "error";
      run.exit_code = -1;
      run.message = "shard " + label + " missing: not run or not given to --merge";
      merged.runs.push_back(std::move(run));
    }
  }
  std::sort(merged.runs.begin(), merged.runs.end(),
            [](const auto& a, const auto& b) { return a.scene < b.scene; });
  return finish(merged, out, opt.keep);
}

}  // namespace

// [command] ---------------------------------------------------------------------------------

void add_nightly_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<NightlyOptions>();
  auto* cmd = app.add_subcommand(
      "nightly",
      "run many scenes in parallel, each with its workspace report, and write a nightly index with "
      "trends, regressions and junit.xml "
      "(exit 0 all pass, 1 any failed or, with --fail-on-regression, regressed, 2 invalid input)");
  cmd->add_option("paths", opt->paths,
                  "scene files and folders (searched for *.toml); with --merge: OUT SHARD_DIRS...");
  cmd->add_option("-o,--out,--output", opt->out,
                  "nightly folder (index.html, nightly.json, junit.xml, history.jsonl, nights/)");
  cmd->add_option("-j,--jobs", opt->jobs,
                  "children at once, runs and workspace reports (default: number of cores)")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--shard", opt->shard,
                  "run only slice K of N of the sorted scene list (index % N == K-1)");
  cmd->add_option("--night", opt->night,
                  "night label in the history (default: the UTC start time)");
  cmd->add_option("--timeout", opt->timeout_s,
                  "seconds before a scene's run or workspace child is killed")
      ->check(positive_number("a number of seconds"));
  cmd->add_option("--keep", opt->keep,
                  "nights whose run folders are kept in nights/ (older ones are pruned)")
      ->capture_default_str();
  cmd->add_option("--golden", opt->golden,
                  "compare each scene's frames with DIR/<scene name>/ (softik run --golden)");
  cmd->add_option("--golden-max-diff-pixels", opt->golden_max_diff_pixels,
                  "a golden frame passes with at most N differing pixels (default 0)")
      ->check(non_negative_count("a pixel count"));
  cmd->add_option("--workspace-samples", opt->workspace_samples,
                  "configurations each scene's workspace report samples, 1000..100000000 (softik "
                  "workspace --samples, into nights/<night>/workspace/<name>/); 0: no workspace "
                  "reports")
      ->capture_default_str();
  cmd->add_flag("--fail-on-regression", opt->fail_on_regression, "exit 1 when a metric regressed");
  cmd->add_flag("--merge", opt->merge,
                "combine shard folders: softik nightly --merge OUT SHARD_DIRS...");
  cmd->callback(
      [opt, &exit_code] { exit_code = opt->merge ? merge_nightly(*opt) : run_nightly(*opt); });
}

}  // namespace softik::app
