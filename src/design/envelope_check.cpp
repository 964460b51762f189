// SPDX-License-Identifier: MIT
#include "vibroimpact/design/envelope_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <numbers>

#include <fmt/format.h>

#include "envelope_point_bytes.hpp"
#include "vibroimpact/analysis/sigma_reference.hpp"
#include "vibroimpact/distributed/work_pool.hpp"
#include "vibroimpact/simulation/simulate.hpp"
#include "vibroimpact/util/early_stop.hpp"
#include "vibroimpact/util/parallel_for.hpp"

namespace vibroimpact {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string regime_name(const RegimeReport& r) {
  if (r.regime == RegimeClass::Periodic)
    return r.multiplicity == 1 ? "harmonic (k = 1)" : fmt::format("k = {}", r.multiplicity);
  return to_string(r.regime);
}

std::string kn(double f) { return fmt::format("{:.1f} kN", f / 1e3); }

/// Fmax(1) of the single-spring machine (extra stages removed) at the same point, if harmonic.
std::optional<double> single_spring_reference(const Case& point_case, const AttractorSearchOptions& o) {
  if (point_case.support.extra_count == 0) return std::nullopt;
  Case single = point_case;
  single.support.extra_count = 0;
  Case at_rest = single;
  at_rest.initial.kind = InitialConditionKind::StaticEquilibrium;
  const RegimeReport r = analyse_regime(single, initial_state(at_rest), o.regime);
  if (!is_harmonic_impacting(r)) return std::nullopt;
  return r.max_impact_force_n;
}

/// The sigma reference of one envelope point; re-bases the attractors' sigma on the
/// single-spring machine when that is the reference (one more regime run, counted in `runs`).
SigmaReference point_sigma_reference(const Case& c, const AttractorSearchOptions& so,
                                     const EnvelopeCheckOptions& options, AttractorSearch& search, int& runs) {
  if (search.harmonic_force_n) {
    // find_attractors' own reference: the coexisting harmonic regime or this point's orbit.
    const std::string source =
        search.attractors.empty() ? std::string("coexisting harmonic regime") : search.attractors.front().sigma_reference;
    return {*search.harmonic_force_n, source};
  }
  if (!options.single_spring_sigma_reference || c.support.extra_count == 0)
    return {kNaN, "none (no harmonic regime coexists)"};
  ++runs;
  const auto ref = single_spring_reference(c, so);
  if (!ref) return {kNaN, "none (no harmonic regime coexists, nor for the single-spring machine)"};
  SigmaReference single{*ref, "harmonic regime of the single-spring machine (C1 only) at this point"};
  apply_sigma_reference(search.attractors, single);
  return single;
}

EnvelopePointCheck check_point(const Case& design, const EnvelopePoint& p, const DesignLimits& limits,
                               const EnvelopeCheckOptions& options, int& runs) {
  EnvelopePointCheck out;
  out.point = p;
  const Case c = case_at(design, p);
  AttractorSearchOptions so = options.search;
  so.threads = 1;
  so.regime.cancel = so.cancel;  // also the single-spring reference's run
  out.search = find_attractors(c, so);
  runs = out.search.starts;
  // sigma reference (see the header): coexisting harmonic, else the single-spring machine.
  const SigmaReference reference = point_sigma_reference(c, so, options, out.search, runs);
  out.sigma_reference_n = reference.force_n;
  out.sigma_reference = reference.source;
  bool sigma_undefined = false;
  for (const auto& a : out.search.attractors) {
    const RegimeReport& r = a.report;
    if (r.regime == RegimeClass::Periodic && r.impacts_in_window > 0)
      out.worst_multiplicity = std::max(out.worst_multiplicity, r.multiplicity);
    out.max_impact_force_n = std::max(out.max_impact_force_n, r.max_impact_force_n);
    out.max_support_force_n = std::max(out.max_support_force_n, r.max_support_force_n);
    out.max_frame_amplitude_m = std::max(out.max_frame_amplitude_m, r.frame_amplitude_m);
    if (std::isfinite(a.sigma)) out.max_sigma = std::max(out.max_sigma, a.sigma);
    else if (r.impacts_in_window > 0) sigma_undefined = true;
  }
  if (sigma_undefined && out.max_sigma == 0.0) out.max_sigma = kNaN;
  out.findings = envelope_point_findings(p, out.search, limits);
  return out;
}

/// Under mpirun: the items over the ranks (run_work_pool), every rank ending with every
/// item's check (the design command runs the same steps on every rank; rank 0 writes).
template <class CheckItem, class Slots>
void check_items_over_ranks(std::size_t count, unsigned threads, const CheckItem& check_item, const Slots& slots,
                            std::vector<char>& done) {
  const auto checked_bytes = [&](std::size_t i) {
    check_item(i);
    if (!done[i]) return std::string();  // not checked (stopped early): no bytes
    const auto [point, runs] = slots(i);
    ByteWriter w;
    encode(w, *point);
    w.put(*runs);
    return w.bytes();
  };
  const std::vector<std::string> bytes = distributed::compute_everywhere(count, checked_bytes, {.threads = threads});
  for (std::size_t i = 0; i < count; ++i) {
    done[i] = !bytes[i].empty();
    if (!done[i]) continue;
    const auto [point, runs] = slots(i);
    ByteReader r(bytes[i]);
    decode(r, *point);
    r.get(*runs);
  }
}

void summarise(EnvelopeCheck& check) {
  check.failing_points = 0;
  for (const auto& p : check.points) {
    if (!p.passes()) ++check.failing_points;
    check.max_impact_force_n = std::max(check.max_impact_force_n, p.max_impact_force_n);
    check.max_support_force_n = std::max(check.max_support_force_n, p.max_support_force_n);
    if (std::isfinite(p.max_sigma)) check.max_sigma = std::max(check.max_sigma, p.max_sigma);
  }
  check.passes = check.failing_points == 0 && !check.points.empty() && check.stopped.empty();
}

}  // namespace

double multiplicity_code(const EnvelopePointCheck& p) {
  bool any_impacts = false, irregular = false, failed = false;
  int k = 0;
  for (const auto& a : p.search.attractors) {
    switch (a.report.regime) {
      case RegimeClass::Diverged:
      case RegimeClass::Failed: failed = true; break;
      case RegimeClass::QuasiPeriodic:
      case RegimeClass::Chaotic:
        irregular = true;
        any_impacts = true;
        break;
      case RegimeClass::NoImpacts: break;
      case RegimeClass::Periodic:
        if (a.report.impacts_in_window > 0) {
          any_impacts = true;
          k = std::max(k, a.report.multiplicity);
        }
        break;
    }
  }
  if (failed) return -2.0;
  if (irregular) return 0.0;
  if (!any_impacts) return -1.0;
  return k;
}

namespace {
// The least grid acceleration (2 pi nu)^2 A1 over the impacting attractors against its minimum:
// the machine must shake out in every regime it can reach.
template <class Add>
void check_grid_acceleration(const AttractorSearch& search, double min_g, Add&& add) {
  constexpr double g = 9.80665;
  double least = INFINITY;
  for (const auto& a : search.attractors) {
    const RegimeReport& r = a.report;
    if (r.regime == RegimeClass::NoImpacts || r.regime == RegimeClass::Diverged || r.regime == RegimeClass::Failed)
      continue;
    const double w = 2.0 * std::numbers::pi * r.excitation_frequency_hz;
    least = std::min(least, w * w * r.frame_amplitude_m / g);
  }
  if (std::isfinite(least) && least < min_g)
    add(FindingKind::GridAcceleration,
        fmt::format("grid acceleration {:.3f} g below the required {:.3f} g (shake-out intensity)", least, min_g), least,
        min_g);
}
}  // namespace

std::vector<Finding> envelope_point_findings(const EnvelopePoint& p, const AttractorSearch& search,
                                             const DesignLimits& limits) {
  std::vector<Finding> findings;
  const std::string where = describe(p);
  auto add = [&](FindingKind kind, std::string what, double value, double limit) {
    Finding f;
    f.kind = kind;
    f.where = where;
    f.what = std::move(what);
    f.value = value;
    f.limit = limit;
    f.envelope_point = p.index;
    findings.push_back(std::move(f));
  };
  // Regimes: one finding listing every non-harmonic attractor.
  std::string bad_regimes, failed_runs, no_impacts;
  double worst_k = 0.0;
  for (const auto& a : search.attractors) {
    const RegimeReport& r = a.report;
    const std::string basin = fmt::format("{} of {} starts", a.starts_reached, search.starts);
    if (r.regime == RegimeClass::Diverged || r.regime == RegimeClass::Failed) {
      failed_runs +=
          fmt::format("{}{} from {} ({})", failed_runs.empty() ? "" : "; ", to_string(r.regime), basin, r.detail);
    } else if (r.regime == RegimeClass::NoImpacts) {
      no_impacts += fmt::format("{}{} ({})", no_impacts.empty() ? "" : "; ", r.detail, basin);
    } else if (!is_harmonic_impacting(r)) {
      bad_regimes += fmt::format("{}{} from {}, Fmax {}{}", bad_regimes.empty() ? "" : "; ", regime_name(r), basin,
                                 kn(r.max_impact_force_n),
                                 std::isfinite(a.sigma) ? fmt::format(", sigma {:.3f}", a.sigma) : std::string());
      worst_k = std::max(worst_k, r.regime == RegimeClass::Periodic ? static_cast<double>(r.multiplicity) : 0.0);
    }
  }
  if (!failed_runs.empty()) add(FindingKind::SolverFailure, failed_runs, kNaN, kNaN);
  if (limits.require_harmonic && !bad_regimes.empty())
    add(FindingKind::Regime, "non-harmonic regime reachable: " + bad_regimes, worst_k, 1.0);
  if (!limits.allow_no_impacts && !no_impacts.empty())
    add(FindingKind::NoImpacts, "no shake-out: " + no_impacts, 0.0, kNaN);
  // Loads: the worst attractor against each limit.
  auto worst = [&](auto get) {
    double v = 0.0;
    for (const auto& a : search.attractors) {
      const double x = get(a);
      if (std::isfinite(x)) v = std::max(v, x);
    }
    return v;
  };
  if (limits.max_impact_force_n) {
    const double v = worst([](const Attractor& a) { return a.report.max_impact_force_n; });
    if (v > *limits.max_impact_force_n)
      add(FindingKind::ImpactForce, fmt::format("impact force {} exceeds {}", kn(v), kn(*limits.max_impact_force_n)), v,
          *limits.max_impact_force_n);
  }
  if (limits.max_support_force_n) {
    const double v = worst([](const Attractor& a) { return a.report.max_support_force_n; });
    if (v > *limits.max_support_force_n)
      add(FindingKind::SupportForce, fmt::format("support force {} exceeds {}", kn(v), kn(*limits.max_support_force_n)),
          v, *limits.max_support_force_n);
  }
  if (limits.max_sigma) {
    const double v = worst([](const Attractor& a) { return a.sigma; });
    if (v > *limits.max_sigma)
      add(FindingKind::Sigma, fmt::format("sigma {:.3f} exceeds {:.3f}", v, *limits.max_sigma), v, *limits.max_sigma);
  }
  if (limits.max_frame_amplitude_m) {
    const double v = worst([](const Attractor& a) { return a.report.frame_amplitude_m; });
    if (v > *limits.max_frame_amplitude_m)
      add(FindingKind::FrameAmplitude,
          fmt::format("frame amplitude {:.2f} mm exceeds {:.2f} mm", v * 1e3, *limits.max_frame_amplitude_m * 1e3), v,
          *limits.max_frame_amplitude_m);
  }
  if (limits.min_grid_acceleration_g) check_grid_acceleration(search, *limits.min_grid_acceleration_g, add);
  return findings;
}

std::vector<EnvelopeCheck> check_envelopes(std::span<const Case> designs, const OperatingEnvelope& envelope,
                                           const DesignLimits& limits, const EnvelopeCheckOptions& options) {
  limits.validate();
  std::vector<EnvelopeCheck> checks(designs.size());
  struct Item {
    std::size_t design, point;
  };
  std::vector<Item> items;
  for (std::size_t d = 0; d < designs.size(); ++d) {
    checks[d].grid = envelope_grid(designs[d], envelope);
    checks[d].points.resize(checks[d].grid.points.size());
    for (std::size_t p = 0; p < checks[d].grid.points.size(); ++p) items.push_back({d, p});
  }
  std::vector<int> runs(items.size(), 0);
  std::vector<char> done(items.size(), 0);  // the point was checked to its end
  EarlyStop stop(options.search.cancel);
  const auto check_item = [&](std::size_t i) {
    if (stop.requested()) return;
    const Item it = items[i];
    try {
      EnvelopePointCheck point =
          check_point(designs[it.design], checks[it.design].grid.points[it.point], limits, options, runs[i]);
      if (!point.search.stopped.empty())
        return stop.note(fmt::format("{} at envelope point {}", point.search.stopped, it.point + 1));
      checks[it.design].points[it.point] = std::move(point);
      done[i] = 1;
    } catch (const std::bad_alloc&) {
      stop.note(fmt::format("out of memory (std::bad_alloc) at envelope point {}", it.point + 1));
    }
  };
  const auto slots = [&](std::size_t i) {
    return std::pair{&checks[items[i].design].points[items[i].point], &runs[i]};
  };
  if (distributed::job().mpi) check_items_over_ranks(items.size(), options.threads, check_item, slots, done);
  else parallel_for(items.size(), options.threads, check_item);
  for (std::size_t i = 0; i < items.size(); ++i) checks[items[i].design].regime_runs += runs[i];
  const bool stopped = std::find(done.begin(), done.end(), 0) != done.end();
  for (std::size_t d = 0; d < checks.size(); ++d) {
    if (!stopped) break;
    // Only the finished points stay, in grid order.
    std::vector<EnvelopePointCheck> finished;
    for (std::size_t i = 0; i < items.size(); ++i)
      if (items[i].design == d && done[i]) finished.push_back(std::move(checks[d].points[items[i].point]));
    checks[d].points = std::move(finished);
    checks[d].stopped = stop.why().empty() ? "stopped early" : stop.why();
  }
  for (auto& c : checks) summarise(c);
  return checks;
}

EnvelopeCheck check_envelope(const Case& design, const OperatingEnvelope& envelope, const DesignLimits& limits,
                             const EnvelopeCheckOptions& options) {
  return std::move(check_envelopes(std::span<const Case>(&design, 1), envelope, limits, options).front());
}

}  // namespace vibroimpact
