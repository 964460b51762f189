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
#include "progress_line.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/output/html_report.hpp"
#include "vibroimpact/output/result_writers.hpp"
#include "vibroimpact/output/run_folder.hpp"
#include "vibroimpact/output/timeseries_csv_writer.hpp"
#include "vibroimpact/plot/simulation_figures.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact::cli {
namespace {

struct SimulateCommandOptions {
  CaseInput input;
  std::filesystem::path output_dir;  // empty: out/<case stem>
  bool quiet = false;
  bool no_plots = false;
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
  if (!std::isfinite(v)) return fmt::format("{} {}", v, unit);
  const double a = std::abs(v);
  if (a >= 1e9) return fmt::format("{:.4g} G{}", v / 1e9, unit);
  if (a >= 1e6) return fmt::format("{:.4g} M{}", v / 1e6, unit);
  if (a >= 1e3) return fmt::format("{:.4g} k{}", v / 1e3, unit);
  if (a >= 1 || a == 0) return fmt::format("{:.4g} {}", v, unit);
  if (a >= 1e-3) return fmt::format("{:.4g} m{}", v * 1e3, unit);
  return fmt::format("{:.4g} u{}", v * 1e6, unit);
}

void print_summary(const Case& c, const SimulationResult& r, const std::filesystem::path& dir) {
  std::printf("%s\n", c.name.c_str());
  std::printf("  status               %s%s%s\n", to_string(r.status), r.status_message.empty() ? "" : ": ",
              r.status_message.c_str());
  std::printf("  machine time         %.6g s of %.6g s\n", r.final_state.t_s, c.duration_s);
  std::printf("  impacts              %zu\n", r.impacts.size());
  std::printf("  max contact force    %s\n", engineering(r.max_contact_force_n, "N").c_str());
  std::printf("  max support force    %s\n", engineering(r.max_support_force_n, "N").c_str());
  std::printf("  frame amplitude      %.4g mm\n", r.frame_amplitude_m * 1e3);
  std::printf("  final load mass      %.6g kg\n", r.final_mass_kg);
  std::printf("  dissipated energy    %s\n", engineering(r.dissipated_energy_j, "J").c_str());
  std::printf("  steps                %ld (%ld rejected, %ld events)\n", r.stats.steps, r.stats.rejected_steps,
              r.stats.events);
  std::printf("  wall time            %s\n", format_duration(r.wall_time_s).c_str());
  std::printf("  output               %s\n", dir.string().c_str());
}

void run_simulate(const SimulateCommandOptions& o) {
  const CaseFile file = load_case(o.input);
  const Case& c = file.machine;
  const std::filesystem::path dir = o.output_dir.empty() ? default_output_dir(o.input.case_file) : o.output_dir;

  SimulateOptions options;
  options.solver = file.solver;
  options.output = file.output;
  options.output.timeseries = file.output.timeseries || !o.no_plots;  // the figures need it
  ProgressLine progress("simulate", ProgressLine::Options{.enabled = !o.quiet});
  options.progress = [&progress, &c](double fraction) {
    progress.update(fraction, fmt::format("t = {:.4g} s", fraction * c.duration_s));
    return !g_interrupted.load();
  };
  // The time series goes to timeseries.csv and to the figures' decimation as it is produced:
  // memory does not grow with the run's length.
  // One run per folder: the previous run's files go before this run's are written (and
  // before the time series starts streaming into the folder).
  const RunFolder folder = RunFolder::begin(dir);
  std::optional<TimeSeriesCsvWriter> csv;
  if (file.output.timeseries) csv.emplace(dir / "timeseries.csv");
  std::optional<plot::FigureSeriesCollector> figure_rows;
  if (!o.no_plots) figure_rows.emplace(c, 0.0, c.duration_s, options.output.sample_rate_hz);
  options.on_timeseries_row = [&csv, &figure_rows](const TimeSeriesRow& row) {
    if (csv) csv->add(row);
    if (figure_rows) figure_rows->add(row);
  };
  SimulationResult result;
  {
    InterruptScope interrupt;
    result = simulate(c, options);
  }
  progress.finish();

  if (csv) csv->commit();
  write_simulation_result(dir, file, result);

  // Figures (write_simulation_figures, include/vibroimpact/plot/). A missing gnuplot is a
  // warning, never a failure: the data files are already written.
  if (!o.no_plots) {
    try {
      const plot::PlotResult plots = plot::write_simulation_figures(c, result, figure_rows->finish(), dir);
      for (const std::string& warning : plots.warnings)
        std::fprintf(stderr, "vibroimpact: warning: %s\n", warning.c_str());
      // One self-contained page with the case, the key numbers, the figures and the warnings.
      ReportContent report;
      report.title = c.name;
      report.case_toml_text = case_to_toml(file);
      report.summary = {
          {"status", std::string(to_string(result.status)) + ": " + result.status_message},
          {"machine time", fmt::format("{:.6g} s of {:.6g} s", result.final_state.t_s, c.duration_s)},
          {"impacts", std::to_string(result.impacts.size())},
          {"max contact force", engineering(result.max_contact_force_n, "N")},
          {"max support force", engineering(result.max_support_force_n, "N")},
          {"frame amplitude (last 20 % of the run)", fmt::format("{:.4g} mm", result.frame_amplitude_m * 1e3)},
          {"final load mass", fmt::format("{:.6g} kg", result.final_mass_kg)},
          {"dissipated energy", engineering(result.dissipated_energy_j, "J")},
          {"solver", fmt::format("{} steps, {} rejected, {} events, {} right-hand sides", result.stats.steps,
                                 result.stats.rejected_steps, result.stats.events, result.stats.rhs_evaluations)},
          {"wall time", format_duration(result.wall_time_s)}};
      report.figures = report_figures(plots);
      report.warnings = plots.warnings;
      if (result.status != RunStatus::Finished) report.warnings.push_back("run ended early: " + result.status_message);
      const WrittenReport written = write_html_report(dir, report);
      for (const std::string& warning : written.warnings)
        std::fprintf(stderr, "vibroimpact: warning: %s\n", warning.c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "vibroimpact: warning: figures not drawn: %s\n", e.what());
    }
  }

  folder.commit();
  print_summary(c, result, dir);
  if (g_interrupted.load())
    std::fprintf(stderr, "vibroimpact: interrupted; partial results written to %s\n", dir.string().c_str());
  if (result.status != RunStatus::Finished) throw CLI::RuntimeError(1);
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto options = std::make_shared<SimulateCommandOptions>();
  CLI::App* command = app.add_subcommand("simulate", "Simulate one case: time series, impacts, summary, figures");
  command->footer(
      "Writes timeseries.csv, impacts.csv, summary.json, case.toml and figures (PNG, SVG) to the\n"
      "output folder, and prints a summary. Ctrl-C stops the run and writes what was computed.\n"
      "Exit status: 0 finished; 1 the run ended early (diverged, step-size underflow, step budget,\n"
      "interrupted); 2 bad input or unwritable output.");
  add_case_input_options(*command, options->input);
  command->add_option("-o,--output", options->output_dir, "Output folder (default: out/<case file stem>)");
  command->add_flag("-q,--quiet", options->quiet, "No progress line on stderr");
  command->add_flag("--no-plots", options->no_plots, "Do not draw figures");
  command->callback([options] { run_simulate(*options); });
}

}  // namespace vibroimpact::cli
