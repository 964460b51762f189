// SPDX-License-Identifier: MIT
// Basin maps (analysis/basins.hpp): labels checked against long direct runs, the same map for
// any thread count, and a map killed with SIGKILL that resumes to the same files.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>
#include <sys/wait.h>

#include <chrono>
#include <random>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "support/test_helpers.hpp"
#include "vibroimpact/analysis/basins.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/output/basin_output.hpp"
#include "vibroimpact/output/basin_store.hpp"

namespace vibroimpact {
namespace {

namespace fs = std::filesystem;
using testing::read_text_file;
using testing::TempDir;

const std::string kExample = std::string(VIBROIMPACT_SOURCE_DIR) + "/examples/paper_dual_spring.toml";

/// The dual-spring machine at its nominal point, on the plane of the excitation phase and the
/// load's start relative to the grid (default ranges).
BasinDefinition dual_spring_map(const Case& c, std::size_t n) {
  return parse_basin_plane(c, "phase,delta", fmt::format("{}x{}", n, n), "");
}

// Reference: long direct simulations, independent of the map's shortcuts. Each checked cell
// is run alone with 10x the map's transient budget (50000 periods), a 10x tighter repeat
// tolerance, no capture by known attractors and no extrapolation; the attractor it settles on
// must be the one the map gives the cell (same k, same stroboscopic orbit, Fmax within 2 %).
// Checked: 6 randomly drawn cells, and the first cell of every attractor with a small basin.
TEST(BasinMap, LabelsAgreeWithLongDirectSimulations) {
  const CaseFile file = read_case_file(kExample);
  const Case& c = file.machine;
  const BasinDefinition def = dual_spring_map(c, 12);
  BasinRunOptions run;
  run.threads = 2;
  const BasinResults results = run_basins(c, def, BasinResults::empty_for(def), run);
  const BasinMap map = classify_basins(c, def, results);
  ASSERT_GE(map.attractors.size(), 1u);
  double total = 0.0;
  for (const auto& a : map.attractors) total += a.share;
  EXPECT_NEAR(total, 1.0, 1e-12);

  std::vector<std::size_t> cells;
  std::mt19937_64 rng(13);
  for (int i = 0; i < 6; ++i) cells.push_back(static_cast<std::size_t>(rng() % def.cell_count()));
  for (std::size_t a = 0; a < map.attractors.size(); ++a)
    if (map.attractors[a].share < 0.5)
      cells.push_back(static_cast<std::size_t>(std::find(map.labels.begin(), map.labels.end(), static_cast<int>(a)) -
                                               map.labels.begin()));
  RegimeOptions strict = def.options.regime;
  strict.max_transient_periods = 10 * def.options.regime.max_transient_periods;
  strict.tolerance = def.options.regime.tolerance / 10.0;
  strict.extrapolate = false;
  strict.capture_tolerance = 0.0;
  for (std::size_t cell : cells) {
    const std::size_t ix = cell % def.x.count, iy = cell / def.x.count;
    const RegimeReport direct = analyse_regime(c, def.cell_state(c, ix, iy), strict);
    BasinCell d;
    d.regime = direct.regime;
    d.multiplicity = direct.multiplicity;
    d.max_impact_force_n = direct.max_impact_force_n;
    d.period_residual = direct.period_residual;
    d.stroboscope = direct.stroboscope;
    const BasinCell& labelled = map.attractors[static_cast<std::size_t>(map.labels[cell])].representative;
    EXPECT_TRUE(same_basin_attractor(labelled, d, c.excitation.frequency_hz, def.options))
        << "cell " << cell << ": map says k = " << labelled.multiplicity << ", Fmax " << labelled.max_impact_force_n
        << " N; direct run (" << direct.transient_periods << " periods, " << direct.method << ") k = "
        << direct.multiplicity << ", Fmax " << direct.max_impact_force_n << " N";
  }
}

// Reference: determinism by construction (each row depends only on the seeds and its cells).
TEST(BasinMap, SameMapForOneAndTwoThreads) {
  const CaseFile file = read_case_file(kExample);
  const Case& c = file.machine;
  const BasinDefinition def = dual_spring_map(c, 6);
  BasinRunOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const BasinResults r1 = run_basins(c, def, BasinResults::empty_for(def), one);
  const BasinResults r2 = run_basins(c, def, BasinResults::empty_for(def), two);
  const BasinMap m1 = classify_basins(c, def, r1), m2 = classify_basins(c, def, r2);
  EXPECT_EQ(basins_csv(def, r1, m1), basins_csv(def, r2, m2));
  EXPECT_EQ(basin_attractors_csv(m1), basin_attractors_csv(m2));
  ASSERT_TRUE(r1.seeds && r2.seeds);
  EXPECT_EQ(basin_record_line(BasinRecord{r1.seeds, {}}), basin_record_line(BasinRecord{r2.seeds, {}}));
}

// Reference: counting. A 4 x 4 map with two labels in a checkerboard has every cell on the
// boundary; in two half planes, the cells of the two middle columns only.
TEST(BasinMap, SharesStandardErrorsAndBoundaryFractionCountCells) {
  const Case c;
  BasinDefinition def = parse_basin_plane(c, "delta,delta_v", "4x4", "");
  BasinResults r = BasinResults::empty_for(def);
  r.seeds = BasinSeeds{};
  BasinCell low, high;
  low.regime = high.regime = RegimeClass::Periodic;
  low.multiplicity = 1;
  high.multiplicity = 2;
  for (bool checker : {true, false}) {
    for (std::size_t iy = 0; iy < 4; ++iy) {
      r.rows[iy] = BasinRow{iy, {}};
      for (std::size_t ix = 0; ix < 4; ++ix)
        r.rows[iy]->cells.push_back((checker ? (ix + iy) % 2 == 0 : ix < 2) ? low : high);
    }
    const BasinMap map = classify_basins(c, def, r);
    ASSERT_EQ(map.attractors.size(), 2u);
    EXPECT_EQ(map.attractors[0].cells, 8u);
    EXPECT_DOUBLE_EQ(map.attractors[0].share, 0.5);
    EXPECT_DOUBLE_EQ(map.attractors[0].share_standard_error, std::sqrt(0.25 / 16.0));
    EXPECT_DOUBLE_EQ(map.boundary_fraction, checker ? 1.0 : 0.5);
  }
}

TEST(BasinMap, BadPlaneGridOrRangeIsNamed) {
  const Case c;
  VIBROIMPACT_EXPECT_THROW_WITH(parse_basin_plane(c, "delta", "4x4", ""), InvalidOption, "basins.plane");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_basin_plane(c, "delta,height", "4x4", ""), InvalidOption, "basins.plane",
                                "height");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_basin_plane(c, "delta,v1", "4x0", ""), InvalidOption, "basins.grid");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_basin_plane(c, "delta,v1", "4x4", "1:2"), InvalidOption, "basins.range");
  VIBROIMPACT_EXPECT_THROW_WITH(parse_basin_plane(c, "delta,v1", "4x4", "1kg:2kg,0:1"), InvalidOption,
                                "basins.range");
  const BasinDefinition same = parse_basin_plane(c, "delta,delta", "4x4", "");
  VIBROIMPACT_EXPECT_THROW_WITH(same.validate(c), InvalidOption, "basins.plane");
  Case motion = c;
  motion.excitation.kind = ExcitationKind::PrescribedMotion;
  motion.excitation.motion_amplitude_m = 1e-3;
  const BasinDefinition frame = parse_basin_plane(motion, "w1,delta", "4x4", "");
  VIBROIMPACT_EXPECT_THROW_WITH(frame.validate(motion), InvalidOption, "basins.plane", "prescribed");
}

// ---- Resume after SIGKILL (the CLI, as a user runs it) ----------------------------------------

pid_t spawn_cli(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::FILE* err = std::freopen("/dev/null", "w", stderr);
    std::FILE* out = std::freopen("/dev/null", "w", stdout);
    (void)err, (void)out;
    std::vector<char*> argv;
    std::string cli = VIBROIMPACT_CLI;
    argv.push_back(cli.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(cli.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

/// Exit code, or -1 when killed by a signal.
int wait_cli(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::size_t count_records(const fs::path& store) {
  if (!fs::exists(store)) return 0;
  std::istringstream in(read_text_file(store));
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) n += !line.empty() && line[0] != '#';
  return n;
}

TEST(BasinMap, KilledMapResumesToTheSameFiles) {
  TempDir dir;
  const std::vector<std::string> map = {"basins", kExample, "--plane", "delta,delta_v", "--grid", "6x12", "--threads", "2", "--quiet", "--no-plots"};
  auto with_out = [&](const fs::path& out, std::vector<std::string> extra) {
    std::vector<std::string> a = map;
    a.push_back("-o");
    a.push_back(out.string());
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  ASSERT_EQ(wait_cli(spawn_cli(with_out(dir.path() / "ref", {}))), 0);

  const fs::path run = dir.path() / "run";
  const pid_t pid = spawn_cli(with_out(run, {}));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  bool killed = false;
  while (std::chrono::steady_clock::now() < deadline) {
    if (count_records(run / "basins.store") >= 4) {  // the seeds and three rows
      kill(pid, SIGKILL);
      killed = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const int killed_code = wait_cli(pid);
  ASSERT_TRUE(killed && killed_code == -1) << "the map finished before it could be killed; make it longer";
  const std::size_t before = count_records(run / "basins.store");
  ASSERT_LT(before, 13u);
  EXPECT_FALSE(fs::exists(run / "basins.csv"));

  ASSERT_EQ(wait_cli(spawn_cli(with_out(run, {"--resume"}))), 0);
  EXPECT_EQ(count_records(run / "basins.store"), 13u);  // seeds + 12 rows, none twice
  for (const char* f : {"basins.csv", "basin_attractors.csv", "basins.json"})
    EXPECT_EQ(read_text_file(run / f), read_text_file(dir.path() / "ref" / f)) << f;
  // A changed definition is refused.
  std::vector<std::string> other = with_out(run, {"--resume"});
  other[5] = "6x10";
  EXPECT_EQ(wait_cli(spawn_cli(other)), 2);
}

}  // namespace
}  // namespace vibroimpact
