// softik nightly end to end: a broken scene fails alone, history accumulates, shards merge into
// the same result as one run.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace {
namespace fs = std::filesystem;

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

std::string tiny_scene(const std::string& name, int points) {
  std::ostringstream s;
  s << "name = \"" << name << "\"\ntitle = \"Tiny " << name << "\"\n"
    << "[robot]\ndimension = 3\nlinks = 6\n"
    << "[[robot.segments]]\nlength_mm = 64.4\nextension_mm = [-6.44, 6.44]\nbending_deg = [0.0, 140.0]\n"
    << "[trajectory]\nkind = \"flower\"\npoints = " << points << "\nduration_s = 0.5\n"
    << "[render]\nwidth = 96\nheight = 64\nfps = 8\nmsaa = 1\n"
    << "[checks]\nmax_ik_error_mm = 1e-3\n";
  return s.str();
}

// Three good scenes (a, b, c) and, when asked, one broken one.
fs::path scene_folder(const fs::path& dir, bool broken) {
  const fs::path scenes = dir / "scenes";
  fs::create_directories(scenes);
  for (const char* n : {"a", "b", "c"}) std::ofstream(scenes / (std::string(n) + ".toml")) << tiny_scene(n, 8 + n[0] - 'a');
  if (broken) std::ofstream(scenes / "broken.toml") << tiny_scene("broken", 8) << "unknown_key = 1\n";
  return scenes;
}

std::string nightly(const fs::path& scenes, const fs::path& out, const std::string& extra = "") {
  return std::string(SOFTIK_BINARY) + " nightly " + q(scenes) + " -o " + q(out) + " --jobs 2 " + extra +
         " >/dev/null 2>" + q(out.string() + ".err");
}

nlohmann::json runs_of(const fs::path& out) { return nlohmann::json::parse(read(out / "nightly.json"))["runs"]; }

TEST(CliNightly, BrokenSceneFailsAloneAndTheOthersComplete) {
  const fs::path dir = scratch("nightly-broken");
  const fs::path scenes = scene_folder(dir, true);
  const fs::path out = dir / "out";
  EXPECT_EQ(sh(nightly(scenes, out)), 1) << read(out.string() + ".err");
  const auto runs = runs_of(out);
  ASSERT_EQ(runs.size(), 4u);
  int failed = 0;
  for (const auto& r : runs) {
    const std::string scene = r["scene"];
    if (scene == "broken") {
      EXPECT_EQ(r["status"], "error");
      EXPECT_EQ(r["exit_code"], 2);
      EXPECT_NE(r["message"].get<std::string>().find("unknown_key"), std::string::npos) << r["message"];
      ++failed;
    } else {
      EXPECT_EQ(r["status"], "pass") << scene << ": " << r["message"];
      EXPECT_TRUE(fs::is_regular_file(out / "runs" / scene / "index.html")) << scene;
      EXPECT_TRUE(fs::is_regular_file(out / r["poster"].get<std::string>())) << scene;
    }
  }
  EXPECT_EQ(failed, 1);
  const std::string index = read(out / "index.html");
  EXPECT_NE(index.find("data-scene=\"broken\" data-status=\"error\""), std::string::npos);
  EXPECT_NE(index.find("3 of 4 runs passed"), std::string::npos);
  EXPECT_NE(index.find("href=\"runs/a/index.html\""), std::string::npos);
}

TEST(CliNightly, HistoryAccumulatesAcrossTwoNights) {
  const fs::path dir = scratch("nightly-history");
  const fs::path scenes = scene_folder(dir, false);
  const fs::path out = dir / "out";
  ASSERT_EQ(sh(nightly(scenes, out, "--night n1")), 0) << read(out.string() + ".err");
  ASSERT_EQ(sh(nightly(scenes, out, "--night n2")), 0) << read(out.string() + ".err");
  std::istringstream lines(read(out / "history.jsonl"));
  std::vector<nlohmann::json> h;
  for (std::string l; std::getline(lines, l);) h.push_back(nlohmann::json::parse(l));
  ASSERT_EQ(h.size(), 6u);
  EXPECT_EQ(h[0]["night"], "n1");
  EXPECT_EQ(h[5]["night"], "n2");
  EXPECT_EQ(h[5]["scene"], "c");
  EXPECT_TRUE(h[5]["metrics"].contains("ik_mean_error_mm"));
  // Tonight's page draws a two-night trend line
  EXPECT_NE(read(out / "index.html").find("class=\"spark\""), std::string::npos);
}

TEST(CliNightly, ShardsMergedEqualOneRun) {
  const fs::path dir = scratch("nightly-shards");
  const fs::path scenes = scene_folder(dir, true);
  EXPECT_EQ(sh(nightly(scenes, dir / "single", "--night n")), 1);
  EXPECT_EQ(sh(nightly(scenes, dir / "s1", "--night n --shard 1/2")), 1);  // a, c (sorted: a b broken c)
  sh(nightly(scenes, dir / "s2", "--night n --shard 2/2"));
  EXPECT_EQ(runs_of(dir / "s1").size() + runs_of(dir / "s2").size(), 4u);
  EXPECT_EQ(sh(std::string(SOFTIK_BINARY) + " nightly --merge " + q(dir / "merged") + " " + q(dir / "s1") + " " +
               q(dir / "s2") + " >/dev/null 2>/dev/null"),
            1);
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

TEST(CliNightly, InvalidArgumentsExit2) {
  const fs::path dir = scratch("nightly-invalid");
  EXPECT_EQ(sh(std::string(SOFTIK_BINARY) + " nightly " + q(dir / "missing") + " -o " + q(dir / "o") + " 2>/dev/null"), 2);
  const fs::path scenes = scene_folder(dir, false);
  EXPECT_EQ(sh(std::string(SOFTIK_BINARY) + " nightly " + q(scenes) + " -o " + q(dir / "o") + " --shard 3/2 2>/dev/null"), 2);
  EXPECT_FALSE(fs::exists(dir / "o"));
}

}  // namespace
