// SPDX-License-Identifier: MIT
// identify() with measured data as NumPy arrays (identification/identify.hpp) and the design
// check with its recommendation (design/design_check.hpp, design/design_spec.hpp). The result
// documents are the CLI's identify.json and design.json, as dicts.
#include <cmath>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "option_kwargs.hpp"
#include "python_callbacks.hpp"
#include "vibroimpact/design/design_option_fields.hpp"
#include "vibroimpact/design/design_spec.hpp"
#include "vibroimpact/formats/case_keys.hpp"
#include "vibroimpact/identification/identification_option_fields.hpp"
#include "vibroimpact/identification/identify.hpp"
#include "vibroimpact/output/design_report.hpp"
#include "vibroimpact/output/identification_report.hpp"

namespace vibroimpact::python {
namespace {

const OptionKwargs<IdentificationOptions>& identification_kwargs() {
  static const OptionKwargs<IdentificationOptions> k(identification_option_fields());
  return k;
}
const OptionKwargs<DesignCheckOptions>& design_kwargs() {
  static const OptionKwargs<DesignCheckOptions> k(design_check_option_fields());
  return k;
}

// measured: a mapping (dict, DataFrame) with the times "t_s" and any channels w1, w2, v1, v2, m2 (SI).
MeasuredData measured_data(py::handle measured) {
  MeasuredData data;
  data.source = "<arrays>";
  bool has_time = false;
  for (const auto& item : py::reinterpret_borrow<py::dict>(py::dict(measured.attr("items")()))) {
    const std::string name = item.first.cast<std::string>();
    if (name == "t_s") {
      data.t_s = finite_vector(item.second, "measured.t_s");
      has_time = true;
    } else if (const auto ch = parse_channel_name(name)) {
      data[*ch] = finite_vector(item.second, "measured." + name);
    } else {
      throw InputError("measured." + name, "unknown column (t_s and the channels w1, w2, v1, v2, m2, SI)");
    }
  }
  if (!has_time) throw InputError("measured.t_s", "missing: the sample times, s");
  validate(data);
  return data;
}

double si_value(const Case& c, const std::string& key, py::handle v, const char* what) {
  if (py::isinstance<py::str>(v)) return parse_value_as(v.cast<std::string>(), case_key_dimension(c, key));
  const double x = v.cast<double>();
  if (std::isnan(x)) throw InputError(key, std::string(what) + " is NaN");
  return x;
}

// fit: keys, or dicts {"key", "start", "lower", "upper", "scale"} (SI numbers or texts with units).
std::vector<FittedParameter> fitted_parameters(const Case& c, py::handle fit) {
  std::vector<FittedParameter> out;
  for (py::handle item : fit) {
    FittedParameter p;
    if (py::isinstance<py::str>(item)) {
      p.key = item.cast<std::string>();
    } else {
      const auto d = py::reinterpret_borrow<py::dict>(item);
      p.key = d["key"].cast<std::string>();
      if (d.contains("start")) p.start = si_value(c, p.key, d["start"], "start");
      if (d.contains("lower")) p.lower = si_value(c, p.key, d["lower"], "lower");
      if (d.contains("upper")) p.upper = si_value(c, p.key, d["upper"], "upper");
      if (d.contains("scale")) p.scale = si_value(c, p.key, d["scale"], "scale");
    }
    case_key_dimension(c, p.key);  // InvalidCase for an unknown key, with the nearest name
    out.push_back(std::move(p));
  }
  if (out.empty()) throw InputError("fit", "give at least one case key, e.g. [\"contact.alpha_10\"]");
  return out;
}

py::dict channel_arrays(const MeasuredData& d) {
  py::dict out;
  out["t_s"] = py::array(py::cast(d.t_s));
  for (MeasuredChannel ch : kMeasuredChannels)
    if (d.has(ch)) out[py::str(std::string(channel_name(ch)))] = py::array(py::cast(d[ch]));
  return out;
}

py::dict run_identify(const CaseFile& file, py::handle measured, py::handle fit, py::object noise_std,
                      py::object channels, py::object progress, py::kwargs kw) {
  IdentificationProblem problem;
  problem.base_case = file.machine;
  problem.parameters = fitted_parameters(file.machine, fit);
  problem.measured = measured_data(measured);
  if (!noise_std.is_none())
    for (const auto& [name, value] : py::reinterpret_borrow<py::dict>(noise_std)) {
      const auto ch = parse_channel_name(name.cast<std::string>());
      if (!ch) throw InputError("noise_std", "unknown channel '" + name.cast<std::string>() + "'");
      problem.noise_std[channel_index(*ch)] = value.cast<double>();
    }
  problem.options.solver = file.solver;
  if (!channels.is_none()) {
    problem.options.use_channel.fill(false);
    for (py::handle name : channels) {
      const auto ch = parse_channel_name(name.cast<std::string>());
      if (!ch) throw InputError("channels", "unknown channel '" + name.cast<std::string>() + "'");
      problem.options.use_channel[channel_index(*ch)] = true;
    }
  }
  apply_kwargs(identification_kwargs(), problem.options, kw);
  problem.options.validate();
  PythonCallbacks callbacks(std::move(progress));
  problem.options.progress = [&callbacks](const std::string& line) { callbacks.call(line); };
  IdentificationResult result;
  {
    py::gil_scoped_release release;
    result = identify(problem);
  }
  callbacks.rethrow();
  py::dict out;
  out["status"] = to_string(result.status);
  out["message"] = result.message;
  out["document"] = json_document(identification_json(problem, result));
  out["fitted_case"] = CaseFile{result.fitted_case, file.solver, file.output};
  out["measured"] = channel_arrays(result.measured);
  out["fitted"] = channel_arrays(result.fitted);
  return out;
}

DesignSpec design_spec(const CaseFile& file, const std::string& spec) {
  const bool is_text = spec.find('\n') != std::string::npos || spec.find('=') != std::string::npos;
  return is_text ? parse_design_spec_toml(spec, "<string>", file.machine) : read_design_spec(spec, file.machine);
}

py::object run_design(const CaseFile& file, const std::string& spec_text, bool recommend, unsigned threads,
                      py::kwargs kw) {
  DesignSpec spec = design_spec(file, spec_text);
  spec.check.solver = file.solver;
  spec.check.envelope_check.threads = threads;
  apply_kwargs(design_kwargs(), spec.check, kw);
  spec.check.validate(file.machine);
  std::atomic<bool> cancel{false};
  spec.check.envelope_check.search.cancel = &cancel;  // Ctrl-C: as the CLI's design
  PythonCallbacks callbacks{py::none()};
  DesignCheck check;
  std::optional<DesignRecommendation> rec;
  run_interruptible(
      [&] {
        check = check_design(file.machine, spec.check);
        if (spec.search && recommend && !cancel.load()) rec = recommend_design(file.machine, *spec.search, spec.check);
      },
      cancel, callbacks);
  py::dict out;
  out["safe"] = check.verdict.safe;
  out["summary"] = check.verdict.summary;
  out["text"] = design_text_summary(file.machine, check, rec ? &*rec : nullptr);
  out["document"] = json_document(design_json(file.machine, check, rec ? &*rec : nullptr));
  out["recommended_case"] = rec && rec->recommended_case
                                ? py::cast(CaseFile{*rec->recommended_case, file.solver, file.output})
                                : py::none();
  return result_or_rethrow(callbacks, out);
}

std::string identify_doc() {
  return R"(identify(case, measured, fit, *, noise_std=None, channels=None, progress=None, **options)

Fits case keys to measured motion (the CLI's `vibroimpact identify`, docs/identification.md):
Levenberg-Marquardt (Ceres) on the weighted mismatch, several starts, covariance and
identifiability warnings. measured: a mapping (dict or pandas DataFrame) of 1-D arrays,
"t_s" (s, strictly increasing) and any of "w1", "w2" (m), "v1", "v2" (m/s), "m2" (kg); a NaN
raises InputError naming the column. fit: case keys, or dicts {"key", "start", "lower",
"upper", "scale"} with SI numbers or texts with units. noise_std: {channel: SI value}
(default: estimated from the data). channels: the channels to fit (default all measured).
progress(line) receives progress lines. Runs without the GIL on `threads` threads. Returns a
dict: status, message, document (identify.json as a dict), fitted_case (Case), measured and
fitted (dicts of arrays at the compared times). Options:
)" + identification_kwargs().doc();
}

std::string design_doc() {
  return R"(design(case, spec, *, recommend=True, threads=0, **options)

The design check (the CLI's `vibroimpact design`, docs/design.md): the regimes over the
operating envelope, the start-up, the shake-out loads and fatigue, the verdict, and (when the
spec names design variables and recommend=True) the recommended detuned design. spec: a
design-spec file path, or its TOML text. The keyword options override the spec's fields.
Returns a dict: safe, summary, text (the CLI's printed summary), document (design.json as a
dict), recommended_case (Case or None). Ctrl-C stops the envelope check within a moment and
raises KeyboardInterrupt with the finished points' dict as .partial_result (no
recommendation). Options:
)" + design_kwargs().doc();
}

}  // namespace

void bind_identification(py::module_& m) {
  static const std::string doc = identify_doc();
  m.def("identify", &run_identify, py::arg("case"), py::arg("measured"), py::arg("fit"), py::kw_only(),
        py::arg("noise_std") = py::none(), py::arg("channels") = py::none(), py::arg("progress") = py::none(),
        doc.c_str());
  py::dict names = m.attr("OPTION_NAMES");
  names["identify"] = identification_kwargs().names();
}

void bind_design(py::module_& m) {
  static const std::string doc = design_doc();
  m.def("design", &run_design, py::arg("case"), py::arg("spec"), py::kw_only(), py::arg("recommend") = true,
        py::arg("threads") = 0u, doc.c_str());
  py::dict names = m.attr("OPTION_NAMES");
  names["design"] = design_kwargs().names();
}

}  // namespace vibroimpact::python
