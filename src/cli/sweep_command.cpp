// SPDX-License-Identifier: MIT
// `vibroimpact sweep CASE.toml --vary KEY=FROM:TO:COUNT [--vary KEY2=...] [-o DIR]
//  [--threads T] [--resume] [--bifurcation] [--starts N] ...`: a parameter study with a
// resumable result store.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <map>
#include <memory>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "study_interrupt.hpp"
#include "case_input.hpp"
#include "commands.hpp"
#include "progress_line.hpp"
#include "study_options.hpp"
#include "study_warnings.hpp"
#include "sweep_ranks.hpp"
#include "vibroimpact/analysis/sweep.hpp"
#include "vibroimpact/distributed/work_pool.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/output/distributed_sweep.hpp"
#include "vibroimpact/output/study_output.hpp"
#include "vibroimpact/output/sweep_store.hpp"

namespace vibroimpact::cli {
namespace {

struct SweepCommandOptions {
  CaseInput input;
  std::vector<std::string> vary;
  std::filesystem::path output_dir;  // empty: out/<case stem>_sweep
  bool resume = false;
  bool overwrite = false;
  bool bifurcation = false;
  int bifurcation_periods = 24;
  StudyCommandOptions study;
  bool strict = false;  // a plausibility warning makes the exit status 1
};

std::string bar(std::size_t done, std::size_t total) {
  constexpr int width = 24;
  const int filled = total ? static_cast<int>(width * done / total) : width;
  return "[" + std::string(static_cast<std::size_t>(filled), '#') +
         std::string(static_cast<std::size_t>(width - filled), '.') + "]";
}

void print_summary(const SweepDefinition& def, const SweepResults& results, const std::filesystem::path& dir,
                   std::size_t computed, double wall_s) {
  std::map<std::string, std::size_t> classes;
  for (const auto& p : results.points) {
    if (!p || p->attractors.empty()) continue;
    const auto& a = p->attractors[dominant_attractor(*p)];
    classes[a.regime == RegimeClass::Periodic ? fmt::format("period {:2}", a.multiplicity) : to_string(a.regime)]++;
  }
  std::printf("sweep: %zu points", def.point_count());
  for (const auto& a : def.axes) std::printf(", %s (%zu values)", a.key.c_str(), a.values.size());
  std::printf("\n  computed now: %zu units in %.1f s", computed, wall_s);
  if (computed > 0 && wall_s > 0) std::printf(" (%.2f per second)", static_cast<double>(computed) / wall_s);
  std::printf("\n  dominant regime (largest basin) per point:\n");
  for (const auto& [name, count] : classes) std::printf("    %-16s %zu\n", name.c_str(), count);
  if (def.bifurcation.enabled) {
    const std::vector<BranchDifference> differ = branch_differences(results.up, results.down);
    std::printf("  bifurcation: %zu up and %zu down steps; the branches differ (class, k or Fmax) at %zu values%s\n",
                results.up.size(), results.down.size(), differ.size(), differ.empty() ? "" : " (hysteresis):");
    for (const BranchDifference& d : differ)
      std::printf("    %s = %.6g: up %s, down %s\n", def.axes.front().key.c_str(), d.value, d.up.c_str(),
                  d.down.c_str());
  }
  std::printf("  output: %s\n", dir.string().c_str());
}

void run_sweep_command(const SweepCommandOptions& o) {
  const CaseFile base = load_case(o.input);
  SweepDefinition def;
  for (const auto& spec : o.vary) def.axes.push_back(parse_sweep_axis(spec, base));
  def.search = attractor_search_options(o.study);
  def.bifurcation.enabled = o.bifurcation;
  def.bifurcation.sample_periods = o.bifurcation_periods;
  validate_sweep_points(base, def);
  if (o.resume && o.overwrite) throw InputError("--resume and --overwrite exclude each other");
  const distributed::JobPlace& place = distributed::job();
  if (place.mpi && place.rank != 0) {
    StudyInterruptScope interrupt;
    return run_sweep_worker_rank(base, def, o.study.threads, &g_study_interrupted);
  }
  ReleaseRanksUnlessStarted release_ranks;  // rank 0 of a job failing before the work began

  std::filesystem::path dir = o.output_dir;
  if (dir.empty()) dir = default_output_dir(o.input.case_file, "sweep");
  const std::filesystem::path store_file = dir / "sweep.store";
  const bool can_resume = o.resume && std::filesystem::exists(store_file);
  if (!o.resume && !o.overwrite && std::filesystem::exists(store_file))
    throw InputError(fmt::format(
        "{} already holds a study: use --resume to continue it, or --overwrite to discard it and start again",
        store_file.string()));
  if (o.resume && !can_resume && !o.study.quiet)
    std::fprintf(stderr, "vibroimpact: no store in %s to resume; starting the study\n", dir.string().c_str());
  SweepStore store =
      can_resume ? SweepStore::resume(store_file, base, def) : SweepStore::create(store_file, base, def, o.overwrite);
  const SweepStoreReadReport& rr = store.read_report();
  if (can_resume && !o.study.quiet) {
    std::fprintf(stderr, "vibroimpact: resuming: %zu of %zu points and %zu + %zu bifurcation steps in the store",
                 store.loaded().points_done(), def.point_count(), store.loaded().up.size(), store.loaded().down.size());
    if (rr.torn_tail || rr.invalid_lines)
      std::fprintf(stderr, "; %zu torn or invalid line(s) ignored", rr.invalid_lines + (rr.torn_tail ? 1 : 0));
    std::fprintf(stderr, "\n");
  }

  // The base case once before the run; each point's distinct warnings once after it.
  const std::vector<PlausibilityWarning> base_warnings = machine_plausibility(base.machine);
  print_plausibility(base_warnings);
  const std::size_t starts = static_cast<std::size_t>(o.study.starts);
  // The counter runs over every task: the points, and the up and down continuation steps.
  const std::string tasks =
      def.bifurcation.enabled
          ? fmt::format("{} points x {} starts + {} up and {} down bifurcation steps = {} tasks", def.point_count(),
                        starts, def.point_count(), def.point_count(), 3 * def.point_count())
          : fmt::format("{} points x {} starts", def.point_count(), starts);
  ProgressLine progress(fmt::format("sweep ({})", tasks),
                        ProgressLine::Options{.enabled = !o.study.quiet});
  SweepRunOptions run;
  run.threads = o.study.threads;
  run.cancel = &g_study_interrupted;
  run.on_record = [&store](const SweepRecord& r) { store.append(r); };
  run.on_progress = [&progress](std::size_t done, std::size_t total) {
    progress.update(total ? static_cast<double>(done) / static_cast<double>(total) : 1.0,
                    fmt::format("{} {}/{}", bar(done, total), done, total));
  };
  const auto t0 = std::chrono::steady_clock::now();
  SweepResults results;
  distributed::WorkPoolReport load;  // under MPI: the load balance
  {
    StudyInterruptScope interrupt;
    if (place.mpi) {
      release_ranks.starting();
      DistributedSweepRun distributed_run =
          run_sweep_distributed(base, def, store.loaded(), distributed_options(run, store));
      results = std::move(distributed_run.results);
      load = std::move(distributed_run.load);
    } else {
      results = run_sweep(base, def, store.loaded(), run);
    }
  }
  progress.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::size_t computed = results.points_done() + results.up.size() + results.down.size() -
                               store.loaded().points_done() - store.loaded().up.size() - store.loaded().down.size();
  if (!results.complete(def)) {
    std::fprintf(stderr,
                 "vibroimpact: interrupted: %zu of %zu points are in %s; run the same command with --resume to "
                 "finish\n",
                 results.points_done(), def.point_count(), store_file.string().c_str());
    throw CLI::RuntimeError(130);
  }
  // The final files come from the store (what a resumed run would read), in point order.
  const SweepResults stored = SweepStore::read(store_file, def);
  if (!stored.complete(def))
    throw std::runtime_error(fmt::format("the store {} lacks records that were appended", store_file.string()));
  StudyOutputOptions out;
  out.plots = !o.study.figures.no_plots;
  out.plot = plot_options(o.study.figures);
  const WrittenOutput written = write_sweep_outputs(dir, base, def, stored, out);
  for (const auto& w : written.warnings) std::fprintf(stderr, "vibroimpact: warning: %s\n", w.c_str());
  const std::size_t warnings =
      print_grouped_plausibility(sweep_plausibility(base, def, stored), base_warnings, "point");
  print_summary(def, stored, dir, computed, wall);
  if (place.mpi) print_load_balance(load);
  exit_if_strict(o.strict, warnings);
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto options = std::make_shared<SweepCommandOptions>();
  CLI::App* command = app.add_subcommand("sweep", "Parameter study: attractors over a grid of one or two case keys");
  command->footer(
      "--vary KEY=FROM:TO:COUNT (units allowed: support.offset=20mm:45mm:26) or KEY=V1,V2,...; one or\n"
      "two keys. Every point runs the attractor search of `regime`. Each finished point is appended to\n"
      "DIR/sweep.store at once (durably); after an interruption (Ctrl-C, kill, power loss) the same\n"
      "command with --resume computes only what is missing; a changed case or study is refused.\n"
      "Writes sweep.csv (one row per point and attractor), with --bifurcation (1-D) bifurcation*.csv\n"
      "(continuation up and down), figures (maps for 2-D studies) and report.html.\n"
      "Exit status: 0 done; 1 a plausibility warning with --strict; 2 bad input; 130 interrupted\n"
      "(resume with --resume).");
  add_case_input_options(*command, options->input);
  command->add_option("--vary", options->vary, "KEY=FROM:TO:COUNT or KEY=V1,V2,... (once or twice)")
      ->type_name("KEY=RANGE")
      ->required()
      ->take_all()
      ->allow_extra_args(false);
  command->add_option("-o,--output", options->output_dir, "Output folder (default: out/<case file stem>/sweep)");
  command->add_flag("--resume", options->resume,
                    "Continue the study in the output folder (computes only missing points)");
  command->add_flag("--overwrite", options->overwrite, "Discard a study already in the output folder and start again");
  command->add_flag("--bifurcation", options->bifurcation,
                    "1-D: also run a bifurcation diagram by continuation, up and down the range");
  command->add_option("--bifurcation-periods", options->bifurcation_periods, "Periods sampled per continuation step")
      ->capture_default_str();
  add_study_options(*command, options->study);
  command->add_flag("--strict", options->strict, "Exit with status 1 when a plausibility warning was given");
  command->callback([options] { run_sweep_command(*options); });
}

}  // namespace vibroimpact::cli
