// SPDX-License-Identifier: MIT
// The identity of a study: its validation and its canonical text. The grid, the scheduler,
// the bifurcation branches and the sigma reference are in sweep_*.cpp and bifurcation_branch.cpp.
#include "vibroimpact/analysis/sweep.hpp"

#include <fmt/format.h>

#include "vibroimpact/errors.hpp"

namespace vibroimpact {

void SweepDefinition::validate() const {
  if (axes.empty()) throw InputError("--vary: give one or two keys to vary (e.g. --vary support.offset=20mm:45mm:26)");
  if (axes.size() > 2) throw InputError(fmt::format("--vary: at most two keys can be varied, got {}", axes.size()));
  for (const auto& a : axes)
    if (a.values.empty()) throw InputError(fmt::format("--vary '{}': no values", a.spec));
  if (axes.size() == 2 && axes[0].key == axes[1].key)
    throw InputError(fmt::format("--vary: key '{}' is varied twice", axes[0].key));
  if (bifurcation.enabled && axes.size() != 1)
    throw InputError("--bifurcation: needs exactly one --vary key (a 1-D study)");
  if (bifurcation.enabled && bifurcation.sample_periods < 1)
    throw InputError("--bifurcation-periods: must be at least 1");
  if (search.regime.analysis_periods < 1) throw InputError("--analysis-periods: must be at least 1");
  if (search.regime.max_transient_periods < 1) throw InputError("--max-transient: must be at least 1");
  if (search.regime.min_transient_periods < 0) throw InputError("--min-transient: must not be negative");
  if (search.regime.max_multiplicity < 1) throw InputError("--max-k: must be at least 1");
  const int starts = (search.starts.zero ? 1 : 0) + (search.starts.static_equilibrium ? 1 : 0) + search.starts.random_starts;
  if (starts < 1) throw InputError("--starts: must be at least 1");
}

std::string sweep_definition_text(const SweepDefinition& def) {
  // One setting per line, numbers in shortest round-trip form (exact), so that a refused
  // resume can quote the lines that changed.
  std::string s = "study format 1\n";
  for (const auto& a : def.axes) {
    // The values, not the option text: "20mm:30mm:3" and "0.02:0.03:3" are the same study.
    s += fmt::format("vary {} over {} values:", a.key, a.values.size());
    for (double v : a.values) s += fmt::format(" {}", v);
    s += '\n';
  }
  const RegimeOptions& r = def.search.regime;
  const InitialConditionSet& st = def.search.starts;
  auto line = [&s](std::string_view name, const auto& value) { s += fmt::format("{} = {}\n", name, value); };
  line("max multiplicity", r.max_multiplicity);
  line("min transient periods", r.min_transient_periods);
  line("max transient periods", r.max_transient_periods);
  line("settle window", r.settle_window);
  line("tolerance", r.tolerance);
  line("loose tolerance", r.loose_tolerance);
  line("analysis periods", r.analysis_periods);
  line("chaos test periods", r.chaos_test_periods);
  line("chaos threshold", r.chaos_threshold);
  line("capture tolerance", r.capture_tolerance);
  line("extrapolation", r.extrapolate ? fmt::format("trigger {} max jump {} max multiplier {}", r.extrapolation_trigger,
                                                    r.max_extrapolation_jump, r.max_extrapolated_multiplier)
                                      : std::string("off"));
  line("stroboscope phase", r.stroboscope_phase_rad);
  line("mass handling", r.mass_handling == MassHandling::FrozenMass ? "frozen" : "drift-compensated");
  line("frozen mass", r.frozen_mass_kg ? fmt::format("{} kg", *r.frozen_mass_kg) : std::string("initial mass"));
  line("start zero", st.zero);
  line("start static equilibrium", st.static_equilibrium);
  line("random starts", st.random_starts);
  line("seed", st.seed);
  line("displacement box", st.displacement_box_m);
  line("velocity box", st.velocity_box_mps);
  line("identity tolerance", def.search.identity_tolerance);
  line("reference force", def.search.reference_force_n ? fmt::format("{} N", *def.search.reference_force_n)
                                                       : std::string("none"));
  line("bifurcation", def.bifurcation.enabled);
  line("bifurcation sample periods", def.bifurcation.sample_periods);
  return s;
}


}  // namespace vibroimpact
