// The documented Slurm workflow of `softik nightly` (docs/nightly.md, docs/slurm/) run on a real
// single-node Slurm (local_slurm.hpp): docs/slurm/submit-nightly.sh submits
// docs/slurm/nightly.sbatch as a 3-task array over small scenes and the merge after it (afterany).
// The merged night must equal an unsharded `softik nightly` of the same scenes, run for run; a
// crashing scene, a cancelled task and shards that do not belong together must show in the merge's
// page and exit code.
//
// Every night is submitted at the start (the cluster works them in parallel on this machine's
// cores); each test then waits for its jobs. Sections: [scenes] [files] [pages] [cluster] [tests]
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "local_slurm.hpp"
#include "tests/app/cli_support.hpp"

namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using softik::test::LocalSlurm;
using softik::test::run_shell;
using softik::test::SlurmJob;

constexpr double kJobTimeoutS = 150.0;

std::string q(const std::string& s) { return "'" + s + "'"; }
std::string q(const fs::path& p) { return q(p.string()); }

// [scenes] ----------------------------------------------------------------------------------

// A one-segment scene of about a second with a 96x64 video. `trajectory` and `extra` are TOML.
std::string scene(const std::string& name, const std::string& trajectory,
                  const std::string& extra = "",
                  const std::string& render = "width = 96\nheight = 64\nfps = 8\n") {
  return "name = \"" + name + "\"\ntitle = \"Slurm test " + name + "\"\n" +
         "[robot]\ndimension = 3\nlinks = 6\n"
         "[[robot.segments]]\nlength_mm = 64.4\nextension_mm = [-6.44, 6.44]\nbending_deg = [0.0, 140.0]\n" +
         "[trajectory]\n" + trajectory + "[render]\n" + render + "msaa = 1\n" + extra;
}

// Six scenes with different results: four passes (one with a closed loop and published numbers),
// one that fails its checks. Sorted a..f, so with 3 shards: 1/3 = a d, 2/3 = b e, 3/3 = c f.
void write_scenes(const fs::path& dir, bool slow_b = false) {
  fs::create_directories(dir);
  const std::string checks = "[checks]\nmax_ik_error_mm = 1e-6\n";
  std::ofstream(dir / "a.toml") << scene("a", "kind = \"flower\"\npoints = 8\nduration_s = 0.5\n",
                                         checks);
  // b: in the cancelled-while-running night a 640x480 video of 20 s (~10 s of work) keeps task 2/3
  // busy
  std::ofstream(dir / "b.toml")
      << (slow_b ? scene("b", "kind = \"circle\"\npoints = 12\nduration_s = 20.0\n", checks,
                         "width = 640\nheight = 480\nfps = 30\n")
                 : scene("b", "kind = \"circle\"\npoints = 12\nduration_s = 0.5\n", checks));
  std::ofstream(dir / "c.toml") << scene("c", "kind = \"line\"\npoints = 10\nduration_s = 0.5\n",
                                         checks);
  std::ofstream(dir / "d.toml") << scene(
      // on the dome the tip reaches at rest length (the authors' actuator barely extends)
      "d",
      "kind = \"circle\"\npoints = 20\nduration_s = 1.0\nradius_mm = 15.0\ncentre_mm = [0.0, 0.0, 62.01]\n",
      "[dynamics]\nrate_hz = 250.0\nstart = \"reference\"\n[controller]\nmode = \"model\"\nkp = 400.0\nkv = 40.0\n"
      "reference_rates = true\nfeedforward = \"full\"\n[actuator]\nkind = \"bellows\"\n" +
          checks +
          "max_tracking_error_pct = 5.0\n[published]\nsource = \"made up for this test\"\nmean_ik_error_mm = 8.41e-6\n");
  // e: an IK error of 1e-15 mm is out of reach (ours is ~1e-10): fails its checks, exit 1
  std::ofstream(dir / "e.toml") << scene("e", "kind = \"flower\"\npoints = 10\nduration_s = 0.5\n",
                                         "[checks]\nmax_ik_error_mm = 1e-15\n");
  std::ofstream(dir / "f.toml") << scene(
      "f",
      "kind = \"helix\"\npoints = 9\nduration_s = 0.5\nradius_mm = 5.0\ncentre_mm = [0.0, 0.0, 58.0]\n",
      checks);
}

// A scene file that makes `softik run` crash: a table header 50,000 levels deep (toml++ recursion,
// issue 15 item 2). Once the loader refuses it, it is a clean exit 2; either way the run fails.
void write_crashing_scene(const fs::path& file) {
  std::string header = "[a";
  for (int i = 1; i < 50000; ++i) header += ".a";
  std::ofstream(file) << header << "]\n";
}

// [files] -----------------------------------------------------------------------------------

using softik::test::read_file;
std::string read(const fs::path& f) { return read_file(f); }

json read_json(const fs::path& f) {
  const std::string text = read(f);
  return json::parse(text, nullptr, false);
}

std::vector<json> read_jsonl(const fs::path& f) {
  std::vector<json> lines;
  std::istringstream in(read(f));
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) lines.push_back(json::parse(l, nullptr, false));
  return lines;
}

// Files under a folder, relative, sorted.
std::vector<std::string> tree(const fs::path& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec);
       !ec && it != fs::recursive_directory_iterator(); ++it)
    if (it->is_regular_file()) files.push_back(fs::relative(it->path(), dir).string());
  std::sort(files.begin(), files.end());
  return files;
}

// Whether a file of this name lies anywhere under `dir` (a run's log: logs/ or
// nights/<night>/logs/).
bool has_file(const fs::path& dir, const std::string& name) {
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec);
       !ec && it != fs::recursive_directory_iterator(); ++it)
    if (it->path().filename() == name) return true;
  return false;
}

// Timings differ run to run; everything else a run reports is deterministic.
bool is_timing(const std::string& key) {
  for (const char* t : {"seconds", "ms_per", "_time", "time_", "wall", "_us", "_ms"})
    if (key.find(t) != std::string::npos) return true;
  return false;
}

json without_timings(json j) {
  if (j.is_object()) {
    json out = json::object();
    for (auto it = j.begin(); it != j.end(); ++it)
      if (!is_timing(it.key())) out[it.key()] = without_timings(it.value());
    return out;
  }
  if (j.is_array()) {
    json out = json::array();
    for (const auto& v : j) out.push_back(without_timings(v));
    return out;
  }
  return j;
}

// [pages] -----------------------------------------------------------------------------------

// One run's row of a nightly index.html: <tr ... data-scene="X" data-status="Y"> and its cells.
struct PageRow {
  std::string scene, status;
  std::vector<std::string> cells;  // inner HTML of each <td>; timing columns left out, "N s" masked
};

struct Page {
  std::string badge, summary;
  std::vector<PageRow> rows;
};

std::string between(const std::string& text, std::size_t from, const std::string& open_end,
                    const std::string& close, std::size_t* end = nullptr) {
  const auto a = text.find(open_end, from);
  if (a == std::string::npos) return "";
  const auto b = text.find(close, a + open_end.size());
  if (b == std::string::npos) return "";
  if (end) *end = b + close.size();
  return text.substr(a + open_end.size(), b - a - open_end.size());
}

std::string attribute(const std::string& tag, const std::string& name) {
  return between(tag, 0, name + "=\"", "\"");
}

// The element with id="X": its text up to the closing tag.
std::string element_by_id(const std::string& html, const std::string& id) {
  const auto at = html.find("id=\"" + id + "\"");
  if (at == std::string::npos) return "";
  const auto gt = html.find('>', at);
  const auto lt = html.find('<', gt);
  return gt == std::string::npos || lt == std::string::npos ? "" : html.substr(gt + 1, lt - gt - 1);
}

Page parse_page(const std::string& html) {
  Page page;
  page.badge = element_by_id(html, "badge");
  page.summary = element_by_id(html, "summary");
  // Column labels, to drop the timing columns (IK time per point, run time, wall)
  std::vector<bool> timing;
  const std::string head = between(html, 0, "<thead>", "</thead>");
  for (std::size_t at = 0; (at = head.find("<th", at)) != std::string::npos;) {
    std::size_t end = 0;
    const std::string label = between(head, at, ">", "</th>", &end);
    timing.push_back(label.find("time") != std::string::npos ||
                     label.find("wall") != std::string::npos);
    at = end;
  }
  for (std::size_t at = 0; (at = html.find("<tr", at)) != std::string::npos;) {
    const auto gt = html.find('>', at);
    const std::string tag = html.substr(at, gt - at);
    const auto row_end = html.find("</tr>", gt);
    at = gt;
    if (tag.find("data-scene=") == std::string::npos || row_end == std::string::npos) continue;
    PageRow row{attribute(tag, "data-scene"), attribute(tag, "data-status"), {}};
    const std::string body = html.substr(gt + 1, row_end - gt - 1);
    std::size_t column = 0;
    for (std::size_t c = 0; (c = body.find("<td", c)) != std::string::npos; ++column) {
      std::size_t end = 0;
      const std::string cell = between(body, c, ">", "</td>", &end);
      // A wall time inside another cell ("wall 0.86 s") is a timing too
      static const std::regex seconds("[0-9][0-9.e+-]* s\\b");
      if (column >= timing.size() || !timing[column])
        row.cells.push_back(std::regex_replace(cell, seconds, "# s"));
      c = end;
    }
    page.rows.push_back(row);
  }
  return page;
}

const PageRow* row_of(const Page& page, const std::string& scene) {
  for (const auto& r : page.rows)
    if (r.scene == scene) return &r;
  return nullptr;
}

// [cluster] ---------------------------------------------------------------------------------

// One night submitted with docs/slurm/submit-nightly.sh in its own folder (scenes/ beside it).
struct Night {
  fs::path dir;
  std::string label;
  std::string array, merge;  // job ids
  std::string submit_output;
  fs::path shard(int k) const { return dir / "shards" / label / std::to_string(k); }
  fs::path out() const { return dir / "nightly-out"; }
};

class SlurmNightly : public ::testing::Test {
 protected:
  static void SetUpTestSuite();
  static void TearDownTestSuite() {
    if (cluster_) cluster_->stop();
    cluster_.reset();
  }
  void SetUp() override {
    if (!cluster_) {
      if (require_)
        FAIL() << "SOFTIK_REQUIRE_SLURM is set and the cluster did not start: " << why_not_;
      GTEST_SKIP() << why_not_;
    }
  }

  // Waits for a job's tasks to end (fails the test on a timeout, with the job's output).
  static std::vector<SlurmJob> wait(const Night& n, const std::string& job) {
    auto tasks = cluster_->wait_ended(job, kJobTimeoutS);
    if (tasks.empty()) {
      ADD_FAILURE() << "job " << job << " of night " << n.label << " did not end within "
                    << kJobTimeoutS << " s; "
                    << "squeue:\n"
                    << run_shell(cluster_->env() + " squeue 2>&1").out;
    }
    return tasks;
  }
  static std::string job_output(const Night& n, const std::string& file_glob) {
    return run_shell("cat " + q(n.dir) + "/" + file_glob + " 2>/dev/null").out;
  }

  static std::unique_ptr<LocalSlurm> cluster_;
  static std::string why_not_;
  static bool require_;
  static fs::path root_;
  static Night full_, crash_, cancelled_, killed_, other_list_;
  static std::string refused_night_job_, refused_list_job_;
  static std::string killed_cancel_;  // scancel's output, or why it was not sent
};

std::unique_ptr<LocalSlurm> SlurmNightly::cluster_;
std::string SlurmNightly::why_not_;
bool SlurmNightly::require_ = false;
fs::path SlurmNightly::root_;
Night SlurmNightly::full_, SlurmNightly::crash_, SlurmNightly::cancelled_, SlurmNightly::killed_,
    SlurmNightly::other_list_;
std::string SlurmNightly::refused_night_job_, SlurmNightly::refused_list_job_,
    SlurmNightly::killed_cancel_;

// Runs the repository's submit script in the night's folder with extra sbatch options.
bool submit(const LocalSlurm& cluster, Night* n, const std::string& sbatch_options) {
  const fs::path script = fs::path(SOFTIK_SOURCE_DIR) / "docs/slurm/submit-nightly.sh";
  const auto r = run_shell("cd " + q(n->dir) + " && " + cluster.env() + " NIGHT=" + q(n->label) +
                           " bash " + q(script) + " " + sbatch_options + " 2>&1");
  n->submit_output = r.out;
  std::smatch m;
  if (r.code != 0 ||
      !std::regex_search(r.out, m, std::regex("array job ([0-9]+), merge job ([0-9]+)")))
    return false;
  n->array = m[1];
  n->merge = m[2];
  return true;
}

// A merge submitted as its own job after `after` (afterany): its job id, or "".
std::string submit_merge(const LocalSlurm& cluster, const fs::path& dir, const std::string& after,
                         const fs::path& out, const std::vector<fs::path>& shards) {
  std::string wrap = "softik nightly --merge " + out.string();
  for (const auto& s : shards) wrap += " " + s.string();
  const auto r = run_shell("cd " + q(dir) + " && " + cluster.env() +
                           " sbatch --parsable --dependency=afterany:" + after + " --output=" +
                           q(out.string() + ".slurm.out") + " --wrap " + q(wrap) + " 2>&1");
  std::string id = r.out.substr(0, r.out.find_first_of(";\n"));
  return r.code == 0 ? id : "";
}

void SlurmNightly::SetUpTestSuite() {
  require_ = std::getenv("SOFTIK_REQUIRE_SLURM") &&
             std::string(std::getenv("SOFTIK_REQUIRE_SLURM")) == "1";
  root_ = fs::path(SOFTIK_TEST_TMP) / "slurm";
  fs::remove_all(root_);
  fs::create_directories(root_);
  const auto t0 = std::chrono::steady_clock::now();
  cluster_ = LocalSlurm::start(root_ / "daemon-logs", &why_not_);
  std::cout << "slurm: cluster of " << (cluster_ ? cluster_->cpus() : 0) << " CPUs "
            << (cluster_ ? "up" : "not up") << " after "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s"
            << std::endl;
  if (!cluster_) {
    // ctest's SKIP_REGULAR_EXPRESSION (tests/slurm/CMakeLists.txt) turns this line into a skip
    std::cout << "softik slurm test skipped: " << why_not_ << std::endl;
    return;
  }
  // The jobs find `softik` on PATH, as the docs assume (sbatch --export=ALL)
  const std::string path =
      fs::path(SOFTIK_BINARY).parent_path().string() + ":" + std::getenv("PATH");
  ::setenv("PATH", path.c_str(), 1);
  // 1 CPU per task (the script asks for 2), so two of the three tasks run at once on 2 cores
  const std::string options = "--array=1-3 --cpus-per-task=1";
  auto prepare = [](Night* n, const std::string& name, const std::string& label) {
    n->dir = root_ / name;
    n->label = label;
  };
  prepare(&full_, "full", "n1");
  prepare(&crash_, "crash", "n1");
  prepare(&cancelled_, "cancelled", "n2");
  prepare(&killed_, "killed", "n3");
  write_scenes(full_.dir / "scenes");
  write_scenes(crash_.dir / "scenes");
  write_crashing_scene(crash_.dir / "scenes" /
                       "crash.toml");  // sorted a b c crash d e f: shard 1/3 = a crash f
  // First, so its task 2 starts at once; cancelled below once it runs (its folder then has no
  // nightly.json)
  write_scenes(killed_.dir / "scenes", /*slow_b=*/true);
  bool ok = submit(*cluster_, &killed_, options) && submit(*cluster_, &full_, options) &&
            submit(*cluster_, &crash_, options);
  if (ok) {
    // Task 2 cancelled before it starts: no folder at all
    write_scenes(cancelled_.dir / "scenes");
    ok = submit(*cluster_, &cancelled_, options + " --hold") &&
         run_shell(cluster_->env() + " scancel " + cancelled_.array + "_2").code == 0 &&
         run_shell(cluster_->env() + " scontrol release " + cancelled_.array).code == 0;
    // Shard 3/3 of another scene list (a..f and g: 3/3 is c f, as in n1): re-run alone, as a lab
    // re-runs a failed task (SHARDS keeps the shard count of the night)
    other_list_.dir = root_ / "other-list";
    other_list_.label = "n1";
    write_scenes(other_list_.dir / "scenes");
    std::ofstream(other_list_.dir / "scenes" / "g.toml")
        << scene("g", "kind = \"flower\"\npoints = 8\nduration_s = 0.5\n",
                 "[checks]\nmax_ik_error_mm = 1e-6\n");
    const auto r =
        run_shell("cd " + q(other_list_.dir) + " && " + cluster_->env() +
                  " SHARDS=3 sbatch --parsable --export=ALL,NIGHT=n1 --array=3 --cpus-per-task=1 " +
                  q(fs::path(SOFTIK_SOURCE_DIR) / "docs/slurm/nightly.sbatch") + " 2>&1");
    other_list_.array = r.out.substr(0, r.out.find_first_of(";\n"));
    ok = ok && r.code == 0;
    // Merges of shards that each look complete and disjoint but do not belong together: the
    // nights n1 and n2 over the same scenes, and n1 over two scene lists
    refused_night_job_ = submit_merge(*cluster_, root_, full_.array + ":" + cancelled_.array,
                                      root_ / "refused-night",
                                      {full_.shard(1), full_.shard(2), cancelled_.shard(3)});
    refused_list_job_ = submit_merge(*cluster_, root_, full_.array + ":" + other_list_.array,
                                     root_ / "refused-list",
                                     {full_.shard(1), full_.shard(2), other_list_.shard(3)});
    ok = ok && !refused_night_job_.empty() && !refused_list_job_.empty();
    // Cancel task 2 of the killed night once it has started b (a 10 s render): its log exists then
    const auto t0 = std::chrono::steady_clock::now();
    bool started = false;
    while (ok && !(started = has_file(killed_.shard(2), "b.log")) &&
           std::chrono::steady_clock::now() - t0 < std::chrono::seconds(90))
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    killed_cancel_ = started
                         ? run_shell(cluster_->env() + " scancel " + killed_.array + "_2 2>&1").out
                         : "task 2 never started b";
  }
  if (!ok) {
    // Not a skip: the cluster runs, so the workflow itself failed
    why_not_ = "submitting failed:\n" + full_.submit_output + crash_.submit_output +
               cancelled_.submit_output + killed_.submit_output;
    require_ = true;
    cluster_->stop();
    cluster_.reset();
  }
}

// [tests] -----------------------------------------------------------------------------------

TEST_F(SlurmNightly, ThreeArrayTasksAndTheirMergeEqualTheUnshardedNight) {
  // The same scenes, unsharded, from the same folder (so `source` reads scenes/x.toml in both)
  const auto single = run_shell("cd " + q(full_.dir) +
                                " && softik nightly scenes/ -o single --jobs 2 --night n1 2>&1");
  ASSERT_EQ(single.code, 1) << single.out;  // e fails its checks
  const auto tasks = wait(full_, full_.array);
  const auto merge = wait(full_, full_.merge);
  ASSERT_EQ(tasks.size(), 3u);
  for (const auto& t : tasks)
    EXPECT_TRUE(t.state == "COMPLETED" && t.exit_code == 0)
        << t.id << ": " << t.state << " " << t.exit_code << "\n"
        << job_output(full_, "slurm-*.out");
  ASSERT_EQ(merge.size(), 1u);
  EXPECT_EQ(merge[0].exit_code, 1) << "the merge exits like the unsharded night (1: e failed)\n"
                                   << job_output(full_, "slurm-" + full_.merge + ".out");

  // Each task ran its slice of the sorted list: index % 3 == K - 1
  const std::vector<std::vector<std::string>> slices = {{"a", "d"}, {"b", "e"}, {"c", "f"}};
  for (int k = 1; k <= 3; ++k) {
    const json shard = read_json(full_.shard(k) / "nightly.json");
    ASSERT_TRUE(shard.is_object()) << full_.shard(k);
    EXPECT_EQ(shard.value("shard", ""), std::to_string(k) + "/3");
    EXPECT_EQ(shard.value("night", ""), "n1");
    std::vector<std::string> names;
    for (const auto& r : shard["runs"]) names.push_back(r["scene"]);
    EXPECT_EQ(names, slices[k - 1]) << "shard " << k;
  }

  // nightly.json: run for run equal but for timings
  const fs::path one = full_.dir / "single", merged = full_.out();
  const json a = read_json(one / "nightly.json"), b = read_json(merged / "nightly.json");
  ASSERT_TRUE(a.is_object() && b.is_object());
  EXPECT_EQ(b["night"], "n1");
  EXPECT_EQ(a["revision"], b["revision"]);
  ASSERT_EQ(a["runs"].size(), 6u);
  ASSERT_EQ(b["runs"].size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    const json ra = without_timings(a["runs"][i]), rb = without_timings(b["runs"][i]);
    EXPECT_EQ(ra, rb) << "run " << i;
    // The runs' own verdicts, against what the scenes were written to do
    EXPECT_EQ(rb["status"], rb["scene"] == "e" ? "fail" : "pass") << rb.dump();
    EXPECT_FALSE(rb["metrics"].empty()) << rb.dump();
  }
  EXPECT_FALSE(b["runs"][3]["paper"].empty()) << "d's published numbers";

  // history.jsonl: one line per run of the one night, equal but for timings
  const auto ha = read_jsonl(one / "history.jsonl"), hb = read_jsonl(merged / "history.jsonl");
  ASSERT_EQ(ha.size(), 6u);
  ASSERT_EQ(hb.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(without_timings(ha[i]), without_timings(hb[i])) << "history line " << i;
    EXPECT_EQ(hb[i]["night"], "n1");
  }

  // index.html: badge, summary and every row's cells (but the timing columns) equal
  const Page pa = parse_page(read(one / "index.html")),
             pb = parse_page(read(merged / "index.html"));
  EXPECT_EQ(pb.badge, "FAIL");
  EXPECT_EQ(pa.badge, pb.badge);
  EXPECT_NE(pb.summary.find("5 of 6"), std::string::npos) << pb.summary;
  EXPECT_EQ(pa.summary, pb.summary);
  ASSERT_EQ(pa.rows.size(), 6u);
  ASSERT_EQ(pb.rows.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(pa.rows[i].scene, pb.rows[i].scene);
    EXPECT_EQ(pa.rows[i].status, pb.rows[i].status) << pb.rows[i].scene;
    EXPECT_EQ(pa.rows[i].cells, pb.rows[i].cells) << pb.rows[i].scene;
  }

  // Run folders and logs: the same files (report, CSV/JSON, video, poster, key frames)
  for (const auto& run : b["runs"]) {
    const std::string scene = run["scene"];
    EXPECT_TRUE(fs::is_regular_file(merged / run["report"].get<std::string>())) << scene;
    EXPECT_TRUE(fs::is_regular_file(merged / run["poster"].get<std::string>())) << scene;
    EXPECT_TRUE(fs::is_regular_file(merged / run["log"].get<std::string>())) << scene;
    const fs::path run_dir = fs::path(run["report"].get<std::string>()).parent_path();
    const auto files = tree(merged / run_dir);
    EXPECT_EQ(files, tree(one / run_dir)) << scene;
    EXPECT_NE(std::find(files.begin(), files.end(), "video.mp4"), files.end()) << scene;
  }
}

TEST_F(SlurmNightly, ACrashingSceneFailsItsRowAndTheMergeExitCode) {
  const auto tasks = wait(crash_, crash_.array);
  const auto merge = wait(crash_, crash_.merge);
  ASSERT_EQ(tasks.size(), 3u);
  // A failing scene is a result: every task completes (the script exits 0 on softik's exit 1)
  for (const auto& t : tasks)
    EXPECT_TRUE(t.state == "COMPLETED" && t.exit_code == 0)
        << t.id << ": " << t.state << " " << t.exit_code;
  ASSERT_EQ(merge.size(), 1u);
  EXPECT_EQ(merge[0].exit_code, 1) << job_output(crash_, "slurm-" + crash_.merge + ".out");
  const json merged = read_json(crash_.out() / "nightly.json");
  ASSERT_TRUE(merged.is_object());
  ASSERT_EQ(merged["runs"].size(), 7u);
  std::string message;
  for (const auto& run : merged["runs"]) {
    const std::string scene = run["scene"];
    if (scene == "crash") {
      EXPECT_EQ(run["status"], "error");
      const int code = run["exit_code"];
      EXPECT_TRUE(code != 0 && code != 1)
          << "a crash (signal) or a refused scene (2), not a result: " << code;
      message = run["message"];
      EXPECT_FALSE(message.empty());
      EXPECT_TRUE(fs::is_regular_file(crash_.out() / run["log"].get<std::string>()));
    } else {
      EXPECT_EQ(run["status"], scene == "e" ? "fail" : "pass") << scene << ": " << run["message"];
    }
  }
  const Page page = parse_page(read(crash_.out() / "index.html"));
  EXPECT_EQ(page.badge, "FAIL");
  EXPECT_NE(page.summary.find("5 of 7"), std::string::npos) << page.summary;
  const PageRow* row = row_of(page, "crash");
  ASSERT_NE(row, nullptr);
  EXPECT_EQ(row->status, "error");
  // The row carries the reason (the message column)
  bool has_message = false;
  for (const auto& c : row->cells)
    has_message = has_message || c.find(message.substr(0, 20)) != std::string::npos;
  EXPECT_TRUE(has_message) << "crash's row does not show its message";
}

// A merge that lost a shard: its exit code is 1 and its page has a non-passing row for every scene
// of the missing shard (b and e, shard 2/3), beside the others' results.
void expect_missing_shard_reported(const Night& n, const SlurmJob& merge,
                                   const std::string& output) {
  EXPECT_EQ(merge.exit_code, 1) << "missing shard 2/3 must fail the merge (not 0, not refused):\n"
                                << output;
  const Page page = parse_page(read(n.out() / "index.html"));
  EXPECT_EQ(page.badge, "FAIL") << output;
  for (const char* scene : {"b", "e"}) {
    const PageRow* row = row_of(page, scene);
    ASSERT_NE(row, nullptr) << scene << " (of the missing shard 2/3) has no row:\n" << output;
    EXPECT_NE(row->status, "pass") << scene;
  }
  for (const char* scene : {"a", "c", "d", "f"}) {
    const PageRow* row = row_of(page, scene);
    ASSERT_NE(row, nullptr) << scene;
    EXPECT_EQ(row->status, "pass") << scene;
  }
}

TEST_F(SlurmNightly, ACancelledPendingTaskLeavesItsScenesMissingInTheMerge) {
  const auto tasks = wait(cancelled_, cancelled_.array);
  const auto merge = wait(cancelled_, cancelled_.merge);
  // A pending task cancelled before the array splits leaves no record: only 1 and 3 ran
  ASSERT_EQ(tasks.size(), 2u);
  for (const auto& t : tasks) {
    EXPECT_NE(t.id, cancelled_.array + "_2");
    EXPECT_EQ(t.state, "COMPLETED") << t.id;
  }
  EXPECT_FALSE(fs::exists(cancelled_.shard(2)));
  ASSERT_EQ(merge.size(), 1u);
  expect_missing_shard_reported(cancelled_, merge[0],
                                job_output(cancelled_, "slurm-" + cancelled_.merge + ".out"));
}

TEST_F(SlurmNightly, ATaskCancelledWhileRunningLeavesItsScenesMissingInTheMerge) {
  EXPECT_TRUE(killed_cancel_.empty()) << killed_cancel_;
  const auto tasks = wait(killed_, killed_.array);
  const auto merge = wait(killed_, killed_.merge);
  ASSERT_EQ(tasks.size(), 3u);
  for (const auto& t : tasks)
    EXPECT_EQ(t.state, t.id == killed_.array + "_2" ? "CANCELLED" : "COMPLETED") << t.id;
  EXPECT_TRUE(fs::is_directory(killed_.shard(2)));
  EXPECT_FALSE(fs::exists(killed_.shard(2) / "nightly.json"))
      << "task 2 finished before the cancel reached it";
  ASSERT_EQ(merge.size(), 1u);
  expect_missing_shard_reported(killed_, merge[0],
                                job_output(killed_, "slurm-" + killed_.merge + ".out"));
}

// A merge job that must be refused: exit 2, nothing written, a message with every fragment.
void expect_refused(const LocalSlurm& cluster, const std::string& job, const fs::path& out,
                    const std::vector<std::string>& fragments) {
  const auto merge = cluster.wait_ended(job, kJobTimeoutS);
  ASSERT_EQ(merge.size(), 1u);
  const std::string output = read(out.string() + ".slurm.out");
  EXPECT_EQ(merge[0].exit_code, 2) << output;
  EXPECT_FALSE(fs::exists(out)) << "a refused merge writes nothing";
  for (const auto& f : fragments)
    EXPECT_NE(output.find(f), std::string::npos) << f << " not in: " << output;
}

TEST_F(SlurmNightly, AMergeOfShardsFromDifferentNightsIsRefused) {
  expect_refused(*cluster_, refused_night_job_, root_ / "refused-night", {"n1", "n2"});
}

TEST_F(SlurmNightly, AMergeOfShardsOfDifferentSceneListsIsRefused) {
  expect_refused(*cluster_, refused_list_job_, root_ / "refused-list", {"scene"});
}

}  // namespace
