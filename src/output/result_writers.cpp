// SPDX-License-Identifier: MIT
#include "vibroimpact/output/result_writers.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "shortest_number.hpp"
#include "vibroimpact/formats/atomic_file.hpp"
#include "vibroimpact/formats/case_enum_names.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/simulation/run_cost.hpp"

namespace vibroimpact {
namespace {

// Appends a row of doubles in shortest round-trip form (fmt's "{}", exact for double), as
// timeseries rows are written (the runtime "{}" through a back_inserter cost half as much again).
void append_row(fmt::memory_buffer& buf, std::initializer_list<double> values) {
  char number[detail::kMaxShortestNumberChars];
  bool first = true;
  for (const double v : values) {
    if (!first) buf.push_back(',');
    first = false;
    buf.append(number, detail::write_shortest_number(number, v));
  }
  buf.push_back('\n');
}

void write_buffer(const std::filesystem::path& file, const fmt::memory_buffer& buf) {
  write_file_atomically(file, std::string_view(buf.data(), buf.size()));
}

nlohmann::ordered_json number(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

// TOML document -> JSON, keeping integers as integers.
nlohmann::ordered_json to_json(const toml::node& n) {
  if (const auto* t = n.as_table()) {
    nlohmann::ordered_json obj = nlohmann::ordered_json::object();
    for (const auto& [k, v] : *t) obj[std::string(k.str())] = to_json(v);
    return obj;
  }
  if (const auto* a = n.as_array()) {
    nlohmann::ordered_json arr = nlohmann::ordered_json::array();
    for (const auto& v : *a) arr.push_back(to_json(v));
    return arr;
  }
  if (const auto* s = n.as_string()) return s->get();
  if (const auto* i = n.as_integer()) return i->get();
  if (const auto* f = n.as_floating_point()) return number(f->get());
  if (const auto* b = n.as_boolean()) return b->get();
  return nullptr;
}

}  // namespace

std::string_view timeseries_csv_header() {
  return "t_s,w1_m,w2_m,v1_mps,v2_mps,m2_kg,contact_force_n,support_force_n,dissipated_energy_j\n";
}

std::size_t format_timeseries_row(char* out, const TimeSeriesRow& r) {
  char* p = out;
  for (const double v : {r.t_s, r.w1_m, r.w2_m, r.v1_mps, r.v2_mps, r.m2_kg, r.contact_force_n, r.support_force_n,
                         r.dissipated_energy_j}) {
    if (p != out) *p++ = ',';
    p = detail::write_shortest_number(p, v);  // fmt's "{}", a third cheaper (shortest_number.hpp)
  }
  *p++ = '\n';
  return static_cast<std::size_t>(p - out);
}

void write_timeseries_csv(const std::filesystem::path& file, const TimeSeries& s) {
  fmt::memory_buffer buf;
  buf.append(timeseries_csv_header());
  const std::size_t n = s.size();
  // Columns the simulator did not fill are written NaN rather than read out of bounds.
  const auto at = [](const std::vector<double>& column, std::size_t i) {
    return i < column.size() ? column[i] : std::nan("");
  };
  char row[512];
  for (std::size_t i = 0; i < n; ++i) {
    const TimeSeriesRow r{s.t_s[i],          at(s.w1_m, i),           at(s.w2_m, i),
                          at(s.v1_mps, i),   at(s.v2_mps, i),         at(s.m2_kg, i),
                          at(s.contact_force_n, i), at(s.support_force_n, i), at(s.dissipated_energy_j, i)};
    const std::size_t length = format_timeseries_row(row, r);
    buf.append(row, row + length);
  }
  write_buffer(file, buf);
}

void write_impacts_csv(const std::filesystem::path& file, const std::vector<ImpactRecord>& impacts) {
  // Written in chunks: a long run's 100 000 impacts never sit in memory twice.
  write_file_atomically(file, [&impacts](std::ostream& out) {
    fmt::memory_buffer buf;
    fmt::format_to(std::back_inserter(buf),
                   "onset_s,release_s,duration_s,impact_velocity_mps,peak_force_n,impulse_n_s,dissipated_energy_j,"
                   "mass_lost_kg\n");
    for (const ImpactRecord& r : impacts) {
      append_row(buf, {r.onset_s, r.release_s, r.duration_s, r.impact_velocity_mps, r.peak_force_n, r.impulse_n_s,
                       r.dissipated_energy_j, r.mass_lost_kg});
      if (buf.size() >= 64 * 1024) {
        out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
        buf.clear();
      }
    }
    out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  });
}

namespace {

nlohmann::ordered_json lines_json(const std::vector<SpectralLine>& lines) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const SpectralLine& l : lines)
    a.push_back({{"order", l.order < 0 ? fmt::format("f/{}", -l.order) : fmt::format("{}f", l.order)},
                 {"frequency_hz", number(l.frequency_hz)},
                 {"amplitude", number(l.amplitude)}});
  return a;
}

nlohmann::ordered_json steady_json(const SteadyStateMeasures& m) {
  nlohmann::ordered_json j;
  j["available"] = m.available;
  j["window"] = m.note;
  if (!m.available) return j;
  j["window_start_s"] = number(m.window_start_s);
  j["window_end_s"] = number(m.window_end_s);
  j["window_periods"] = m.window_periods;
  j["regime"] = m.regime;
  j["multiplicity"] = m.multiplicity ? nlohmann::ordered_json(*m.multiplicity) : nlohmann::ordered_json(nullptr);
  j["impacts_in_window"] = m.impacts_in_window;
  j["impacts_per_period"] = number(m.impacts_per_period);
  j["max_contact_force_n"] = number(m.max_contact_force_n);
  j["max_support_force_n"] = number(m.max_support_force_n);
  j["frame_amplitude_m"] = number(m.frame_amplitude_m);
  j["load_amplitude_m"] = number(m.load_amplitude_m);
  j["frame_acceleration_amplitude_mps2"] = number(m.frame_acceleration_amplitude_mps2);
  j["frame_acceleration_amplitude_g"] = number(m.frame_acceleration_amplitude_mps2 / kStandardGravity_mps2);
  j["frame_acceleration_peak_mps2"] = number(m.frame_acceleration_peak_mps2);
  j["load_acceleration_peak_mps2"] = number(m.load_acceleration_peak_mps2);
  j["load_acceleration_peak_g"] = number(m.load_acceleration_peak_mps2 / kStandardGravity_mps2);
  j["foundation_force_amplitude_n"] = number(m.foundation_force_amplitude_n);
  j["impact_energy_per_period_j"] = number(m.impact_energy_per_period_j);
  j["mean_impact_velocity_mps"] = number(m.mean_impact_velocity_mps);
  j["excitation_force_amplitude_n"] = number(m.excitation_force_amplitude_n);
  j["transmissibility"] = m.transmissibility ? number(*m.transmissibility) : nlohmann::ordered_json(nullptr);
  j["frame_acceleration_lines_mps2"] = lines_json(m.frame_acceleration_lines);
  j["foundation_force_lines_n"] = lines_json(m.foundation_force_lines);
  return j;
}

/// The method the run used and, for solver.method = "auto", why (simulation/run_cost.hpp).
void add_method_choice(nlohmann::ordered_json& solver, const CaseFile& c) {
  const double duration_s = c.machine.duration_s;
  const RunCostEstimate cost = estimate_run_cost(c.machine, c.solver, duration_s);
  solver["method"] = integration_method_name(cost.method);
  solver["method_requested"] = integration_method_name(c.solver.method);
  if (c.solver.method != IntegrationMethod::Auto) return;
  solver["method_choice"] = {{"reason", auto_method_reason(cost, duration_s)},
                             {"fastest_mode", cost.fastest.configuration},
                             {"fastest_mode_key", cost.fastest.key},
                             {"fastest_mode_rate_per_s", number(cost.fastest.rate_per_s)},
                             {"explicit_stability_steps", number(cost.explicit_stability_steps)},
                             {"largest_step_s", number(cost.largest_step_s)}};
}

}  // namespace

std::string simulation_summary_json(const CaseFile& c, const SimulationResult& r, const RunExtras& extras) {
  const std::string case_toml = case_to_toml(c);
  nlohmann::ordered_json j;
  j["case_name"] = c.machine.name;
  j["status"] = to_string(r.status);
  j["status_message"] = r.status_message;
  j["finished"] = r.status == RunStatus::Finished;
  j["impact_count"] = r.impacts.size();
  j["max_contact_force_n"] = number(r.max_contact_force_n);
  j["max_support_force_n"] = number(r.max_support_force_n);
  j["frame_amplitude_m"] = number(r.frame_amplitude_m);
  j["final_mass_kg"] = number(r.final_mass_kg);
  j["dissipated_energy_j"] = number(r.dissipated_energy_j);
  j["solver"] = {{"steps", r.stats.steps},
                 {"rejected_steps", r.stats.rejected_steps},
                 {"rhs_evaluations", r.stats.rhs_evaluations},
                 {"events", r.stats.events}};
  add_method_choice(j["solver"], c);
  j["wall_time_s"] = number(r.wall_time_s);
  if (extras.steady) j["steady_state"] = steady_json(*extras.steady);
  j["warnings"] = extras.warnings;
  const MachineState& f = r.final_state;
  j["final_state"] = {{"t_s", number(f.t_s)},
                      {"w1_m", number(f.x[kW1])},
                      {"v1_mps", number(f.x[kV1])},
                      {"w2_m", number(f.x[kW2])},
                      {"v2_mps", number(f.x[kV2])},
                      {"m2_kg", number(f.x[kMass])},
                      {"dissipated_energy_j", number(f.x[kEnergy])}};
  j["timeseries_rows"] = std::max(r.series.size(), r.timeseries_rows);
  j["case_toml"] = case_toml;
  j["case"] = to_json(toml::parse(std::string_view(case_toml), std::string_view("case echo")));
  return j.dump(2) + "\n";
}

void write_summary_json(const std::filesystem::path& file, const CaseFile& c, const SimulationResult& result,
                        const RunExtras& extras) {
  write_file_atomically(file, simulation_summary_json(c, result, extras));
}

void write_spectra_csv(const std::filesystem::path& file, const SteadyStateMeasures& m) {
  fmt::memory_buffer buf;
  fmt::format_to(std::back_inserter(buf), "frequency_hz,frame_acceleration_mps2,foundation_force_n\n");
  const auto& a = m.frame_acceleration_spectrum;
  const auto& f = m.foundation_force_spectrum;
  for (std::size_t i = 0; i < a.frequency_hz.size() && i < f.amplitude.size(); ++i)
    append_row(buf, {a.frequency_hz[i], a.amplitude[i], f.amplitude[i]});
  write_buffer(file, buf);
}

std::vector<std::filesystem::path> write_simulation_result(const std::filesystem::path& dir, const CaseFile& c,
                                                           const SimulationResult& result, const RunExtras& extras) {
  std::vector<std::filesystem::path> written;
  // A series streamed during the run (TimeSeriesCsvWriter) is already in place.
  const bool streamed = result.series.size() == 0 && result.timeseries_rows > 0;
  if (c.output.timeseries && !streamed) {
    write_timeseries_csv(dir / "timeseries.csv", result.series);
    written.push_back(dir / "timeseries.csv");
  }
  write_impacts_csv(dir / "impacts.csv", result.impacts);
  written.push_back(dir / "impacts.csv");
  write_file_atomically(dir / "case.toml", case_to_toml(c));
  written.push_back(dir / "case.toml");
  if (extras.steady && extras.steady->available) {
    write_spectra_csv(dir / "spectra.csv", *extras.steady);
    written.push_back(dir / "spectra.csv");
  }
  // The summary last: its presence means the folder is complete.
  write_summary_json(dir / "summary.json", c, result, extras);
  written.push_back(dir / "summary.json");
  return written;
}

}  // namespace vibroimpact
