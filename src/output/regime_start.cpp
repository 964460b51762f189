// SPDX-License-Identifier: MIT
#include "vibroimpact/output/regime_start.hpp"

#include <charconv>
#include <cmath>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "store_file.hpp"
#include "vibroimpact/analysis/regime.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/case_keys.hpp"
#include "vibroimpact/output/sweep_store.hpp"
#include "vibroimpact/simulation/simulate.hpp"

namespace vibroimpact {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json read_regime_json(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw InputError(fmt::format("cannot read {}: no such file (give a regime.json, or the folder of a `regime` run)",
                                 file.string()));
  try {
    json j = json::parse(in);
    if (!j.is_object() || !j.contains("attractors") || !j.contains("case_toml"))
      throw InputError(fmt::format("{} is not the regime.json of a `regime` run (no attractors or case_toml)",
                                   file.string()));
    return j;
  } catch (const json::exception& e) {
    throw InputError(fmt::format("{} is not valid JSON: {}", file.string(), e.what()));
  }
}

/// The regime run's case must be `now` (with `key` at `from`): same values, comments aside.
void check_same_case(const fs::path& file, const json& j, const CaseFile& now, std::string_view key, double from) {
  CaseFile was;
  try {
    was = parse_case_toml(j.at("case_toml").get<std::string>(), file.string() + " (case_toml)");
  } catch (const UserError& e) {
    throw InputError(fmt::format("{}: its case_toml cannot be read: {}", file.string(), e.what()));
  }
  const double at = case_key_applies(was, key) ? get_case_value(was, key) : NAN;
  if (!(std::abs(at - from) <= 1e-9 * std::max(std::abs(from), std::abs(at))))
    throw InputError(fmt::format("{} was run at {} = {:.9g} (SI), not at the branch's start {:.9g}: start the branch "
                                 "where the attractor was found, or run `regime` at the start",
                                 file.string(), key, at, from));
  store_file::Header a, b;
  a.case_lines = store_file::lines_of(case_to_toml(was));
  b.case_lines = store_file::lines_of(case_to_toml(now));
  a.case_hash = fnv1a64(case_to_toml(was));
  b.case_hash = fnv1a64(case_to_toml(now));
  if (!store_file::same_case(a, b))
    throw InputError(fmt::format("{} is of another case: {}. Run `regime` on this case (with the same --set "
                                 "overrides) first",
                                 file.string(), store_file::describe_differences(a.case_lines, b.case_lines)));
}

std::string attractor_list(const json& attractors) {
  std::string s;
  for (const auto& a : attractors) {
    if (!s.empty()) s += ", ";
    s += fmt::format("#{} {}", a.value("index", 0), a.value("regime", std::string("?")));
    if (a.value("regime", std::string()) == "periodic") s += fmt::format(" k = {}", a.value("multiplicity", 0));
  }
  return s.empty() ? "none" : s;
}

}  // namespace

std::pair<fs::path, std::size_t> split_regime_reference(std::string_view text) {
  const auto hash = text.rfind('#');
  if (hash == std::string_view::npos) return {fs::path(std::string(text)), 0};
  const std::string_view n = text.substr(hash + 1);
  std::size_t index = 0;
  const auto [end, ec] = std::from_chars(n.data(), n.data() + n.size(), index);
  if (n.empty() || ec != std::errc() || end != n.data() + n.size() || index == 0)
    throw InputError::about_text("from_regime", std::string(text),
                                 "expected PATH or PATH#N, N the attractor's index in regime.json (1, 2, ...)");
  return {fs::path(std::string(text.substr(0, hash))), index};
}

RegimeStart read_regime_start(const fs::path& path, std::size_t index, const CaseFile& now, std::string_view key,
                              double from) {
  std::error_code ec;
  const fs::path file = fs::is_directory(path, ec) ? path / "regime.json" : path;
  const json j = read_regime_json(file);
  check_same_case(file, j, now, key, from);
  const json& attractors = j.at("attractors");
  const std::size_t count = attractors.size();
  if (index > count)
    throw InputError(fmt::format("{} has {} attractor{} ({}): there is no attractor #{}", file.string(), count,
                                 count == 1 ? "" : "s", attractor_list(attractors), index));
  if (index == 0) {
    for (std::size_t i = 0; i < count && index == 0; ++i)
      if (attractors[i].value("regime", std::string()) == to_string(RegimeClass::Periodic)) index = i + 1;
    if (index == 0)
      throw InputError(fmt::format("{} has no periodic attractor ({}): continuation follows a periodic orbit",
                                   file.string(), attractor_list(attractors)));
  }
  const json& a = attractors[index - 1];
  try {
    if (a.at("regime").get<std::string>() != to_string(RegimeClass::Periodic))
      throw InputError(fmt::format("attractor #{} of {} is {}, not periodic: continuation follows a periodic orbit "
                                   "(the attractors: {})",
                                   index, file.string(), a.at("regime").get<std::string>(), attractor_list(attractors)));
    const json& strobe = a.at("stroboscope_w1_v1_w2_v2");
    if (strobe.empty() || strobe[0].size() != 4 || !std::all_of(strobe[0].begin(), strobe[0].end(), [](const json& v) {
          return v.is_number();
        }))
      throw InputError(fmt::format("attractor #{} of {} has no stroboscopic point to start from", index, file.string()));
    RegimeStart s;
    s.file = file;
    s.index = index;
    s.multiplicity = a.at("multiplicity").get<int>();
    s.state = initial_state(now.machine);
    // The points' phase as the run recorded it (a regime.json from before it did: 0, the default).
    s.stroboscope_phase_rad = j.value("stroboscope_phase_rad", 0.0);
    if (!std::isfinite(s.stroboscope_phase_rad))
      throw InputError(fmt::format("{} has no finite stroboscope_phase_rad", file.string()));
    s.state.t_s = next_stroboscopic_instant(now.machine, 0.0, s.stroboscope_phase_rad);
    for (std::size_t i = 0; i < 4; ++i) s.state.x[i] = strobe[0][i].get<double>();
    s.state.mode = consistent_contact_mode(now.machine, s.state.x);
    return s;
  } catch (const json::exception& e) {
    throw InputError(fmt::format("attractor #{} of {} cannot be read: {}", index, file.string(), e.what()));
  }
}

}  // namespace vibroimpact
