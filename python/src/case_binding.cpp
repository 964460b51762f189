// SPDX-License-Identifier: MIT
// vibroimpact.Case: a case file (formats/case_file.hpp: the machine and its [solver] and
// [output] settings). Read from a file or TOML text, changed key by key through the key
// registry (formats/case_keys.hpp), written back as TOML. The dict constructor and the
// setting of non-numeric keys (a law's name) are Python (vibroimpact/_case.py): they go
// through the TOML text.
#include <cmath>

#include "bindings.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/formats/case_keys.hpp"
#include "vibroimpact/formats/units.hpp"

namespace vibroimpact::python {
namespace {

// The text of a value for apply_override: a quantity text as it is, a number in shortest
// round-trip form (Python's repr), so that the SI value arrives bit for bit.
std::string value_text(const std::string& key, py::handle value) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (PyBool_Check(value.ptr()) || !(PyFloat_Check(value.ptr()) || PyIndex_Check(value.ptr())))
    throw InputError(key, "must be a number (SI) or a quantity text such as \"33 mm\", got " +
                              py::repr(value).cast<std::string>());
  const double x = value.cast<double>();
  if (!std::isfinite(x)) throw InputError(key, "must be finite, got " + py::repr(value).cast<std::string>());
  return py::repr(value).cast<std::string>();
}

// Sets a numeric key and validates the case; on any error the case is left as it was and
// the error names `key` (not the CLI's "case.overrides").
void set_numeric(CaseFile& file, const std::string& key, py::handle value) {
  const std::string text = value_text(key, value);
  CaseFile changed = file;
  try {
    apply_override(changed, key + "=" + text);
  } catch (const InputError& e) {
    // why() is "key 'KEY': why" for the assignment; say it about the key and the text.
    std::string why = e.why();
    const std::string prefix = "key '" + key + "': ";
    if (why.rfind(prefix, 0) == 0) why = why.substr(prefix.size());
    throw InputError::about_text(key, text, why);
  }
  validate(changed);
  file = std::move(changed);
}

std::vector<std::string> applicable_keys(const CaseFile& file) {
  std::vector<std::string> keys;
  for (const KeyInfo& k : numeric_case_keys())
    if (k.key.find(".stage.") == std::string::npos && case_key_applies(file, k.key)) keys.push_back(k.key);
  return keys;
}

}  // namespace

void bind_case(py::module_& m) {
  py::class_<CaseFile>(m, "Case", R"(A machine and the settings to run it with: one case file (docs/case-file-schema.md).

Build it with Case.from_file(path), Case.from_toml(text) or Case.from_dict(dict); Case() is
the default case (the paper's machine, constant mass). Values are SI numbers or quantity
texts with units ("5280 kN/m"). Bad input raises vibroimpact.InputError with .key, .file and
.line. A Case is a value: copy() it, set() keys, simulate again.)")
      .def(py::init<>())
      .def_static("from_file", [](const std::string& path) { return read_case_file(path); }, py::arg("path"),
                  "Reads and validates a TOML case file. Raises InputError (key, file, line).")
      .def_static(
          "from_toml", [](const std::string& text, const std::string& source) { return parse_case_toml(text, source); },
          py::arg("text"), py::arg("source") = "<string>",
          "Parses and validates TOML text; `source` names it in messages (its folder is the base of a relative "
          "load.table CSV path).")
      .def("to_toml", [](const CaseFile& f) { return case_to_toml(f); },
           "The complete case file as TOML (every value, SI, a unit comment per line); from_toml reads it back "
           "bit for bit.")
      .def(
          "get", [](const CaseFile& f, const std::string& key) { return get_case_value(f, key); }, py::arg("key"),
          "The SI value of a numeric key, e.g. case.get(\"support.stiffness\") -> 5280000.0 (N/m).")
      .def("_set_numeric", &set_numeric, py::arg("key"), py::arg("value"))
      .def("_assign", [](CaseFile& a, const CaseFile& b) { a = b; })
      .def("numeric_keys", &applicable_keys, "The numeric keys that apply to this case (stage keys excepted).")
      .def_property_readonly("name", [](const CaseFile& f) { return f.machine.name; })
      .def_property_readonly("duration_s", [](const CaseFile& f) { return f.machine.duration_s; },
                             "Machine time simulated, s.")
      .def_property_readonly("excitation_frequency_hz",
                             [](const CaseFile& f) { return f.machine.excitation.frequency_hz; }, "nu, Hz.")
      .def("copy", [](const CaseFile& f) { return f; })
      .def("__copy__", [](const CaseFile& f) { return f; })
      .def("__deepcopy__", [](const CaseFile& f, py::dict) { return f; }, py::arg("memo"))
      .def("__eq__", [](const CaseFile& a, const CaseFile& b) { return case_to_toml(a) == case_to_toml(b); })
      .def("__repr__", [](const CaseFile& f) { return "<vibroimpact.Case '" + f.machine.name + "'>"; })
      .def(py::pickle([](const CaseFile& f) { return case_to_toml(f); },
                      [](const std::string& text) { return parse_case_toml(text, "<pickle>"); }));
  m.def("is_numeric_case_key", [](const std::string& key) { return find_case_key(key) != nullptr; }, py::arg("key"));
  m.def(
      "quantity", [](const std::string& text, const std::string& key) {
        const KeyInfo* k = find_case_key(key);
        if (!k) throw InputError(key, "not a numeric case key");
        return parse_value_as(text, k->dimension);
      },
      py::arg("text"), py::arg("key"), "The SI value of a quantity text for a case key's dimension: quantity(\"33 mm\", \"support.offset\") -> 0.033.");
}

}  // namespace vibroimpact::python
