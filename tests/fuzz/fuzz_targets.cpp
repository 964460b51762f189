// SPDX-License-Identifier: MIT
// libFuzzer targets of the input readers: one executable per reader, chosen at compile time
// by VIBROIMPACT_FUZZ_TARGET (tests/fuzz/CMakeLists.txt). A reader may reject its input with a
// UserError (a message for the user); anything else (a crash, a sanitizer report, another
// exception, a hang) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "vibroimpact/design/design_spec.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/formats/mass_table_csv.hpp"
#include "vibroimpact/formats/units.hpp"
#include "vibroimpact/identification/measurement_csv.hpp"
#include "vibroimpact/output/sweep_store.hpp"

namespace {

void read_input(std::string_view text) {
  using namespace vibroimpact;
#if VIBROIMPACT_FUZZ_TARGET == 1
  (void)parse_case_toml(text, "fuzz.toml");
#elif VIBROIMPACT_FUZZ_TARGET == 2
  (void)parse_quantity(text);
#elif VIBROIMPACT_FUZZ_TARGET == 3
  (void)parse_measurement_csv(text, "fuzz.csv", MeasurementCsvOptions{});
#elif VIBROIMPACT_FUZZ_TARGET == 4
  (void)parse_mass_table_csv(text, "fuzz.csv");
#elif VIBROIMPACT_FUZZ_TARGET == 5
  (void)parse_design_spec_toml(text, "fuzz.toml", Case{});
#elif VIBROIMPACT_FUZZ_TARGET == 6
  SweepRecord record;
  (void)parse_sweep_record_line(text, record);
#else
#error "VIBROIMPACT_FUZZ_TARGET must be 1..6"
#endif
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    read_input(std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const vibroimpact::UserError&) {
    // Rejected with a message: the expected outcome for bad input.
  }
  return 0;
}
