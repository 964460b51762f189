// SPDX-License-Identifier: MIT
#pragma once
// Keyword arguments from a field list (formats/option_fields.hpp): one kwarg per field, named
// by the field's last part ("regime.max_multiplicity" -> max_multiplicity), or by the whole
// name with '_' for '.' where the last part is not unique in the list. Values are Python
// numbers in SI, booleans, None (an unset optional), or text parsed as the CLI parses its
// flags ("3 t", "5 mm", "frozen"). The same list gives the docstring lines, with defaults,
// units and bounds, so that help() and the CLI's --help and docs say the same.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/pybind11.h>

#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/key_suggestion.hpp"
#include "vibroimpact/formats/option_fields.hpp"

namespace vibroimpact::python {

namespace py = pybind11;

template <class S>
class OptionKwargs {
 public:
  /// `excluded`: field names a binding sets otherwise (e.g. search.threads of a sweep).
  explicit OptionKwargs(const OptionFieldList<S>& list, std::vector<std::string> excluded = {}) {
    std::map<std::string, int> uses;
    for (const auto& f : list) uses[last_part(f.name)]++;
    for (const auto& f : list) {
      if (std::find(excluded.begin(), excluded.end(), f.name) != excluded.end()) continue;
      std::string kwarg = uses[last_part(f.name)] == 1 ? last_part(f.name) : f.name;
      std::replace(kwarg.begin(), kwarg.end(), '.', '_');
      entries_.emplace_back(std::move(kwarg), &f);
    }
  }

  /// Sets the field of this kwarg from `value`; false when no field has this name.
  bool apply(S& s, const std::string& kwarg, py::handle value) const {
    for (const auto& [name, f] : entries_)
      if (name == kwarg || f->name == kwarg) {
        set_from_python(*f, s, value);
        return true;
      }
    return false;
  }

  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : entries_) out.push_back(e.first);
    return out;
  }

  /// One line per kwarg: "    name: type = default unit  -- doc [bounds] (field NAME)".
  std::string doc() const {
    const S defaults{};
    std::string out;
    for (const auto& [name, f] : entries_) {
      // Python spellings of the default: True / False, None for an unset optional.
      std::string value = field_text(*f, defaults);
      if (f->kind == FieldKind::Boolean) value = value == "true" ? "True" : "False";
      if (f->kind == FieldKind::Choice) value = "'" + value + "'";
      const bool unset = value == "unset";
      if (unset) value = "None";
      std::string line = "    " + name + ": " + type_name(*f) + " = " + value;
      const bool has_unit = f->kind == FieldKind::Real || f->kind == FieldKind::OptionalReal;
      const std::string unit = has_unit ? si_unit(f->dimension) : "";
      if (!unit.empty() && unit != "1") line += unset ? " (" + unit + ")" : " " + unit;
      line += "\n        " + f->doc;
      const std::string bounds = f->kind == FieldKind::Choice ? "" : field_bounds_text(f->bounds);
      if (!bounds.empty()) line += " [" + bounds + "]";
      line += " (" + f->name + ")\n";
      out += line;
    }
    return out;
  }

 private:
  static std::string last_part(const std::string& name) { return name.substr(name.rfind('.') + 1); }

  static std::string type_name(const OptionField<S>& f) {
    switch (f.kind) {
      case FieldKind::Integer: return "int";
      case FieldKind::Real: return "float | str";
      case FieldKind::Boolean: return "bool";
      case FieldKind::OptionalReal: return "float | str | None";
      case FieldKind::Choice: {
        std::string c;
        for (const auto& name : f.choices) c += (c.empty() ? "" : " | ") + ("'" + name + "'");
        return c;
      }
    }
    return "";
  }

  static void set_from_python(const OptionField<S>& f, S& s, py::handle v) {
    if (py::isinstance<py::str>(v)) return set_field_text(f, s, v.cast<std::string>());
    const bool is_bool = PyBool_Check(v.ptr());
    switch (f.kind) {
      case FieldKind::Boolean:
        if (!is_bool) throw InvalidOption(f.name, "must be True or False");
        return f.set(s, v.cast<bool>());
      case FieldKind::Integer:
        if (is_bool || !PyIndex_Check(v.ptr())) throw InvalidOption(f.name, "must be a whole number");
        return f.set(s, v.cast<long long>());
      case FieldKind::OptionalReal:
        if (v.is_none()) return f.set(s, FieldValue{});
        [[fallthrough]];
      case FieldKind::Real: {
        if (is_bool || !(PyFloat_Check(v.ptr()) || PyIndex_Check(v.ptr())))
          throw InvalidOption(f.name, "must be a number (SI) or a quantity text such as \"5 mm\"");
        const double x = v.cast<double>();
        if (!std::isfinite(x)) throw InvalidOption(f.name, "must be a finite number, got " + py::repr(v).cast<std::string>());
        return f.set(s, x);
      }
      case FieldKind::Choice: throw InvalidOption(f.name, "must be the name of a choice: " + type_name(f));
    }
  }

  std::vector<std::pair<std::string, const OptionField<S>*>> entries_;
};

/// Applies every kwarg to the struct of the first list that has it; a kwarg none has is a
/// TypeError with the nearest name.
template <class S>
void apply_kwargs(const OptionKwargs<S>& options, S& s, const py::kwargs& kwargs) {
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::cast<std::string>(key);
    if (!options.apply(s, name, value)) {
      const std::vector<std::string> names = options.names();
      throw py::type_error("unexpected keyword argument '" + name + "'" + did_you_mean(name, names));
    }
  }
}

}  // namespace vibroimpact::python
