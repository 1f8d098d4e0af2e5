// docs/nightly.md shows the Slurm scripts that tests/slurm runs: each code block that follows a
// "<!-- docs/slurm/FILE -->" marker must equal that file, so the docs cannot drift from what is
// tested.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/app/cli_support.hpp"

namespace {
namespace fs = std::filesystem;
using softik::test::read_file;

// The text of the first ``` block after the marker, or "" when there is none.
std::string block_after(const std::string& doc, const std::string& marker) {
  const auto at = doc.find(marker);
  if (at == std::string::npos) return "";
  const auto open = doc.find("```", at);
  const auto body = doc.find('\n', open);
  const auto close = doc.find("\n```", body);
  if (open == std::string::npos || body == std::string::npos || close == std::string::npos)
    return "";
  return doc.substr(body + 1, close - body);
}

TEST(SlurmDocs, TheDocsShowTheScriptsTheTestRuns) {
  const fs::path src = SOFTIK_SOURCE_DIR;
  const std::string doc = read_file(src / "docs/nightly.md");
  for (const char* file : {"docs/slurm/nightly.sbatch", "docs/slurm/submit-nightly.sh"}) {
    const std::string text = read_file(src / file);
    ASSERT_FALSE(text.empty()) << file;
    EXPECT_EQ(block_after(doc, std::string("<!-- ") + file + " -->"), text)
        << "docs/nightly.md's block after <!-- " << file
        << " --> differs from the file; copy the file into it";
    EXPECT_EQ(std::system(("bash -n '" + (src / file).string() + "'").c_str()), 0)
        << file << " is not valid bash";
  }
}

}  // namespace
