// SPDX-License-Identifier: MIT
#include "transient_settling.hpp"

#include <algorithm>
#include <span>

#include "regime_classification.hpp"
#include "vibroimpact/analysis/fixed_point_extrapolation.hpp"

namespace vibroimpact {
namespace {

/// The extrapolated limit to jump to from sample `s` (the last of `points`), or nullopt;
/// `near` is the smallest lag that repeats within the extrapolation trigger.
/// Six lag-k samples after the last jump are needed for one estimate, seven for two, one
/// cycle apart (so at the same point of the k-cycle). Only towards an attractor: both fitted
/// maps contracting, the two estimates agreeing, and the jump neither tiny nor too long.
std::optional<MachineState> extrapolation_jump(const Case& c, const MachineState& s,
                                               const std::vector<StroboscopicPoint>& points, std::size_t last_jump,
                                               std::optional<int> near, const PointScale& scale,
                                               const RegimeOptions& o) {
  if (!near) return std::nullopt;
  const std::size_t k = static_cast<std::size_t>(*near);
  // Both estimates read only samples after the last jump (the last 5 k + 1, and those one
  // cycle earlier).
  if (points.size() - last_jump < 6 * k + 1) return std::nullopt;
  const std::span<const StroboscopicPoint> all(points);
  const auto estimate = extrapolate_fixed_point(all, *near, scale);
  const auto previous = extrapolate_fixed_point(all.first(all.size() - k), *near, scale);
  if (!estimate || !previous) return std::nullopt;
  if (!(std::max(estimate->largest_multiplier, previous->largest_multiplier) < o.max_extrapolated_multiplier))
    return std::nullopt;
  const StroboscopicPoint& limit = estimate->limit;
  const double jump = scaled_distance(limit, points.back(), scale);
  if (!(jump <= o.max_extrapolation_jump) || jump <= o.tolerance) return std::nullopt;
  constexpr double kEstimateAgreement = 0.3;  // of the jump
  if (!(scaled_distance(limit, previous->limit, scale) <= kEstimateAgreement * jump)) return std::nullopt;
  MachineState to = s;
  to.x[kW2] = limit.w2;
  to.x[kV2] = limit.v2;
  if (c.excitation.kind != ExcitationKind::PrescribedMotion) {  // a prescribed frame stays on its motion
    to.x[kW1] = limit.w1;
    to.x[kV1] = limit.v1;
  }
  to.mode = consistent_contact_mode(c, to.x);
  return to;
}

}  // namespace

TransientSampler::TransientSampler(const RegimeSetup& setup, const std::vector<RegimeReport>& known,
                                   const KnownTrackIndex* tracks)
    : setup_(setup) {
  const RegimeOptions& o = setup.options;
  // Capture needs a fixed orbit to compare with: constant or frozen mass only.
  if (o.capture_tolerance > 0.0 && setup.test == PeriodTest::Repeat) {
    orbits_ = known_orbits(known, setup.omega_rad_s);
    if (tracks && !tracks->empty()) tracks_ = tracks;
    if (o.capture_irregular) clouds_ = known_clouds(known);
    known_ = &known;
  }
  // Extrapolation needs a fixed map and smooth dependence on the state (soft contact).
  may_extrapolate_ = o.extrapolate && setup.test == PeriodTest::Repeat &&
                     !std::holds_alternative<NewtonRestitutionContact>(setup.c.contact);
  points_.reserve(static_cast<std::size_t>(o.max_transient_periods) + 1);
}

TransientDecision TransientSampler::judge(const MachineState& s) {
  const RegimeOptions& o = setup_.options;
  points_.push_back(setup_.sample(s));
  if (!orbits_.empty())
    if (const auto known = captured_by(points_, orbits_, o.capture_tolerance)) return CapturedByKnown{*known, false};
  if (tracks_)
    if (const auto known = tracks_->captured_by(points_)) return CapturedByKnown{*known, true};
  const std::size_t n = points_.size();
  if (static_cast<int>(n) < o.min_transient_periods) return KeepSampling{};
  const PointScale scale = setup_.tail_scale(points_);
  const std::vector<double> residuals = period_residuals(points_, setup_.max_k, setup_.window, setup_.test, scale);
  if (const auto lag = smallest_lag_within(residuals, o.tolerance)) return SamplesRepeat{*lag};
  const std::optional<int> near = smallest_lag_within(residuals, o.extrapolation_trigger);
  // Far from any repeat: the samples after the first min_transient_periods (of a run without
  // a jump) may overlap a known irregular attractor's cloud, window after window, up to
  // half the transient budget at least: a start on a chaotic transient to a periodic orbit
  // that coexists leaves the cloud within that time as a rule (IrregularCapture tests).
  if (!near && !clouds_.empty() && last_jump_ == 0) {
    const std::size_t from = static_cast<std::size_t>(o.min_transient_periods);
    const std::size_t budget = static_cast<std::size_t>(o.max_transient_periods);
    const std::size_t least = budget / 2 > from ? budget / 2 - from : 0;
    const auto known = captured_by_cloud(std::span(points_).subspan(from), clouds_, setup_.omega_rad_s, least);
    // ... and only by one of the class the 0-1 test gives the samples' second half (the
    // samples classify_regime would test at this length): a torus within a chaotic set's
    // spread overlaps its cloud but is no part of it.
    if (known && zero_one_classification(setup_, points_, n / 2).regime ==
                     (*known_)[static_cast<std::size_t>(*known)].regime)
      return CapturedByKnown{*known, false, true};
  }
  if (!may_extrapolate_) return KeepSampling{};
  const std::optional<MachineState> to = extrapolation_jump(setup_.c, s, points_, last_jump_, near, scale, o);
  if (!to) return KeepSampling{};
  points_.back() = stroboscopic_point(*to);
  last_jump_ = n - 1;
  return JumpToLimit{*to};
}

SettledTransient settle_transient(const RegimeSetup& setup, const std::vector<RegimeReport>& known,
                                  const KnownTrackIndex* tracks) {
  const RegimeOptions& o = setup.options;
  // Make sure the run starts after any frequency ramp: regimes are those of the working frequency.
  const double t_sample0 = next_stroboscopic_instant(setup.c, setup.start.t_s, o.stroboscope_phase_rad);
  const double t_end = t_sample0 + o.max_transient_periods * setup.period_s + 1e-9 * setup.period_s;
  TransientSampler sampler(setup, known, tracks);
  TransientDecision decision = KeepSampling{};
  SimulateOptions so = setup.stroboscope_only(t_sample0);
  // The stroboscope stops the run on any decision but "keep sampling"; the loop acts on it.
  so.on_stroboscope = [&](const MachineState& s) {
    decision = sampler.judge(s);
    return std::holds_alternative<KeepSampling>(decision);
  };
  SettledTransient out;
  for (MachineState from = setup.start;;) {
    decision = KeepSampling{};
    out.run = simulate_from(setup.c, from, t_end, so);
    const auto* jump = std::get_if<JumpToLimit>(&decision);
    if (!jump || !ended_as_asked(out.run.status)) break;
    // Go on from the extrapolated state, at the sample's instant (already in the samples).
    from = jump->state;
    so.stroboscope_offset_s = from.t_s + setup.period_s;
    ++out.extrapolations;
  }
  if (const auto* repeat = std::get_if<SamplesRepeat>(&decision)) out.repeat_lag = repeat->lag;
  if (const auto* capture = std::get_if<CapturedByKnown>(&decision)) {
    out.captured_by = capture->index;
    out.captured_by_track = capture->by_track;
    out.captured_by_cloud = capture->by_cloud;
  }
  out.points = std::move(sampler.points());
  return out;
}

}  // namespace vibroimpact
