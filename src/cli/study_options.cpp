// SPDX-License-Identifier: MIT
#include "threads_flag.hpp"
#include "study_options.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdint>

#include "field_flags.hpp"
#include "vibroimpact/analysis/study_option_fields.hpp"
#include "vibroimpact/errors.hpp"

namespace vibroimpact::cli {
namespace {

// Fields set by a flag of their own: not starts.random (--starts N sets it with the two start
// booleans), not --threads (a run setting, written by hand), not booleans (switched by
// --no-extrapolation, or not a command-line matter).
bool has_generated_flag(const OptionField<AttractorSearchOptions>& f) {
  return f.kind != FieldKind::Boolean && f.name != "starts.random" && f.name != "search.threads";
}

std::string help_of(const OptionField<AttractorSearchOptions>& f, const AttractorSearchOptions& defaults) {
  const std::string def = field_text(f, defaults);
  if (def == "unset") return f.doc;  // the doc says what unset means
  const bool has_unit = f.kind == FieldKind::Real || f.kind == FieldKind::OptionalReal;
  const std::string unit = has_unit ? si_unit(f.dimension) : "";
  return fmt::format("{} (default {}{})", f.doc, def, unit.empty() || unit == "1" ? "" : " " + unit);
}

}  // namespace

void add_study_options(CLI::App& command, StudyCommandOptions& o) {
  command
      .add_option("--starts", o.starts,
                  "Initial conditions per point: zero, static equilibrium, and N - 2 random ones from a box "
                  "around the equilibrium (1: static equilibrium only)")
      ->capture_default_str();
  add_threads_option(command, o.threads, "Worker threads (0: all cores)");
  const AttractorSearchOptions defaults;
  for (const auto& f : attractor_search_option_fields()) {
    if (!has_generated_flag(f)) continue;
    // Units are allowed where the field has a dimension ("3000 kg", "5 mm"); bare numbers are SI.
    CLI::Option* opt = command.add_option_function<std::string>(
        flag_for_field(f.name), [&o, name = f.name](const std::string& text) { o.field_texts[name] = text; },
        help_of(f, defaults));
    if (f.kind == FieldKind::Choice) opt->check(CLI::IsMember(f.choices));
    opt->type_name(f.kind == FieldKind::Integer ? "INT" : f.kind == FieldKind::Choice ? "CHOICE" : "VALUE");
  }
  command.add_flag_function(
      "--neighbour-sigma-reference", [&o](std::int64_t) { o.field_texts["search.neighbour_sigma_reference"] = "true"; },
      "Studies: where a point has no harmonic orbit, take sigma's reference from the nearest harmonic point along "
      "the first axis (another design; warned)");
  command.add_flag_function(
      "--no-neighbour-seeds", [&o](std::int64_t) { o.field_texts["search.neighbour_seeds"] = "false"; },
      "Studies: search every point on its own, not also from its neighbouring points' attractors");
  command.add_flag_function(
      "--irregular-capture", [&o](std::int64_t) { o.field_texts["search.irregular_capture"] = "true"; },
      "Studies: stop a start on a known quasi-periodic or chaotic attractor's cloud after half the transient "
      "budget (about 10 % less CPU; may lose a coexisting attractor: docs/regimes-and-sweeps.md)");
  command.add_flag_function(
      "--no-harmonic-orbit-reference", [&o](std::int64_t) { o.field_texts["search.harmonic_orbit_reference"] = "false"; },
      "Do not seek the point's own harmonic orbit (Newton) as sigma's reference");
  command.add_flag("-q,--quiet", o.quiet, "No progress line on stderr");
  add_figure_flags(command, o.figures, "Do not draw figures or report.html");
  command.add_flag("--no-extrapolation", o.no_extrapolation,
                   "Do not jump slowly converging transients to their extrapolated limit (docs/regimes-and-sweeps.md)");
}

AttractorSearchOptions attractor_search_options(const StudyCommandOptions& o) {
  AttractorSearchOptions s;
  if (o.starts < 1) throw InputError(fmt::format("--starts: must be at least 1, got {}", o.starts));
  s.starts.zero = o.starts >= 2;
  s.starts.static_equilibrium = true;
  s.starts.random_starts = std::max(0, o.starts - 2);
  s.threads = o.threads;
  s.regime.extrapolate = !o.no_extrapolation;
  const auto& fields = attractor_search_option_fields();
  for (const auto& [name, text] : o.field_texts) set_field_text(*find_field(fields, name), s, text);
  // Relations between flags, in the flags' terms (validate() says the same in field names).
  const RegimeOptions& r = s.regime;
  if (r.min_transient_periods > r.max_transient_periods)
    throw InputError(fmt::format("--min-transient ({}) is more than --max-transient ({})", r.min_transient_periods,
                                 r.max_transient_periods));
  if (r.frozen_mass_kg && r.mass_handling != MassHandling::FrozenMass)
    throw InputError("--frozen-mass: needs --mass frozen");
  s.validate();
  return s;
}

}  // namespace vibroimpact::cli
