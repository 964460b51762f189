// SPDX-License-Identifier: MIT
// One run per output folder (output/run_folder.hpp): a second run into a folder removes the
// files of the first run, never the user's own files.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/cli_runner.hpp"
#include "support/test_helpers.hpp"
#include "vibroimpact/output/run_folder.hpp"

namespace vibroimpact {
namespace {

namespace fs = std::filesystem;
using testing::CliRun;
using testing::quoted;
using testing::read_text_file;
using testing::run_cli;
using testing::TempDir;

bool any_with_extension(const fs::path& dir, const std::string& ext) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ext) return true;
  return false;
}

TEST(RunFolder, RemovesExactlyThePreviousRunsFiles) {
  TempDir dir;
  const fs::path out = dir.path() / "run";
  {
    const RunFolder first = RunFolder::begin(out);
    dir.write("run/a.csv", "1");
    dir.write("run/b.svg", "2");
    first.commit();
  }
  dir.write("run/notes.txt", "the user's own file");
  const RunFolder second = RunFolder::begin(out);
  EXPECT_FALSE(fs::exists(out / "a.csv"));
  EXPECT_FALSE(fs::exists(out / "b.svg"));
  EXPECT_TRUE(fs::exists(out / "notes.txt"));
  dir.write("run/a.csv", "3");
  second.commit();
  EXPECT_EQ(read_text_file(out / RunFolder::kManifestName), "a.csv\n");
  // A manifest naming something outside the folder is not followed.
  dir.write("outside.txt", "keep");
  dir.write("run/" + std::string(RunFolder::kManifestName), "../outside.txt\n/etc/passwd\n..\n");
  RunFolder::begin(out);
  EXPECT_TRUE(fs::exists(dir.path() / "outside.txt"));
}

// The defect the issue reports: simulate with figures, then simulate --no-plots into the same
// folder left the first run's figures and report beside the new data.
TEST(RunFolder, SimulateWithoutPlotsLeavesNoFiguresOfTheEarlierRun) {
  TempDir dir;
  const std::string example = std::string(VIBROIMPACT_SOURCE_DIR) + "/examples/paper_constant_mass.toml";
  const std::string simulate = "simulate " + quoted(example) + " --set duration=1 --quiet -o run";
  CliRun r = run_cli(dir, simulate);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  if (!any_with_extension(dir.path() / "run", ".svg")) GTEST_SKIP() << "no figures drawn (gnuplot missing?)";
  r = run_cli(dir, simulate + " --no-plots");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(any_with_extension(dir.path() / "run", ".svg"));
  EXPECT_FALSE(any_with_extension(dir.path() / "run", ".png"));
  EXPECT_FALSE(fs::exists(dir.path() / "run" / "report.html"));
  EXPECT_TRUE(fs::exists(dir.path() / "run" / "summary.json"));
}

// regime into a folder whose earlier run had two attractors: attractor_2_* must go. The
// earlier run is the manifest's word (the tool wrote attractor_2_cycle.csv there).
TEST(RunFolder, RegimeLeavesNoStaleAttractorFiles) {
  TempDir dir;
  dir.write("r/attractor_2_cycle.csv", "stale");
  dir.write("r/attractor_2_stroboscope.csv", "stale");
  dir.write("r/" + std::string(RunFolder::kManifestName), "attractor_2_cycle.csv\nattractor_2_stroboscope.csv\n");
  const std::string example = std::string(VIBROIMPACT_SOURCE_DIR) + "/examples/paper_constant_mass.toml";
  const CliRun r = run_cli(dir, "regime " + quoted(example) + " --starts 1 --quiet --no-plots -o r");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(dir.path() / "r" / "attractor_2_cycle.csv"));
  EXPECT_FALSE(fs::exists(dir.path() / "r" / "attractor_2_stroboscope.csv"));
  EXPECT_TRUE(fs::exists(dir.path() / "r" / "attractor_1_cycle.csv"));
  EXPECT_NE(read_text_file(dir.path() / "r" / RunFolder::kManifestName).find("attractor_1_cycle.csv"),
            std::string::npos);
}

}  // namespace
}  // namespace vibroimpact
