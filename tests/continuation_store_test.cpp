// SPDX-License-Identifier: MIT
// The continuation store (output/continuation_store.hpp) on the shared store core
// (output/record_file.hpp): records round-trip exactly, a torn last line is cut off on resume
// and later records follow it on a line of their own, a second writer is refused by the lock,
// and every refusal keeps its key and its message word for word (the strings are those of the
// store before it moved onto the core; a user's scripts may match them).
#include <gtest/gtest.h>

#include <fstream>

#include "support/test_helpers.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/output/continuation_store.hpp"

namespace vibroimpact {
namespace {

namespace fs = std::filesystem;
using testing::read_text_file;
using testing::TempDir;
using Durability = ContinuationStore::Durability;

/// A branch point with non-trivial values (exact doubles, a NaN, a 2 x 2 monodromy).
ContinuationRecord point_record(std::size_t index) {
  ContinuationCheckpoint c;
  c.point.parameter = 0.03 + 1e-3 * static_cast<double>(index) / 3.0;
  c.point.step = 0.1;
  c.point.orbit.converged = true;
  c.point.orbit.multiplicity = 1;
  c.point.orbit.state.t_s = 0.1 * static_cast<double>(index);
  c.point.orbit.state.x[kW2] = -1.0 / 7.0;
  c.point.orbit.monodromy = Eigen::MatrixXd{{0.5, -0.25}, {1.0 / 3.0, 2.0}};
  c.point.orbit.floquet_multipliers = {{0.5, 0.1}, {0.5, -0.1}};
  c.point.orbit.events.min_impact_velocity_mps = std::numeric_limits<double>::quiet_NaN();
  c.state.unknowns = {1.0, 2.0 / 3.0, 0.03};
  c.state.tangent = {0.0, 0.6, 0.8};
  ContinuationRecord r;
  r.index = index;
  r.point = c;
  return r;
}

struct Study {
  CaseFile base;
  std::string definition;
  std::size_t max_points = 50;
};

Study study() {
  Study s;
  s.base.machine.frame_mass_kg = 15960.0;
  ContinuationOptions o;
  o.key = "support.offset";
  o.from = 0.06;
  o.to = 0.03;
  s.definition = continuation_definition_text(o, MachineState{});
  return s;
}

template <class F>
InputError input_error_of(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError";
  return InputError("", "");
}

TEST(ContinuationStore, RecordsRoundTripAndATornLineIsCutOnResume) {
  TempDir dir;
  const Study s = study();
  const fs::path file = dir.path() / "continue.store";
  {
    ContinuationStore store =
        ContinuationStore::create(file, s.base, s.definition, s.max_points, false, Durability::NoSync);
    store.append(point_record(0));
    store.append(point_record(1));
  }
  const std::string whole = read_text_file(file);
  const std::string half = continuation_record_line(point_record(2)).substr(0, 40);
  std::ofstream(file, std::ios::app | std::ios::binary) << half;  // a kill in mid-write
  {
    ContinuationStore store = ContinuationStore::resume(file, s.base, s.definition, s.max_points, Durability::NoSync);
    EXPECT_TRUE(store.read_report().torn_tail);
    EXPECT_EQ(store.read_report().records, 2u);
    ASSERT_EQ(store.loaded().points.size(), 2u);
    EXPECT_FALSE(store.loaded().end);
    EXPECT_EQ(read_text_file(file), whole);  // cut back to the last complete line
    store.append(point_record(2));
    ContinuationRecord end;
    end.end = ContinuationEnd{"left the range", 17};
    store.append(end);
  }
  SweepStoreReadReport report;
  const ContinuationStoreContent content = ContinuationStore::read(file, s.definition, &report);
  EXPECT_EQ(report.invalid_lines, 0u);
  ASSERT_EQ(content.points.size(), 3u);
  ASSERT_TRUE(content.end);
  EXPECT_EQ(content.end->stop_reason, "left the range");
  EXPECT_EQ(content.end->orbits_computed, 17);
  // Exact: the written line of every point read back is the line of the record written.
  for (std::size_t i = 0; i < 3; ++i) {
    ContinuationRecord back;
    back.point = content.points[i];
    back.index = i;
    EXPECT_EQ(continuation_record_line(back), continuation_record_line(point_record(i))) << i;
  }
}

TEST(ContinuationStore, RefusalsKeepTheirKeysAndMessages) {
  TempDir dir;
  const Study s = study();
  const fs::path file = dir.path() / "continue.store";
  const std::string f = file.string();
  InputError e = input_error_of([&] { (void)ContinuationStore::resume(file, s.base, s.definition, s.max_points); });
  EXPECT_EQ(e.key(), "continuation_store.resume");
  EXPECT_EQ(e.why(), "there is no continuation store " + f + " to resume");
  {
    ContinuationStore first = ContinuationStore::create(file, s.base, s.definition, s.max_points);
    first.append(point_record(0));
    // While `first` holds the store, neither a resume nor an overwrite may touch it.
    e = input_error_of([&] { (void)ContinuationStore::resume(file, s.base, s.definition, s.max_points); });
    EXPECT_NE(e.why().find("being written by another running study"), std::string::npos) << e.what();
    e = input_error_of([&] { (void)ContinuationStore::create(file, s.base, s.definition, s.max_points, true); });
    EXPECT_NE(e.why().find("being written by another running study"), std::string::npos) << e.what();
  }
  e = input_error_of([&] { (void)ContinuationStore::create(file, s.base, s.definition, s.max_points); });
  EXPECT_EQ(e.key(), "continuation_store.overwrite");
  EXPECT_EQ(e.why(), f + " already holds a continuation: resume it to continue it, or overwrite it to start again");

  CaseFile other_case = s.base;
  other_case.machine.frame_mass_kg = 16000.0;
  e = input_error_of([&] { (void)ContinuationStore::resume(file, other_case, s.definition, s.max_points); });
  EXPECT_EQ(e.key(), "continuation_store.resume");
  EXPECT_EQ(e.why().rfind("refused: " + f + " was started with a different case: ", 0), 0u) << e.why();
  EXPECT_NE(e.why().find("16000"), std::string::npos) << e.why();  // names the line that differs

  const std::string other_definition = s.definition + "max_points = 7\n";
  e = input_error_of([&] { (void)ContinuationStore::resume(file, s.base, other_definition, s.max_points); });
  EXPECT_EQ(e.key(), "continuation_store.resume");
  EXPECT_EQ(
      e.why().rfind(
          "refused: " + f + " was started with a different continuation (parameter range, k, options or start): ", 0),
      0u)
      << e.why();
  e = input_error_of([&] { (void)ContinuationStore::read(file, other_definition); });
  EXPECT_EQ(e.why(), f + " holds a different continuation");

  const fs::path junk = dir.write("junk.store", "# vibroimpact sweep store, format 1\n");
  e = input_error_of([&] { (void)ContinuationStore::resume(junk, s.base, s.definition, s.max_points); });
  EXPECT_EQ(e.key(), "continuation_store.resume");
  EXPECT_EQ(e.why(), junk.string() + " has no valid continuation-store header; start again, overwriting it");
  e = input_error_of([&] { (void)ContinuationStore::read(junk, s.definition); });
  EXPECT_EQ(e.why(), junk.string() + " is not a continuation store (no valid header)");

  // The unchanged study resumes with what it held.
  ContinuationStore again = ContinuationStore::resume(file, s.base, s.definition, s.max_points);
  EXPECT_EQ(again.loaded().points.size(), 1u);
}

}  // namespace
}  // namespace vibroimpact
