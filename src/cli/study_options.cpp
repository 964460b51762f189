// SPDX-License-Identifier: MIT
#include "study_options.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/units.hpp"

namespace vibroimpact::cli {
namespace {

double quantity_option(const std::string& option, const std::string& text, const Dimension& d) {
  try {
    return parse_value_as(text, d);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{} '{}': {}", option, text, e.what()));
  }
}

}  // namespace

void add_study_options(CLI::App& command, StudyCommandOptions& o) {
  const RegimeOptions defaults;
  command.add_option("--starts", o.starts,
                     "Initial conditions per point: zero, static equilibrium, and N - 2 random ones from a box "
                     "around the equilibrium (1: static equilibrium only)")
      ->capture_default_str();
  command.add_option("--seed", o.seed, "Seed of the random initial conditions")->capture_default_str();
  command.add_option("--max-k", o.max_k, "Largest multiplicity k looked for")->capture_default_str();
  command.add_option("--threads", o.threads, "Worker threads (0: all cores)")->capture_default_str();
  command.add_option("--min-transient", o.min_transient,
                     fmt::format("Never decide before this many periods (default {})", defaults.min_transient_periods));
  command.add_option("--max-transient", o.max_transient,
                     fmt::format("Give up settling after this many periods (default {})", defaults.max_transient_periods));
  command.add_option("--analysis-periods", o.analysis_periods,
                     fmt::format("Periods recorded in the steady window (default {})", defaults.analysis_periods));
  command.add_option("--chaos-periods", o.chaos_periods,
                     fmt::format("Extra periods for the 0-1 test when no period is found; 0: test the transient's second half (default {})",
                                 defaults.chaos_test_periods));
  command.add_option("--tolerance", o.tolerance,
                     fmt::format("Scaled distance under which the stroboscopic map repeats (default {})", defaults.tolerance));
  command.add_option("--loose-tolerance", o.loose_tolerance,
                     fmt::format("Repeat tolerance accepted at the end of the transient budget (default {})",
                                 defaults.loose_tolerance));
  command.add_option("--mass", o.mass,
                     "Variable load mass: 'frozen' (analyse at a constant mass, --frozen-mass or the initial one) "
                     "or 'drift' (the variable-mass run, drift-compensated period test)")
      ->check(CLI::IsMember({"frozen", "drift"}))
      ->capture_default_str();
  command.add_option("--frozen-mass", o.frozen_mass, "Load mass for --mass frozen, e.g. \"3000 kg\"");
  command.add_option("--box", o.box, "Half-width of the random starts' displacements, e.g. \"5 mm\" (default 5 mm)");
  command.add_option("--velocity-box", o.velocity_box,
                     "Half-width of the random starts' velocities, e.g. \"0.1 m/s\" (default 0.1 m/s)");
  command.add_option("--reference-force", o.reference_force,
                     "sigma reference force where no harmonic regime coexists, e.g. \"120 kN\"");
  command.add_flag("-q,--quiet", o.quiet, "No progress line on stderr");
  command.add_flag("--no-plots", o.no_plots, "Do not draw figures or report.html");
  command.add_flag("--no-extrapolation", o.no_extrapolation,
                   "Do not jump slowly converging transients to their extrapolated limit (docs/regimes-and-sweeps.md)");
}

AttractorSearchOptions attractor_search_options(const StudyCommandOptions& o) {
  using namespace dimensions;
  AttractorSearchOptions s;
  if (o.starts < 1) throw InputError(fmt::format("--starts: must be at least 1, got {}", o.starts));
  s.starts.zero = o.starts >= 2;
  s.starts.static_equilibrium = true;
  s.starts.random_starts = std::max(0, o.starts - 2);
  s.starts.seed = o.seed;
  if (o.max_k < 1 || o.max_k > 64) throw InputError(fmt::format("--max-k: must be in 1..64, got {}", o.max_k));
  s.regime.max_multiplicity = o.max_k;
  s.threads = o.threads;
  RegimeOptions& r = s.regime;
  r.extrapolate = !o.no_extrapolation;
  auto count = [](const char* name, int v, int min) {
    if (v < min) throw InputError(fmt::format("{}: must be at least {}, got {}", name, min, v));
    return v;
  };
  if (o.min_transient >= 0) r.min_transient_periods = o.min_transient;
  auto chaos_periods = [](int v) {
    if (v != 0 && v < 16)
      throw InputError(fmt::format("--chaos-periods: must be 0 (test the transient's second half) or at least 16, got {}", v));
    return v;
  };
  if (o.max_transient != -1) r.max_transient_periods = count("--max-transient", o.max_transient, 1);
  if (o.analysis_periods != -1) r.analysis_periods = count("--analysis-periods", o.analysis_periods, 1);
  if (o.chaos_periods != -1) r.chaos_test_periods = chaos_periods(o.chaos_periods);
  if (r.min_transient_periods > r.max_transient_periods)
    throw InputError(fmt::format("--min-transient ({}) is more than --max-transient ({})", r.min_transient_periods,
                                 r.max_transient_periods));
  if (o.tolerance != -1.0) {
    if (!(o.tolerance > 0.0)) throw InputError("--tolerance: must be positive");
    r.tolerance = o.tolerance;
  }
  if (o.loose_tolerance != -1.0) {
    if (!(o.loose_tolerance > 0.0)) throw InputError("--loose-tolerance: must be positive");
    r.loose_tolerance = o.loose_tolerance;
  }
  r.mass_handling = o.mass == "drift" ? MassHandling::DriftCompensated : MassHandling::FrozenMass;
  if (!o.frozen_mass.empty()) {
    const double m = quantity_option("--frozen-mass", o.frozen_mass, dimensions::kMass);
    if (!(m > 0.0)) throw InputError("--frozen-mass: must be positive");
    if (r.mass_handling != MassHandling::FrozenMass) throw InputError("--frozen-mass: needs --mass frozen");
    r.frozen_mass_kg = m;
  }
  if (!o.box.empty()) {
    s.starts.displacement_box_m = quantity_option("--box", o.box, kLength);
    if (!(s.starts.displacement_box_m >= 0.0)) throw InputError("--box: must not be negative");
  }
  if (!o.velocity_box.empty()) {
    s.starts.velocity_box_mps = quantity_option("--velocity-box", o.velocity_box, kVelocity);
    if (!(s.starts.velocity_box_mps >= 0.0)) throw InputError("--velocity-box: must not be negative");
  }
  if (!o.reference_force.empty()) {
    const double f = quantity_option("--reference-force", o.reference_force, kForce);
    if (!(f > 0.0)) throw InputError("--reference-force: must be positive");
    s.reference_force_n = f;
  }
  return s;
}

}  // namespace vibroimpact::cli
