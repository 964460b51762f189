// SPDX-License-Identifier: MIT
// `vibroimpact continue CASE.toml --param KEY=FROM:TO [--k K] [-o DIR] [--quiet]`: the
// k-periodic orbit followed in one numeric case key by pseudo-arclength continuation, stable
// or not, with its bifurcations (analysis/continuation.hpp). Writes branch.csv,
// bifurcations.csv and, with gnuplot, the branch over a brute-force bifurcation diagram and
// the multipliers in the complex plane. --switch-at-pd adds the 2k branches born at the
// period doublings; --param2 with --track the two-parameter curve (continue_branches.hpp).
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "case_input.hpp"
#include "commands.hpp"
#include "continue_branches.hpp"
#include "continue_durable.hpp"
#include "progress_line.hpp"
#include "vibroimpact/analysis/brute_force_diagram.hpp"
#include "vibroimpact/analysis/continuation.hpp"
#include "vibroimpact/analysis/harmonic_orbit.hpp"
#include "vibroimpact/analysis/period_detection.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/atomic_file.hpp"
#include "vibroimpact/formats/case_keys.hpp"
#include "vibroimpact/formats/units.hpp"
#include "vibroimpact/output/regime_start.hpp"
#include "vibroimpact/plot/render.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact::cli {
namespace {

struct ContinueCommandOptions {
  CaseInput input;
  std::string param;  // KEY=FROM:TO
  int k = 1;
  std::filesystem::path output_dir;
  int max_points = 500;
  double max_step = 0.25;
  int transient_periods = 300;
  int brute_force_values = 40;
  FigureFlags figures;
  bool quiet = false;
  bool switch_at_pd = false;  // also the 2k branches born at the period doublings
  std::string param2;         // KEY2=FROM:TO: two-parameter curve of the --track bifurcation
  std::string track;          // fold | pd
  std::string from_regime;  // PATH[#N]: start from attractor N of an earlier `regime` run
  bool k_given = false;     // --k given (else k is the regime attractor's, or 1)
  bool resume = false, overwrite = false;
};

/// A branch of the output: id 0 the k branch, 1.. the 2k branches switched onto.
struct OutputBranch {
  int id = 0;
  int k = 1;
  const ContinuationResult* result = nullptr;
};

struct ParameterRange {
  std::string key;
  double from = 0.0, to = 0.0;
};

ParameterRange parse_param(const std::string& text, const CaseFile& file) {
  const auto eq = text.find('=');
  const auto colon = text.find(':', eq == std::string::npos ? 0 : eq);
  if (eq == std::string::npos || colon == std::string::npos)
    throw InputError::about_text("--param", text, "expected KEY=FROM:TO, e.g. support.offset=0mm:60mm");
  ParameterRange r;
  r.key = text.substr(0, eq);
  if (!find_case_key(r.key) || is_run_setting_key(r.key))
    throw InputError::about_text("--param", text, fmt::format("'{}' is not a numeric machine key", r.key));
  const Dimension d = case_key_dimension(file, r.key);
  r.from = parse_value_as(text.substr(eq + 1, colon - eq - 1), d);
  r.to = parse_value_as(text.substr(colon + 1), d);
  if (!(r.from != r.to)) throw InputError::about_text("--param", text, "FROM and TO must differ");
  return r;
}

/// The start: the case at FROM simulated for the transient, then (k = 1) the harmonic orbit
/// search when Newton from there fails.
MachineState start_guess(const Case& at_from, const ContinueCommandOptions& o, const SolverOptions& solver) {
  SimulateOptions so;
  so.solver = solver;
  so.output.timeseries = false;
  so.record_impacts = false;
  const double t_end = o.transient_periods * at_from.excitation.period_s();
  const SimulationResult r = simulate_from(at_from, initial_state(at_from), t_end, so);
  if (o.k == 1) {
    ShootingOptions shooting = HarmonicOrbitOptions::default_shooting();
    shooting.solver = solver;
    const double omega = 2.0 * std::numbers::pi * at_from.excitation.frequency_hz;
    const PeriodicOrbit direct = find_periodic_orbit(at_from, r.final_state, 1, PointScale{1e-3, 1e-3 * omega}, shooting);
    if (direct.converged) return direct.state;
    const HarmonicOrbitResult h = find_harmonic_orbit(at_from, {}, harmonic_orbit_options(solver));
    if (h.found) return h.orbit.state;
  }
  return r.final_state;
}

std::string branch_csv(const std::vector<OutputBranch>& branches, const std::string& key, const Case& c) {
  std::ostringstream s;
  s << "point," << key << ",w1_m,v1_mps,w2_m,v2_mps";
  const std::size_t n = orbit_coordinates(c).size();
  for (std::size_t i = 0; i < n; ++i) s << ",mu" << i + 1 << "_re,mu" << i + 1 << "_im";
  s << ",max_multiplier_modulus,stable,max_impact_force_n,max_support_force_n,impacts,stage_switches,"
       "min_impact_velocity_mps,step,branch,k\n";
  std::size_t p = 0;
  for (const OutputBranch& ob : branches) {
    for (const BranchPoint& b : ob.result->branch) {
      const PeriodicOrbit& o = b.orbit;
      s << fmt::format("{},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g}", p++, b.parameter, o.state.x[kW1], o.state.x[kV1],
                       o.state.x[kW2], o.state.x[kV2]);
      for (std::size_t i = 0; i < n; ++i) {
        const auto mu = i < o.floquet_multipliers.size() ? o.floquet_multipliers[i] : std::complex<double>(NAN, NAN);
        s << fmt::format(",{:.9g},{:.9g}", mu.real(), mu.imag());
      }
      const double v = o.events.min_impact_velocity_mps;
      s << fmt::format(",{:.9g},{},{:.9g},{:.9g},{},{},{},{:.4g},{},{}\n", o.max_multiplier_modulus,
                       o.stable ? 1 : 0, o.events.max_contact_force_n, o.events.max_support_force_n, o.events.impacts,
                       o.events.stage_switches, std::isfinite(v) ? fmt::format("{:.9g}", v) : std::string("nan"),
                       b.step, ob.id, ob.k);
    }
  }
  return s.str();
}

std::string bifurcations_csv(const std::vector<OutputBranch>& branches, const std::string& key) {
  std::ostringstream s;
  s << "kind," << key << ",uncertainty,w1_m,w2_m,max_multiplier_modulus,detail,branch\n";
  for (const OutputBranch& ob : branches)
    for (const BifurcationPoint& b : ob.result->bifurcations)
      s << fmt::format("{},{:.12g},{:.3g},{:.12g},{:.12g},{:.9g},\"{}\",{}\n", to_string(b.kind), b.parameter,
                       b.uncertainty, b.orbit.state.x[kW1], b.orbit.state.x[kW2], b.orbit.max_multiplier_modulus,
                       b.detail, ob.id);
  return s.str();
}

/// The brute-force diagram beside the branch: stroboscopic points after a transient at evenly
/// spaced parameter values, sampled at the phase of the branch's orbit states (`phase_time_s`).
BruteForceDiagram brute_force(const Case& base, const ParameterRange& range, const ContinueCommandOptions& o,
                              const SolverOptions& solver, std::size_t coordinate, double phase_time_s) {
  BruteForceOptions bo;
  bo.key = range.key;
  bo.from = range.from;
  bo.to = range.to;
  bo.values = o.brute_force_values;
  bo.transient_periods = 100;
  bo.sample_periods = 24 * o.k;
  bo.phase_time_s = phase_time_s;
  bo.coordinate = coordinate;
  bo.solver = solver;
  return brute_force_diagram(base, initial_state(base), bo);
}

/// The 2k branches: both points x and P^k(x) of each orbit, stable solid, unstable dashed.
void add_switched_series(plot::Panel& panel, const std::vector<SwitchedBranch>& switched, std::size_t coordinate,
                         int k) {
  for (const SwitchedBranch& s : switched) {
    std::vector<double> x, stable_y, unstable_y;
    for (std::size_t half : {std::size_t{0}, static_cast<std::size_t>(k)}) {
      for (const BranchPoint& b : s.branch.branch) {
        if (b.orbit.points.size() <= half) continue;
        const StroboscopicPoint& q = b.orbit.points[half];
        const double y = coordinate == kW2 ? q.w2 : q.w1;
        x.push_back(b.parameter);
        stable_y.push_back(b.orbit.stable ? y : NAN);
        unstable_y.push_back(b.orbit.stable ? NAN : y);
      }
      x.push_back(NAN);  // a break between the two points' lines
      stable_y.push_back(NAN);
      unstable_y.push_back(NAN);
    }
    plot::Series stable = plot::line(fmt::format("k = {} branch, stable", 2 * k), x, stable_y, plot::colours::green);
    plot::Series unstable =
        plot::line(fmt::format("k = {} branch, unstable", 2 * k), x, unstable_y, plot::colours::orange);
    stable.decimate = unstable.decimate = false;
    unstable.dashed = true;
    panel.series.push_back(stable);
    panel.series.push_back(unstable);
  }
}

std::vector<plot::Figure> figures(const Case& c, const ParameterRange& range, const ContinuationResult& r,
                                  const std::vector<SwitchedBranch>& switched, int k,
                                  const BruteForceDiagram& brute) {
  const bool kinematic = c.excitation.kind == ExcitationKind::PrescribedMotion;
  const std::size_t coordinate = kinematic ? kW2 : kW1;
  plot::Panel branch;
  branch.x = plot::axis(range.key + " (SI)", plot::DisplayUnit::None);
  branch.y = plot::axis(kinematic ? "stroboscopic w₂" : "stroboscopic w₁", plot::DisplayUnit::Millimetre);
  branch.series.push_back(plot::points("brute force (simulation)", brute.parameter, brute.value, plot::colours::grey));
  // Stable solid, unstable dashed: one series per stability, NaN breaks the other's stretches.
  std::vector<double> x, stable_y, unstable_y;
  for (const BranchPoint& b : r.branch) {
    x.push_back(b.parameter);
    const double y = b.orbit.state.x[coordinate];
    stable_y.push_back(b.orbit.stable ? y : NAN);
    unstable_y.push_back(b.orbit.stable ? NAN : y);
  }
  plot::Series stable = plot::line("stable orbit", x, stable_y, plot::colours::blue);
  plot::Series unstable = plot::line("unstable orbit", x, unstable_y, plot::colours::red);
  stable.decimate = unstable.decimate = false;
  unstable.dashed = true;
  branch.series.push_back(stable);
  branch.series.push_back(unstable);
  add_switched_series(branch, switched, coordinate, k);
  std::vector<double> bx, by;
  for (const BifurcationPoint& b : r.bifurcations) {
    bx.push_back(b.parameter);
    by.push_back(b.orbit.state.x[coordinate]);
  }
  for (const SwitchedBranch& s : switched)
    for (const BifurcationPoint& b : s.branch.bifurcations) {
      bx.push_back(b.parameter);
      by.push_back(b.orbit.state.x[coordinate]);
    }
  plot::Series marks = plot::points("bifurcations", bx, by, plot::colours::black);
  marks.point_size = 1.5;
  marks.point_type = 9;
  branch.series.push_back(marks);
  plot::Panel plane;
  plane.x = plot::axis("Re μ", plot::DisplayUnit::None);
  plane.y = plot::axis("Im μ", plot::DisplayUnit::None);
  std::vector<double> cx, cy;
  for (int i = 0; i <= 200; ++i) {
    cx.push_back(std::cos(2.0 * std::numbers::pi * i / 200.0));
    cy.push_back(std::sin(2.0 * std::numbers::pi * i / 200.0));
  }
  plot::Series circle = plot::line("unit circle", cx, cy, plot::colours::grey);
  circle.decimate = false;
  plane.series.push_back(circle);
  std::vector<double> mx, my;
  for (const BranchPoint& b : r.branch)
    for (const auto& mu : b.orbit.floquet_multipliers) {
      mx.push_back(mu.real());
      my.push_back(mu.imag());
    }
  plane.series.push_back(plot::points("Floquet multipliers along the branch", mx, my, plot::colours::blue));
  const std::string title = fmt::format(" — {} ({} = {:g} .. {:g})", c.name, range.key, range.from, range.to);
  plot::Figure branch_figure, plane_figure;
  branch_figure.name = "continuation_branch";
  branch_figure.title = "Branch over brute force" + title;
  branch_figure.caption = "stable orbit solid, unstable dashed, bifurcations marked; grey: simulation";
  branch_figure.panels = {branch};
  plane_figure.name = "continuation_multipliers";
  plane_figure.title = "Floquet multipliers" + title;
  plane_figure.caption = "multipliers of every branch point; outside the unit circle: unstable";
  plane_figure.panels = {plane};
  return {branch_figure, plane_figure};
}

void print_summary(const ContinuationResult& r, const std::string& key, const std::filesystem::path& dir) {
  std::printf("continuation in %s: %zu branch points, %d orbits computed; %s\n", key.c_str(), r.branch.size(),
              r.orbits_computed, r.stop_reason.c_str());
  for (const BifurcationPoint& b : r.bifurcations)
    std::printf("  %-16s %s = %.9g +- %.2g  (%s)\n", to_string(b.kind), key.c_str(), b.parameter, b.uncertainty,
                b.detail.c_str());
  std::printf("  output: %s\n", dir.string().c_str());
}

void print_switched(const std::vector<SwitchedBranch>& switched, const std::string& key, int k) {
  for (std::size_t i = 0; i < switched.size(); ++i) {
    const SwitchedBranch& s = switched[i];
    std::printf("branch %zu (k = %d, from the period doubling): %zu points, %d orbits computed; %s\n", i + 1, 2 * k,
                s.branch.branch.size(), s.branch.orbits_computed, s.stop_reason.c_str());
    for (const BifurcationPoint& b : s.branch.bifurcations)
      std::printf("  %-16s %s = %.9g +- %.2g  (%s)\n", to_string(b.kind), key.c_str(), b.parameter, b.uncertainty,
                  b.detail.c_str());
  }
}

/// --param2 and --track: both or neither, a second key other than the first, not with
/// --switch-at-pd. The curve is computed at key2 = FROM2, so the case gets that value.
std::optional<CurveRequest> curve_request(const ContinueCommandOptions& o, const ParameterRange& range,
                                          CaseFile& file) {
  if (o.param2.empty() && o.track.empty()) return std::nullopt;
  if (o.param2.empty()) throw InputError::about_text("--track", o.track, "needs --param2 KEY2=FROM:TO");
  if (o.track.empty()) throw InputError::about_text("--param2", o.param2, "needs --track fold|pd");
  if (o.switch_at_pd)
    throw InputError::about_text("--switch-at-pd", "", "cannot be combined with --param2 (one-parameter branches only)");
  const ParameterRange second = parse_param(o.param2, file);
  if (second.key == range.key)
    throw InputError::about_text("--param2", o.param2, fmt::format("the second key must differ from --param's {}", range.key));
  CurveRequest r;
  r.key2 = second.key;
  r.from2 = second.from;
  r.to2 = second.to;
  r.kind = o.track == "fold" ? TrackedBifurcation::Fold : TrackedBifurcation::PeriodDoubling;
  set_case_value(file, r.key2, r.from2);
  return r;
}

void run_continue(const ContinueCommandOptions& given) {
  ContinueCommandOptions o = given;
  CaseFile file = load_case(o.input);
  const ParameterRange range = parse_param(o.param, file);
  std::optional<RegimeStart> from_regime;
  if (!o.from_regime.empty()) {
    CaseFile file_at_from = file;
    set_case_value(file_at_from, range.key, range.from);
    std::pair<std::filesystem::path, std::size_t> reference;
    try {
      reference = split_regime_reference(o.from_regime);
    } catch (const InputError& e) {
      throw InputError::about_text("--from-regime", o.from_regime, e.why());
    }
    from_regime = read_regime_start(reference.first, reference.second, file_at_from, range.key, range.from);
    if (!o.k_given) o.k = from_regime->multiplicity;
  }
  if (o.k < 1 || o.k > 64) throw InputError::about_text("--k", std::to_string(o.k), "must be in 1..64");
  const std::optional<CurveRequest> curve = curve_request(o, range, file);
  Case at_from = file.machine;
  set_case_value(at_from, range.key, range.from);
  validate(at_from);
  std::filesystem::path dir = o.output_dir;
  if (dir.empty()) dir = default_output_dir(o.input.case_file, "continue");
  std::filesystem::create_directories(dir);
  ContinuationOptions co;
  co.key = range.key;
  co.from = range.from;
  co.to = range.to;
  co.multiplicity = o.k;
  co.max_points = o.max_points;
  co.max_step = o.max_step;
  co.shooting = HarmonicOrbitOptions::default_shooting();
  co.shooting.solver = file.solver;
  ProgressLine progress("continue", ProgressLine::Options{.enabled = !o.quiet});
  co.progress = [&](std::size_t points) {
    progress.update(static_cast<double>(points) / o.max_points, fmt::format("{} points", points));
    return true;
  };
  const MachineState start = from_regime ? from_regime->state : start_guess(at_from, o, file.solver);
  const DurableContinuationResult run =
      run_durable_continuation(file, start, co, {.dir = dir, .resume = o.resume, .overwrite = o.overwrite, .quiet = o.quiet});
  const ContinuationResult& r = run.result;
  progress.finish();
  const std::vector<SwitchedBranch> switched =
      o.switch_at_pd && !run.interrupted ? switch_at_period_doublings(file.machine, r, co) : std::vector<SwitchedBranch>{};
  std::vector<OutputBranch> branches{{0, o.k, &r}};
  for (std::size_t i = 0; i < switched.size(); ++i)
    branches.push_back({static_cast<int>(i) + 1, 2 * o.k, &switched[i].branch});
  write_file_atomically(dir / "branch.csv", branch_csv(branches, range.key, file.machine));
  write_file_atomically(dir / "bifurcations.csv", bifurcations_csv(branches, range.key));
  if (!o.figures.no_plots) {
    const std::size_t coordinate = file.machine.excitation.kind == ExcitationKind::PrescribedMotion ? kW2 : kW1;
    const double phase_time_s = r.branch.empty() ? start.t_s : r.branch.front().orbit.state.t_s;
    const BruteForceDiagram brute = brute_force(file.machine, range, o, file.solver, coordinate, phase_time_s);
    const plot::PlotResult written = plot::write_figures(figures(file.machine, range, r, switched, o.k, brute), dir,
                                                             plot_options(o.figures));
    for (const auto& w : written.warnings) std::fprintf(stderr, "vibroimpact: warning: %s\n", w.c_str());
  }
  if (!o.quiet) print_summary(r, range.key, dir);
  if (run.interrupted) {
    std::fprintf(stderr, "vibroimpact: interrupted: %zu branch points are in %s; run the same command with --resume to "
                 "finish\n", r.branch.size(), run.store.string().c_str());
    throw CLI::RuntimeError(130);
  }
  if (!o.quiet) print_switched(switched, range.key, o.k);
  if (curve && !r.branch.empty()) {
    const TwoParameterResult c = run_bifurcation_curve(file.machine, r, co, *curve, dir, o.figures, o.quiet);
    if (!o.quiet)
      std::printf("%s curve in (%s, %s): %zu points, %d orbits computed, %d grazings crossed; %s\n",
                  to_string(curve->kind), range.key.c_str(), curve->key2.c_str(), c.curve.size(), c.orbits_computed,
                  c.grazings, c.stop_reason.c_str());
  }
  if (r.branch.empty()) throw CLI::RuntimeError(1);
}

}  // namespace

void add_continue_command(CLI::App& app) {
  auto o = std::make_shared<ContinueCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "continue", "Follow a periodic orbit, stable or not, in one case key; find its bifurcations");
  command->footer(
      "Pseudo-arclength continuation of the k-periodic orbit (Newton on P^k(x) = x with the\n"
      "monodromy from the variational equations) from KEY = FROM towards TO. Detects folds,\n"
      "period doubling, Neimark-Sacker and grazing, each located by bisection. Writes branch.csv,\n"
      "bifurcations.csv and the figures continuation_branch and continuation_multipliers.\n"
      "--switch-at-pd adds the 2k branches born at the period doublings (branch id column);\n"
      "--param2 KEY2=FROM:TO --track fold|pd follows that bifurcation in two keys (curve.csv).\n"
      "Every branch point is appended to DIR/continue.store as it is found; after Ctrl-C or a kill\n"
      "the same command with --resume goes on from the last one (the files come out the same).\n"
      "Exit status: 0 done; 1 no orbit at the start; 2 bad input; 130 interrupted.");
  add_case_input_options(*command, o->input);
  command->add_option("--param", o->param, "KEY=FROM:TO, e.g. support.offset=0mm:60mm (units as in the case file)")
      ->required();
  command->add_option("--k", o->k, "multiplicity k of the orbit (default 1, or the --from-regime attractor's)");
  command->add_option("--from-regime", o->from_regime,
                      "PATH[#N]: start from attractor N (default: the first periodic one) of a `regime` run's "
                      "regime.json (or its folder); it must be of this case, at KEY = FROM");
  command->add_flag("--resume", o->resume, "Go on with the branch in the output folder's continue.store");
  command->add_flag("--overwrite", o->overwrite, "Discard a branch already in the output folder and start again");
  command->add_option("-o,--output", o->output_dir, "Output folder (default: out/<case file stem>/continue)");
  command->add_option("--max-points", o->max_points, "branch points budget (default 500)");
  command->add_option("--max-step", o->max_step, "largest scaled arclength step (default 0.25)");
  command->add_option("--transient", o->transient_periods, "periods simulated at FROM for the start guess (default 300)");
  command->add_option("--brute-force-values", o->brute_force_values,
                      "parameter values of the brute-force diagram (default 40)");
  add_figure_flags(*command, o->figures, "write no figures (and skip the brute-force diagram)");
  command->add_flag("--quiet", o->quiet, "no progress and no summary");
  command->add_flag("--switch-at-pd", o->switch_at_pd,
                    "also follow the 2k branch born at each period doubling (up to 4), rows of branch id 1.. in branch.csv");
  command->add_option("--param2", o->param2,
                      "KEY2=FROM:TO: two-parameter curve of the --track bifurcation, traced from KEY2 = FROM towards TO "
                      "(writes curve.csv and the figure continuation_curve)");
  command->add_option("--track", o->track, "with --param2: fold | pd, the first one on the branch at KEY2 = FROM")
      ->check(CLI::IsMember({"fold", "pd"}));
  command->callback([o, command] {
    o->k_given = command->count("--k") > 0;
    run_continue(*o);
  });
}

}  // namespace vibroimpact::cli
