// SPDX-License-Identifier: MIT
#include "field_flags.hpp"

#include <array>
#include <utility>

namespace vibroimpact::cli {
namespace {

// Flags whose name is not derived from their field (the names the CLI has always had), and
// the non-options fields the library names in its errors.
constexpr std::array<std::pair<std::string_view, std::string_view>, 28> kFlags{{
    {"regime.max_multiplicity", "--max-k"},
    {"regime.min_transient_periods", "--min-transient"},
    {"regime.max_transient_periods", "--max-transient"},
    {"regime.chaos_test_periods", "--chaos-periods"},
    {"regime.mass_handling", "--mass"},
    {"regime.frozen_mass", "--frozen-mass"},
    {"regime.extrapolate", "--no-extrapolation"},
    {"regime.analysis_periods", "--analysis-periods"},
    {"regime.loose_tolerance", "--loose-tolerance"},
    {"starts.zero", "--starts"},
    {"starts.static_equilibrium", "--starts"},
    {"starts.random", "--starts"},
    {"starts.seed", "--seed"},
    {"starts.displacement_box", "--box"},
    {"starts.velocity_box", "--velocity-box"},
    {"search.reference_force", "--reference-force"},
    {"search.threads", "--threads"},
    {"bifurcation.enabled", "--bifurcation"},
    {"bifurcation.sample_periods", "--bifurcation-periods"},
    {"sweep.axes", "--vary"},
    {"case.overrides", "--set"},
    {"sweep_store.resume", "--resume"},
    {"sweep_store.overwrite", "--overwrite"},
    {"basins.plane", "--plane"},
    {"basins.grid", "--grid"},
    {"basins.range", "--range"},
    {"basin_store.resume", "--resume"},
    {"basin_store.overwrite", "--overwrite"},
}};

// Prefixes of the options fields: a key with one of them is a field with a (derived) flag.
constexpr std::array<std::string_view, 5> kOptionPrefixes{"regime.", "starts.", "search.", "bifurcation.", "basins."};

}  // namespace

std::string flag_for_field(std::string_view field) {
  for (const auto& [name, flag] : kFlags)
    if (name == field) return std::string(flag);
  std::string last(field.substr(field.rfind('.') + 1));
  for (char& ch : last)
    if (ch == '_') ch = '-';
  return "--" + last;
}

std::string user_message(const UserError& e) {
  const std::string& key = e.key();
  bool is_option = false;
  for (const auto& [name, flag] : kFlags) is_option = is_option || name == key;
  for (const auto prefix : kOptionPrefixes) is_option = is_option || key.starts_with(prefix);
  // Case keys in a case file or an override keep their names: they are the file's keys.
  if (!is_option || !e.file().empty()) return e.what();
  return e.message_with_key(flag_for_field(key));
}

}  // namespace vibroimpact::cli
