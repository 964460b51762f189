// SPDX-License-Identifier: MIT
// Steady regimes and studies: analyse_regime, find_attractors, sweep (analysis/regime.hpp,
// analysis/sweep.hpp). Options are keyword arguments generated from the field lists of
// analysis/study_option_fields.hpp. A sweep runs on a worker thread without the GIL while the
// calling thread watches for Ctrl-C; progress callbacks come from the sweep's workers.
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <future>
#include <thread>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "option_kwargs.hpp"
#include "python_callbacks.hpp"
#include "vibroimpact/analysis/regime.hpp"
#include "vibroimpact/analysis/study_option_fields.hpp"
#include "vibroimpact/analysis/study_plausibility.hpp"
#include "vibroimpact/analysis/sweep.hpp"
#include "vibroimpact/output/study_output.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact::python {
namespace {

static_assert(sizeof(StroboscopicPoint) == 4 * sizeof(double), "StroboscopicPoint viewed as 4 doubles");

const OptionKwargs<RegimeOptions>& regime_kwargs() {
  static const OptionKwargs<RegimeOptions> k(regime_option_fields());
  return k;
}
const OptionKwargs<AttractorSearchOptions>& search_kwargs() {
  static const OptionKwargs<AttractorSearchOptions> k(attractor_search_option_fields());
  return k;
}
const OptionKwargs<SweepDefinition>& sweep_kwargs() {
  static const OptionKwargs<SweepDefinition> k(sweep_definition_fields(), {"search.threads", "bifurcation.enabled"});
  return k;
}

// `starts=N` as the CLI's --starts: zero, static equilibrium and N - 2 random starts.
void apply_start_count(InitialConditionSet& set, py::object starts) {
  if (starts.is_none()) return;
  const int n = starts.cast<int>();
  if (n < 1) throw InvalidOption("starts", "must be at least 1, got " + std::to_string(n));
  set.zero = n >= 2;
  set.static_equilibrium = true;
  set.random_starts = std::max(0, n - 2);
}

py::object regime_report_object(RegimeReport r) { return py::cast(std::move(r)); }

py::dict portrait_views(const py::object& self) {
  const RegimeReport& r = self.cast<const RegimeReport&>();
  py::dict d;
  d["t_s"] = view_of(r.t_s, self);
  d["w1_m"] = view_of(r.w1_m, self);
  d["v1_mps"] = view_of(r.v1_mps, self);
  d["w2_m"] = view_of(r.w2_m, self);
  d["v2_mps"] = view_of(r.v2_mps, self);
  d["contact_force_n"] = view_of(r.contact_force_n, self);
  d["support_force_n"] = view_of(r.support_force_n, self);
  return d;
}

py::object analyse(const CaseFile& file, py::object start, py::kwargs kw) {
  RegimeOptions options;
  options.solver = file.solver;
  apply_kwargs(regime_kwargs(), options, kw);
  options.validate();
  const MachineState from = start.is_none() ? initial_state(file.machine) : start.cast<MachineState>();
  RegimeReport report;
  {
    py::gil_scoped_release release;
    report = analyse_regime(file.machine, from, options);
  }
  return regime_report_object(std::move(report));
}

AttractorSearchOptions search_options(const CaseFile& file, py::kwargs& kw) {
  AttractorSearchOptions options;
  apply_start_count(options.starts, take_kwarg(kw, "starts"));
  apply_kwargs(search_kwargs(), options, kw);
  options.regime.solver = file.solver;
  options.validate();
  return options;
}

py::object attractors(const CaseFile& file, py::kwargs kw) {
  AttractorSearchOptions options = search_options(file, kw);
  std::atomic<bool> cancel{false};
  options.cancel = &cancel;  // Ctrl-C: the starts that finished (a start stops within 256 steps)
  PythonCallbacks callbacks{py::none()};
  AttractorSearch search;
  run_interruptible([&] { search = find_attractors(file.machine, options); }, cancel, callbacks);
  py::list list;
  for (const Attractor& a : search.attractors) {
    py::dict d;
    d["report"] = regime_report_object(a.report);
    d["starts_reached"] = a.starts_reached;
    d["basin_share"] = a.basin_share;
    d["start_indices"] = a.start_indices;
    d["sigma"] = a.sigma;
    d["sigma_reference"] = a.sigma_reference;
    list.append(d);
  }
  py::dict out;
  out["attractors"] = list;
  out["starts"] = search.starts;
  out["harmonic_force_n"] = search.harmonic_force_n ? py::object(py::float_(*search.harmonic_force_n)) : py::none();
  out["note"] = search.note;
  out["stopped"] = search.stopped;
  out["document"] = json_document(regime_json(file, search, options));
  return result_or_rethrow(callbacks, out);
}

// ---- sweep ------------------------------------------------------------------------------

struct SweepRun {
  CaseFile base;
  SweepDefinition definition;
  SweepResults results;
  bool cancelled = false;
};

py::dict attractor_dict(const SweepAttractor& a, const ResolvedSigma& sigma) {
  py::dict d;
  d["regime"] = to_string(a.regime);
  d["multiplicity"] = a.multiplicity;
  d["code"] = multiplicity_code(a);
  d["basin_share"] = a.basin_share;
  d["starts_reached"] = a.starts_reached;
  d["impacts_per_cycle"] = a.impacts_per_cycle;
  d["max_impact_force_n"] = a.max_impact_force_n;
  d["max_support_force_n"] = a.max_support_force_n;
  d["frame_amplitude_m"] = a.frame_amplitude_m;
  d["load_amplitude_m"] = a.load_amplitude_m;
  d["mean_impact_velocity_mps"] = a.mean_impact_velocity_mps;
  d["sigma"] = sigma.sigma;
  d["sigma_reference"] = sigma.reference;
  d["method"] = a.method;
  d["transient_periods"] = a.transient_periods;
  d["settled"] = a.settled;
  d["stroboscope_w1_m"] = py::array(py::cast(a.stroboscope_w1_m));
  d["largest_lyapunov_per_s"] = a.largest_lyapunov_per_s;
  return d;
}

// The point's search coverage: sweep.csv's point_* coverage columns, by the same names.
py::dict coverage_dict(const SearchCoverage& c) {
  py::dict d;
  d["random_starts"] = c.random_starts;
  d["coverage_share"] = c.stated_share;
  d["miss_probability"] = c.miss_probability;
  d["share_found_at_95"] = c.share_found_at_95;
  d["unseen_share_good_turing"] = c.unseen_share_estimate;
  return d;
}

py::list point_dicts(const SweepRun& run) {
  const auto sigma = resolve_sigma(run.definition, run.results);
  py::list out;
  for (std::size_t p = 0; p < run.results.points.size(); ++p) {
    const auto& point = run.results.points[p];
    if (!point) {
      out.append(py::none());
      continue;
    }
    py::list attractors;
    for (std::size_t i = 0; i < point->attractors.size(); ++i) attractors.append(attractor_dict(point->attractors[i], sigma[p][i]));
    py::dict d;
    d["index"] = point->index;
    d["values"] = point->values;
    d["attractors"] = attractors;
    d["dominant"] = point->attractors.empty() ? py::none() : py::object(py::int_(dominant_attractor(*point)));
    d["harmonic_force_n"] = point->harmonic_force_n ? py::object(py::float_(*point->harmonic_force_n)) : py::none();
    d["note"] = point->note;
    d["coverage"] = coverage_dict(point->coverage);
    out.append(d);
  }
  return out;
}

py::list branch_dicts(const std::vector<BifurcationStep>& steps) {
  py::list out;
  for (const BifurcationStep& s : steps) {
    py::dict d;
    d["direction"] = to_string(s.direction);
    d["step"] = s.step;
    d["value_index"] = s.value_index;
    d["value"] = s.value;
    d["regime"] = to_string(s.regime);
    d["multiplicity"] = s.multiplicity;
    d["stroboscope_w1_m"] = py::array(py::cast(s.stroboscope_w1_m));
    d["impact_peaks_n"] = py::array(py::cast(s.impact_peaks_n));
    d["impact_velocities_mps"] = py::array(py::cast(s.impact_velocities_mps));
    d["max_impact_force_n"] = s.max_impact_force_n;
    d["frame_amplitude_m"] = s.frame_amplitude_m;
    d["transient_periods"] = s.transient_periods;
    out.append(d);
  }
  return out;
}

// The dominant attractor's `what` at every point as an array shaped like the grid
// (axis 1, axis 0), NaN where a point is missing.
py::array_t<double> dominant_map(const SweepRun& run, const std::string& what) {
  const auto& axes = run.definition.axes;
  const std::size_t n0 = axes[0].values.size(), n1 = axes.size() > 1 ? axes[1].values.size() : 1;
  const auto sigma = what == "sigma" ? resolve_sigma(run.definition, run.results) : decltype(resolve_sigma(run.definition, run.results)){};
  std::vector<double> values(n0 * n1, std::nan(""));
  for (std::size_t p = 0; p < run.results.points.size(); ++p) {
    const auto& point = run.results.points[p];
    if (!point || point->attractors.empty()) continue;
    const std::size_t i = dominant_attractor(*point);
    const SweepAttractor& a = point->attractors[i];
    if (what == "code") values[p] = multiplicity_code(a);
    else if (what == "sigma") values[p] = sigma[p][i].sigma;
    else if (what == "max_impact_force_n") values[p] = a.max_impact_force_n;
    else if (what == "frame_amplitude_m") values[p] = a.frame_amplitude_m;
    else if (what == "basin_share") values[p] = a.basin_share;
    else if (what == "attractors") values[p] = static_cast<double>(point->attractors.size());
    else throw InvalidOption("what", "one of code, sigma, max_impact_force_n, frame_amplitude_m, basin_share, attractors");
  }
  py::array_t<double> a(std::vector<std::size_t>{n1, n0});
  std::copy(values.begin(), values.end(), a.mutable_data());
  return axes.size() > 1 ? a : py::array_t<double>(a.attr("reshape")(n0));
}

SweepDefinition sweep_definition(const CaseFile& base, const std::vector<std::string>& vary, bool bifurcation,
                                 py::kwargs& kw) {
  SweepDefinition def;
  for (const auto& spec : vary) def.axes.push_back(parse_sweep_axis(spec, base));
  apply_start_count(def.search.starts, take_kwarg(kw, "starts"));
  def.bifurcation.enabled = bifurcation;
  apply_kwargs(sweep_kwargs(), def, kw);
  def.validate();
  validate_sweep_points(base, def);
  return def;
}

// Runs the sweep on a worker thread; this thread checks for Ctrl-C every 20 ms. After a stop
// (Ctrl-C, a callback's False or exception) no new unit starts; the units in progress finish.
void run_with_interrupts(SweepRun& run, unsigned threads, PythonCallbacks& callbacks) {
  std::atomic<bool> cancel{false};
  SweepRunOptions options;
  options.threads = threads;
  options.cancel = &cancel;
  options.on_progress = [&](std::size_t units_done, std::size_t total) {
    if (!callbacks.call(units_done, total)) cancel.store(true);
  };
  run_interruptible(
      [&] { run.results = run_sweep(run.base, run.definition, SweepResults::empty_for(run.definition), options); },
      cancel, callbacks);
  run.cancelled = cancel.load();
}

py::object sweep(const CaseFile& base, const std::vector<std::string>& vary, bool bifurcation, py::object progress,
                 unsigned threads, py::kwargs kw) {
  auto run = std::make_unique<SweepRun>();
  run->base = base;
  run->definition = sweep_definition(base, vary, bifurcation, kw);
  PythonCallbacks callbacks(std::move(progress));
  run_with_interrupts(*run, threads, callbacks);
  return result_or_rethrow(callbacks, py::cast(std::move(run)));
}

std::string regime_doc() {
  return R"(analyse_regime(case, start=None, **options)

The steady regime reached from `start` (a MachineState; None: the case's initial
conditions) by the stroboscopic map: the transient is discarded automatically, then the
steady window is recorded (docs/regimes-and-sweeps.md). The case's [solver] settings are
used. Returns a RegimeReport (class, multiplicity k, Fmax in N, amplitudes in m, portrait
arrays). Options (keyword arguments, the fields of regime_option_fields(); a text value is
parsed with units as the CLI's flags are):
)" + regime_kwargs().doc();
}

std::string attractors_doc() {
  return R"(find_attractors(case, *, starts=None, **options)

Every steady regime reached from a set of initial conditions (the CLI's `vibroimpact regime`):
attractors merged, basin shares counted, sigma = Fmax(k) / Fmax(1). Runs in parallel
(threads, 0: all cores; the result does not depend on it) without the GIL. starts=N is the
CLI's --starts N (zero, static equilibrium and N - 2 random starts). Returns a dict:
attractors (list of dicts: report (RegimeReport), starts_reached, basin_share,
start_indices, sigma, sigma_reference), starts, harmonic_force_n (N or None), note, stopped
(empty, or why the search stopped early), and document (the CLI's regime.json as a dict).
Ctrl-C stops it within a moment and raises KeyboardInterrupt with the finished starts' dict as
.partial_result. Options:
)" + search_kwargs().doc();
}

std::string sweep_doc() {
  return R"(sweep(case, vary, *, bifurcation=False, progress=None, threads=0, starts=None, **options)

A parameter study (the CLI's `vibroimpact sweep`): vary is a list of one or two axis texts
"KEY=FROM:TO:COUNT" or "KEY=V1,V2,..." (values with units, e.g. "support.offset=20mm:45mm:26");
at every point the attractor search of find_attractors; with bifurcation=True (1-D) the
continuation branches up and down. Runs on `threads` worker threads (0: all cores; results
do not depend on it) without the GIL. progress(done, total) is called after each finished
unit (from a worker thread, with the GIL); returning False stops the study (the result says
cancelled), raising stops it and re-raises. Ctrl-C stops it and raises KeyboardInterrupt with
what was finished as .partial_result. Returns a SweepResult. Options:
)" + sweep_kwargs().doc();
}

}  // namespace

void bind_studies(py::module_& m) {
  py::class_<RegimeReport>(m, "RegimeReport", "One steady regime reached from one start (SI units).")
      .def_property_readonly("regime", [](const RegimeReport& r) { return to_string(r.regime); },
                             "periodic | quasi-periodic | chaotic | no impacts | diverged | failed")
      .def_readonly("multiplicity", &RegimeReport::multiplicity, "k for a periodic regime, 0 otherwise")
      .def_readonly("excitation_frequency_hz", &RegimeReport::excitation_frequency_hz)
      .def_readonly("method", &RegimeReport::method)
      .def_readonly("detail", &RegimeReport::detail)
      .def_readonly("transient_periods", &RegimeReport::transient_periods)
      .def_readonly("settled", &RegimeReport::settled)
      .def_readonly("period_residual", &RegimeReport::period_residual)
      .def_readonly("zero_one_k", &RegimeReport::zero_one_k)
      .def_readonly("window_periods", &RegimeReport::window_periods)
      .def_readonly("impacts_in_window", &RegimeReport::impacts_in_window)
      .def_readonly("impacts_per_cycle", &RegimeReport::impacts_per_cycle)
      .def_readonly("max_impact_force_n", &RegimeReport::max_impact_force_n, "Fmax, N")
      .def_readonly("max_support_force_n", &RegimeReport::max_support_force_n, "N")
      .def_readonly("frame_amplitude_m", &RegimeReport::frame_amplitude_m, "half peak-to-peak w1, m")
      .def_readonly("load_amplitude_m", &RegimeReport::load_amplitude_m, "half peak-to-peak w2, m")
      .def_readonly("mean_impact_velocity_mps", &RegimeReport::mean_impact_velocity_mps)
      .def_readonly("captured_by", &RegimeReport::captured_by)
      .def_readonly("extrapolations", &RegimeReport::extrapolations)
      .def_readonly("end_state", &RegimeReport::end_state)
      .def_property_readonly("portrait", &portrait_views,
                             "dict of read-only arrays over one cycle of k periods (views): t_s, w1_m, v1_mps, w2_m, "
                             "v2_mps, contact_force_n, support_force_n")
      .def_property_readonly(
          "stroboscope",
          [](const py::object& self) {
            const auto& p = self.cast<const RegimeReport&>().stroboscope;
            return view_of(reinterpret_cast<const double*>(p.data()), p.size(), 4, self);
          },
          "stroboscopic points of the steady regime, rows w1 (m), v1 (m/s), w2 (m), v2 (m/s) (a view)")
      .def("__repr__", [](const RegimeReport& r) {
        return "<vibroimpact.RegimeReport " + std::string(to_string(r.regime)) +
               (r.regime == RegimeClass::Periodic ? " k=" + std::to_string(r.multiplicity) : "") + ">";
      });

  py::class_<SweepRun>(m, "SweepResult", "What a sweep computed (SI units).")
      .def_property_readonly("axes",
                             [](const SweepRun& r) {
                               py::list axes;
                               for (const auto& a : r.definition.axes)
                                 axes.append(py::make_tuple(a.key, py::array(py::cast(a.values))));
                               return axes;
                             },
                             "list of (key, values) per axis, axis 0 first")
      .def_property_readonly("points", &point_dicts, "one dict per grid point (None where not computed)")
      .def_property_readonly("up", [](const SweepRun& r) { return branch_dicts(r.results.up); })
      .def_property_readonly("down", [](const SweepRun& r) { return branch_dicts(r.results.down); })
      .def_readonly("cancelled", &SweepRun::cancelled)
      .def_property_readonly("complete", [](const SweepRun& r) { return r.results.complete(r.definition); })
      .def_property_readonly("points_done", [](const SweepRun& r) { return r.results.points_done(); })
      .def_property_readonly("point_count", [](const SweepRun& r) { return r.definition.point_count(); })
      .def("dominant", &dominant_map, py::arg("what") = "code",
           "The dominant (largest-basin) attractor's value at every point, shaped (n1, n0) for 2 axes, (n0,) for "
           "one: code (k, 0 no period, -1 no impacts, -2 diverged), sigma, max_impact_force_n, frame_amplitude_m, "
           "basin_share, attractors (count). NaN where missing.")
      .def("sweep_csv", [](const SweepRun& r) {
             return sweep_csv(r.definition, r.results, sweep_plausibility(r.base, r.definition, r.results));
           },
           "sweep.csv of the CLI as text")
      .def("bifurcation_csv", [](const SweepRun& r) { return bifurcation_csv(r.definition, r.results); },
           "bifurcation.csv of the CLI as text")
      .def("__repr__", [](const SweepRun& r) {
        return "<vibroimpact.SweepResult " + std::to_string(r.results.points_done()) + " of " +
               std::to_string(r.definition.point_count()) + " points" + (r.cancelled ? ", cancelled" : "") + ">";
      });

  static const std::string regime = regime_doc(), search = attractors_doc(), study = sweep_doc();
  m.def("analyse_regime", &analyse, py::arg("case"), py::arg("start") = py::none(), regime.c_str());
  m.def("find_attractors", &attractors, py::arg("case"), search.c_str());
  m.def("sweep", &sweep, py::arg("case"), py::arg("vary"), py::kw_only(), py::arg("bifurcation") = false,
        py::arg("progress") = py::none(), py::arg("threads") = 0u, study.c_str());
  py::dict names = m.attr("OPTION_NAMES");
  names["analyse_regime"] = regime_kwargs().names();
  names["find_attractors"] = search_kwargs().names();
  names["sweep"] = sweep_kwargs().names();
}

}  // namespace vibroimpact::python
