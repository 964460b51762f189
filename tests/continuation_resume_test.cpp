// SPDX-License-Identifier: MIT
// `vibroimpact continue` as a durable study: killed with SIGKILL at random moments (twice in
// one run) or stopped with Ctrl-C, the same command with --resume finishes the branch, and
// branch.csv and bifurcations.csv are byte-identical to those of a run never interrupted (the
// reference is that run: continuation is deterministic, so any difference is a lost or
// altered point). And --from-regime: the start from a `regime` run's attractor, refused with
// a clear message for a missing file, a bad index, another case or another start value.
#include <gtest/gtest.h>

#include <signal.h>

#include <random>

#include "support/cli_process.hpp"

namespace vibroimpact {
namespace {

namespace fs = std::filesystem;
using testing::CliExit;
using testing::count_store_records;
using testing::read_text_file;
using testing::run_cli;
using testing::signal_after;
using testing::spawn_cli;
using testing::TempDir;
using testing::with;

const std::string kExample = std::string(VIBROIMPACT_SOURCE_DIR) + "/examples/paper_dual_spring.toml";
// The harmonic orbit over offset 60 -> 30 mm (C2 = 12 C1): about 60 points in 1 s, a stage
// grazing at 41.03 mm and a Neimark-Sacker point at 39.74 mm on the way.
const std::vector<std::string> kBranch = {"continue",  kExample,    "--set", "support.extra_stiffness=63360kN/m",
                                          "--param",   "support.offset=60mm:30mm", "--no-plots", "--quiet"};

TEST(ContinuationResume, KilledTwiceAtRandomMomentsTheResumedBranchIsByteIdentical) {
  TempDir dir;
  const auto err = dir.path() / "stderr.txt";
  const fs::path ref = dir.path() / "ref";
  const CliExit uninterrupted = run_cli(with(kBranch, {"-o", ref.string()}), err);
  ASSERT_EQ(uninterrupted.exit_code, 0) << uninterrupted.err;
  const std::size_t records = count_store_records(ref / "continue.store");  // the points and the end record
  ASSERT_GE(records, 40u);

  // Random moments (a different pair each run; the seed is printed for a failure's rerun).
  const unsigned seed = std::random_device{}();
  std::mt19937 random(seed);
  const std::size_t first = std::uniform_int_distribution<std::size_t>(1, records / 2)(random);
  // The second moment stays in the first three quarters: the branch's last records come faster
  // than the store is polled on a busy machine (a kill at 53 of 60 once came too late).
  const std::size_t second = std::uniform_int_distribution<std::size_t>(first + 1, records * 3 / 4)(random);
  SCOPED_TRACE("seed " + std::to_string(seed) + ": killed at " + std::to_string(first) + " and " +
               std::to_string(second) + " of " + std::to_string(records) + " records");
  const fs::path run = dir.path() / "run";
  const fs::path store = run / "continue.store";
  const CliExit a = signal_after(spawn_cli(with(kBranch, {"-o", run.string()}), err), store, first, SIGKILL, err);
  ASSERT_TRUE(a.killed) << "finished before it could be killed";
  EXPECT_FALSE(fs::exists(run / "branch.csv"));
  const CliExit b =
      signal_after(spawn_cli(with(kBranch, {"-o", run.string(), "--resume"}), err), store, second, SIGKILL, err);
  ASSERT_TRUE(b.killed) << "finished before it could be killed";
  const CliExit c = run_cli(with(kBranch, {"-o", run.string(), "--resume"}), err);
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(read_text_file(run / "branch.csv"), read_text_file(ref / "branch.csv"));
  EXPECT_EQ(read_text_file(run / "bifurcations.csv"), read_text_file(ref / "bifurcations.csv"));
  EXPECT_EQ(count_store_records(store), records);  // nothing computed twice into the store

  // Without --resume the store is not overwritten.
  const CliExit again = run_cli(with(kBranch, {"-o", run.string()}), err);
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find("use --resume to continue it, or --overwrite"), std::string::npos) << again.err;
}

TEST(ContinuationResume, CtrlCWritesTheBranchSoFarAndResumeFinishesIt) {
  TempDir dir;
  const auto err = dir.path() / "stderr.txt";
  const fs::path ref = dir.path() / "ref";
  ASSERT_EQ(run_cli(with(kBranch, {"-o", ref.string()}), err).exit_code, 0);
  const fs::path run = dir.path() / "run";
  const CliExit stopped =
      signal_after(spawn_cli(with(kBranch, {"-o", run.string()}), err), run / "continue.store", 20, SIGINT, err);
  ASSERT_EQ(stopped.exit_code, 130) << stopped.err;
  EXPECT_NE(stopped.err.find("with --resume to finish"), std::string::npos) << stopped.err;
  // What was found is written: the reference's first lines.
  const std::string partial = read_text_file(run / "branch.csv"), full = read_text_file(ref / "branch.csv");
  ASSERT_GT(partial.size(), 200u);
  EXPECT_LT(partial.size(), full.size());
  EXPECT_EQ(full.compare(0, partial.size(), partial), 0);
  ASSERT_EQ(run_cli(with(kBranch, {"-o", run.string(), "--resume"}), err).exit_code, 0);
  EXPECT_EQ(read_text_file(run / "branch.csv"), full);
  EXPECT_EQ(read_text_file(run / "bifurcations.csv"), read_text_file(ref / "bifurcations.csv"));
}

TEST(ContinuationFromRegime, StartsFromAnAttractorAndRefusesWhatDoesNotFit) {
  TempDir dir;
  const auto err = dir.path() / "stderr.txt";
  const fs::path regime = dir.path() / "regime";
  ASSERT_EQ(run_cli({"regime", kExample, "--quiet", "--no-plots", "-o", regime.string()}, err).exit_code, 0);
  const std::vector<std::string> cont = {"continue", kExample, "--quiet", "--no-plots", "--max-points", "8"};
  auto from = [&](const std::string& range, const std::string& reference, const std::string& out) {
    return run_cli(with(cont, {"--param", range, "--from-regime", reference, "-o", (dir.path() / out).string()}), err);
  };
  // The example's attractors at 30 mm are both k = 3 orbits: the branch is of k = 3.
  const CliExit ok = from("support.offset=30mm:31mm", regime.string() + "#2", "ok");
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const std::string branch = read_text_file(dir.path() / "ok" / "branch.csv");
  EXPECT_NE(branch.find("\n0,0.03,"), std::string::npos) << branch.substr(0, 400);
  const CliExit missing = from("support.offset=30mm:31mm", (dir.path() / "nothere").string(), "m");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("no such file"), std::string::npos) << missing.err;
  const CliExit index = from("support.offset=30mm:31mm", regime.string() + "#9", "i");
  EXPECT_EQ(index.exit_code, 2);
  EXPECT_NE(index.err.find("there is no attractor #9"), std::string::npos) << index.err;
  const CliExit bad = from("support.offset=30mm:31mm", regime.string() + "#two", "b");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--from-regime"), std::string::npos) << bad.err;
  const CliExit elsewhere = from("support.offset=32mm:33mm", regime.string(), "e");
  EXPECT_EQ(elsewhere.exit_code, 2);
  EXPECT_NE(elsewhere.err.find("was run at support.offset = 0.03"), std::string::npos) << elsewhere.err;
  const CliExit other = run_cli(with(cont, {"--set", "frame.mass=16000", "--param", "support.offset=30mm:31mm",
                                            "--from-regime", regime.string(), "-o", (dir.path() / "o").string()}),
                                err);
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("is of another case"), std::string::npos) << other.err;
  EXPECT_NE(other.err.find("mass = 16000"), std::string::npos) << other.err;
  // A regime.json whose attractors are not periodic (edited: the same run, classes changed).
  std::string text = read_text_file(regime / "regime.json");
  const std::string periodic = "\"regime\": \"periodic\"";
  for (auto at = text.find(periodic); at != std::string::npos; at = text.find(periodic, at))
    text.replace(at, periodic.size(), "\"regime\": \"chaotic\"");
  dir.write("chaotic/regime.json", text);
  const CliExit chaotic = from("support.offset=30mm:31mm", (dir.path() / "chaotic").string() + "#1", "c1");
  EXPECT_EQ(chaotic.exit_code, 2);
  EXPECT_NE(chaotic.err.find("is chaotic, not periodic"), std::string::npos) << chaotic.err;
  const CliExit none = from("support.offset=30mm:31mm", (dir.path() / "chaotic").string(), "c2");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("has no periodic attractor"), std::string::npos) << none.err;
}

TEST(ContinuationFromRegime, StartsAtTheStroboscopePhaseTheRegimeRunRecorded) {
  // A regime run sampled at omega t = 2 pi n + 1.2 rad records that phase in regime.json, and
  // the continuation starts there: its first branch point is that run's attractor (the same
  // orbit at the same phase: its stroboscopic w1 to the regime analysis' tolerance). Read at
  // phase 0 instead, the point is on no orbit and Newton fails at the start (exit 1).
  TempDir dir;
  const auto err = dir.path() / "stderr.txt";
  const fs::path regime = dir.path() / "regime";
  ASSERT_EQ(run_cli({"regime", kExample, "--quiet", "--no-plots", "--stroboscope-phase", "1.2", "-o", regime.string()},
                    err)
                .exit_code,
            0)
      << read_text_file(err);
  const std::string json = read_text_file(regime / "regime.json");
  EXPECT_NE(json.find("\"stroboscope_phase_rad\": 1.2,"), std::string::npos);
  const CliExit ok = run_cli({"continue", kExample, "--quiet", "--no-plots", "--max-points", "4", "--param",
                              "support.offset=30mm:31mm", "--from-regime", regime.string() + "#1", "-o",
                              (dir.path() / "ok").string()},
                             err);
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const std::string branch = read_text_file(dir.path() / "ok" / "branch.csv");
  const auto row = branch.find("\n0,0.03,");
  ASSERT_NE(row, std::string::npos) << branch.substr(0, 400);
  const double w1 = std::stod(branch.substr(row + 9));
  const auto strobe = json.find("\"stroboscope_w1_v1_w2_v2\": [");
  ASSERT_NE(strobe, std::string::npos);
  const double regime_w1 = std::stod(json.substr(json.find_first_of("-0123456789", strobe + 28)));
  EXPECT_NEAR(w1, regime_w1, 1e-5) << branch.substr(0, 400);
}

}  // namespace
}  // namespace vibroimpact
