// SPDX-License-Identifier: MIT
// `vibroimpact regime CASE.toml [-o DIR] [--set k=v] [--starts N] [--seed S] [--max-k K]
//  [--threads T] ...`: every steady regime the machine reaches from a set of initial
// conditions, with its basin share, loads and sigma.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "case_input.hpp"
#include "commands.hpp"
#include "study_interrupt.hpp"
#include "study_options.hpp"
#include "study_warnings.hpp"
#include "vibroimpact/analysis/regime.hpp"
#include "vibroimpact/output/run_folder.hpp"
#include "vibroimpact/output/study_output.hpp"

namespace vibroimpact::cli {
namespace {

struct RegimeCommandOptions {
  CaseInput input;
  std::filesystem::path output_dir;  // empty: out/<case stem>_regime
  StudyCommandOptions study;
  bool strict = false;  // a plausibility warning makes the exit status 1
};

std::string cell(double v, const char* spec) { return std::isfinite(v) ? fmt::format(fmt::runtime(spec), v) : "n/a"; }

void print_table(const Case& c, const AttractorSearch& s, const std::filesystem::path& dir) {
  std::printf("%s: %d starts, %zu attractor%s\n", c.name.c_str(), s.starts, s.attractors.size(),
              s.attractors.size() == 1 ? "" : "s");
  std::printf("  #  regime           k  basin  impacts/cycle  Fmax kN  support kN  w1 amp mm  w2 amp mm  sigma\n");
  for (std::size_t i = 0; i < s.attractors.size(); ++i) {
    const Attractor& a = s.attractors[i];
    const RegimeReport& r = a.report;
    std::printf("%3zu  %-15s %2d  %4.0f %%  %13s  %7s  %10s  %9s  %9s  %5s\n", i + 1, to_string(r.regime),
                r.multiplicity, 100.0 * a.basin_share, cell(r.impacts_per_cycle, "{:.3g}").c_str(),
                cell(r.max_impact_force_n / 1e3, "{:.1f}").c_str(), cell(r.max_support_force_n / 1e3, "{:.1f}").c_str(),
                cell(r.frame_amplitude_m * 1e3, "{:.3f}").c_str(), cell(r.load_amplitude_m * 1e3, "{:.3f}").c_str(),
                cell(a.sigma, "{:.3f}").c_str());
  }
  for (std::size_t i = 0; i < s.attractors.size(); ++i) {
    const Attractor& a = s.attractors[i];
    std::printf("  %zu: decided by %s; sigma reference: %s\n", i + 1, a.report.method.c_str(),
                a.sigma_reference.c_str());
    if (!a.report.detail.empty()) std::printf("     %s\n", a.report.detail.c_str());
  }
  if (!s.note.empty()) std::printf("  note: %s\n", s.note.c_str());
  std::printf("  coverage: %s\n", coverage_text(s.coverage).c_str());
  std::printf("  output: %s\n", dir.string().c_str());
}

// Starts whose runs ended before a regime was found (a solver bound: the step budget, the
// smallest step, the memory budget) are named on stderr with the bound; when no start found a
// regime, the command has no answer: exit status 1.
void report_failed_starts(const AttractorSearch& search, const std::filesystem::path& dir) {
  int failed = 0;
  std::string first_detail;
  for (const Attractor& a : search.attractors) {
    if (a.report.regime != RegimeClass::Failed) continue;
    failed += a.starts_reached;
    if (first_detail.empty()) first_detail = a.report.detail;
  }
  if (failed == 0) return;
  std::fprintf(stderr, "vibroimpact: warning: %d of %d starts ended before their regime was found (%s)\n", failed,
               search.starts, first_detail.c_str());
  if (failed < search.starts) return;
  std::fprintf(stderr, "vibroimpact: no start found a regime: raise the bound named above; results written to %s\n",
               dir.string().c_str());
  throw CLI::RuntimeError(1);
}

void run_regime(const RegimeCommandOptions& o) {
  const CaseFile file = load_case(o.input);
  const Case& c = file.machine;
  AttractorSearchOptions search_options = attractor_search_options(o.study);
  search_options.regime.solver = file.solver;
  // The largest Lyapunov exponent beside the 0-1 test (off by default in studies: it costs
  // about as much as a start's whole transient).
  if (!o.study.field_texts.contains("regime.lyapunov_periods")) search_options.regime.lyapunov_periods = 100;
  std::filesystem::path dir = o.output_dir;
  if (dir.empty()) dir = default_output_dir(o.input.case_file, "regime");
  std::size_t warnings = print_plausibility(machine_plausibility(c));  // before the run
  // Ctrl-C / SIGTERM (and running out of memory) stop the search, inside a start too (its runs
  // end within 256 steps); what the finished starts found is written, with the status, and the
  // exit status is 1.
  AttractorSearch search;
  {
    StudyInterruptScope interrupt;
    search_options.cancel = &g_study_interrupted;
    search = find_attractors(c, search_options);
  }
  StudyOutputOptions out;
  out.plots = !o.study.figures.no_plots;
  out.plot = plot_options(o.study.figures);
  const RunFolder folder = RunFolder::begin(dir);  // one run per folder
  const WrittenOutput written = write_regime_outputs(dir, file, search, search_options, out);
  folder.commit();
  for (const auto& w : written.warnings) std::fprintf(stderr, "vibroimpact: warning: %s\n", w.c_str());
  warnings += print_plausibility(search_run_plausibility(c, search));
  print_table(c, search, dir);
  if (!search.stopped.empty()) {
    std::fprintf(stderr, "vibroimpact: stopped early after %d of %d starts: %s; partial results written to %s\n",
                 search.starts, search.planned_starts, search.stopped.c_str(), dir.string().c_str());
    throw CLI::RuntimeError(1);
  }
  report_failed_starts(search, dir);
  exit_if_strict(o.strict, warnings);
}

}  // namespace

void add_regime_command(CLI::App& app) {
  auto options = std::make_shared<RegimeCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "regime", "Steady regimes from a set of initial conditions: multiplicity k, basins, loads, sigma");
  command->footer(
      "Each start is simulated until its stroboscopic map repeats (or the transient budget ends), then\n"
      "a steady window is analysed. Equal end regimes are merged into attractors; sigma =\n"
      "Fmax(k) / Fmax(1) uses the coexisting harmonic regime (see docs/regimes-and-sweeps.md).\n"
      "Writes regime.json, attractor_<i>_cycle.csv, attractor_<i>_stroboscope.csv, case.toml,\n"
      "figures and report.html to the output folder. Ctrl-C stops the search at once (a start under way\n"
      "within 256 steps; it is left out) and writes what the finished starts found. Exit status: 0 done;\n"
      "1 stopped early (Ctrl-C, SIGTERM, out of memory), no start found a regime (a solver bound such as\n"
      "solver.max_steps ended every start), or a plausibility warning with --strict; 2 bad input.");
  add_case_input_options(*command, options->input);
  command->add_option("-o,--output", options->output_dir, "Output folder (default: out/<case file stem>/regime)");
  add_study_options(*command, options->study);
  command->add_flag("--strict", options->strict, "Exit with status 1 when a plausibility warning was given");
  command->callback([options] { run_regime(*options); });
}

}  // namespace vibroimpact::cli
