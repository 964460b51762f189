// SPDX-License-Identifier: MIT
#pragma once
// The determinism check of a map: the same sweep run with 1, 2 and 3 threads must give the
// same sweep.csv, byte for byte.
#include <gtest/gtest.h>

#include <string>

#include "vibroimpact/analysis/sweep.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/output/study_output.hpp"

namespace vibroimpact::testing {

/// Runs `def` on `c` with 1, 2 and 3 threads, expects one sweep.csv, and returns the results of
/// the one-thread run.
inline SweepResults expect_same_sweep_for_one_two_and_three_threads(const CaseFile& c, const SweepDefinition& def) {
  std::string first_csv;
  SweepResults first;
  for (unsigned threads : {1u, 2u, 3u}) {
    SweepRunOptions run;
    run.threads = threads;
    SweepResults r = run_sweep(c, def, SweepResults::empty_for(def), run);
    EXPECT_TRUE(r.complete(def)) << threads << " threads";
    const std::string csv = sweep_csv(def, r);
    if (threads == 1) {
      first_csv = csv;
      first = std::move(r);
    } else {
      EXPECT_EQ(csv, first_csv) << threads << " threads";
    }
  }
  return first;
}

}  // namespace vibroimpact::testing
