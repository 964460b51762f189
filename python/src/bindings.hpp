// SPDX-License-Identifier: MIT
#pragma once
// The pieces of the Python module _core, one function per group of the public API. Each binds
// public headers of include/vibroimpact only; results that the CLI writes as JSON or CSV are
// handed to Python as the same documents (json.loads of the same text), so the two agree.
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "vibroimpact/simulation/machine_state.hpp"

namespace vibroimpact::python {

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_case(py::module_& m);
void bind_simulation(py::module_& m);
void bind_orbits(py::module_& m);
void bind_studies(py::module_& m);
void bind_identification(py::module_& m);
void bind_design(py::module_& m);

/// A read-only 1-D array over `values` that keeps `owner` (the Python object holding them)
/// alive as its base: no copy.
py::array_t<double> view_of(const std::vector<double>& values, py::handle owner);

/// A read-only 2-D (rows x cols) array over contiguous doubles owned by `owner`.
py::array_t<double> view_of(const double* data, std::size_t rows, std::size_t cols, py::handle owner);

/// json.loads(text): the plain dict of a document the CLI writes.
py::object json_document(const std::string& text);

/// The values of a 1-D array-like as doubles; throws InputError naming `key` for a value
/// that is not finite (NaN, inf) or an array that is not one-dimensional.
std::vector<double> finite_vector(py::handle values, const std::string& key);

/// A machine state from Python: a MachineState, or an array-like of the 6 state values
/// (w1, v1, w2, v2, m2, energy) at time `t_s`. Checks finiteness (InputError naming `key`).
MachineState machine_state_of(py::handle value, const std::string& key);

/// The value of kwargs[name] removed from kwargs, or None.
py::object take_kwarg(py::kwargs& kwargs, const char* name);

}  // namespace vibroimpact::python
