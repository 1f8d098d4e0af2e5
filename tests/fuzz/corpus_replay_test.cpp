// Replays the kept fuzz corpus (tests/fuzz/corpus/<target>/) and every input that once crashed a
// target (tests/fuzz/regressions/<target>/, named after what it found) through the fuzz targets,
// in the normal build: a regression of any of them fails ctest without clang or libFuzzer.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_targets.hpp"

namespace softik::fuzz {
namespace {
namespace fs = std::filesystem;

using Target = const char* (*)(const std::uint8_t*, std::size_t);

struct Harness {
  const char* name;
  Target target;
};

const Harness kHarnesses[] = {{"scene", scene_target},
                              {"waypoints", waypoints_target},
                              {"expression", expression_target},
                              {"png", png_target},
                              {"image_diff", image_diff_target}};

// Runs every file of <root>/<kind>/<harness>; returns how many.
int replay(const Harness& h, const char* kind) {
  const fs::path dir = fs::path(SOFTIK_SOURCE_DIR) / "tests" / "fuzz" / kind / h.name;
  if (!fs::is_directory(dir)) return 0;
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
    const char* failure =
        h.target(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    EXPECT_EQ(failure, nullptr) << e.path() << ": " << (failure ? failure : "");
    ++files;
  }
  return files;
}

class FuzzReplay : public ::testing::TestWithParam<Harness> {};

TEST_P(FuzzReplay, CorpusAndRegressionsPass) {
  const int corpus = replay(GetParam(), "corpus");
  replay(GetParam(), "regressions");
  EXPECT_GT(corpus, 0) << "no corpus for " << GetParam().name;
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzReplay, ::testing::ValuesIn(kHarnesses),
                         [](const ::testing::TestParamInfo<Harness>& info) {
                           return std::string(info.param.name);
                         });

}  // namespace
}  // namespace softik::fuzz
