// softik nightly end to end: a broken scene fails alone, history accumulates and is pruned, shards
// merge into the same result as one run (and bad merges are refused or reported), a regression
// fails with --fail-on-regression, golden frames give a visual-regression state, and SIGTERM or
// a timeout leaves no child running and no staging folder behind; every scene gets a workspace
// report beside its run (--workspace-samples), linked from the page and carried by a merge.
// Sections: [helpers] (scratch folders, scene folders, nightly/merge runners) [runs and history]
// [merge] [workspace reports] [regressions and golden frames] [arguments] [signals and timeouts]
// [browser]
#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "render/media/png.hpp"

extern char** environ;

namespace {
namespace fs = std::filesystem;

// [helpers]
// ----------------------------------------------------------------------------------------

fs::path scratch(const std::string& name) {
  const fs::path d = fs::path(SOFTIK_TEST_TMP) / "h-report" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int sh(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

std::string tiny_scene(const std::string& name, int points, double duration_s = 0.5, int fps = 8,
                       int width = 96, int height = 64) {
  std::ostringstream s;
  s << "name = \"" << name << "\"\ntitle = \"Tiny " << name << "\"\n"
    << "[robot]\ndimension = 3\nlinks = 6\n"
    << "[[robot.segments]]\nlength_mm = 64.4\nextension_mm = [-6.44, 6.44]\nbending_deg = [0.0, 140.0]\n"
    << "[trajectory]\nkind = \"flower\"\npoints = " << points << "\nduration_s = " << duration_s
    << "\n"
    << "[render]\nwidth = " << width << "\nheight = " << height << "\nfps = " << fps
    << "\nmsaa = 1\n"
    << "[checks]\nmax_ik_error_mm = 1e-3\n";
  return s.str();
}

// Three good scenes (a, b, c) and, when asked, one broken one.
fs::path scene_folder(const fs::path& dir, bool broken) {
  const fs::path scenes = dir / "scenes";
  fs::create_directories(scenes);
  for (const char* n : {"a", "b", "c"})
    std::ofstream(scenes / (std::string(n) + ".toml")) << tiny_scene(n, 8 + n[0] - 'a');
  if (broken)
    std::ofstream(scenes / "broken.toml") << tiny_scene("broken", 8) << "unknown_key = 1\n";
  return scenes;
}

const std::string kSoftik = SOFTIK_BINARY;

std::string nightly(const fs::path& scenes, const fs::path& out, const std::string& extra = "") {
  return kSoftik + " nightly " + q(scenes) + " -o " + q(out) + " --jobs 2 " + extra +
         " >/dev/null 2>" + q(out.string() + ".err");
}

// stderr into `err` (default OUT.err)
std::string merge(const fs::path& out, const std::vector<fs::path>& shards, fs::path err = {}) {
  std::string cmd = kSoftik + " nightly --merge " + q(out);
  for (const auto& s : shards) cmd += " " + q(s);
  if (err.empty()) err = out.string() + ".err";
  return cmd + " >/dev/null 2>" + q(err);
}

nlohmann::json nightly_json(const fs::path& out) {
  return nlohmann::json::parse(read(out / "nightly.json"));
}
nlohmann::json runs_of(const fs::path& out) { return nightly_json(out)["runs"]; }

// Every file under dir with its size (a cheap fingerprint of a folder tree).
std::map<std::string, std::uintmax_t> tree(const fs::path& dir) {
  std::map<std::string, std::uintmax_t> t;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) t[fs::relative(e.path(), dir).string()] = e.file_size();
  return t;
}

// Staging folders (*.partial-*) anywhere under dir.
std::vector<std::string> staging_folders(const fs::path& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec))
    if (e.path().filename().string().find(".partial-") != std::string::npos)
      found.push_back(e.path().string());
  return found;
}

// A scene failing its checks: the row's message names the check (issue 13).
// [runs and history]
// -------------------------------------------------------------------------------

TEST(CliNightly, AFailingRowNamesItsFailingCheck) {
  const fs::path dir = scratch("nightly-failing-check");
  fs::create_directories(dir / "scenes");
  std::string text = tiny_scene("strict", 8);
  text.replace(text.find("max_ik_error_mm = 1e-3"), 22, "max_ik_error_mm = 1e-30");  // out of reach
  std::ofstream(dir / "scenes/strict.toml") << text;
  EXPECT_EQ(sh(nightly(dir / "scenes", dir / "out", "--night n1")), 1) << read(dir / "out.err");
  const auto runs = runs_of(dir / "out");
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0]["status"], "fail");
  const std::string message = runs[0]["message"].get<std::string>();
  EXPECT_EQ(message.rfind("checks failed: ", 0), 0u) << message;
  EXPECT_NE(message.find("(max_ik_error_mm)"), std::string::npos) << message;
}

TEST(CliNightly, BrokenSceneFailsAloneAndTheOthersComplete) {
  const fs::path dir = scratch("nightly-broken");
  const fs::path scenes = scene_folder(dir, true);
  const fs::path out = dir / "out";
  EXPECT_EQ(sh(nightly(scenes, out, "--night n1")), 1) << read(out.string() + ".err");
  const auto runs = runs_of(out);
  ASSERT_EQ(runs.size(), 4u);
  int failed = 0;
  for (const auto& r : runs) {
    const std::string scene = r["scene"];
    if (scene == "broken") {
      EXPECT_EQ(r["status"], "error");
      EXPECT_EQ(r["exit_code"], 2);
      EXPECT_NE(r["message"].get<std::string>().find("unknown_key"), std::string::npos)
          << r["message"];
      ++failed;
    } else {
      EXPECT_EQ(r["status"], "pass") << scene << ": " << r["message"];
      EXPECT_TRUE(fs::is_regular_file(out / "nights/n1/runs" / scene / "index.html")) << scene;
      EXPECT_TRUE(fs::is_regular_file(out / r["poster"].get<std::string>())) << scene;
    }
  }
  EXPECT_EQ(failed, 1);
  const std::string index = read(out / "index.html");
  EXPECT_NE(index.find("data-scene=\"broken\" data-status=\"error\""), std::string::npos);
  EXPECT_NE(index.find("3 of 4 runs passed"), std::string::npos);
  EXPECT_NE(index.find("href=\"nights/n1/runs/a/index.html\""), std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(out / "junit.xml"));
}

TEST(CliNightly, RowsAreNamedByTheScenesName) {
  const fs::path dir = scratch("nightly-names");
  fs::create_directories(dir / "scenes");
  std::ofstream(dir / "scenes/file_stem.toml") << tiny_scene("flower-3seg", 8);
  ASSERT_EQ(sh(nightly(dir / "scenes", dir / "out", "--night n1")), 0) << read(dir / "out.err");
  EXPECT_EQ(runs_of(dir / "out")[0]["scene"], "flower-3seg");
  EXPECT_TRUE(fs::is_regular_file(dir / "out/nights/n1/runs/flower-3seg/index.html"));
}

TEST(CliNightly, HistoryAccumulatesKeepsTheLastNightsAndLinksThem) {
  const fs::path dir = scratch("nightly-history");
  const fs::path scenes = scene_folder(dir, false);
  const fs::path out = dir / "out";
  for (const char* night : {"n1", "n2", "n3"})
    ASSERT_EQ(sh(nightly(scenes, out, std::string("--keep 2 --night ") + night)), 0)
        << read(out.string() + ".err");
  std::istringstream lines(read(out / "history.jsonl"));
  std::vector<nlohmann::json> h;
  for (std::string l; std::getline(lines, l);) h.push_back(nlohmann::json::parse(l));
  ASSERT_EQ(h.size(), 9u);
  EXPECT_EQ(h[0]["night"], "n1");
  EXPECT_EQ(h[8]["night"], "n3");
  EXPECT_EQ(h[8]["scene"], "c");
  EXPECT_TRUE(h[8]["metrics"].contains("ik_mean_error_mm"));
  // --keep 2: n1's run folders are pruned, n2's and n3's kept
  EXPECT_FALSE(fs::exists(out / "nights/n1"));
  EXPECT_TRUE(fs::is_regular_file(out / "nights/n2/runs/a/index.html"));
  EXPECT_TRUE(fs::is_regular_file(out / "nights/n3/runs/a/index.html"));
  // ... and so are their workspace reports (made by default), which go with the night
  EXPECT_TRUE(fs::is_regular_file(out / "nights/n2/workspace/a/index.html"));
  EXPECT_TRUE(fs::is_regular_file(out / "nights/n3/workspace/c/workspace.json"));
  // Tonight's page draws trend charts linking to the history pages, which link the kept nights
  const std::string index = read(out / "index.html");
  EXPECT_NE(index.find("<svg class=\"trend"), std::string::npos);
  EXPECT_NE(index.find("href=\"history/a/ik_mean_error_mm.html\""), std::string::npos);
  const std::string page = read(out / "history/a/ik_mean_error_mm.html");
  EXPECT_NE(page.find("href=\"../../nights/n2/runs/a/index.html\""), std::string::npos);
  EXPECT_EQ(page.find("href=\"../../nights/n1/runs/a/index.html\""), std::string::npos);
  EXPECT_NE(page.find("<td>n1</td>"),
            std::string::npos);  // the pruned night is still in the history
}

TEST(CliNightly, ShardsMergedEqualOneRun) {
  const fs::path dir = scratch("nightly-shards");
  const fs::path scenes = scene_folder(dir, true);
  EXPECT_EQ(sh(nightly(scenes, dir / "single", "--night n")), 1);
  EXPECT_EQ(sh(nightly(scenes, dir / "s1", "--night n --shard 1/2")),
            1);  // a, c (sorted: a b broken c)
  sh(nightly(scenes, dir / "s2", "--night n --shard 2/2"));
  EXPECT_EQ(runs_of(dir / "s1").size() + runs_of(dir / "s2").size(), 4u);
  EXPECT_EQ(sh(merge(dir / "merged", {dir / "s1", dir / "s2"})), 1) << read(dir / "merged.err");
  const auto single = runs_of(dir / "single");
  const auto merged = runs_of(dir / "merged");
  ASSERT_EQ(single.size(), merged.size());
  for (std::size_t i = 0; i < single.size(); ++i) {
    EXPECT_EQ(single[i]["scene"], merged[i]["scene"]);
    EXPECT_EQ(single[i]["status"], merged[i]["status"]);
    EXPECT_EQ(single[i]["report"], merged[i]["report"]);
    // Deterministic metrics agree exactly (timings differ run to run)
    for (const char* k : {"ik_mean_error_mm", "ik_max_error_mm", "converged_pct"})
      EXPECT_EQ(single[i]["metrics"].value(k, -1.0), merged[i]["metrics"].value(k, -1.0)) << k;
    if (!single[i]["report"].get<std::string>().empty())
      EXPECT_TRUE(fs::is_regular_file(dir / "merged" / merged[i]["report"].get<std::string>()));
  }
  std::istringstream lines(read(dir / "merged/history.jsonl"));
  int n = 0;
  for (std::string l; std::getline(lines, l);) ++n;
  EXPECT_EQ(n, 4);
}

// Issue 15 item 3: a merge never deletes or overwrites its inputs.
// [merge]
// ------------------------------------------------------------------------------------------

TEST(CliNightlyMerge, OutEqualToOrInsideAnInputIsRefusedAndTheShardsStayIntact) {
  const fs::path dir = scratch("nightly-merge-self");
  const fs::path scenes = scene_folder(dir, false);
  const fs::path m = dir / "m";
  fs::create_directories(m);
  ASSERT_EQ(sh(nightly(scenes, m / "s1", "--night A --shard 1/2")), 0);
  ASSERT_EQ(sh(nightly(scenes, m / "s2", "--night A --shard 2/2")), 0);
  const auto s1 = tree(m / "s1"), s2 = tree(m / "s2");
  ASSERT_TRUE(fs::is_regular_file(m / "s1/nights/A/runs/a/index.html"));
  // The reproduction of issue 15: OUT is the first shard (given again as an input)
  const fs::path err = dir / "merge.err";
  EXPECT_EQ(sh(merge(m / "s1", {m / "s1", m / "s2"}, err)), 2);
  EXPECT_NE(read(err).find("is the shard folder"), std::string::npos) << read(err);
  EXPECT_EQ(sh(merge(m / "s1/merged", {m / "s1", m / "s2"}, err)), 2);  // inside an input
  EXPECT_NE(read(err).find("inside the shard folder"), std::string::npos) << read(err);
  EXPECT_EQ(sh(merge(m / "s1/../s1", {m / "s1", m / "s2"}, err)),
            2);  // the same folder spelled differently
  EXPECT_EQ(sh(merge(m / "out", {m / "s1", m / "s1", m / "s2"}, err)), 2);  // an input twice
  EXPECT_EQ(sh(merge(dir, {m / "s1", m / "s2"}, err)), 2);                  // OUT holds the inputs
  EXPECT_EQ(tree(m / "s1"), s1);
  EXPECT_EQ(tree(m / "s2"), s2);
  EXPECT_FALSE(fs::exists(m / "s1/merged"));
  EXPECT_FALSE(fs::exists(m / "out"));
  // The right way still works
  EXPECT_EQ(sh(merge(dir / "merged", {m / "s1", m / "s2"})), 0) << read(dir / "merged.err");
  EXPECT_EQ(tree(m / "s1"), s1);
}

// Issue 15 item 10: nights, the shard set and the scene list are checked.
TEST(CliNightlyMerge, ChecksNightsShardSetAndSceneListAndReportsAMissingShard) {
  const fs::path dir = scratch("nightly-merge-checks");
  const fs::path scenes = scene_folder(dir, false);  // a b c: shard 1/2 = a, c; 2/2 = b
  ASSERT_EQ(sh(nightly(scenes, dir / "s1", "--night A --shard 1/2")), 0);
  ASSERT_EQ(sh(nightly(scenes, dir / "s2", "--night A --shard 2/2")), 0);
  ASSERT_EQ(sh(nightly(scenes, dir / "s2b", "--night B --shard 2/2")), 0);
  ASSERT_EQ(sh(nightly(scenes, dir / "t1", "--night A --shard 1/3")), 0);
  ASSERT_EQ(sh("cp -r " + q(dir / "s1") + " " + q(dir / "s1copy")), 0);
  // Different nights
  EXPECT_EQ(sh(merge(dir / "o1", {dir / "s1", dir / "s2b"})), 2);
  EXPECT_NE(read(dir / "o1.err").find("different nights"), std::string::npos)
      << read(dir / "o1.err");
  // The same shard twice, shards of different N
  EXPECT_EQ(sh(merge(dir / "o2", {dir / "s1", dir / "s1copy"})), 2);
  EXPECT_NE(read(dir / "o2.err").find("are both shard 1/2"), std::string::npos)
      << read(dir / "o2.err");
  EXPECT_EQ(sh(merge(dir / "o3", {dir / "s1", dir / "t1"})), 2);
  // A different scene list
  fs::create_directories(dir / "other");
  fs::copy(scenes, dir / "other/scenes", fs::copy_options::recursive);
  std::ofstream(dir / "other/scenes/d.toml") << tiny_scene("d", 8);
  ASSERT_EQ(sh(nightly(dir / "other/scenes", dir / "u2", "--night A --shard 2/2")), 0);
  EXPECT_EQ(sh(merge(dir / "o4", {dir / "s1", dir / "u2"})), 2);
  EXPECT_NE(read(dir / "o4.err").find("different scene list"), std::string::npos)
      << read(dir / "o4.err");
  for (const char* o : {"o1", "o2", "o3", "o4"}) EXPECT_FALSE(fs::exists(dir / o)) << o;
  // One of two shards: the missing shard's scene is an error, the merge fails
  EXPECT_EQ(sh(merge(dir / "o5", {dir / "s1"})), 1) << read(dir / "o5.err");
  const auto j = nightly_json(dir / "o5");
  ASSERT_EQ(j["runs"].size(), 3u);
  EXPECT_EQ(j["runs"][1]["scene"], "b");
  EXPECT_EQ(j["runs"][1]["status"], "error");
  EXPECT_NE(j["runs"][1]["message"].get<std::string>().find("shard 2/2 missing"),
            std::string::npos);
  EXPECT_EQ(j["missing_shards"][0], "2/2");
  EXPECT_NE(read(dir / "o5/index.html").find("2 of 3 runs passed"), std::string::npos);
}

// [workspace reports]
// ------------------------------------------------------------------------------------------

// A PNG's width and height ({0, 0} when the file is not a PNG softik can read).
std::pair<int, int> png_size(const fs::path& file) {
  const auto image = softik::media::read_png(file);
  if (!image.ok()) return {0, 0};
  return {image.value().width, image.value().height};
}

// workspace.json of a scene's workspace report in a nightly folder (null when there is none).
nlohmann::json workspace_json(const fs::path& out, const std::string& night,
                              const std::string& scene) {
  const fs::path f = out / "nights" / night / "workspace" / scene / "workspace.json";
  return fs::is_regular_file(f) ? nlohmann::json::parse(read(f)) : nlohmann::json();
}

TEST(CliNightlyWorkspace, EverySceneGetsAWorkspaceReportWithTheRequestedSamplesLinkedFromItsRow) {
  const fs::path dir = scratch("nightly-workspace");
  fs::create_directories(dir / "scenes");
  for (const char* n : {"a", "b"})
    std::ofstream(dir / "scenes" / (std::string(n) + ".toml")) << tiny_scene(n, 8);
  const fs::path out = dir / "out";
  ASSERT_EQ(sh(nightly(dir / "scenes", out, "--night n1 --workspace-samples 3000")), 0)
      << read(out.string() + ".err");
  const auto runs = runs_of(out);
  ASSERT_EQ(runs.size(), 2u);
  const std::string index = read(out / "index.html");
  for (const auto& r : runs) {
    const std::string scene = r["scene"];
    EXPECT_EQ(r["status"], "pass") << scene << ": " << r["message"];
    // The child sampled what was asked, on one thread (it is one of --jobs)
    const auto ws = workspace_json(out, "n1", scene);
    ASSERT_TRUE(ws.is_object()) << scene;
    EXPECT_EQ(ws["samples"], 3000) << scene;
    EXPECT_EQ(ws["threads"], 1) << scene;
    EXPECT_EQ(ws["scene"]["name"], scene);
    // A sibling of the run folder, named in nightly.json and linked with its picture
    const std::string report = "nights/n1/workspace/" + scene + "/index.html";
    EXPECT_EQ(r["workspace"], report) << scene;
    EXPECT_TRUE(r["workspace_error"].is_null()) << r["workspace_error"];
    EXPECT_EQ(r["workspace_log"], "nights/n1/logs/" + scene + ".workspace.log");
    EXPECT_TRUE(fs::is_regular_file(out / r["workspace_log"].get<std::string>())) << scene;
    EXPECT_TRUE(fs::is_regular_file(out / report)) << scene;
    EXPECT_FALSE(fs::exists(out / "nights/n1/runs" / scene / "workspace.json")) << scene;
    EXPECT_NE(index.find("href=\"" + report + "\""), std::string::npos) << scene;
    // The row's picture: workspace.png (1280 x 960) shrunk 8 times, beside it
    const std::string thumb = "nights/n1/workspace/" + scene + "/nightly-thumb.png";
    EXPECT_EQ(r["workspace_image"], thumb) << scene;
    EXPECT_NE(index.find("src=\"" + thumb + "\""), std::string::npos) << scene;
    EXPECT_EQ(png_size(out / thumb), std::make_pair(160, 120)) << scene;
    EXPECT_EQ(png_size(out / "nights/n1/workspace" / scene / "workspace.png"),
              std::make_pair(1280, 960));
    EXPECT_LT(fs::file_size(out / thumb),
              fs::file_size(out / "nights/n1/workspace" / scene / "workspace.png") / 10);
  }
  EXPECT_NE(read(out / "junit.xml").find("workspace: nights/n1/workspace/a/index.html"),
            std::string::npos);
  EXPECT_TRUE(staging_folders(out).empty()) << staging_folders(out).front();
}

TEST(CliNightlyWorkspace, ZeroSamplesMakeNoWorkspaceReports) {
  const fs::path dir = scratch("nightly-workspace-off");
  const fs::path scenes = scene_folder(dir, false);
  const fs::path out = dir / "out";
  ASSERT_EQ(sh(nightly(scenes, out, "--night n1 --workspace-samples 0")), 0)
      << read(out.string() + ".err");
  EXPECT_FALSE(fs::exists(out / "nights/n1/workspace"));
  const auto runs = runs_of(out);
  ASSERT_EQ(runs.size(), 3u);
  for (const auto& r : runs) {
    EXPECT_TRUE(r["workspace"].is_null()) << r["workspace"];
    EXPECT_TRUE(r["workspace_log"].is_null()) << r["workspace_log"];
    EXPECT_FALSE(
        fs::exists(out / "nights/n1/logs" / (r["scene"].get<std::string>() + ".workspace.log")));
  }
  const std::string index = read(out / "index.html");
  EXPECT_EQ(index.find("workspace/"), std::string::npos);
  EXPECT_EQ(index.find("workspace: "), std::string::npos);
}

// The workspace child fails (its folder is someone else's), the run passes: the verdict is the
// run's, the row says the workspace failed and links the log.
TEST(CliNightlyWorkspace, AFailedWorkspaceShowsOnTheRowAndLeavesTheVerdictAlone) {
  const fs::path dir = scratch("nightly-workspace-failed");
  fs::create_directories(dir / "scenes");
  std::ofstream(dir / "scenes/a.toml") << tiny_scene("a", 8);
  const fs::path out = dir / "out";
  fs::create_directories(out / "nights/n1/workspace/a");
  std::ofstream(out / ".softik-nightly") << "planted\n";
  std::ofstream(out / "nights/n1/workspace/a/notes.txt") << "not softik's\n";
  EXPECT_EQ(sh(nightly(dir / "scenes", out, "--night n1 --workspace-samples 2000")), 0)
      << read(out.string() + ".err");
  const auto r = runs_of(out).at(0);
  EXPECT_EQ(r["status"], "pass") << r["message"];
  EXPECT_TRUE(r["workspace"].is_null()) << r["workspace"];
  const std::string error = r["workspace_error"];
  EXPECT_EQ(error.rfind("exit 2: ", 0), 0u) << error;
  EXPECT_EQ(r["workspace_log"], "nights/n1/logs/a.workspace.log");
  const std::string index = read(out / "index.html");
  EXPECT_NE(index.find("1 of 1 runs passed"), std::string::npos);
  EXPECT_NE(index.find("workspace: failed, see <a href=\"nights/n1/logs/a.workspace.log\">log</a>"),
            std::string::npos);
  EXPECT_EQ(read(out / "nights/n1/workspace/a/notes.txt"), "not softik's\n");  // left alone
}

TEST(CliNightlyWorkspace, AMergeCarriesTheShardsWorkspaceReports) {
  const fs::path dir = scratch("nightly-workspace-merge");
  const fs::path scenes = scene_folder(dir, false);  // a b c: shard 1/2 = a, c; 2/2 = b
  for (const char* k : {"1", "2"})
    ASSERT_EQ(sh(nightly(scenes, dir / ("s" + std::string(k)),
                         std::string("--night A --workspace-samples 2000 --shard ") + k + "/2")),
              0)
        << read(dir / ("s" + std::string(k) + ".err"));
  EXPECT_EQ(sh(merge(dir / "merged", {dir / "s1", dir / "s2"})), 0) << read(dir / "merged.err");
  const auto runs = runs_of(dir / "merged");
  ASSERT_EQ(runs.size(), 3u);
  const std::string index = read(dir / "merged/index.html");
  for (const auto& r : runs) {
    const std::string scene = r["scene"];
    const std::string report = "nights/A/workspace/" + scene + "/index.html";
    EXPECT_EQ(r["workspace"], report) << scene;
    EXPECT_TRUE(fs::is_regular_file(dir / "merged" / report)) << scene;
    EXPECT_EQ(workspace_json(dir / "merged", "A", scene).value("samples", 0), 2000) << scene;
    EXPECT_TRUE(fs::is_regular_file(dir / "merged/nights/A/logs" / (scene + ".workspace.log")))
        << scene;
    EXPECT_NE(index.find("href=\"" + report + "\""), std::string::npos) << scene;
  }
  // The same files as the shard that made it
  EXPECT_EQ(tree(dir / "merged/nights/A/workspace/b"), tree(dir / "s2/nights/A/workspace/b"));
}

// A history planted before tonight: five fast nights and two slow ones (run time), so that a
// slow tonight is the third slow night in a row.
// [regressions and golden frames]
// ------------------------------------------------------------------

void plant_slow_history(const fs::path& out, const std::vector<std::string>& scenes) {
  fs::create_directories(out);
  std::ofstream(out / ".softik-nightly") << "planted\n";
  std::ofstream h(out / "history.jsonl");
  for (int night = 1; night <= 7; ++night)
    for (const auto& s : scenes)
      h << nlohmann::json({{"night", "p" + std::to_string(night)},
                           {"scene", s},
                           {"status", "pass"},
                           {"revision", "rev" + std::to_string(night)},
                           {"metrics", {{"total_seconds", night <= 5 ? 0.001 : 30.0}}}})
               .dump()
        << "\n";
}

TEST(CliNightly, FailOnRegressionTurnsAPersistentSlowdownIntoExitOne) {
  const fs::path dir = scratch("nightly-regression");
  fs::create_directories(dir / "scenes");
  // 600 frames at 960x540: about 2.6 s of work on a 2-core CI machine, 5x the 0.5 s noise floor
  // that tonight must exceed (96x64 took 0.33 s there and made this test depend on the machine).
  std::ofstream(dir / "scenes/slow.toml") << tiny_scene("slow", 40, 20.0, 30, 960, 540);
  plant_slow_history(dir / "out1", {"slow"});
  plant_slow_history(dir / "out2", {"slow"});
  // Reported, exit 0 ...
  EXPECT_EQ(sh(nightly(dir / "scenes", dir / "out1", "--night tonight")), 0)
      << read(dir / "out1.err");
  const auto j = nightly_json(dir / "out1");
  ASSERT_EQ(j["runs"][0]["regressions"].size(), 1u) << j.dump(2);
  EXPECT_EQ(j["runs"][0]["regressions"][0]["metric"], "total_seconds");
  EXPECT_EQ(j["runs"][0]["regressions"][0]["from_revision"], "rev5");
  EXPECT_NE(read(dir / "out1.err").find("regression: run time (s)"), std::string::npos)
      << read(dir / "out1.err");
  const std::string index = read(dir / "out1/index.html");
  EXPECT_NE(index.find("id=\"badge\">REGRESSION"), std::string::npos);
  EXPECT_NE(index.find("id=\"regressions\""), std::string::npos);
  // ... and with --fail-on-regression exit 1, a failing testcase in junit.xml
  EXPECT_EQ(sh(nightly(dir / "scenes", dir / "out2", "--night tonight --fail-on-regression")), 1)
      << read(dir / "out2.err");
  EXPECT_NE(read(dir / "out2/junit.xml").find("type=\"metric regression\""), std::string::npos);
  // The same scene with no planted history: no regression, exit 0 either way
  EXPECT_EQ(sh(nightly(dir / "scenes", dir / "out3", "--night tonight --fail-on-regression")), 0)
      << read(dir / "out3.err");
}

TEST(CliNightly, GoldenFramesGiveAVisualRegressionRowWithTheDiffPage) {
  const fs::path dir = scratch("nightly-golden");
  const fs::path scenes = scene_folder(dir, false);
  const fs::path golden = dir / "golden";
  for (const char* n : {"a", "b"})
    ASSERT_EQ(
        sh(kSoftik + " run " + q(scenes / (std::string(n) + ".toml")) + " -o " + q(dir / "g" / n) +
           " --golden " + q(golden / n) + " --update-golden >/dev/null 2>&1"),
        0);
  // c has no golden folder; b's first frame gets a planted square
  fs::path first;
  for (const auto& e : fs::directory_iterator(golden / "b"))
    if (e.path().extension() == ".png" && (first.empty() || e.path() < first)) first = e.path();
  ASSERT_EQ(sh("convert " + q(first) + " -fill black -draw 'rectangle 20,20 25,25' " + q(first)),
            0);
  const fs::path out = dir / "out";
  EXPECT_EQ(sh(nightly(scenes, out, "--night n1 --golden " + q(golden))), 1)
      << read(out.string() + ".err");
  std::map<std::string, nlohmann::json> by;
  for (const auto& r : runs_of(out)) by[r["scene"]] = r;
  EXPECT_EQ(by["a"]["status"], "pass") << by["a"].dump(2);
  EXPECT_TRUE(by["a"]["golden"].is_object());
  EXPECT_EQ(by["b"]["status"], "visual") << by["b"].dump(2);
  EXPECT_EQ(by["b"]["golden"]["failing"], 1);
  EXPECT_EQ(by["b"]["golden"]["images"], 4);
  const std::string page = by["b"]["golden"]["diff_page"];
  EXPECT_TRUE(fs::is_regular_file(out / page)) << page;
  EXPECT_EQ(by["c"]["status"], "visual");
  EXPECT_NE(by["c"]["message"].get<std::string>().find("no golden frames"), std::string::npos);
  const std::string index = read(out / "index.html");
  EXPECT_NE(index.find("href=\"" + page + "\""), std::string::npos);
  EXPECT_NE(read(out / "junit.xml").find("type=\"visual regression\""), std::string::npos);
}

// [arguments]
// --------------------------------------------------------------------------------------

TEST(CliNightly, InvalidArgumentsExit2) {
  const fs::path dir = scratch("nightly-invalid");
  EXPECT_EQ(sh(kSoftik + " nightly " + q(dir / "missing") + " -o " + q(dir / "o") + " 2>/dev/null"),
            2);
  const fs::path scenes = scene_folder(dir, false);
  EXPECT_EQ(
      sh(kSoftik + " nightly " + q(scenes) + " -o " + q(dir / "o") + " --shard 3/2 2>/dev/null"),
      2);
  EXPECT_EQ(
      sh(kSoftik + " nightly " + q(scenes) + " -o " + q(dir / "o") + " --night ../x 2>/dev/null"),
      2);
  EXPECT_EQ(sh(kSoftik + " nightly " + q(scenes) + " -o " + q(dir / "o") + " --keep 0 2>/dev/null"),
            2);
  EXPECT_EQ(sh(kSoftik + " nightly " + q(scenes) + " -o " + q(dir / "o") + " --golden " +
               q(dir / "nope") + " 2>/dev/null"),
            2);
  for (const char* samples : {"5", "-1", "100000001"})  // softik workspace takes 1000..1e8
    EXPECT_EQ(sh(kSoftik + " nightly " + q(scenes) + " -o " + q(dir / "o") +
                 " --workspace-samples " + samples + " 2>/dev/null"),
              2)
        << samples;
  EXPECT_FALSE(fs::exists(dir / "o"));
}

// Children of `parent` (from /proc/<pid>/stat), not yet reaped zombies included.
// [signals and timeouts]
// ---------------------------------------------------------------------------

std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> kids;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::istringstream stat(read(e.path() / "stat"));
    std::string pid, comm, state;
    long ppid = 0;
    stat >> pid >> comm >> state >> ppid;
    if (ppid == parent) kids.push_back(static_cast<pid_t>(std::stol(pid)));
  }
  return kids;
}

// Alive: exists and is not a zombie.
bool alive(pid_t pid) {
  std::istringstream stat(read("/proc/" + std::to_string(pid) + "/stat"));
  std::string p, comm, state;
  stat >> p >> comm >> state;
  return !p.empty() && state != "Z";
}

// Issue 15 item 9: SIGTERM to the nightly reaches its children, which are reaped; nothing of the
// interrupted night is recorded and no staging folder is left.
TEST(CliNightlySignals, SigtermStopsEveryChildAndLeavesNoStagingFolder) {
  const fs::path dir = scratch("nightly-sigterm");
  fs::create_directories(dir / "scenes");
  for (const char* n : {"long1", "long2"})
    std::ofstream(dir / "scenes" / (std::string(n) + ".toml")) << tiny_scene(n, 200, 120.0, 30);
  const fs::path out = dir / "out";
  std::vector<std::string> args = {
      kSoftik, "nightly", (dir / "scenes").string(), "-o", out.string(), "--jobs", "2"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t nightly_pid = -1;
  ASSERT_EQ(posix_spawn(&nightly_pid, kSoftik.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  // Wait until both children are at work (their staging folders exist)
  std::vector<pid_t> kids;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    kids = children_of(nightly_pid);
    if (kids.size() == 2 && staging_folders(out).size() == 2) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ASSERT_EQ(kids.size(), 2u);
  ASSERT_EQ(staging_folders(out).size(), 2u);
  ASSERT_EQ(::kill(nightly_pid, SIGTERM), 0);
  int status = 0;
  pid_t done = 0;
  for (int i = 0; i < 600 && done == 0; ++i) {
    done = ::waitpid(nightly_pid, &status, WNOHANG);
    if (done == 0) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (done == 0) {
    ::kill(nightly_pid, SIGKILL);
    for (pid_t k : kids) ::kill(k, SIGKILL);
    FAIL() << "the nightly did not stop within 30 s of SIGTERM";
  }
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << "status " << status;
  // Give an orphaned child (today's bug) a moment to show itself
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  for (pid_t k : kids) {
    EXPECT_FALSE(alive(k)) << "child " << k << " still runs after the nightly got SIGTERM";
    if (alive(k)) ::kill(k, SIGKILL);
  }
  EXPECT_TRUE(staging_folders(out).empty()) << staging_folders(out).front();
  EXPECT_FALSE(fs::exists(out / "nightly.json"));
  EXPECT_FALSE(fs::exists(out / "history.jsonl"));
}

TEST(CliNightlySignals, ATimedOutRunIsKilledAndItsStagingFolderRemoved) {
  const fs::path dir = scratch("nightly-timeout");
  fs::create_directories(dir / "scenes");
  // The long run needs minutes (18,000 frames and 600 s simulated); the short one about a second in
  // a release build, several under the sanitizers on a loaded machine: the timeout sits between.
  std::ofstream(dir / "scenes/long.toml") << tiny_scene("long", 200, 600.0, 30);
  std::ofstream(dir / "scenes/short.toml") << tiny_scene("short", 8);
  const fs::path out = dir / "out";
  const std::string timeout = std::getenv("SOFTIK_SANITIZED") ? "15" : "5";
  EXPECT_EQ(sh(nightly(dir / "scenes", out, "--night n1 --timeout " + timeout)), 1)
      << read(out.string() + ".err");
  std::map<std::string, nlohmann::json> by;
  for (const auto& r : runs_of(out)) by[r["scene"]] = r;
  EXPECT_EQ(by["long"]["status"], "error");
  EXPECT_NE(by["long"]["message"].get<std::string>().find("timed out"), std::string::npos);
  EXPECT_EQ(by["short"]["status"], "pass");
  EXPECT_TRUE(staging_folders(out).empty()) << staging_folders(out).front();
  EXPECT_FALSE(fs::exists(out / "nights/n1/runs/long"));
}

}  // namespace

#include "browser/browser_support.hpp"

namespace {

// The nightly page, a history page and a golden diff page in headless Chromium at 1280 and 420 px:
// no sideways scrolling, every image loaded, no console errors; and valid HTML for the Nu checker.
// [browser]
// ----------------------------------------------------------------------------------------

TEST(CliNightlyBrowser, PagesFitBothWidthsLoadEveryImageAndValidate) {
  std::string why;
  const fs::path deps = softik::test::browser_deps(&why);
  if (deps.empty()) GTEST_SKIP() << why;
  const fs::path dir = scratch("nightly-browser");
  const fs::path scenes = scene_folder(dir, true);
  const fs::path golden = dir / "golden";
  ASSERT_EQ(sh(kSoftik + " run " + q(scenes / "a.toml") + " -o " + q(dir / "g") + " --golden " +
               q(golden / "a") + " --update-golden >/dev/null 2>&1"),
            0);
  fs::path first;
  for (const auto& e : fs::directory_iterator(golden / "a"))
    if (e.path().extension() == ".png" && (first.empty() || e.path() < first)) first = e.path();
  ASSERT_EQ(sh("convert " + q(first) + " -fill black -draw 'rectangle 20,20 25,25' " + q(first)),
            0);
  const fs::path out = dir / "out";
  sh(nightly(scenes, out, "--night 2026-12-12"));
  sh(nightly(scenes, out, "--night 2026-12-13 --golden " + q(golden)));
  const std::vector<fs::path> pages = {out / "index.html", out / "history/a/ik_mean_error_mm.html",
                                       out / "nights/2026-12-13/runs/a/golden-diff/index.html"};
  for (const auto& p : pages) ASSERT_TRUE(fs::is_regular_file(p)) << p;
  const auto page = softik::test::check_pages(deps, dir / "shots", pages);
  EXPECT_EQ(page.code, 0) << page.out;
  const auto j = nlohmann::json::parse(page.out.substr(page.out.find('{')), nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << page.out;
  EXPECT_EQ(softik::test::page_problems(page.out), "");
  EXPECT_GT(j["pages"][0]["images"].get<int>(), 0);        // the posters
  EXPECT_GT(j["pages"][0]["trend_titles"].get<int>(), 0);  // hover texts: night, revision, value
  const auto nu = softik::test::nu_check(deps, pages);
  EXPECT_EQ(nu.code, 0) << nu.out;
  EXPECT_EQ(nu.out, "");
}

}  // namespace
