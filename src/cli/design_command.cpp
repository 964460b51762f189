// SPDX-License-Identifier: MIT
// `vibroimpact design SPEC.toml [--case CASE.toml] [--set key=value ...] [-o DIR] ...`
// Reads the design spec and its case, runs the design check (envelope, start-up, loads,
// verdict) and, when the spec names design variables, the search for the recommended design;
// writes design.json, recommended_case.toml, figures and report.html; prints a summary.
#include <cstdio>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "threads_flag.hpp"
#include "case_input.hpp"
#include "commands.hpp"
#include "figure_flags.hpp"
#include "study_warnings.hpp"
#include "vibroimpact/design/design_plausibility.hpp"
#include "vibroimpact/design/design_spec.hpp"
#include "vibroimpact/distributed/work_pool.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/output/design_report.hpp"
#include "vibroimpact/output/run_folder.hpp"
// After the headers above: <signal.h> defines si_value, a parameter name in design_report.hpp.
#include "study_interrupt.hpp"

namespace vibroimpact::cli {
namespace {

struct DesignCommandOptions {
  std::filesystem::path spec_file;
  CaseInput input;  // case_file empty: the spec's `case`
  std::filesystem::path output_dir;
  unsigned threads = 0;
  bool no_recommend = false;
  bool no_startup = false;
  bool no_loads = false;
  FigureFlags figures;
  bool strict = false;
  bool quiet = false;
};

void run_design(DesignCommandOptions o) {
  // Under mpirun every rank runs the same steps (the envelope points are spread over the
  // ranks, distributed::compute_everywhere); only rank 0 prints and writes.
  const bool writer = distributed::job().rank == 0;
  if (!writer) o.quiet = true;
  if (o.input.case_file.empty()) {
    const auto named = design_spec_case_file(o.spec_file);
    if (!named)
      throw InputError(fmt::format("{}: no case: name it in the spec (case = \"machine.toml\") or give --case",
                                   o.spec_file.string()));
    o.input.case_file = *named;
  }
  const CaseFile file = load_case(o.input);
  const Case& current = file.machine;
  DesignSpec spec = read_design_spec(o.spec_file, current);
  spec.check.solver = file.solver;
  spec.check.envelope_check.threads = o.threads;
  if (o.no_startup) spec.check.check_startup = false;
  if (o.no_loads) spec.check.check_loads = false;
  auto say = [&](const std::string& text) {
    if (!o.quiet) std::fprintf(stderr, "design: %s\n", text.c_str());
  };
  // The design's machine once before the run; the envelope points' distinct warnings after it.
  const std::vector<PlausibilityWarning> design_warnings = machine_plausibility(current);
  if (writer) print_plausibility(design_warnings);
  const EnvelopeGrid grid = envelope_grid(current, spec.check.envelope);
  say(fmt::format("checking {} over {} envelope points{}{}", current.name, grid.points.size(),
                  spec.check.check_startup ? ", start-up" : "", spec.check.check_loads ? ", shake-out loads" : ""));
  // Ctrl-C / SIGTERM (and running out of memory) stop the check, inside a run too:
  // the finished points are written with the status, and the exit status is 1. An interrupted
  // design search is dropped; the finished check is still written.
  StudyInterruptScope interrupt;
  spec.check.envelope_check.search.cancel = &g_study_interrupted;
  DesignCheck check = check_design(current, spec.check);
  say(fmt::format("{} ({:.2f} s)", check.verdict.summary, check.wall_time_s));
  std::optional<DesignRecommendation> rec;
  if (spec.search && !o.no_recommend && check.stopped.empty()) {
    std::size_t n = 1;
    for (const auto& v : spec.search->variables) n *= static_cast<std::size_t>(v.points);
    say(fmt::format("searching {} designs over {} envelope points each", n,
                    envelope_grid(current, spec.search->envelope).points.size()));
    try {
      rec = recommend_design(current, *spec.search, spec.check);
    } catch (const std::bad_alloc&) {  // the finished check is still written
      check.stopped = "out of memory (std::bad_alloc) during the design search (the check above is complete; no "
                      "recommendation)";
    }
    if (rec && rec->recommended_case) {
      // The case name carries the --set values; the recommended case names its own design.
      std::vector<std::string> keys;
      for (const auto& v : spec.search->variables) keys.push_back(v.key);
      rec->recommended_case->name =
          derived_case_name(o.input, CaseFile{*rec->recommended_case, file.solver, file.output}, keys, "recommended");
    }
    if (rec) say(fmt::format("{} ({:.2f} s)", rec->message, rec->wall_time_s));
    if (rec && g_study_interrupted.load()) {
      rec.reset();
      check.stopped = "interrupted during the design search (the check above is complete; no recommendation)";
    }
  }
  if (!writer) return;
  const std::filesystem::path dir =
      o.output_dir.empty() ? default_output_dir(o.input.case_file, "design") : o.output_dir;
  DesignOutputOptions out_options;
  out_options.plots = !o.figures.no_plots;
  out_options.plot = plot_options(o.figures);
  const RunFolder folder = RunFolder::begin(dir);  // one run per folder
  const WrittenOutput written = write_design_result(dir, file, check, rec ? &*rec : nullptr, out_options);
  folder.commit();
  for (const auto& w : written.warnings) std::fprintf(stderr, "vibroimpact: warning: %s\n", w.c_str());
  std::fputs(design_text_summary(current, check, rec ? &*rec : nullptr).c_str(), stdout);
  std::printf("  %-13s%s\n", "output", dir.string().c_str());
  const std::size_t warnings = print_grouped_plausibility(envelope_plausibility(current, check.envelope),
                                                          design_warnings, "envelope point");
  if (!check.stopped.empty()) {
    std::fprintf(stderr, "vibroimpact: stopped early: %s; partial results written to %s\n", check.stopped.c_str(),
                 dir.string().c_str());
    throw CLI::RuntimeError(1);
  }
  if (o.strict && !check.verdict.safe) throw CLI::RuntimeError(1);
  exit_if_strict(o.strict, warnings);
}

}  // namespace

void add_design_command(CLI::App& app) {
  auto o = std::make_shared<DesignCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "design", "Check a design over its operating envelope and recommend the nearest safe (detuned) design");
  cmd->footer(
      "The design spec (TOML, see docs/design.md and examples/paper_design.toml) gives the operating\n"
      "envelope (load mass range, frequency tolerance, contact spread), the limits, the start-up ramp,\n"
      "the S-N curves and the design variables to search. Checks every envelope point for the regimes\n"
      "reachable from the initial-condition set, the start-up / run-down transient, the loads of one\n"
      "shake-out cycle (rainflow, Miner), and gives the verdict; then searches the design grid and\n"
      "verifies the recommended design. Writes design.json, recommended_case.toml, figures, report.html.\n"
      "Ctrl-C stops the check at once (a run under way within 256 steps) and writes the finished points.\n"
      "Exit status: 0 check done (with --strict: and the design is safe); 1 not safe or a\n"
      "plausibility warning (--strict), or stopped early (Ctrl-C, SIGTERM, out of memory); 2 bad input.");
  cmd->add_option("spec", o->spec_file, "Design spec (TOML)")->required();
  cmd->add_option("--case", o->input.case_file, "Case file (default: the spec's `case`)");
  cmd->add_option("--set", o->input.overrides,
                  "Override a numeric case key, e.g. --set support.offset=\"30 mm\" (repeatable)")
      ->type_name("KEY=VALUE")
      ->take_all()
      ->allow_extra_args(false);
  cmd->add_option("-o,--output", o->output_dir, "Output folder (default: out/<case file stem>/design)");
  add_threads_option(*cmd, o->threads, "Regime analyses at once (0: all hardware threads)");
  cmd->add_flag("--no-recommend", o->no_recommend, "Check only; do not search the design variables");
  cmd->add_flag("--no-startup", o->no_startup, "Skip the start-up / run-down transient");
  cmd->add_flag("--no-loads", o->no_loads, "Skip the shake-out loads (histograms, rainflow, fatigue)");
  add_figure_flags(*cmd, o->figures, "Do not draw figures or report.html");
  cmd->add_flag("--strict", o->strict, "Exit with status 1 when the design is not safe or a plausibility warning was given");
  cmd->add_flag("-q,--quiet", o->quiet, "No progress lines on stderr");
  cmd->callback([o] { run_design(*o); });
}

}  // namespace vibroimpact::cli
