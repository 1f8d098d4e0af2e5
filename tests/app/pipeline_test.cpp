// run_pipeline: where it stops, what it writes (the manifest against the folder), the verdict in
// memory, bad input before the folder, the one per-step error.
#include "app/pipeline.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/cli_support.hpp"
#include "app/output_dir.hpp"
#include "app/scene_loader.hpp"

namespace softik::app {
namespace {
namespace fs = std::filesystem;

Scene default_scene() {
  Result<Scene> s = load_default_scene();
  EXPECT_TRUE(s.ok());
  return s.value();
}

// The files under dir, relative ('/'), without the output marker.
std::set<std::string> files_in(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename() != kOutputMarker)
      out.insert(fs::relative(e.path(), dir).generic_string());
  return out;
}

std::set<std::string> listed(const media::Manifest& m) {
  std::set<std::string> out;
  for (const media::OutputFile& f : m.files()) out.insert(f.path);
  return out;
}

TEST(Pipeline, StopsAfterIkWithOnlyTheIkFiles) {
  const fs::path dir = test::scratch_dir("pipeline", "ik") / "out";
  PipelineOptions o;
  o.stop_after = Stage::Ik;
  o.output = dir;
  Result<RunResult> run = run_pipeline(default_scene(), o);
  ASSERT_TRUE(run.ok()) << run.error().message;
  const RunResult& r = run.value();
  EXPECT_EQ(listed(r.files), (std::set<std::string>{"ik.csv", "ik.json"}));
  EXPECT_EQ(files_in(dir), listed(r.files));
  EXPECT_FALSE(r.sim.has_value());
  EXPECT_FALSE(r.verdict.has_value());
  EXPECT_EQ(r.ik_summary.points, 300);  // scenes/default.toml: points = 300
  EXPECT_EQ(run_exit_code(r), ExitCode::Ok);
}

// The verdict comes back in memory; summary.json, read independently, says the same; every file
// of the folder is in the manifest and every manifest entry is in the folder.
TEST(Pipeline, VerdictInMemoryAgreesWithSummaryJsonAndTheManifestWithTheFolder) {
  const fs::path dir = test::scratch_dir("pipeline", "report") / "out";
  PipelineOptions o;
  o.output = dir;
  o.render = false;
  Result<RunResult> run = run_pipeline(default_scene(), o);
  ASSERT_TRUE(run.ok()) << run.error().message;
  const RunResult& r = run.value();
  ASSERT_TRUE(r.verdict.has_value());
  const auto summary = nlohmann::json::parse(test::read_file(dir / "summary.json"));
  EXPECT_EQ(summary["passed"].get<bool>(), r.verdict->passed);
  EXPECT_EQ(summary["checks"]["outcomes"].size(), r.verdict->outcomes.size());
  EXPECT_EQ(files_in(dir), listed(r.files));
  EXPECT_EQ(r.files.paths(media::FileKind::Data),
            (std::vector<std::string>{"ik.csv", "ik.json", "sim.csv", "sim.json"}));
  std::vector<std::string> stages;
  for (const StageTime& t : r.stage_times) stages.push_back(t.stage);
  EXPECT_EQ(stages,
            (std::vector<std::string>{"ik", "write ik", "workspace", "simulate", "write sim"}));
}

// sim.csv's error column is the summary's per-step error, and that is |tip - target| of the
// CSV's own columns.
TEST(Pipeline, SimCsvErrorColumnIsTheSummarysPerStepError) {
  const fs::path dir = test::scratch_dir("pipeline", "sim") / "out";
  PipelineOptions o;
  o.stop_after = Stage::Simulation;
  o.output = dir;
  Result<RunResult> run = run_pipeline(default_scene(), o);
  ASSERT_TRUE(run.ok()) << run.error().message;
  const core::SimSummary& s = *run.value().sim_summary;
  std::istringstream csv(test::read_file(dir / "sim.csv"));
  std::string line;
  std::getline(csv, line);
  ASSERT_EQ(line.rfind("t,x,y,z,x_d,y_d,z_d,error_mm", 0), 0u);
  std::size_t row = 0;
  while (std::getline(csv, line)) {
    std::istringstream cells(line);
    std::string c;
    double v[8];
    for (double& x : v) {
      std::getline(cells, c, ',');
      x = std::stod(c);
    }
    ASSERT_LT(row, s.error_mm.size());
    EXPECT_EQ(v[7], s.error_mm[row]);
    EXPECT_NEAR(v[7], std::hypot(v[1] - v[4], v[2] - v[5], v[3] - v[6]), 1e-12);
    ++row;
  }
  EXPECT_EQ(row, s.error_mm.size());
  EXPECT_EQ(static_cast<int>(row), s.steps);
}

TEST(Pipeline, BadRenderConfigIsRejectedBeforeTheFolderIsTouched) {
  const fs::path dir = test::scratch_dir("pipeline", "bad") / "out";
  Scene scene = default_scene();
  scene.render.width = 321;
  PipelineOptions o;
  o.output = dir;
  Result<RunResult> run = run_pipeline(scene, o);
  ASSERT_FALSE(run.ok());
  EXPECT_EQ(run.error().kind, ErrorKind::InvalidInput);
  EXPECT_FALSE(fs::exists(dir));
  // The same settings are fine when the run stops before the render.
  o.stop_after = Stage::Ik;
  EXPECT_TRUE(run_pipeline(scene, o).ok());
}

}  // namespace
}  // namespace softik::app
