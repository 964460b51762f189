// SPDX-License-Identifier: MIT
// `vibroimpact identify CASE.toml --measured DATA.csv --fit KEY[,KEY...] [-o DIR] ...`
// Parses, validates, calls identify() and write_identification_result(), prints a summary.
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "threads_flag.hpp"
#include "case_input.hpp"
#include "commands.hpp"
#include "figure_flags.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/case_keys.hpp"
#include "vibroimpact/formats/units.hpp"
#include "vibroimpact/identification/identify.hpp"
#include "vibroimpact/identification/measurement_csv.hpp"
#include "vibroimpact/output/identification_report.hpp"

namespace vibroimpact::cli {
namespace {

struct IdentifyCommandOptions {
  CaseInput input;
  std::filesystem::path measured;
  std::vector<std::string> fit;     // keys, each entry may hold several separated by ','
  std::vector<std::string> starts;  // KEY=VALUE
  std::vector<std::string> bounds;  // KEY=LOW:HIGH
  std::vector<std::string> scales;  // KEY=VALUE
  std::string window;               // T0:T1
  std::string time_column, time_unit;
  std::vector<std::string> columns;   // CH=NAME
  std::vector<std::string> units;     // CH=UNIT
  std::vector<std::string> noise;     // CH=VALUE
  std::vector<std::string> channels;  // subset to fit
  std::string velocities = "none";
  int sg_half_window = SavitzkyGolayOptions{}.half_window;
  int sg_order = SavitzkyGolayOptions{}.polynomial_order;
  int start_count = IdentificationOptions{}.starts;
  unsigned seed = IdentificationOptions{}.seed;
  double spread = IdentificationOptions{}.start_spread;
  bool starts_within_bounds = false;
  double rtol = IdentificationOptions{}.simulation_relative_tolerance;
  double step = IdentificationOptions{}.relative_step;
  bool central = false;
  std::string sampling = "dense";
  int max_iterations = IdentificationOptions{}.max_iterations;
  unsigned threads = 0;
  std::filesystem::path output_dir;
  bool quiet = false;
  FigureFlags figures;
};

/// "KEY=VALUE" -> {KEY, VALUE}; `option` names the flag in messages.
std::pair<std::string, std::string> split_assignment(const std::string& text, std::string_view option) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw InputError(fmt::format("{} '{}': expected KEY=VALUE", option, text));
  auto trim = [](std::string s) {
    while (!s.empty() && s.front() == ' ') s.erase(s.begin());
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
  };
  return {trim(text.substr(0, eq)), trim(text.substr(eq + 1))};
}

MeasuredChannel channel_from(const std::string& name, std::string_view option) {
  if (const auto ch = parse_channel_name(name)) return *ch;
  throw InputError(fmt::format("{}: unknown channel '{}' (channels: w1, w2, v1, v2, m2)", option, name));
}

double value_of(const std::string& text, const Dimension& d, std::string_view what) {
  try {
    return parse_value_as(text, d);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", what, e.what()));
  }
}

FittedParameter& parameter(std::vector<FittedParameter>& ps, const std::string& key, std::string_view option) {
  for (auto& p : ps)
    if (p.key == key) return p;
  throw InputError(fmt::format("{}: key '{}' is not in --fit", option, key));
}

/// The items of a comma-separated list, as written (untrimmed, empty items included).
std::vector<std::string> comma_separated_items(const std::string& list) {
  std::vector<std::string> items;
  std::size_t pos = 0;
  while (pos <= list.size()) {
    const auto comma = list.find(',', pos);
    items.push_back(list.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return items;
}

/// The unknowns named by --fit a,b --fit c, in order, each checked to be a key of the case.
std::vector<FittedParameter> fitted_keys(const std::vector<std::string>& fit, const Case& c) {
  std::vector<FittedParameter> parameters;
  for (const auto& entry : fit)
    for (std::string key : comma_separated_items(entry)) {
      while (!key.empty() && key.front() == ' ') key.erase(key.begin());
      while (!key.empty() && key.back() == ' ') key.pop_back();
      if (key.empty()) continue;
      case_key_dimension(c, key);  // throws InvalidCase for an unknown key, with the nearest name
      parameters.push_back(FittedParameter{key, std::nullopt});
    }
  if (parameters.empty())
    throw InputError("--fit: give at least one case key, e.g. --fit contact.alpha_10,contact.alpha_01");
  return parameters;
}

/// --bounds KEY=LOW:HIGH, either side may be empty.
void apply_bounds(const std::vector<std::string>& bounds, const Case& c, std::vector<FittedParameter>& parameters) {
  for (const auto& s : bounds) {
    const auto [key, range] = split_assignment(s, "--bounds");
    const auto colon = range.find(':');
    if (colon == std::string::npos)
      throw InputError(fmt::format("--bounds '{}': expected KEY=LOW:HIGH (either may be empty)", s));
    FittedParameter& fp = parameter(parameters, key, "--bounds");
    const Dimension d = case_key_dimension(c, key);
    const std::string low = range.substr(0, colon), high = range.substr(colon + 1);
    if (!low.empty()) fp.lower = value_of(low, d, "--bounds " + key + " (lower)");
    if (!high.empty()) fp.upper = value_of(high, d, "--bounds " + key + " (upper)");
  }
}

/// The unknowns with their --start, --scale and --bounds, values in the key's unit.
std::vector<FittedParameter> fit_parameters(const IdentifyCommandOptions& o, const Case& c) {
  std::vector<FittedParameter> parameters = fitted_keys(o.fit, c);
  for (const auto& s : o.starts) {
    const auto [key, value] = split_assignment(s, "--start");
    parameter(parameters, key, "--start").start = value_of(value, case_key_dimension(c, key), "--start " + key);
  }
  for (const auto& s : o.scales) {
    const auto [key, value] = split_assignment(s, "--scale");
    parameter(parameters, key, "--scale").scale = value_of(value, case_key_dimension(c, key), "--scale " + key);
  }
  apply_bounds(o.bounds, c, parameters);
  return parameters;
}

/// --window T0:T1 into the reader's time limits; either side may be empty.
void apply_window(const std::string& window, MeasurementCsvOptions& csv) {
  if (window.empty()) return;
  const auto colon = window.find(':');
  if (colon == std::string::npos) throw InputError(fmt::format("--window '{}': expected T0:T1, e.g. 0.5:2.5", window));
  const std::string a = window.substr(0, colon), b = window.substr(colon + 1);
  if (!a.empty()) csv.t_begin_s = value_of(a, dimensions::kTime, "--window (begin)");
  if (!b.empty()) csv.t_end_s = value_of(b, dimensions::kTime, "--window (end)");
}

/// How to read the measurement file: --time-column, --time-unit, --column, --unit, --window.
MeasurementCsvOptions measurement_csv_options(const IdentifyCommandOptions& o) {
  MeasurementCsvOptions csv;
  csv.time_column = o.time_column;
  csv.time_unit = o.time_unit;
  for (const auto& s : o.columns) {
    const auto [ch, name] = split_assignment(s, "--column");
    csv.channel_columns[channel_index(channel_from(ch, "--column"))] = name;
  }
  for (const auto& s : o.units) {
    const auto [ch, unit] = split_assignment(s, "--unit");
    csv.channel_units[channel_index(channel_from(ch, "--unit"))] = unit;
  }
  apply_window(o.window, csv);
  return csv;
}

/// --noise CH=VALUE into the per-channel noise standard deviations, SI.
void apply_noise(const std::vector<std::string>& noise, std::array<double, kMeasuredChannelCount>& noise_std) {
  for (const auto& s : noise) {
    const auto [name, value] = split_assignment(s, "--noise");
    const MeasuredChannel ch = channel_from(name, "--noise");
    noise_std[channel_index(ch)] = value_of(value, channel_dimension(ch), "--noise " + name);
  }
}

/// --channels: only the listed channels are fitted; without it, all measured ones.
void apply_channel_selection(const std::vector<std::string>& channels, IdentificationOptions& io) {
  if (channels.empty()) return;
  io.use_channel.fill(false);
  for (const auto& list : channels)
    for (const auto& name : comma_separated_items(list))
      if (!name.empty()) io.use_channel[channel_index(channel_from(name, "--channels"))] = true;
}

VelocityEstimate velocity_estimate_from(const std::string& velocities) {
  if (velocities == "none") return VelocityEstimate::None;
  if (velocities == "savitzky-golay" || velocities == "sg") return VelocityEstimate::SavitzkyGolay;
  throw InputError(fmt::format("--velocities '{}': expected none or savitzky-golay", velocities));
}

SamplingMethod sampling_method_from(const std::string& sampling) {
  if (sampling == "dense") return SamplingMethod::DenseOutput;
  if (sampling == "restart") return SamplingMethod::Restart;
  throw InputError(fmt::format("--sampling '{}': expected dense or restart", sampling));
}

/// The fit's settings from the command line, validated; the simulations use the case file's solver.
IdentificationOptions identification_options(const IdentifyCommandOptions& o, const CaseFile& file) {
  IdentificationOptions io;
  io.solver = file.solver;
  apply_channel_selection(o.channels, io);
  io.velocity_estimate = velocity_estimate_from(o.velocities);
  io.savitzky_golay = {o.sg_half_window, o.sg_order};
  io.starts = o.start_count;
  io.seed = o.seed;
  io.start_spread = o.spread;
  io.starts_within_bounds = o.starts_within_bounds;
  io.simulation_relative_tolerance = o.rtol;
  io.relative_step = o.step;
  io.finite_difference = o.central ? FiniteDifference::Central : FiniteDifference::Forward;
  io.sampling.method = sampling_method_from(o.sampling);
  io.max_iterations = o.max_iterations;
  io.threads = static_cast<int>(o.threads);
  io.validate();
  return io;
}

IdentificationProblem build_problem(const IdentifyCommandOptions& o, const CaseFile& file) {
  IdentificationProblem p;
  p.base_case = file.machine;
  // Checked in the order the user reads the command line: unknowns, measurement, fit settings.
  p.parameters = fit_parameters(o, p.base_case);
  p.measured = read_measurement_csv(o.measured, measurement_csv_options(o));
  apply_noise(o.noise, p.noise_std);
  p.options = identification_options(o, file);
  return p;
}

void print_summary(const IdentificationProblem& p, const IdentificationResult& r, const std::filesystem::path& dir) {
  std::printf("%s\n", p.base_case.name.c_str());
  std::printf("  status               %s: %s\n", to_string(r.status), r.message.c_str());
  std::printf("  measured             %s: %zu samples, %.6g to %.6g s\n", p.measured.source.c_str(), p.measured.size(),
              p.measured.t_s.front(), p.measured.t_s.back());
  for (const auto& e : r.parameters) {
    const double rel = e.standard_error / std::max(std::abs(e.value), e.scale);
    std::printf("  %-20s %.7g +- %.3g %s (%.2g %%)%s%s\n", e.key.c_str(), e.value, e.standard_error, e.unit.c_str(),
                100.0 * rel, e.at_bound ? "  [at bound]" : "", r.identifiable(e.key) ? "" : "  [not identifiable]");
  }
  for (const auto& c : r.channels)
    std::printf("  RMS residual %-7s %.4g %s (noise std %.4g%s%s)\n", std::string(channel_name(c.channel)).c_str(),
                c.rms_residual, std::string(channel_si_unit(c.channel)).c_str(), c.noise_std,
                c.noise_estimated ? ", estimated" : "", c.estimated ? "; velocity from Savitzky-Golay" : "");
  std::printf("  reduced chi-square   %.4g\n", r.residual_variance);
  std::printf("  impacts in window    %zu\n", r.impacts_in_window);
  std::printf("  simulations          %ld (%ld failed), %d iterations over %zu starts, %.3g s\n", r.simulations,
              r.failed_simulations, r.iterations, r.starts.size(), r.wall_time_s);
  std::printf("  output               %s\n", dir.string().c_str());
  for (const auto& w : r.warnings) std::printf("  warning: %s\n", w.message.c_str());
}

void run_identify(const IdentifyCommandOptions& o) {
  const CaseFile file = load_case(o.input);
  IdentificationProblem problem = build_problem(o, file);
  if (!o.quiet)
    problem.options.progress = [](const std::string& line) { std::fprintf(stderr, "identify: %s\n", line.c_str()); };
  const std::filesystem::path dir =
      o.output_dir.empty() ? default_output_dir(o.input.case_file, "identify") : o.output_dir;
  const IdentificationResult result = identify(problem);
  IdentificationOutputOptions out_options;
  out_options.plots = !o.figures.no_plots;
  out_options.plot = plot_options(o.figures);
  const WrittenOutput written = write_identification_result(dir, problem, result, file, out_options);
  for (const auto& w : written.warnings) std::fprintf(stderr, "vibroimpact: warning: %s\n", w.c_str());
  print_summary(problem, result, dir);
  if (result.status == IdentificationStatus::LackOfFit) throw CLI::RuntimeError(4);
  if (result.status != IdentificationStatus::Converged) throw CLI::RuntimeError(1);
}

}  // namespace

void add_identify_command(CLI::App& app) {
  auto o = std::make_shared<IdentifyCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "identify", "Fit case parameters (e.g. the Taylor impact-law coefficients) to measured motion");
  cmd->footer(
      "Minimises the weighted mismatch between the measured and the simulated w1, w2, v1, v2, m2\n"
      "(paper section 1.1) with Ceres (Levenberg-Marquardt, finite-difference derivatives, several\n"
      "starts). Writes identify.json, fitted_case.toml, fit.csv, figures and report.html; see\n"
      "docs/identification.md. Values take units as in the case file (a bare number is SI).\n"
      "Exit status: 0 converged; 1 not converged or failed; 2 bad input; 4 lack of fit (converged,\n"
      "but the reduced chi-square says the residuals are not noise).");
  add_case_input_options(*cmd, o->input);
  cmd->add_option("--measured", o->measured, "Measured data (CSV: a time column and any of w1, w2, v1, v2, m2)")
      ->required();
  cmd->add_option("--fit", o->fit,
                  "Case keys to fit, comma-separated or repeated, e.g. contact.alpha_10,contact.alpha_01")
      ->required()
      ->type_name("KEY[,KEY...]");
  cmd->add_option("--start", o->starts,
                  "Start value of a key (default: the case's value), e.g. contact.alpha_10=\"15 MN/m\"")
      ->type_name("KEY=VALUE");
  cmd->add_option("--bounds", o->bounds, "Bounds of a key, either side may be empty, e.g. contact.alpha_10=1e6:1e9")
      ->type_name("KEY=LOW:HIGH");
  cmd->add_option("--scale", o->scales, "Typical magnitude of a key (needed when its start is 0 and it has no bounds)")
      ->type_name("KEY=VALUE");
  cmd->add_option("--window", o->window, "Time window of the data used, e.g. 0.5:2.5 or \"500 ms:2 s\"")
      ->type_name("T0:T1");
  cmd->add_option("--time-column", o->time_column, "Name of the time column (default: t, time or t_s)");
  cmd->add_option("--time-unit", o->time_unit, "Unit of the time column when its header has none, e.g. ms");
  cmd->add_option("--column", o->columns, "Column name of a channel, e.g. w1=frame_disp")->type_name("CH=NAME");
  cmd->add_option("--unit", o->units, "Unit of a channel's column when its header has none, e.g. w1=mm")
      ->type_name("CH=UNIT");
  cmd->add_option("--noise", o->noise,
                  "Noise std of a channel = its residual weight, e.g. w1=\"10 um\" (default: estimated)")
      ->type_name("CH=VALUE");
  cmd->add_option("--channels", o->channels, "Channels to fit (default: all measured), e.g. w1,w2")
      ->type_name("CH[,CH...]");
  cmd->add_option("--velocities", o->velocities,
                  "Velocities not measured: none (fit what is measured) or savitzky-golay (derive them from w)")
      ->capture_default_str();
  cmd->add_option("--sg-half-window", o->sg_half_window, "Savitzky-Golay half window, samples")->capture_default_str();
  cmd->add_option("--sg-order", o->sg_order, "Savitzky-Golay polynomial order")->capture_default_str();
  cmd->add_option("--starts", o->start_count, "Number of starts (the first is the given start)")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the further starts")->capture_default_str();
  cmd->add_option("--spread", o->spread, "Further starts: factor up to 1+spread either side of the first")
      ->capture_default_str();
  cmd->add_flag("--starts-within-bounds", o->starts_within_bounds, "Draw further starts between the bounds instead");
  cmd->add_option("--rtol", o->rtol, "Relative tolerance of the simulations inside the fit")->capture_default_str();
  cmd->add_option("--step", o->step, "Relative finite-difference step")->capture_default_str();
  cmd->add_flag("--central", o->central, "Central instead of forward differences (twice the simulations)");
  cmd->add_option("--sampling", o->sampling, "Model at the sample times: dense (one run) or restart (exact, slower)")
      ->capture_default_str();
  cmd->add_option("--max-iterations", o->max_iterations, "Levenberg-Marquardt iterations per start")
      ->capture_default_str();
  add_threads_option(*cmd, o->threads, "Simulations at once (0: all hardware threads)");
  cmd->add_option("-o,--output", o->output_dir, "Output folder (default: out/<case file stem>/identify)");
  cmd->add_flag("-q,--quiet", o->quiet, "No progress lines on stderr");
  add_figure_flags(*cmd, o->figures, "Do not draw figures or report.html");
  cmd->callback([o] { run_identify(*o); });
}

}  // namespace vibroimpact::cli
