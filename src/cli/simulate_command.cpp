// SPDX-License-Identifier: MIT
// `vibroimpact simulate CASE.toml [-o DIR] [--set key=value ...] [--quiet] [--no-plots]`
#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>
#include <optional>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "case_input.hpp"
#include "commands.hpp"
#include "figure_flags.hpp"
#include "progress_line.hpp"
#include "vibroimpact/analysis/plausibility.hpp"
#include "vibroimpact/analysis/run_measures.hpp"
#include "vibroimpact/analysis/steady_window_collector.hpp"
#include "vibroimpact/formats/case_enum_names.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/output/html_report.hpp"
#include "vibroimpact/output/result_writers.hpp"
#include "vibroimpact/output/run_folder.hpp"
#include "vibroimpact/output/timeseries_csv_writer.hpp"
#include "vibroimpact/plot/run_measure_figures.hpp"
#include "vibroimpact/plot/simulation_figures.hpp"
#include "vibroimpact/simulation/run_cost.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact::cli {
namespace {

struct SimulateCommandOptions {
  CaseInput input;
  std::filesystem::path output_dir;  // empty: out/<case stem>/simulate
  bool quiet = false;
  FigureFlags figures;
  bool strict = false;  // a plausibility warning makes the exit status 1
};

// Ctrl-C asks the running simulation to stop; it then ends as Cancelled and its partial
// results are written as usual. A signal handler can only reach a flag like this one.
std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) { g_interrupted.store(true); }

class InterruptScope {
 public:
  InterruptScope() : previous_(std::signal(SIGINT, on_interrupt)) { g_interrupted.store(false); }
  ~InterruptScope() { std::signal(SIGINT, previous_ == SIG_ERR ? SIG_DFL : previous_); }
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;

 private:
  void (*previous_)(int);
};

// 1234567 N -> "1.235 MN"
std::string engineering(double v, const char* unit) {
  if (std::isnan(v)) return "unknown";
  if (!std::isfinite(v)) return fmt::format("{} {}", v, unit);
  const double a = std::abs(v);
  if (a >= 1e9) return fmt::format("{:.4g} G{}", v / 1e9, unit);
  if (a >= 1e6) return fmt::format("{:.4g} M{}", v / 1e6, unit);
  if (a >= 1e3) return fmt::format("{:.4g} k{}", v / 1e3, unit);
  if (a >= 1 || a == 0) return fmt::format("{:.4g} {}", v, unit);
  if (a >= 1e-3) return fmt::format("{:.4g} m{}", v * 1e3, unit);
  return fmt::format("{:.4g} u{}", v * 1e6, unit);
}

std::string millimetres(double v) { return std::isnan(v) ? "unknown" : fmt::format("{:.4g} mm", v * 1e3); }

// "21.33 m/s^2 = 2.18 g (amplitude; peak 2.22 g)"; "unknown" when the window had no samples.
std::string accelerations(double value_mps2, const char* what, double peak_mps2) {
  if (std::isnan(value_mps2)) return "unknown";
  const double g = kStandardGravity_mps2;
  std::string text = fmt::format("{:.4g} m/s^2 = {:.3g} g", value_mps2, value_mps2 / g);
  if (*what) text += fmt::format(" ({}; peak {:.3g} g)", what, peak_mps2 / g);
  return text;
}

// The report's and the terminal's rows: whole-run maxima, then the steady state at the end.
std::vector<std::pair<std::string, std::string>> summary_rows(const Case& c, const SimulationResult& r,
                                                              const SteadyStateMeasures& m) {
  std::vector<std::pair<std::string, std::string>> rows = {
      {"status", std::string(to_string(r.status)) + (r.status_message.empty() ? "" : ": " + r.status_message)},
      {"machine time", fmt::format("{:.6g} s of {:.6g} s", r.final_state.t_s, c.duration_s)},
      {"impacts", std::to_string(r.impacts.size())},
      {"max contact force, whole run", engineering(r.max_contact_force_n, "N")},
      {"max support force, whole run", engineering(r.max_support_force_n, "N")}};
  if (m.available) {
    rows.insert(rows.end(),
                {{"steady window", m.note},
                 {"regime at the end", m.regime},
                 {"impacts per period", fmt::format("{:.4g}", m.impacts_per_period)},
                 {"steady max contact force", engineering(m.max_contact_force_n, "N")},
                 {"steady max support force", engineering(m.max_support_force_n, "N")},
                 {"steady frame amplitude", millimetres(m.frame_amplitude_m)},
                 {"steady load amplitude", millimetres(m.load_amplitude_m)},
                 {"grid acceleration", accelerations(m.frame_acceleration_amplitude_mps2, "amplitude",
                                                     m.frame_acceleration_peak_mps2)},
                 {"load acceleration peak", accelerations(m.load_acceleration_peak_mps2, "", std::nan(""))},
                 {"foundation force amplitude", engineering(m.foundation_force_amplitude_n, "N")},
                 {"impact energy per period", engineering(m.impact_energy_per_period_j, "J")}});
    if (m.transmissibility)
      rows.emplace_back("transmissibility at the drive frequency", fmt::format("{:.3g}", *m.transmissibility));
  } else {
    rows.emplace_back("steady state", "not available: " + m.note);
  }
  rows.insert(rows.end(), {{"final load mass", fmt::format("{:.6g} kg", r.final_mass_kg)},
                           {"dissipated energy", engineering(r.dissipated_energy_j, "J")}});
  return rows;
}

// The report's row of the method the run used: solver.method, or what auto chose and why.
std::string solver_method_text(const CaseFile& file) {
  const RunCostEstimate cost = estimate_run_cost(file.machine, file.solver, file.machine.duration_s);
  if (file.solver.method != IntegrationMethod::Auto)
    return fmt::format("{} (solver.method)", integration_method_name(cost.method));
  return "solver.method = auto chose " + auto_method_reason(cost, file.machine.duration_s);
}

void print_summary(const Case& c, const std::vector<std::pair<std::string, std::string>>& rows,
                   const SimulationResult& r, const std::filesystem::path& dir) {
  std::printf("%s\n", c.name.c_str());
  for (const auto& [name, value] : rows) std::printf("  %-40s %s\n", name.c_str(), value.c_str());
  std::printf("  %-40s %ld (%ld rejected, %ld events)\n", "steps", r.stats.steps, r.stats.rejected_steps,
              r.stats.events);
  std::printf("  %-40s %s\n", "wall time", format_duration(r.wall_time_s).c_str());
  std::printf("  %-40s %s\n", "output", dir.string().c_str());
}

std::vector<std::string> warning_texts(const std::vector<PlausibilityWarning>& warnings) {
  std::vector<std::string> out;
  for (const PlausibilityWarning& w : warnings) out.push_back(to_string(w));
  return out;
}

void run_simulate(const SimulateCommandOptions& o) {
  const CaseFile file = load_case(o.input);
  const Case& c = file.machine;
  const std::filesystem::path dir = o.output_dir.empty() ? default_output_dir(o.input.case_file, "simulate") : o.output_dir;

  SimulateOptions options;
  options.solver = file.solver;
  options.output = file.output;
  options.output.timeseries = file.output.timeseries || !o.figures.no_plots;  // the figures need it
  // Once per period after any ramp: the samples the steady state's multiplicity is read from.
  if (c.excitation.frequency_hz > 0.0) {
    options.stroboscope_period_s = c.excitation.period_s();
    options.stroboscope_offset_s = c.excitation.ramp_end_s();
  }
  std::vector<std::string> warnings = warning_texts(machine_plausibility(c));
  for (const std::string& w : warnings) std::fprintf(stderr, "vibroimpact: warning: %s\n", w.c_str());
  ProgressLine progress("simulate", ProgressLine::Options{.enabled = !o.quiet});
  options.progress = [&progress, &c](double fraction) {
    progress.update(fraction, fmt::format("t = {:.4g} s", fraction * c.duration_s));
    return !g_interrupted.load();
  };
  // One run per folder: the previous run's files go before this run's are written (and
  // before the time series starts streaming into the folder).
  const RunFolder folder = RunFolder::begin(dir);
  // The time series goes to timeseries.csv, to the figures' decimation and to the steady
  // window's rows as it is produced: memory does not grow with the run's length.
  std::optional<TimeSeriesCsvWriter> csv;
  if (file.output.timeseries) csv.emplace(dir / "timeseries.csv");
  std::optional<plot::FigureSeriesCollector> figure_rows;
  if (!o.figures.no_plots) {
    plot::PlotOptions collect;  // raw zoom rows for the largest zoom any detected k needs
    collect.zoom_periods = plot::zoom_periods_for(RunMeasureOptions{}.max_multiplicity);
    figure_rows.emplace(c, 0.0, c.duration_s, options.output.sample_rate_hz, collect);
  }
  std::optional<SteadyWindowCollector> steady_rows;
  if (options.output.timeseries) steady_rows.emplace(c, c.duration_s, options.output.sample_rate_hz);
  options.on_timeseries_row = [&csv, &figure_rows, &steady_rows](const TimeSeriesRow& row) {
    if (csv) csv->add(row);
    if (figure_rows) figure_rows->add(row);
    if (steady_rows) steady_rows->add(row);
  };
  SimulationResult result;
  {
    InterruptScope interrupt;
    result = simulate(c, options);
  }
  progress.finish();

  if (csv) csv->commit();
  csv.reset();
  RunExtras extras;
  const RunExtremes extremes = steady_rows ? steady_rows->extremes() : RunExtremes{};
  extras.steady = steady_state_measures(c, result, steady_rows ? steady_rows->finish() : TimeSeries{});
  if (steady_rows && steady_rows->stride() > 1)
    extras.steady->note += fmt::format("; every {}th sample of the window kept (spectra up to {:.4g} Hz)",
                                       steady_rows->stride(),
                                       0.5 * options.output.sample_rate_hz / static_cast<double>(steady_rows->stride()));
  for (const std::string& w : warning_texts(run_plausibility(c, extremes))) {
    std::fprintf(stderr, "vibroimpact: warning: %s\n", w.c_str());
    warnings.push_back(w);
  }
  extras.warnings = warnings;
  const auto rows = summary_rows(c, result, *extras.steady);
  write_simulation_result(dir, file, result, extras);

  // Figures (write_simulation_figures, include/vibroimpact/plot/). A missing gnuplot is a
  // warning, never a failure: the data files are already written.
  if (!o.figures.no_plots) {
    try {
      plot::PlotOptions plot_options = cli::plot_options(o.figures);
      plot_options.zoom_periods = plot::zoom_periods_for(extras.steady->multiplicity);  // whole cycles of the detected k
      const plot::FigureSeries figure_series = figure_rows->finish();
      figure_rows.reset();  // its buckets and ring are in figure_series now: memory for the drawing
      // The measure figures drawn by the same gnuplot process as the others.
      const plot::PlotResult plots = plot::write_simulation_figures(
          c, result, figure_series, dir, plot_options, plot::run_measure_figures(c, figure_series.series, *extras.steady));
      for (const std::string& warning : plots.warnings)
        std::fprintf(stderr, "vibroimpact: warning: %s\n", warning.c_str());
      // One self-contained page with the case, the key numbers, the figures and the warnings.
      ReportContent report;
      report.title = c.name;
      report.case_toml_text = case_to_toml(file);
      report.summary = rows;
      report.summary.emplace_back(
          "solver", fmt::format("{} steps, {} rejected, {} events, {} right-hand sides", result.stats.steps,
                                result.stats.rejected_steps, result.stats.events, result.stats.rhs_evaluations));
      report.summary.emplace_back("solver method", solver_method_text(file));
      report.summary.emplace_back("wall time", format_duration(result.wall_time_s));
      report.figures = report_figures(plots);
      report.warnings = warnings;
      report.warnings.insert(report.warnings.end(), plots.warnings.begin(), plots.warnings.end());
      if (result.status != RunStatus::Finished) report.warnings.push_back("run ended early: " + result.status_message);
      const WrittenReport written = write_html_report(dir, report);
      for (const std::string& warning : written.warnings)
        std::fprintf(stderr, "vibroimpact: warning: %s\n", warning.c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "vibroimpact: warning: figures not drawn: %s\n", e.what());
    }
  }

  folder.commit();
  print_summary(c, rows, result, dir);
  if (g_interrupted.load())
    std::fprintf(stderr, "vibroimpact: interrupted; partial results written to %s\n", dir.string().c_str());
  if (result.status != RunStatus::Finished) throw CLI::RuntimeError(1);
  if (o.strict && !warnings.empty()) {
    std::fprintf(stderr, "vibroimpact: %zu plausibility warning(s) and --strict: exit status 1\n", warnings.size());
    throw CLI::RuntimeError(1);
  }
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto options = std::make_shared<SimulateCommandOptions>();
  CLI::App* command = app.add_subcommand("simulate", "Simulate one case: time series, impacts, summary, figures");
  command->footer(
      "Writes timeseries.csv, impacts.csv, summary.json, case.toml and figures (PNG, SVG) to the\n"
      "output folder, and prints a summary. Ctrl-C stops the run and writes what was computed.\n"
      "Exit status: 0 finished; 1 the run ended early (diverged, step-size underflow, step budget,\n"
      "interrupted), or a plausibility warning with --strict; 2 bad input or unwritable output.");
  add_case_input_options(*command, options->input);
  command->add_option("-o,--output", options->output_dir, "Output folder (default: out/<case file stem>/simulate)");
  command->add_flag("-q,--quiet", options->quiet, "No progress line on stderr");
  add_figure_flags(*command, options->figures, "Do not draw figures or report.html");
  command->add_flag("--strict", options->strict, "Exit with status 1 when a plausibility warning was given");
  command->callback([options] { run_simulate(*options); });
}

}  // namespace vibroimpact::cli
