// SPDX-License-Identifier: MIT
// `vibroimpact basins CASE.toml --plane X,Y --grid NXxNY [--range FROM:TO,FROM:TO] [--at N=V,...] [-o DIR]
//  [--threads T] [--resume | --overwrite] ...`: the basins of attraction on a 2-D slice of the
// state space, with a resumable result store.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <map>
#include <memory>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "threads_flag.hpp"
#include "study_interrupt.hpp"
#include "case_input.hpp"
#include "sweep_ranks.hpp"
#include "commands.hpp"
#include "field_flags.hpp"
#include "figure_flags.hpp"
#include "progress_line.hpp"
#include "vibroimpact/analysis/basins.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/output/basin_output.hpp"
#include "vibroimpact/output/basin_store.hpp"
#include "vibroimpact/output/distributed_basins.hpp"

namespace vibroimpact::cli {
namespace {

struct BasinsCommandOptions {
  CaseInput input;
  std::string plane, grid, range, at;
  std::filesystem::path output_dir;  // empty: out/<case stem>/basins
  unsigned threads = 0;
  bool resume = false, overwrite = false, quiet = false, no_extrapolation = false;
  std::map<std::string, std::string> field_texts;  // field name -> the text given for its flag
  FigureFlags figures;
};

BasinDefinition definition_of(const BasinsCommandOptions& o, const Case& c) {
  BasinDefinition def = parse_basin_plane(c, o.plane, o.grid, o.range);
  parse_basin_fixed_values(o.at, def);
  def.options.regime.extrapolate = !o.no_extrapolation;
  const auto& fields = basin_option_fields();
  for (const auto& [name, text] : o.field_texts) set_field_text(*find_field(fields, name), def.options, text);
  def.validate(c);
  return def;
}

BasinStore open_store(const BasinsCommandOptions& o, const CaseFile& file, const BasinDefinition& def,
                      const std::filesystem::path& store_file) {
  if (o.resume && o.overwrite) throw InputError("--resume and --overwrite exclude each other");
  const bool exists = std::filesystem::exists(store_file);
  if (!o.resume && !o.overwrite && exists)
    throw InputError(fmt::format(
        "{} already holds a basin map: use --resume to continue it, or --overwrite to discard it and start again",
        store_file.string()));
  if (o.resume && exists) {
    BasinStore store = BasinStore::resume(store_file, file, def);
    if (!o.quiet)
      std::fprintf(stderr, "vibroimpact: resuming: %zu of %zu rows in the store%s\n", store.loaded().rows_done(),
                   def.y.count, store.read_report().torn_tail ? "; a torn last line was cut off" : "");
    return store;
  }
  if (o.resume && !o.quiet)
    std::fprintf(stderr, "vibroimpact: no store in %s to resume; starting the map\n",
                 store_file.parent_path().string().c_str());
  return BasinStore::create(store_file, file, def, o.overwrite);
}

void print_summary(const BasinDefinition& def, const BasinMap& map, const std::filesystem::path& dir, double wall_s) {
  std::printf("basins: %zu x %zu cells over %s x %s, %zu attractor%s, computed in %.1f s\n", def.x.count, def.y.count,
              to_string(def.x.coordinate), to_string(def.y.coordinate), map.attractors.size(),
              map.attractors.size() == 1 ? "" : "s", wall_s);
  std::printf("  #  regime           k  share     +-    Fmax kN\n");
  for (std::size_t i = 0; i < map.attractors.size(); ++i) {
    const BasinAttractor& a = map.attractors[i];
    std::printf("%3zu  %-15s %2d  %5.1f %%  %4.1f %%  %8.1f\n", i + 1, to_string(a.representative.regime),
                a.representative.multiplicity, 100.0 * a.share, 100.0 * a.share_standard_error,
                a.representative.max_impact_force_n / 1e3);
  }
  std::printf("  basin-boundary fraction: %.4f\n  output: %s\n", map.boundary_fraction, dir.string().c_str());
}

/// Under mpirun, a rank > 0: computes the cells and rows rank 0 hands out, writes nothing.
void run_basins_worker_rank(const CaseFile& file, const BasinDefinition& def, unsigned threads) {
  StudyInterruptScope interrupt;
  DistributedBasinsOptions run;
  run.threads = threads;
  run.cancel = &g_study_interrupted;
  // Not started: rank 0 could not start the map (it reports why).
  if (!run_basins_distributed(file.machine, def, BasinResults{}, run).started) throw CLI::RuntimeError(2);
}

/// The map's records, computed on this process's threads or (under mpirun) over the job.
BasinResults compute_basins(const CaseFile& file, const BasinDefinition& def, BasinStore& store,
                            const BasinRunOptions& run, ReleaseRanksUnlessStarted& release_ranks,
                            distributed::WorkPoolReport& load) {
  StudyInterruptScope interrupt;
  if (!distributed::job().mpi) return run_basins(file.machine, def, store.loaded(), run);
  DistributedBasinsOptions d;
  d.threads = run.threads;
  d.cancel = run.cancel;
  d.on_progress = run.on_progress;
  d.on_records = [&store](std::span<const BasinRecord> records) { store.append_all(records); };
  release_ranks.starting();
  DistributedBasinsRun r = run_basins_distributed(file.machine, def, store.loaded(), d);
  load = std::move(r.load);
  return std::move(r.results);
}

void run_basins_command(const BasinsCommandOptions& o) {
  const CaseFile file = load_case(o.input);
  BasinDefinition def = definition_of(o, file.machine);
  def.options.regime.solver = file.solver;
  const distributed::JobPlace& place = distributed::job();
  if (place.mpi && place.rank != 0) return run_basins_worker_rank(file, def, o.threads);
  ReleaseRanksUnlessStarted release_ranks;  // rank 0 of a job failing before the work began
  std::filesystem::path dir = o.output_dir;
  if (dir.empty()) dir = default_output_dir(o.input.case_file, "basins");
  const std::filesystem::path store_file = dir / "basins.store";
  BasinStore store = open_store(o, file, def, store_file);

  ProgressLine progress(fmt::format("basins ({} x {} cells)", def.x.count, def.y.count),
                        ProgressLine::Options{.enabled = !o.quiet});
  BasinRunOptions run;
  run.threads = o.threads;
  run.cancel = &g_study_interrupted;
  run.on_record = [&store](const BasinRecord& r) { store.append(r); };
  run.on_progress = [&progress](std::size_t done, std::size_t total) {
    progress.update(total ? static_cast<double>(done) / static_cast<double>(total) : 1.0,
                    fmt::format("{}/{} rows", done, total));
  };
  const auto t0 = std::chrono::steady_clock::now();
  distributed::WorkPoolReport load;  // under MPI: the load balance of the rows
  const BasinResults results = compute_basins(file, def, store, run, release_ranks, load);
  progress.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!results.complete(def)) {
    std::fprintf(stderr,
                 "vibroimpact: interrupted: %zu of %zu rows are in %s; run the same command with --resume to finish\n",
                 results.rows_done(), def.y.count, store_file.string().c_str());
    throw CLI::RuntimeError(130);
  }
  // The final files come from the store (what a resumed run would read).
  const BasinResults stored = BasinStore::read(store_file, def);
  if (!stored.complete(def))
    throw std::runtime_error(fmt::format("the store {} lacks records that were appended", store_file.string()));
  const BasinMap map = classify_basins(file.machine, def, stored);
  FigureOutputOptions out;
  out.plots = !o.figures.no_plots;
  out.plot = plot_options(o.figures);
  const WrittenOutput written = write_basin_outputs(dir, file, def, stored, map, out);
  for (const auto& w : written.warnings) std::fprintf(stderr, "vibroimpact: warning: %s\n", w.c_str());
  print_summary(def, map, dir, wall);
  if (place.mpi) print_load_balance(load);
}

/// One flag per non-boolean field of basin_option_fields() (regime.* as `regime` spells them).
void add_field_flags(CLI::App& command, BasinsCommandOptions& o) {
  const BasinOptions defaults;
  for (const auto& f : basin_option_fields()) {
    if (f.kind == FieldKind::Boolean || f.name == "regime.portrait_samples_per_period") continue;
    const std::string def = field_text(f, defaults);
    const std::string unit =
        f.kind == FieldKind::Real || f.kind == FieldKind::OptionalReal ? si_unit(f.dimension) : std::string();
    const std::string help = def == "unset" ? f.doc
                                            : fmt::format("{} (default {}{})", f.doc, def,
                                                          unit.empty() || unit == "1" ? "" : " " + unit);
    CLI::Option* opt = command.add_option_function<std::string>(
        flag_for_field(f.name), [&o, name = f.name](const std::string& text) { o.field_texts[name] = text; }, help);
    if (f.kind == FieldKind::Choice) opt->check(CLI::IsMember(f.choices));
    opt->type_name(f.kind == FieldKind::Integer ? "INT" : f.kind == FieldKind::Choice ? "CHOICE" : "VALUE");
  }
}

}  // namespace

void add_basins_command(CLI::App& app) {
  auto options = std::make_shared<BasinsCommandOptions>();
  CLI::App* command =
      app.add_subcommand("basins", "Basins of attraction on a 2-D slice of the state space: shares, boundary, map");
  command->footer(
      "--plane X,Y: two of w1 (frame position, m), v1 (frame velocity, m/s), delta (load relative to the\n"
      "grid w2 - w1, m, positive into the grid), delta_v (its rate, m/s), phase (excitation phase at the\n"
      "start, rad); the others at their static-equilibrium values or at --at NAME=VALUE,... values.\n"
      "--grid NXxNY cells; --range FROM:TO,FROM:TO (units allowed, default around the static\n"
      "equilibrium). Every cell is classified by\n"
      "the attractor it reaches, attractors matched across the grid (docs/basins.md). Each finished row\n"
      "is appended to DIR/basins.store durably; after an interruption the same command with --resume\n"
      "computes only what is missing. Writes basins.csv, basin_attractors.csv, basins.json, case.toml,\n"
      "basin_map.svg (--figures png,svg adds the PNG) and report.html. Exit status: 0 done; 2 bad input; 130 interrupted.");
  add_case_input_options(*command, options->input);
  command->add_option("--plane", options->plane, "The two varied start coordinates, e.g. delta,delta_v")->required();
  command->add_option("--grid", options->grid, "Cells along each axis, e.g. 200x200")->required();
  command->add_option("--range", options->range, "FROM:TO,FROM:TO of the two axes (e.g. -20mm:2mm,-0.5:0.5)");
  command->add_option("--at", options->at,
                      "Values of off-plane start coordinates, NAME=VALUE[,...] (e.g. v1=0.1,phase=0.3; units "
                      "allowed); the others stay at their static values");
  command->add_option("-o,--output", options->output_dir, "Output folder (default: out/<case file stem>/basins)");
  add_threads_option(*command, options->threads, "Worker threads (0: all cores)");
  command->add_flag("--resume", options->resume, "Continue the map in the output folder (computes only missing rows)");
  command->add_flag("--overwrite", options->overwrite, "Discard a map already in the output folder and start again");
  add_field_flags(*command, *options);
  command->add_flag("-q,--quiet", options->quiet, "No progress line on stderr");
  add_figure_flags(*command, options->figures, "Do not draw the figure or report.html");
  command->add_flag("--no-extrapolation", options->no_extrapolation,
                    "Do not jump slowly converging transients to their extrapolated limit");
  command->callback([options] { run_basins_command(*options); });
}

}  // namespace vibroimpact::cli
