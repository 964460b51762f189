// SPDX-License-Identifier: MIT
#include "vibroimpact/analysis/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <numbers>
#include <numeric>
#include <set>

#include <fmt/format.h>

#include "vibroimpact/util/parallel_for.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/analysis/study_option_fields.hpp"
#include "vibroimpact/formats/case_keys.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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
  return r;
}

std::string value_text(double v) { return fmt::format("{:.6g}", v); }

}  // namespace

// Grid definition

std::size_t SweepDefinition::point_count() const {
  std::size_t n = axes.empty() ? 0 : 1;
  for (const auto& a : axes) n *= a.values.size();
  return n;
}

std::vector<std::size_t> SweepDefinition::axis_indices(std::size_t p) const {
  std::vector<std::size_t> idx;
  for (const auto& a : axes) {
    idx.push_back(p % a.values.size());
    p /= a.values.size();
  }
  return idx;
}

std::vector<double> SweepDefinition::point_values(std::size_t p) const {
  const auto idx = axis_indices(p);
  std::vector<double> v;
  for (std::size_t i = 0; i < axes.size(); ++i) v.push_back(axes[i].values[idx[i]]);
  return v;
}

void SweepDefinition::validate() const {
  if (axes.empty()) throw InvalidOption("sweep.axes", "give one or two keys to vary (e.g. support.offset=20mm:45mm:26)");
  if (axes.size() > 2) throw InvalidOption("sweep.axes", fmt::format("at most two keys can be varied, got {}", axes.size()));
  for (const auto& a : axes)
    if (a.values.empty()) throw InputError::about_text("sweep.axes", a.spec, "no values");
  if (axes.size() == 2 && axes[0].key == axes[1].key)
    throw InvalidOption("sweep.axes", fmt::format("key '{}' is varied twice", axes[0].key));
  if (bifurcation.enabled && axes.size() != 1)
    throw InvalidOption("bifurcation.enabled", "needs exactly one axis (a 1-D study)");
  search.regime.validate();
  search.starts.validate();
  validate_fields(sweep_definition_fields(), *this);
}

Case point_case(const Case& base, const SweepDefinition& def, std::size_t p) {
  Case c = base;
  const auto values = def.point_values(p);
  for (std::size_t i = 0; i < def.axes.size(); ++i) set_case_value(c, def.axes[i].key, values[i]);
  try {
    validate(c);
  } catch (const InvalidCase& e) {
    std::string at;
    for (std::size_t i = 0; i < def.axes.size(); ++i)
      at += fmt::format("{}{} = {}", i ? ", " : "", def.axes[i].key, value_text(values[i]));
    throw InputError::about_text("sweep.axes", def.axes.back().spec,
                                 fmt::format("the case is not valid at {}: {}", at, e.what()));
  }
  return c;
}

void validate_sweep_points(const Case& base, const SweepDefinition& def) {
  def.validate();
  for (std::size_t p = 0; p < def.point_count(); ++p) (void)point_case(base, def, p);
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
  // Every field of the list, in its order (identity_text): the lines of a given study are
  // those written before the list existed, so stores started then still resume.
  s += identity_text(sweep_definition_fields(), def);
  return s;
}

// ---------------------------------------------------------------------------------------------
// Work units

SweepPointResult compute_sweep_point(const Case& base, const SweepDefinition& def, std::size_t p) {
  const Case c = point_case(base, def, p);
  AttractorSearchOptions o = def.search;
  o.threads = 1;  // points run in parallel; the starts of one point one after another
  o.sequential_starts = true;
  o.regime.record_portrait = false;
  const AttractorSearch search = find_attractors(c, o);
  SweepPointResult r;
  r.index = p;
  r.values = def.point_values(p);
  for (const auto& a : search.attractors) r.attractors.push_back(reduce(a));
  r.harmonic_force_n = search.harmonic_force_n;
  r.note = search.note;
  return r;
}

const char* to_string(BranchDirection d) { return d == BranchDirection::Up ? "up" : "down"; }

std::vector<std::size_t> branch_order(const SweepAxis& axis, BranchDirection d) {
  std::vector<std::size_t> order(axis.values.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return axis.values[a] < axis.values[b]; });
  if (d == BranchDirection::Down) std::reverse(order.begin(), order.end());
  return order;
}

BifurcationStep compute_bifurcation_step(const Case& base, const SweepDefinition& def, BranchDirection d,
                                         std::size_t step, const std::optional<MachineState>& start) {
  const SweepAxis& axis = def.axes.at(0);
  BifurcationStep r;
  r.direction = d;
  r.step = step;
  r.value_index = branch_order(axis, d).at(step);
  r.value = axis.values[r.value_index];
  const Case c = point_case(base, def, r.value_index);
  RegimeOptions o = def.search.regime;
  o.record_portrait = false;

  MachineState s;
  if (!start) {
    Case cs = c;
    cs.initial.kind = InitialConditionKind::StaticEquilibrium;
    s = initial_state(cs);
  } else {
    // Carry the previous end state over: same phase of the excitation (the next stroboscopic
    // instant of this case), this case's load mass, a contact mode consistent with this case.
    s = *start;
    s.t_s = next_stroboscopic_instant(c, s.t_s, o.stroboscope_phase_rad);
    s.x[kMass] = o.frozen_mass_kg.value_or(initial_mass(c.load_mass));
    s.mass_at_floor = false;
    s.mode = consistent_contact_mode(c, s.x);
  }
  const RegimeReport rep = analyse_regime(c, s, o);
  r.regime = rep.regime;
  r.multiplicity = rep.multiplicity;
  r.transient_periods = rep.transient_periods;
  r.end_state = rep.end_state;
  if (rep.regime == RegimeClass::Diverged || rep.regime == RegimeClass::Failed) return r;

  // The sample window, from the analysis end state (a stroboscopic instant). Frozen mass as in
  // the analysis, so the branch describes one instant of the shake-out.
  Case cw = c;
  if (o.mass_handling == MassHandling::FrozenMass && !std::holds_alternative<ConstantMass>(cw.load_mass))
    cw.load_mass = ConstantMass{o.frozen_mass_kg.value_or(initial_mass(c.load_mass))};
  const double period = c.excitation.period_s();
  const MachineState from = rep.end_state;
  SimulateOptions so;
  so.record_timeseries = false;
  so.record_impacts = true;
  so.steady_fraction = 1.0;
  so.stroboscope_period_s = period;
  so.stroboscope_offset_s = from.t_s + period;
  const int n = def.bifurcation.sample_periods;
  const SimulationResult w = simulate_from(cw, from, from.t_s + (n + 1e-6) * period, so);
  if (w.status != RunStatus::Finished) {
    r.regime = w.status == RunStatus::Diverged ? RegimeClass::Diverged : RegimeClass::Failed;
    r.end_state = w.final_state;
    return r;
  }
  for (const auto& p : w.stroboscope) r.stroboscope_w1_m.push_back(p.x[kW1]);
  for (const auto& im : w.impacts) {
    r.impact_peaks_n.push_back(im.peak_force_n);
    r.impact_velocities_mps.push_back(im.impact_velocity_mps);
  }
  r.max_impact_force_n = w.max_contact_force_n;
  r.frame_amplitude_m = w.frame_amplitude_m;
  // Continue from the last stroboscopic sample: exactly on the stroboscopic phase.
  r.end_state = w.stroboscope.empty() ? w.final_state : w.stroboscope.back();
  return r;
}

// ---------------------------------------------------------------------------------------------
// Running a study

SweepResults SweepResults::empty_for(const SweepDefinition& def) {
  SweepResults r;
  r.points.resize(def.point_count());
  return r;
}

std::size_t SweepResults::points_done() const {
  return static_cast<std::size_t>(std::count_if(points.begin(), points.end(), [](const auto& p) { return p.has_value(); }));
}

bool SweepResults::complete(const SweepDefinition& def) const {
  if (points.size() != def.point_count() || points_done() != points.size()) return false;
  if (!def.bifurcation.enabled) return true;
  const std::size_t n = def.axes.at(0).values.size();
  return up.size() == n && down.size() == n;
}

SweepResults run_sweep(const Case& base, const SweepDefinition& def, SweepResults done, const SweepRunOptions& run) {
  def.validate();
  if (done.points.size() != def.point_count()) done.points.resize(def.point_count());
  const std::size_t branch_length = def.bifurcation.enabled ? def.axes.at(0).values.size() : 0;
  if (done.up.size() > branch_length) done.up.resize(branch_length);
  if (done.down.size() > branch_length) done.down.resize(branch_length);

  // Work: the two branches first (long sequential chains), then the missing points.
  enum class Kind { Branch, Point };
  struct Task { Kind kind; BranchDirection direction; std::size_t point; };
  std::vector<Task> tasks;
  std::size_t total_units = 0;
  if (def.bifurcation.enabled) {
    if (done.up.size() < branch_length) tasks.push_back({Kind::Branch, BranchDirection::Up, 0});
    if (done.down.size() < branch_length) tasks.push_back({Kind::Branch, BranchDirection::Down, 0});
    total_units += 2 * branch_length - done.up.size() - done.down.size();
  }
  for (std::size_t p = 0; p < done.points.size(); ++p)
    if (!done.points[p]) tasks.push_back({Kind::Point, BranchDirection::Up, p});
  total_units += done.points.size() - done.points_done();

  std::mutex mutex;  // guards `done` and on_progress
  std::size_t units_done = 0;
  std::atomic<bool> failed{false};  // a unit threw (e.g. the store could not be written): stop
  auto cancelled = [&] { return failed.load() || (run.cancel && run.cancel->load()); };
  auto finish = [&](SweepRecord record) {
    // Outside the lock: a durable store's sync then holds up only this worker.
    if (run.on_record) run.on_record(record);
    std::lock_guard lock(mutex);
    if (record.point) {
      const std::size_t p = record.point->index;
      done.points[p] = std::move(*record.point);
    } else if (record.step) {
      auto& branch = record.step->direction == BranchDirection::Up ? done.up : done.down;
      branch.push_back(std::move(*record.step));
    }
    ++units_done;
    if (run.on_progress) run.on_progress(units_done, total_units);
  };

  auto run_task = [&](const Task& task) {
    if (task.kind == Kind::Point) {
      if (cancelled()) return;
      SweepRecord record;
      record.point = compute_sweep_point(base, def, task.point);
      finish(std::move(record));
      return;
    }
    // A branch: continue from its last finished step. Only this task touches this branch.
    std::optional<MachineState> state;
    std::size_t next = 0;
    {
      std::lock_guard lock(mutex);
      const auto& branch = task.direction == BranchDirection::Up ? done.up : done.down;
      next = branch.size();
      if (!branch.empty()) {
        const BifurcationStep& last = branch.back();
        if (last.regime != RegimeClass::Diverged && last.regime != RegimeClass::Failed) state = last.end_state;
      }
    }
    for (; next < branch_length; ++next) {
      if (cancelled()) return;
      SweepRecord record;
      record.step = compute_bifurcation_step(base, def, task.direction, next, state);
      const BifurcationStep& s = *record.step;
      // After a divergence the branch restarts from the static equilibrium.
      if (s.regime == RegimeClass::Diverged || s.regime == RegimeClass::Failed) state.reset();
      else state = s.end_state;
      finish(std::move(record));
    }
  };
  parallel_for(tasks.size(), run.threads, [&](std::size_t t) {
    try {
      run_task(tasks[t]);
    } catch (...) {
      failed.store(true);  // the other workers stop taking work; parallel_for rethrows
      throw;
    }
  });
  return done;
}

// ---------------------------------------------------------------------------------------------
// Post-processing

std::vector<std::vector<ResolvedSigma>> resolve_sigma(const SweepDefinition& def, const SweepResults& results) {
  std::vector<std::vector<ResolvedSigma>> out(results.points.size());
  if (def.axes.empty()) return out;
  const SweepAxis& axis0 = def.axes[0];
  const std::size_t n0 = axis0.values.size();
  for (std::size_t p = 0; p < results.points.size(); ++p) {
    if (!results.points[p]) continue;
    const SweepPointResult& point = *results.points[p];
    double reference = kNaN;
    std::string note;
    std::optional<std::size_t> ref_point;
    if (point.harmonic_force_n) {
      reference = *point.harmonic_force_n;
      note = "coexisting harmonic regime (k = 1)";
      ref_point = p;
    } else {
      // Nearest point along axis 0 (same axis-1 index) that has a harmonic regime.
      const std::size_t i0 = p % n0;
      const std::size_t row = p - i0;
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < n0; ++j) {
        const std::size_t q = row + j;
        if (q == p || !results.points[q] || !results.points[q]->harmonic_force_n) continue;
        const double dist = std::abs(axis0.values[j] - axis0.values[i0]);
        if (dist < best || (dist == best && ref_point && q < *ref_point)) {
          best = dist;
          ref_point = q;
        }
      }
      if (ref_point) {
        reference = *results.points[*ref_point]->harmonic_force_n;
        note = fmt::format("no harmonic regime here; harmonic regime of point {} ({} = {}), nearest along {}",
                           *ref_point, axis0.key, value_text(axis0.values[*ref_point - row]), axis0.key);
      } else {
        note = fmt::format("none: no harmonic regime here nor anywhere along {}", axis0.key);
      }
    }
    for (const auto& a : point.attractors) {
      ResolvedSigma s;
      s.reference = note;
      s.reference_point = ref_point;
      s.sigma = reference > 0.0 && a.regime != RegimeClass::Diverged && a.regime != RegimeClass::Failed
                    ? a.max_impact_force_n / reference
                    : kNaN;
      out[p].push_back(s);
    }
  }
  return out;
}

std::size_t dominant_attractor(const SweepPointResult& p) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < p.attractors.size(); ++i)
    if (p.attractors[i].starts_reached > p.attractors[best].starts_reached) best = i;
  return best;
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
