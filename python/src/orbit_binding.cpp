// SPDX-License-Identifier: MIT
// The stroboscopic flow map and periodic orbits by shooting with their Floquet multipliers
// (analysis/periodic_orbit.hpp), and the next stroboscopic instant (analysis/regime.hpp).
#include <complex>

#include <pybind11/complex.h>
#include <pybind11/stl.h>

#include "bindings.hpp"
#include "vibroimpact/analysis/periodic_orbit.hpp"
#include "vibroimpact/analysis/regime.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/case_file.hpp"

namespace vibroimpact::python {
namespace {

py::array_t<double> points_array(const std::vector<StroboscopicPoint>& points) {
  py::array_t<double> a({points.size(), std::size_t{4}});
  auto v = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i) {
    v(i, 0) = points[i].w1;
    v(i, 1) = points[i].v1;
    v(i, 2) = points[i].w2;
    v(i, 3) = points[i].v2;
  }
  return a;
}

py::object flow_map_of(const CaseFile& file, const MachineState& start, int periods) {
  if (periods < 1) throw InvalidOption("periods", "must be at least 1");
  std::vector<StroboscopicPoint> samples;
  std::optional<MachineState> end;
  {
    py::gil_scoped_release release;
    end = flow_map(file.machine, start, periods, &samples, file.solver);
  }
  if (!end) return py::none();
  return py::make_tuple(*end, points_array(samples));
}

ShootingOptions shooting_options(const CaseFile& file, py::kwargs& kw) {
  ShootingOptions o;
  o.solver = file.solver;
  if (auto v = take_kwarg(kw, "max_iterations"); !v.is_none()) o.max_iterations = v.cast<int>();
  if (auto v = take_kwarg(kw, "tolerance"); !v.is_none()) o.tolerance = v.cast<double>();
  if (auto v = take_kwarg(kw, "relative_perturbation"); !v.is_none()) o.relative_perturbation = v.cast<double>();
  if (auto v = take_kwarg(kw, "max_step"); !v.is_none()) o.max_step = v.cast<double>();
  if (o.max_iterations < 1) throw InvalidOption("max_iterations", "must be at least 1");
  if (!(o.tolerance > 0) || !(o.relative_perturbation > 0) || !(o.max_step > 0))
    throw InvalidOption("tolerance", "tolerance, relative_perturbation and max_step must be positive");
  for (const auto& [key, value] : kw) {
    (void)value;
    throw py::type_error("find_periodic_orbit() got an unexpected keyword argument '" + key.cast<std::string>() + "'");
  }
  return o;
}

py::dict periodic_orbit(const CaseFile& file, const MachineState& guess, int k, double length_m, double velocity_mps,
                        py::kwargs kw) {
  if (k < 1) throw InvalidOption("k", "must be at least 1");
  if (!(length_m > 0) || !(velocity_mps > 0)) throw InvalidOption("scale", "length_m and velocity_mps must be positive");
  const ShootingOptions options = shooting_options(file, kw);
  PeriodicOrbit orbit;
  {
    py::gil_scoped_release release;
    orbit = find_periodic_orbit(file.machine, guess, k, PointScale{length_m, velocity_mps}, options);
  }
  py::dict d;
  d["converged"] = orbit.converged;
  d["multiplicity"] = orbit.multiplicity;
  d["iterations"] = orbit.iterations;
  d["periods_simulated"] = orbit.periods_simulated;
  d["residual"] = orbit.residual;
  d["state"] = orbit.state;
  d["points"] = points_array(orbit.points);
  d["floquet_multipliers"] = py::array(py::cast(orbit.floquet_multipliers));
  d["max_multiplier_modulus"] = orbit.max_multiplier_modulus;
  d["stable"] = orbit.stable;
  d["message"] = orbit.message;
  return d;
}

}  // namespace

void bind_orbits(py::module_& m) {
  m.def("flow_map", &flow_map_of, py::arg("case"), py::arg("start"), py::arg("periods") = 1,
        R"(P^periods: the state `periods` excitation periods after `start` (a MachineState at a
stroboscopic instant, see next_stroboscopic_instant), with the case's [solver] settings.
Returns (end_state, samples) with samples the start and intermediate stroboscopic points as
rows w1 (m), v1 (m/s), w2 (m), v2 (m/s); None when the run does not finish (divergence,
solver failure).)");
  m.def("find_periodic_orbit", &periodic_orbit, py::arg("case"), py::arg("guess"), py::arg("k") = 1, py::kw_only(),
        py::arg("length_m") = 1e-3, py::arg("velocity_mps") = 0.1,
        R"(Newton's method on P^k(x) = x from `guess` (a MachineState at a stroboscopic instant).

Keyword options: length_m (m) and velocity_mps (m/s) scale the distance |P^k(x) - x|;
max_iterations (6), tolerance (1e-5, scaled), relative_perturbation (1e-3, of the difference
Jacobian), max_step (0.1, scaled Newton step). Returns a dict: converged, multiplicity,
iterations, periods_simulated, residual, state (MachineState on the orbit), points (k rows
w1, v1, w2, v2), floquet_multipliers (complex array: eigenvalues of dP^k/dx),
max_multiplier_modulus, stable (converged and every |multiplier| < 1), message. The load mass
is taken as it is in the case: freeze a variable-mass law first.)");
  m.def(
      "next_stroboscopic_instant",
      [](const CaseFile& f, double t_s, double phase_rad) { return next_stroboscopic_instant(f.machine, t_s, phase_rad); },
      py::arg("case"), py::arg("t_s"), py::arg("phase_rad") = 0.0,
      "First t >= t_s (s) with omega t = 2 pi n + phase_rad, after any frequency ramp.");
}

}  // namespace vibroimpact::python
