// SPDX-License-Identifier: MIT
#include "vibroimpact/design/design_option_fields.hpp"

#include "vibroimpact/analysis/study_option_fields.hpp"

namespace vibroimpact {
namespace {

using namespace dimensions;

OptionFieldList<OperatingEnvelope> build_envelope() {
  using E = OperatingEnvelope;
  OptionFieldList<E> f;
  f.push_back(field("envelope.min_mass", &E::min_mass_kg, dimensions::kMass,
                    "lightest load (unset: the mass law's final mass), kg", positive()));
  f.push_back(field("envelope.max_mass", &E::max_mass_kg, dimensions::kMass,
                    "heaviest load (unset: the mass law's initial mass), kg", positive()));
  f.push_back(
      field("envelope.mass_points", &E::mass_points, kDimensionless, "masses sampled, evenly spaced, 1", at_least(1)));
  f.push_back(field("envelope.frequency_tolerance", &E::frequency_tolerance_hz, kFrequency,
                    "band: nominal excitation.frequency +- this, Hz", at_least(0)));
  f.push_back(field("envelope.frequency_points", &E::frequency_points, kDimensionless,
                    "frequencies sampled over the band (1: nominal only), 1", at_least(1)));
  f.push_back(field("envelope.contact_stiffness_spread", &E::contact_stiffness_spread, kDimensionless,
                    "relative spread: contact.stiffness * (1 +- spread), 1", at_least(0)));
  f.push_back(field("envelope.contact_stiffness_points", &E::contact_stiffness_points, kDimensionless,
                    "samples of the stiffness spread (1: nominal only), 1", at_least(1)));
  f.push_back(field("envelope.contact_damping_spread", &E::contact_damping_spread, kDimensionless,
                    "relative spread: contact.damping * (1 +- spread), 1", at_least(0)));
  f.push_back(field("envelope.contact_damping_points", &E::contact_damping_points, kDimensionless,
                    "samples of the damping spread (1: nominal only), 1", at_least(1)));
  return f;
}

OptionFieldList<DesignLimits> build_limits() {
  using L = DesignLimits;
  OptionFieldList<L> f;
  f.push_back(field("limits.require_harmonic", &L::require_harmonic, kDimensionless,
                    "a subharmonic, quasi-periodic or chaotic regime fails"));
  f.push_back(field("limits.allow_no_impacts", &L::allow_no_impacts, kDimensionless,
                    "a point where the load never bounces passes"));
  f.push_back(field("limits.max_impact_force", &L::max_impact_force_n, kForce,
                    "Fmax of any reachable regime (unset: no limit), N", positive()));
  f.push_back(field("limits.max_support_force", &L::max_support_force_n, kForce,
                    "support force of any reachable regime (unset: no limit), N", positive()));
  f.push_back(field("limits.max_sigma", &L::max_sigma, kDimensionless, "sigma = Fmax(k) / Fmax(1) (unset: no limit), 1",
                    positive()));
  f.push_back(field("limits.max_frame_amplitude", &L::max_frame_amplitude_m, kLength,
                    "half peak-to-peak of w1 (unset: no limit), m", positive()));
  f.push_back(field("limits.max_startup_support_force", &L::max_startup_support_force_n, kForce,
                    "peak support force in run-up / run-down (unset: no limit), N", positive()));
  f.push_back(field("limits.max_startup_displacement", &L::max_startup_displacement_m, kLength,
                    "peak |w1 - w1 static| in run-up / run-down (unset: no limit), m", positive()));
  f.push_back(field("limits.max_damage_per_hour", &L::max_damage_per_hour, kDimensionless,
                    "Miner's damage per operating hour, any component (unset: no limit), 1", positive()));
  f.push_back(field("limits.min_grid_acceleration", &L::min_grid_acceleration_g, kDimensionless,
                    "performance: grid acceleration (2 pi nu)^2 A1 of every reachable impacting regime, in g "
                    "(unset: no limit), 1",
                    positive()));
  return f;
}

OptionFieldList<StartupOptions> build_startup() {
  using S = StartupOptions;
  OptionFieldList<S> f;
  f.push_back(field("startup.start", &S::start_hz, kFrequency, "run-up start frequency, Hz", at_least(0)));
  f.push_back(field("startup.rate", &S::rate_hz_per_s, kFrequencyRate, "|df/dt| of both ramps, Hz/s", positive()));
  f.push_back(field("startup.settle", &S::settle_s, kTime,
                    "time at the working frequency after the run-up / before the run-down, s", at_least(0)));
  f.push_back(field("startup.run_down", &S::run_down, kDimensionless, "also simulate the run-down"));
  f.push_back(
      field("startup.run_down_end", &S::run_down_end_hz, kFrequency, "run-down target frequency, Hz", positive()));
  f.push_back(field("startup.force_scales_with_frequency", &S::force_scales_with_frequency, kDimensionless,
                    "a force amplitude scales as (f / nu)^2 during the ramps (an unbalance)"));
  f.push_back(field("startup.run_up_mass", &S::run_up_mass_kg, dimensions::kMass,
                    "load mass of the run-up (unset: the mass law's initial mass), kg", positive()));
  f.push_back(field("startup.run_down_mass", &S::run_down_mass_kg, dimensions::kMass,
                    "load mass of the run-down (unset: the mass law's final mass), kg", positive()));
  f.push_back(field("startup.samples_per_period", &S::samples_per_period, kDimensionless,
                    "recorded samples per working period, 1", positive()));
  f.push_back(field("startup.resonance_window", &S::resonance_window_factor, kDimensionless,
                    "resonance peak searched where f <= this x the upper natural frequency, 1", positive()));
  return f;
}

OptionFieldList<ShakeOutLoadOptions> build_loads() {
  using O = ShakeOutLoadOptions;
  OptionFieldList<O> f;
  f.push_back(field("loads.cycle_duration", &O::cycle_duration_s, kTime,
                    "length of one shake-out cycle (unset: the mass law's duration, else the case's), s", positive()));
  f.push_back(field("loads.samples_per_period", &O::samples_per_period, kDimensionless,
                    "force samples per excitation period for the counting, 1", positive()));
  f.push_back(
      field("loads.histogram_bins", &O::histogram_bins, kDimensionless, "bins of the load histograms, 1", at_least(1)));
  f.push_back(field("loads.hysteresis", &O::hysteresis_fraction, kDimensionless,
                    "rainflow gate: reversals below this x the largest range are ignored, 1", at_least(0)));
  return f;
}

OptionFieldList<DesignCheckOptions> build_design_check() {
  using D = DesignCheckOptions;
  OptionFieldList<D> f;
  append_nested(f, &D::envelope, operating_envelope_fields());
  append_nested(
      f, [](auto& o) -> auto& { return o.envelope_check.search.starts; }, initial_condition_set_fields(), "envelope.");
  append_nested(
      f, [](auto& o) -> auto& { return o.envelope_check.search.regime; }, regime_option_fields());
  OptionFieldList<EnvelopeCheckOptions> sigma;
  sigma.push_back(field("regime.single_spring_sigma_reference", &EnvelopeCheckOptions::single_spring_sigma_reference,
                        kDimensionless, "sigma's reference regime is that of the single-spring machine"));
  append_nested(f, &D::envelope_check, sigma);
  append_nested(f, &D::limits, design_limits_fields());
  f.push_back(field("startup.enabled", &D::check_startup, kDimensionless, "check the start-up / run-down transient"));
  append_nested(f, &D::startup, startup_option_fields());
  f.push_back(field("loads.enabled", &D::check_loads, kDimensionless, "check the loads of one shake-out cycle"));
  append_nested(f, &D::loads, shake_out_load_fields());
  return f;
}

}  // namespace

const OptionFieldList<OperatingEnvelope>& operating_envelope_fields() {
  static const auto list = build_envelope();
  return list;
}
const OptionFieldList<DesignLimits>& design_limits_fields() {
  static const auto list = build_limits();
  return list;
}
const OptionFieldList<StartupOptions>& startup_option_fields() {
  static const auto list = build_startup();
  return list;
}
const OptionFieldList<ShakeOutLoadOptions>& shake_out_load_fields() {
  static const auto list = build_loads();
  return list;
}
const OptionFieldList<DesignCheckOptions>& design_check_option_fields() {
  static const auto list = build_design_check();
  return list;
}

}  // namespace vibroimpact
