// SPDX-License-Identifier: MIT
// One point of a study: the attractor search at the point, reduced to what the study keeps.
#include <limits>
#include <new>

#include "vibroimpact/analysis/sweep.hpp"

namespace vibroimpact {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// What a study keeps of an attractor.
SweepAttractor reduce(const Attractor& a) {
  SweepAttractor r;
  const RegimeReport& rep = a.report;
  r.regime = rep.regime;
  r.multiplicity = rep.multiplicity;
  r.basin_share = a.basin_share;
  r.starts_reached = a.starts_reached;
  r.impacts_per_cycle = rep.impacts_per_cycle;
  r.max_impact_force_n = rep.max_impact_force_n;
  r.max_support_force_n = rep.max_support_force_n;
  r.frame_amplitude_m = rep.frame_amplitude_m;
  r.load_amplitude_m = rep.load_amplitude_m;
  r.mean_impact_velocity_mps = rep.mean_impact_velocity_mps;
  r.sigma = a.sigma;
  r.sigma_reference = a.sigma_reference;
  r.method = rep.method;
  r.transient_periods = rep.transient_periods;
  r.settled = rep.settled;
  for (const auto& p : rep.stroboscope) r.stroboscope_w1_m.push_back(p.w1);
  r.largest_lyapunov_per_s = rep.largest_lyapunov_per_s;
  r.end_state = rep.end_state;
  return r;
}

}  // namespace

std::optional<SweepPointResult> compute_sweep_point(const CaseFile& base, const SweepDefinition& def, std::size_t p,
                                                    const SearchSeeds& seeds, const std::atomic<bool>* cancel) {
  const CaseFile point = point_case(base, def, p);
  AttractorSearchOptions o = def.search;
  o.regime.solver = point.solver;
  o.threads = 1;  // points run in parallel; the starts of one point one after another
  o.sequential_starts = true;
  o.regime.capture_irregular = o.irregular_capture;
  o.regime.record_portrait = false;
  // A point seeded from both sides has states from nearby parameters already: the two
  // continuation probes (states from f (1 +- step)) play the same part and are not run. At the
  // end of an axis (one source point) they are: there the seeds alone lost the nominal
  // machine's second k = 3 attractor in a mass study (docs/regimes-and-sweeps.md).
  if (!seeds.starts.empty() && seeds.source_points >= 2) o.starts.continuation_step = 0.0;
  o.cancel = cancel;
  const AttractorSearch search = find_attractors(point.machine, o, seeds);
  // A point is stored whole or not at all: an interrupted search gives no point, and one that
  // ran out of memory fails the point as before (the durable store keeps the finished points;
  // --resume reruns this one).
  if (!search.stopped.empty()) {
    if (cancel && cancel->load()) return std::nullopt;
    throw std::bad_alloc();
  }
  SweepPointResult r;
  r.index = p;
  r.values = def.point_values(p);
  for (const auto& a : search.attractors) r.attractors.push_back(reduce(a));
  r.harmonic_force_n = search.harmonic_force_n;
  r.note = search.note;
  r.coverage = search.coverage;
  r.harmonic_state = search.harmonic_state;
  return r;
}

std::size_t dominant_attractor(const SweepPointResult& p) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < p.attractors.size(); ++i)
    if (p.attractors[i].starts_reached > p.attractors[best].starts_reached) best = i;
  return best;
}

double dangerous_basin_share(const SweepPointResult& p) {
  double share = 0.0;
  for (const SweepAttractor& a : p.attractors) {
    const bool subharmonic = a.regime == RegimeClass::Periodic && a.multiplicity >= 2;
    if (subharmonic || a.regime == RegimeClass::QuasiPeriodic || a.regime == RegimeClass::Chaotic)
      share += a.basin_share;
  }
  return share;
}

double multiplicity_code(const SweepAttractor& a) {
  switch (a.regime) {
    case RegimeClass::Periodic: return static_cast<double>(a.multiplicity);
    case RegimeClass::QuasiPeriodic:
    case RegimeClass::Chaotic: return 0.0;
    case RegimeClass::NoImpacts: return -1.0;
    case RegimeClass::Diverged: return -2.0;
    case RegimeClass::Failed: return kNaN;
  }
  return kNaN;
}

}  // namespace vibroimpact
