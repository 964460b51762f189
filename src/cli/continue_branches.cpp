// SPDX-License-Identifier: MIT
#include "continue_branches.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <fmt/format.h>

#include "progress_line.hpp"
#include "vibroimpact/formats/atomic_file.hpp"
#include "vibroimpact/plot/render.hpp"

namespace vibroimpact::cli {
namespace {

BifurcationKind located_kind(TrackedBifurcation t) {
  return t == TrackedBifurcation::Fold ? BifurcationKind::Fold : BifurcationKind::PeriodDoubling;
}

std::string curve_csv(const TwoParameterResult& r, const std::string& key, const std::string& key2, const Case& c) {
  std::ostringstream s;
  s << "point," << key << "," << key2 << ",w1_m,v1_mps,w2_m,v2_mps";
  const std::size_t n = orbit_coordinates(c).size();
  for (std::size_t i = 0; i < n; ++i) s << ",mu" << i + 1 << "_re,mu" << i + 1 << "_im";
  s << ",test_function,max_impact_force_n,max_support_force_n,impacts,stage_switches,min_impact_velocity_mps,"
       "min_stage_speed_mps,step\n";
  for (std::size_t p = 0; p < r.curve.size(); ++p) {
    const CurvePoint& cp = r.curve[p];
    const PeriodicOrbit& o = cp.orbit;
    s << fmt::format("{},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g}", p, cp.parameter, cp.parameter2,
                     o.state.x[kW1], o.state.x[kV1], o.state.x[kW2], o.state.x[kV2]);
    for (std::size_t i = 0; i < n; ++i) {
      const auto mu = i < o.floquet_multipliers.size() ? o.floquet_multipliers[i] : std::complex<double>(NAN, NAN);
      s << fmt::format(",{:.9g},{:.9g}", mu.real(), mu.imag());
    }
    // The grazing margins: a curve that ends where one reaches 0 has met a grazing.
    const auto margin = [](double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string("nan"); };
    s << fmt::format(",{:.3g},{:.9g},{:.9g},{},{},{},{},{:.4g}\n", cp.test_function, o.events.max_contact_force_n,
                     o.events.max_support_force_n, o.events.impacts, o.events.stage_switches,
                     margin(o.events.min_impact_velocity_mps), margin(o.events.min_stage_speed_mps), cp.step);
  }
  return s.str();
}

plot::Figure curve_figure(const Case& c, const TwoParameterResult& r, const std::string& key, const std::string& key2,
                          TrackedBifurcation kind, int k) {
  plot::Panel panel;
  panel.x = plot::axis(key + " (SI)", plot::DisplayUnit::None);
  panel.y = plot::axis(key2 + " (SI)", plot::DisplayUnit::None);
  std::vector<double> x, y;
  for (const CurvePoint& p : r.curve) {
    x.push_back(p.parameter);
    y.push_back(p.parameter2);
  }
  plot::Series curve = plot::line(fmt::format("{} of the k = {} orbit", to_string(kind), k), x, y, plot::colours::blue);
  curve.decimate = false;  // x is not sorted along a curve
  panel.series.push_back(curve);
  if (!r.curve.empty()) {
    plot::Series start = plot::points("start (located on the branch)", {x.front()}, {y.front()}, plot::colours::black);
    start.point_size = 1.5;
    start.point_type = 9;
    panel.series.push_back(start);
  }
  plot::Figure f;
  f.name = "continuation_curve";
  f.title = fmt::format("{} curve of the k = {} orbit — {}", to_string(kind), k, c.name);
  f.caption = fmt::format("two-parameter continuation in ({}, {}): {} points; {}", key, key2, r.curve.size(),
                          r.stop_reason);
  f.panels = {panel};
  return f;
}

}  // namespace

std::vector<SwitchedBranch> switch_at_period_doublings(const Case& machine, const ContinuationResult& k_branch,
                                                       const ContinuationOptions& co) {
  std::vector<SwitchedBranch> branches;
  for (const BifurcationPoint& b : k_branch.bifurcations) {
    if (b.kind != BifurcationKind::PeriodDoubling) continue;
    if (branches.size() == kMaxSwitchedBranches) break;
    BranchSwitchOptions o;
    o.continuation = co;
    o.continuation.progress = nullptr;
    branches.push_back(switch_at_period_doubling(machine, b, co.multiplicity, o));
  }
  return branches;
}

TwoParameterResult run_bifurcation_curve(const Case& machine, const ContinuationResult& k_branch,
                                         const ContinuationOptions& co, const CurveRequest& request,
                                         const std::filesystem::path& dir, const FigureFlags& figures,
                                         bool quiet) {
  TwoParameterResult r;
  const BifurcationPoint* start = nullptr;
  for (const BifurcationPoint& b : k_branch.bifurcations)
    if (b.kind == located_kind(request.kind)) {
      start = &b;
      break;
    }
  if (start) {
    TwoParameterOptions o;
    o.shooting = co.shooting;
    o.kind = request.kind;
    o.multiplicity = co.multiplicity;
    o.key = co.key;
    o.key2 = request.key2;
    o.from = co.from;
    o.to = co.to;
    o.from2 = request.from2;
    o.to2 = request.to2;
    o.max_points = co.max_points;
    o.max_step = co.max_step;
    ProgressLine progress("curve", ProgressLine::Options{.enabled = !quiet});
    o.progress = [&](std::size_t points) {
      progress.update(static_cast<double>(points) / o.max_points, fmt::format("{} points", points));
      return true;
    };
    r = continue_bifurcation_curve(machine, *start, o);
    progress.finish();
  } else {
    r.stop_reason = fmt::format("no {} on the k = {} branch in {} at {} = {:.8g}", to_string(request.kind),
                                co.multiplicity, co.key, request.key2, request.from2);
  }
  write_file_atomically(dir / "curve.csv", curve_csv(r, co.key, request.key2, machine));
  if (!figures.no_plots) {
    const std::vector<plot::Figure> figure{curve_figure(machine, r, co.key, request.key2, request.kind, co.multiplicity)};
    const plot::PlotResult written = plot::write_figures(figure, dir, plot_options(figures));
    for (const auto& w : written.warnings) std::fprintf(stderr, "vibroimpact: warning: %s\n", w.c_str());
  }
  return r;
}

}  // namespace vibroimpact::cli
