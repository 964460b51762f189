// SPDX-License-Identifier: MIT
// The extension module vibroimpact._core: error translation, the shared array helpers, and the
// module definition. The Python package (python/vibroimpact/__init__.py) re-exports it.
#include <cmath>

#include "bindings.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/version.hpp"

namespace vibroimpact::python {
namespace {

// The C++ error as the Python class of the same name (vibroimpact/_errors.py), with the parts
// apart: key, why, given, file, line.
void raise_user_error(const char* class_name, const UserError& e) {
  const py::object type = py::module_::import("vibroimpact._errors").attr(class_name);
  const py::object error = type(e.what(), py::arg("key") = e.key(), py::arg("why") = e.why(),
                                py::arg("given") = e.given(), py::arg("file") = e.file(), py::arg("line") = e.line());
  PyErr_SetObject(type.ptr(), error.ptr());
}

void translate_user_errors(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const CaseFileError& e) {
    raise_user_error("CaseFileError", e);
  } catch (const InvalidOption& e) {
    raise_user_error("InvalidOption", e);
  } catch (const InputError& e) {
    raise_user_error("InputError", e);
  } catch (const InvalidCase& e) {
    raise_user_error("InvalidCase", e);
  } catch (const OutputError& e) {
    raise_user_error("OutputError", e);
  } catch (const UserError& e) {
    raise_user_error("UserError", e);
  }
}

}  // namespace

void bind_errors(py::module_&) { py::register_exception_translator(translate_user_errors); }

py::array_t<double> view_of(const std::vector<double>& values, py::handle owner) {
  return view_of(values.data(), values.size(), 0, owner);
}

py::array_t<double> view_of(const double* data, std::size_t rows, std::size_t cols, py::handle owner) {
  py::array_t<double> a = cols == 0 ? py::array_t<double>({rows}, {sizeof(double)}, data, owner)
                                    : py::array_t<double>({rows, cols}, {cols * sizeof(double), sizeof(double)}, data, owner);
  // Results are values: a view must not change the C++ result behind it.
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

py::object json_document(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

std::vector<double> finite_vector(py::handle values, const std::string& key) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
  if (!a) throw InputError(key, "must be an array of numbers");
  if (a.ndim() != 1) throw InputError(key, "must be one-dimensional, got " + std::to_string(a.ndim()) + " dimensions");
  std::vector<double> out(a.data(), a.data() + a.size());
  for (std::size_t i = 0; i < out.size(); ++i)
    if (!std::isfinite(out[i]))
      throw InputError(key, "value " + std::to_string(i) + " is not finite (" + std::to_string(out[i]) + ")");
  return out;
}

py::object take_kwarg(py::kwargs& kwargs, const char* name) {
  if (!kwargs.contains(name)) return py::none();
  py::object v = kwargs[name];
  PyDict_DelItemString(kwargs.ptr(), name);
  return v;
}

}  // namespace vibroimpact::python

PYBIND11_MODULE(_core, m) {
  namespace vp = vibroimpact::python;
  m.doc() = "The vibroimpact C++ library (import the package vibroimpact, not this module).";
  m.attr("__version__") = vibroimpact::kVersion;
  // Keyword options generated from field lists, per function (the .pyi stubs are checked against them).
  m.attr("OPTION_NAMES") = pybind11::dict();
  vp::bind_errors(m);
  vp::bind_case(m);
  vp::bind_simulation(m);
  vp::bind_orbits(m);
  vp::bind_studies(m);
  vp::bind_identification(m);
  vp::bind_design(m);
}
