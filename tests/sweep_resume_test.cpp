// SPDX-License-Identifier: MIT
// A study killed with SIGKILL part-way resumes with --resume: nothing finished is lost, nothing
// is computed twice, and the final files equal those of an uninterrupted run. A resume against
// a changed case or study is refused.
#include <gtest/gtest.h>

#include <signal.h>

#include <fstream>
#include <set>

#include "support/cli_process.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/output/sweep_store.hpp"

namespace vibroimpact {
namespace {

namespace fs = std::filesystem;
using testing::CliExit;
using testing::read_text_file;
using testing::run_cli;
using testing::signal_after;
using testing::spawn_cli;
using testing::store_record_lines;
using testing::TempDir;
using testing::with;

const std::string kExample = std::string(VIBROIMPACT_SOURCE_DIR) + "/examples/paper_dual_spring.toml";

/// Short transients: each point takes a few tens of milliseconds.
const std::vector<std::string> kQuick = {"--max-transient",    "60", "--min-transient", "10",
                                         "--analysis-periods", "8",  "--chaos-periods", "64",
                                         "--starts",           "3",  "--quiet",         "--no-plots"};

/// Runs the 36-point study once uninterrupted, once killed with SIGKILL after `kill_at`
/// records and resumed, and compares (the body of the two tests below).
void kill_resume_and_compare(std::size_t kill_at) {
  TempDir dir;
  const auto err = dir.path() / "stderr.txt";
  const std::vector<std::string> study =
      with({"sweep", kExample, "--vary", "support.offset=22mm:38mm:12", "--vary",
            "support.extra_stiffness=31680kN/m,52800kN/m,79200kN/m", "--threads", "2"},
           kQuick);
  const std::size_t points = 36;

  // The reference: one uninterrupted run.
  const CliExit ref = run_cli(with(study, {"-o", (dir.path() / "ref").string()}), err);
  ASSERT_EQ(ref.exit_code, 0) << ref.err;

  // Kill -9 part-way.
  const fs::path run = dir.path() / "run";
  const fs::path store = run / "sweep.store";
  const CliExit killed = signal_after(spawn_cli(with(study, {"-o", run.string()}), err), store, kill_at, SIGKILL, err);
  ASSERT_TRUE(killed.killed) << "the study finished before it could be killed; make it longer";
  const std::vector<std::string> before = store_record_lines(store);
  ASSERT_GE(before.size(), kill_at);
  ASSERT_LT(before.size(), points);
  EXPECT_FALSE(fs::exists(run / "sweep.csv"));

  // A record torn by the kill (half a line, no newline) must be ignored, not break the resume.
  {
    std::ofstream out(store, std::ios::app | std::ios::binary);
    out << before.back().substr(0, before.back().size() / 2);
  }

  const CliExit resumed = run_cli(with(study, {"-o", run.string(), "--resume"}), err);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;

  // Nothing lost: the records from before the kill are still first, byte for byte.
  const std::vector<std::string> after = store_record_lines(store);
  ASSERT_GE(after.size(), before.size());
  for (std::size_t i = 0; i < before.size(); ++i) EXPECT_EQ(after[i], before[i]) << "record " << i;
  // Nothing repeated: exactly one valid record per point.
  std::set<std::size_t> indices;
  for (const auto& line : after) {
    SweepRecord r;
    ASSERT_TRUE(parse_sweep_record_line(line, r)) << line;
    ASSERT_TRUE(r.point);
    EXPECT_TRUE(indices.insert(r.point->index).second) << "point " << r.point->index << " stored twice";
  }
  EXPECT_EQ(indices.size(), points);
  EXPECT_EQ(after.size(), points);
  // The final CSV equals that of the uninterrupted run.
  EXPECT_EQ(read_text_file(run / "sweep.csv"), read_text_file(dir.path() / "ref" / "sweep.csv"));
}

// Killed in the first seed pass (sweep.hpp: 12 of the 36 points are pass 0).
TEST(SweepResume, KilledStudyResumesWithoutLossOrRepeat) { kill_resume_and_compare(6); }

// Killed in the second pass: its seeds are then read back from the store (each attractor's end
// state and the harmonic orbit's, exact), and the resumed files are still byte-identical.
TEST(SweepResume, KilledInTheSeededPassResumesByteIdentical) { kill_resume_and_compare(20); }

// Ctrl-C reaches into a running point (issue 11: it was honoured only between points). Each
// point here needs a million periods of transient (minutes); after SIGINT the study must end
// within seconds with exit 130, store no half-finished point, and name --resume.
TEST(SweepResume, InterruptReachesIntoARunningPoint) {
  TempDir dir;
  const auto err = dir.path() / "stderr.txt";
  const fs::path run = dir.path() / "run";
  const pid_t pid = spawn_cli({"sweep", kExample, "--vary", "support.offset=22mm:38mm:4", "--threads", "2",
                               "--max-transient", "1000000", "--min-transient", "1000000", "--starts", "2",
                               "--quiet", "--no-plots", "-o", run.string()},
                              err);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // inside the first points by now
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int status = 0;
  bool ended = false;
  for (int poll = 0; poll < 100 && !ended; ++poll) {  // 10 s
    ended = waitpid(pid, &status, WNOHANG) == pid;
    if (!ended) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (!ended) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
  }
  ASSERT_TRUE(ended) << "the sweep went on for 10 s after SIGINT";
  ASSERT_TRUE(WIFEXITED(status)) << "ended by a signal, not by its handler";
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_EQ(testing::count_store_records(run / "sweep.store"), 0u);
  EXPECT_NE(read_text_file(err).find("--resume"), std::string::npos) << read_text_file(err);
}

TEST(SweepResume, KilledBifurcationContinuesFromTheStoredEndState) {
  TempDir dir;
  const auto err = dir.path() / "stderr.txt";
  const std::vector<std::string> study = with({"sweep", kExample, "--vary", "support.offset=24mm:36mm:16",
                                               "--bifurcation", "--bifurcation-periods", "6", "--threads", "2"},
                                              kQuick);
  const CliExit ref = run_cli(with(study, {"-o", (dir.path() / "ref").string()}), err);
  ASSERT_EQ(ref.exit_code, 0) << ref.err;
  const fs::path run = dir.path() / "run";
  const CliExit killed =
      signal_after(spawn_cli(with(study, {"-o", run.string()}), err), run / "sweep.store", 8, SIGKILL, err);
  ASSERT_TRUE(killed.killed) << "the study finished before it could be killed";
  const CliExit resumed = run_cli(with(study, {"-o", run.string(), "--resume"}), err);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(store_record_lines(run / "sweep.store").size(), 16u + 2u * 16u);  // points + up + down steps
  for (const char* file : {"sweep.csv", "bifurcation.csv", "bifurcation_impacts.csv", "bifurcation_steps.csv"})
    EXPECT_EQ(read_text_file(run / file), read_text_file(dir.path() / "ref" / file)) << file;
}

TEST(SweepResume, RefusedAgainstChangedCaseOrStudy) {
  TempDir dir;
  const auto err = dir.path() / "stderr.txt";
  const fs::path case_file = dir.write("case.toml", read_text_file(kExample));
  const std::string out = (dir.path() / "run").string();
  const std::vector<std::string> study =
      with({"sweep", case_file.string(), "--vary", "support.offset=26mm:34mm:3", "-o", out}, kQuick);
  ASSERT_EQ(run_cli(study, err).exit_code, 0);
  const std::string csv = read_text_file(dir.path() / "run" / "sweep.csv");

  // Without --resume an existing study is never overwritten.
  CliExit r = run_cli(study, err);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("already holds a study: use --resume to continue it, or --overwrite"), std::string::npos)
      << r.err;

  // A --set that changes the case.
  r = run_cli(with(study, {"--resume", "--set", "support.damping=100000"}), err);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--resume: refused"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("different case"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("damping = 127680"), std::string::npos) << r.err;  // names what changed
  EXPECT_NE(r.err.find("damping = 100000"), std::string::npos) << r.err;

  // An edited case file.
  {
    std::string text = read_text_file(case_file);
    text.replace(text.find("15960 kg"), 8, "16000 kg");
    dir.write("case.toml", text);
    r = run_cli(with(study, {"--resume"}), err);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("different case"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("mass = 16000"), std::string::npos) << r.err;
    dir.write("case.toml", read_text_file(kExample));
  }

  // A changed study definition (one more point).
  std::vector<std::string> other = study;
  other[3] = "support.offset=26mm:34mm:4";
  r = run_cli(with(other, {"--resume"}), err);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("different study definition"), std::string::npos) << r.err;

  // The unchanged study resumes (nothing to compute) and gives the same CSV.
  r = run_cli(with(study, {"--resume"}), err);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_text_file(dir.path() / "run" / "sweep.csv"), csv);
}

TEST(SweepResume, SecondWriterOfOneStoreIsRefused) {
  TempDir dir;
  CaseFile c;
  SweepDefinition def;
  def.axes.push_back(SweepAxis{"support.offset", {0.02, 0.03}, "support.offset=0.02,0.03"});
  c.machine.support = dual_spring(5.28e6, 3.168e7, 0.03, 127680.0);
  const fs::path file = dir.path() / "sweep.store";
  SweepStore first = SweepStore::create(file, c, def);
  // While `first` holds the store, neither a resume nor an overwrite may touch it.
  try {
    (void)SweepStore::resume(file, c, def);
    ADD_FAILURE() << "a second writer was allowed to resume";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("being written by another running study"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)SweepStore::create(file, c, def, true), InputError);
}

}  // namespace
}  // namespace vibroimpact
