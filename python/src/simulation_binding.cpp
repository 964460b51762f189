// SPDX-License-Identifier: MIT
// simulate() and its result, MachineState, initial_state(). The result's time series and
// impacts are NumPy views into the C++ result (read-only, the result object as their base);
// its summary is the CLI's summary.json as a dict.
#include <cmath>
#include <cstddef>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "python_callbacks.hpp"
#include "vibroimpact/analysis/plausibility.hpp"
#include "vibroimpact/analysis/run_measures.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/output/result_writers.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact::python {

/// A simulation's result with the case file it was made from (for the summary document).
struct Simulation {
  CaseFile file;
  SimulationResult result;
  RunExtras extras;  // summary.json's steady_state and warnings, as the CLI computes them
};

namespace {

const char* mode_name(ContactMode m) {
  switch (m) {
    case ContactMode::Separated: return "separated";
    case ContactMode::Pressing: return "pressing";
    case ContactMode::Sticking: return "sticking";
  }
  return "separated";
}

ContactMode mode_of(const std::string& name) {
  if (name == "separated") return ContactMode::Separated;
  if (name == "pressing") return ContactMode::Pressing;
  if (name == "sticking") return ContactMode::Sticking;
  throw InputError("state.mode", "must be 'separated', 'pressing' or 'sticking', got '" + name + "'");
}

MachineState make_state(double t_s, py::handle x, const std::string& mode, bool mass_at_floor) {
  if (!std::isfinite(t_s)) throw InputError("state.t_s", "must be finite");
  const std::vector<double> values = finite_vector(x, "state.x");
  if (values.size() != kStateSize)
    throw InputError("state.x", "must hold the 6 values w1, v1, w2, v2, m2, energy; got " + std::to_string(values.size()));
  MachineState s;
  s.t_s = t_s;
  std::copy(values.begin(), values.end(), s.x.begin());
  s.mode = mode_of(mode);
  s.mass_at_floor = mass_at_floor;
  return s;
}

py::dict time_series_views(const py::object& self) {
  const TimeSeries& s = self.cast<const Simulation&>().result.series;
  py::dict d;
  d["t_s"] = view_of(s.t_s, self);
  d["w1_m"] = view_of(s.w1_m, self);
  d["w2_m"] = view_of(s.w2_m, self);
  d["v1_mps"] = view_of(s.v1_mps, self);
  d["v2_mps"] = view_of(s.v2_mps, self);
  d["m2_kg"] = view_of(s.m2_kg, self);
  d["contact_force_n"] = view_of(s.contact_force_n, self);
  d["support_force_n"] = view_of(s.support_force_n, self);
  d["dissipated_energy_j"] = view_of(s.dissipated_energy_j, self);
  return d;
}

py::array impacts_view(const py::object& self) {
  const std::vector<ImpactRecord>& impacts = self.cast<const Simulation&>().result.impacts;
  py::array_t<ImpactRecord> a({impacts.size()}, {sizeof(ImpactRecord)}, impacts.data(), self);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

py::array_t<double> stroboscope_array(const SimulationResult& r) {
  py::array_t<double> a({r.stroboscope.size(), static_cast<std::size_t>(kStateSize + 1)});
  auto v = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < r.stroboscope.size(); ++i) {
    v(i, 0) = r.stroboscope[i].t_s;
    for (int j = 0; j < kStateSize; ++j) v(i, j + 1) = r.stroboscope[i].x[static_cast<std::size_t>(j)];
  }
  return a;
}

// The CLI's steady-state measures and plausibility warnings (machine first, then the run's),
// from the series kept in memory.
RunExtras run_extras(const Case& c, const SimulationResult& r) {
  RunExtras extras;
  extras.steady = steady_state_measures(c, r);
  for (const auto& list : {machine_plausibility(c), run_plausibility(c, r)})
    for (const PlausibilityWarning& w : list) extras.warnings.push_back(to_string(w));
  return extras;
}

// Fills SimulateOptions from the case file and the keyword arguments.
SimulateOptions simulate_options(const CaseFile& file, py::kwargs& kw) {
  SimulateOptions o;
  o.solver = file.solver;
  o.output = file.output;
  if (auto v = take_kwarg(kw, "timeseries"); !v.is_none()) o.output.timeseries = v.cast<bool>();
  if (auto v = take_kwarg(kw, "sample_rate_hz"); !v.is_none()) o.output.sample_rate_hz = v.cast<double>();
  if (auto v = take_kwarg(kw, "record_impacts"); !v.is_none()) o.record_impacts = v.cast<bool>();
  if (auto v = take_kwarg(kw, "steady_fraction"); !v.is_none()) o.steady_fraction = v.cast<double>();
  // Default as `vibroimpact simulate`: once per period after any ramp (the steady state's k).
  if (file.machine.excitation.frequency_hz > 0.0) {
    o.stroboscope_period_s = file.machine.excitation.period_s();
    o.stroboscope_offset_s = file.machine.excitation.ramp_end_s();
  }
  if (auto v = take_kwarg(kw, "stroboscope_period_s"); !v.is_none()) o.stroboscope_period_s = v.cast<double>();
  if (auto v = take_kwarg(kw, "stroboscope_offset_s"); !v.is_none()) o.stroboscope_offset_s = v.cast<double>();
  if (!(o.steady_fraction > 0.0 && o.steady_fraction <= 1.0))
    throw InvalidOption("steady_fraction", "must be in (0, 1]");
  if (!(std::isfinite(o.stroboscope_period_s) && o.stroboscope_period_s >= 0.0))
    throw InvalidOption("stroboscope_period_s", "must be finite and >= 0");
  for (const auto& [key, value] : kw) {
    (void)value;
    throw py::type_error("simulate() got an unexpected keyword argument '" + key.cast<std::string>() + "'");
  }
  return o;
}

py::object run_simulation(const CaseFile& file, py::object start, py::object progress, py::kwargs kw) {
  SimulateOptions options = simulate_options(file, kw);
  PythonCallbacks callbacks(std::move(progress));
  options.progress = [&callbacks](double fraction) { return callbacks.call(fraction); };
  auto sim = std::make_unique<Simulation>();
  sim->file = file;
  {
    const std::optional<MachineState> from =
        start.is_none() ? std::nullopt : std::optional<MachineState>(start.cast<MachineState>());
    py::gil_scoped_release release;
    sim->result = from ? simulate_from(file.machine, *from, file.machine.duration_s, options)
                       : simulate(file.machine, options);
    sim->extras = run_extras(file.machine, sim->result);
  }
  if (callbacks.has_error()) {
    // Ctrl-C or an exception in the callback: raised, the partial result attached to it.
    py::object partial = py::cast(std::move(sim));
    py::object error = callbacks.error_value();
    if (!error.is_none()) py::setattr(error, "partial_result", partial);
    callbacks.rethrow();
  }
  return py::cast(std::move(sim));
}

constexpr const char* kSimulateDoc = R"(simulate(case, *, start=None, progress=None, timeseries=None, sample_rate_hz=None,
         record_impacts=True, steady_fraction=0.2, stroboscope_period_s=None, stroboscope_offset_s=None)

Simulates the case over [0, case.duration_s] from its initial conditions (or from `start`,
a MachineState, to case.duration_s): the CLI's `vibroimpact simulate` without the files.
Runs without the GIL; Ctrl-C stops the run and raises KeyboardInterrupt with the partial
result as its .partial_result.

Arguments (SI units):
    case: Case
    start: MachineState | None -- state to start from (time t_s, s); None: the case's initial conditions
    progress: callable(fraction) | None -- called every 256 steps with the fraction of machine
        time done (0..1); returning False cancels (status 'cancelled'), raising stops the run
        and re-raises the exception
    timeseries: bool | None -- record the time series (default: the case's output.timeseries)
    sample_rate_hz: float | None -- time-series rows per second of machine time, Hz (default:
        the case's output.sample_rate; 0: every step)
    record_impacts: bool -- record one row per impact
    steady_fraction: float -- tail of the run for the amplitudes, 1 (0..1]
    stroboscope_period_s, stroboscope_offset_s: float | None -- stroboscopic samples at
        t = offset + n period, s (0: none; default as the CLI: the excitation period, from
        the end of any frequency ramp)

Returns a Simulation: .time_series (dict of read-only arrays, columns of timeseries.csv:
t_s, w1_m, w2_m, v1_mps, v2_mps, m2_kg, contact_force_n, support_force_n,
dissipated_energy_j), .impacts (structured array, columns of impacts.csv), .summary (the
dict of summary.json), .status, .final_state. Raises InputError / InvalidCase for a bad case.)";

}  // namespace

void bind_simulation(py::module_& m) {
  PYBIND11_NUMPY_DTYPE(ImpactRecord, onset_s, release_s, duration_s, impact_velocity_mps, peak_force_n, impulse_n_s,
                       dissipated_energy_j, mass_lost_kg);
  py::class_<MachineState>(m, "MachineState", R"(The hybrid state of the machine at one instant.

t_s: time, s; x: w1 (m), v1 (m/s), w2 (m), v2 (m/s) positive down, m2 (kg), dissipated
energy (J); mode: 'separated' | 'pressing' | 'sticking'; mass_at_floor: the energy law's
final mass is reached.)")
      .def(py::init(&make_state), py::arg("t_s"), py::arg("x"), py::arg("mode") = "separated",
           py::arg("mass_at_floor") = false)
      .def_readonly("t_s", &MachineState::t_s)
      .def_property_readonly("x", [](const MachineState& s) {
        return py::array_t<double>(kStateSize, s.x.data());
      })
      .def_property_readonly("mode", [](const MachineState& s) { return mode_name(s.mode); })
      .def_readonly("mass_at_floor", &MachineState::mass_at_floor)
      .def("__repr__", [](const MachineState& s) {
        return py::str("MachineState(t_s={!r}, x={!r}, mode={!r})")
            .format(s.t_s, py::array_t<double>(kStateSize, s.x.data()).attr("tolist")(), mode_name(s.mode))
            .cast<std::string>();
      });

  py::class_<Simulation>(m, "Simulation", "The result of simulate(): arrays are views into it (no copies).")
      .def_property_readonly("status", [](const Simulation& s) { return to_string(s.result.status); })
      .def_property_readonly("status_message", [](const Simulation& s) { return s.result.status_message; })
      .def_property_readonly("finished", [](const Simulation& s) { return s.result.status == RunStatus::Finished; })
      .def_property_readonly("time_series", &time_series_views,
                             "dict of read-only 1-D arrays (views, base: this result), SI columns of timeseries.csv")
      .def_property_readonly("impacts", &impacts_view,
                             "structured read-only array (view), one row per impact, SI columns of impacts.csv")
      .def_property_readonly(
          "summary", [](const Simulation& s) { return json_document(simulation_summary_json(s.file, s.result, s.extras)); },
          "summary.json of the CLI as a dict (status, maxima in N, amplitudes in m, solver statistics, case)")
      .def_property_readonly("max_contact_force_n", [](const Simulation& s) { return s.result.max_contact_force_n; })
      .def_property_readonly("max_support_force_n", [](const Simulation& s) { return s.result.max_support_force_n; })
      .def_property_readonly("frame_amplitude_m", [](const Simulation& s) { return s.result.frame_amplitude_m; })
      .def_property_readonly("load_amplitude_m", [](const Simulation& s) { return s.result.load_amplitude_m; })
      .def_property_readonly("final_mass_kg", [](const Simulation& s) { return s.result.final_mass_kg; })
      .def_property_readonly("wall_time_s", [](const Simulation& s) { return s.result.wall_time_s; })
      .def_property_readonly("final_state", [](const Simulation& s) { return s.result.final_state; })
      .def_property_readonly("stroboscope", [](const Simulation& s) { return stroboscope_array(s.result); },
                             "stroboscopic samples, rows t_s, w1, v1, w2, v2, m2, energy (a copy)")
      .def_property_readonly("case", [](const Simulation& s) { return s.file; })
      .def("__len__", [](const Simulation& s) { return s.result.series.size(); })
      .def("__repr__", [](const Simulation& s) {
        return "<vibroimpact.Simulation '" + s.file.machine.name + "': " + to_string(s.result.status) + ", " +
               std::to_string(s.result.impacts.size()) + " impacts>";
      });

  m.def("simulate", &run_simulation, py::arg("case"), py::kw_only(), py::arg("start") = py::none(),
        py::arg("progress") = py::none(), kSimulateDoc);
  m.def(
      "initial_state", [](const CaseFile& f) { return initial_state(f.machine); }, py::arg("case"),
      "The machine state at t = 0 for the case's initial conditions.");
}

}  // namespace vibroimpact::python
