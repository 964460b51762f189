// SPDX-License-Identifier: MIT
#include "vibroimpact/output/basin_output.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string_view>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "vibroimpact/formats/atomic_file.hpp"
#include "vibroimpact/plot/basin_figures.hpp"
#include "json_number.hpp"

namespace vibroimpact {
namespace {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

std::string num(double v) { return fmt::format("{}", v); }  // shortest round trip; nan

/// "delta_m", "delta_v_mps", "phase_rad": the coordinate with its SI unit.
std::string column(BasinCoordinate c) {
  const std::string_view unit = basin_coordinate_unit(c);
  return fmt::format("{}_{}", to_string(c), unit == "m/s" ? "mps" : unit);
}

void write_text(const fs::path& file, const std::string& text, WrittenOutput& w) {
  write_file_atomically(file, text);
  w.files.push_back(file);
}

ojson axis_json(const BasinAxis& a) {
  return ojson{{"coordinate", to_string(a.coordinate)},
               {"unit", basin_coordinate_unit(a.coordinate)},
               {"from", json_number(a.from_si)},
               {"to", json_number(a.to_si)},
               {"cells", a.count}};
}

}  // namespace

std::string basins_csv(const BasinDefinition& def, const BasinResults& results, const BasinMap& map) {
  fmt::memory_buffer b;
  fmt::format_to(std::back_inserter(b),
                 "cell,ix,iy,{},{},attractor,regime,k,max_impact_force_n,transient_periods,captured\n",
                 column(def.x.coordinate), column(def.y.coordinate));
  for (std::size_t iy = 0; iy < def.y.count; ++iy)
    for (std::size_t ix = 0; ix < def.x.count; ++ix) {
      const std::size_t cell = ix + def.x.count * iy;
      const BasinCell& c = results.rows[iy]->cells[ix];
      const int label = map.labels[cell];
      const BasinCell& rep = map.attractors[static_cast<std::size_t>(label)].representative;
      fmt::format_to(std::back_inserter(b), "{},{},{},{},{},{},{},{},{},{},{}\n", cell, ix, iy, num(def.x.value(ix)),
                     num(def.y.value(iy)), label + 1, to_string(rep.regime), rep.multiplicity,
                     num(c.captured_by >= 0 ? rep.max_impact_force_n : c.max_impact_force_n), c.transient_periods,
                     c.captured_by >= 0 ? 1 : 0);
    }
  return fmt::to_string(b);
}

std::string basin_attractors_csv(const BasinMap& map) {
  fmt::memory_buffer b;
  fmt::format_to(std::back_inserter(b),
                 "attractor,regime,k,cells,share,share_standard_error,max_impact_force_n,max_support_force_n,"
                 "frame_amplitude_m,impacts_per_cycle\n");
  for (std::size_t i = 0; i < map.attractors.size(); ++i) {
    const BasinAttractor& a = map.attractors[i];
    const BasinCell& r = a.representative;
    fmt::format_to(std::back_inserter(b), "{},{},{},{},{},{},{},{},{},{}\n", i + 1, to_string(r.regime), r.multiplicity,
                   a.cells, num(a.share), num(a.share_standard_error), num(r.max_impact_force_n),
                   num(r.max_support_force_n), num(r.frame_amplitude_m), num(r.impacts_per_cycle));
  }
  return fmt::to_string(b);
}

std::string basins_json(const CaseFile& file, const BasinDefinition& def, const BasinMap& map) {
  ojson j;
  j["case"] = file.machine.name;
  j["plane"] = {axis_json(def.x), axis_json(def.y)};
  ojson off = ojson::array();
  for (BasinCoordinate co : def.off_plane()) {
    const bool given = std::any_of(def.fixed.begin(), def.fixed.end(), [&](const auto& f) { return f.coordinate == co; });
    off.push_back(ojson{{"coordinate", to_string(co)},
                        {"unit", basin_coordinate_unit(co)},
                        {"value", json_number(def.off_plane_value(file.machine, co))},  // null: follows the prescribed motion
                        {"source", given ? "given (--at)" : "static equilibrium"}});
  }
  j["off_plane"] = off;
  j["cells"] = def.cell_count();
  j["boundary_fraction"] = json_number(map.boundary_fraction);
  ojson options = ojson::object();
  for (const auto& f : basin_option_fields()) options[f.name] = field_text(f, def.options);
  j["options"] = options;
  ojson attractors = ojson::array();
  for (std::size_t i = 0; i < map.attractors.size(); ++i) {
    const BasinAttractor& a = map.attractors[i];
    const BasinCell& r = a.representative;
    attractors.push_back(ojson{{"attractor", i + 1},
                               {"regime", to_string(r.regime)},
                               {"k", r.multiplicity},
                               {"cells", a.cells},
                               {"share", json_number(a.share)},
                               {"share_standard_error", json_number(a.share_standard_error)},
                               {"max_impact_force_n", json_number(r.max_impact_force_n)},
                               {"max_support_force_n", json_number(r.max_support_force_n)},
                               {"frame_amplitude_m", json_number(r.frame_amplitude_m)}});
  }
  j["attractors"] = attractors;
  j["case_toml"] = case_to_toml(file);
  return j.dump(2) + "\n";
}

WrittenOutput write_basin_outputs(const fs::path& dir, const CaseFile& file, const BasinDefinition& def,
                                  const BasinResults& results, const BasinMap& map, const FigureOutputOptions& out) {
  WrittenOutput w;
  write_text(dir / "basins.csv", basins_csv(def, results, map), w);
  write_text(dir / "basin_attractors.csv", basin_attractors_csv(map), w);
  write_text(dir / "basins.json", basins_json(file, def, map), w);
  write_text(dir / "case.toml", case_to_toml(file), w);
  if (!out.plots) return w;
  ReportContent report;
  report.title = "Basins of attraction — " + file.machine.name;
  report.case_toml_text = case_to_toml(file);
  report.summary.push_back({"plane", fmt::format("{} x {} ({} x {} cells)", to_string(def.x.coordinate),
                                                 to_string(def.y.coordinate), def.x.count, def.y.count)});
  for (std::size_t i = 0; i < map.attractors.size(); ++i)
    report.summary.push_back({fmt::format("attractor {}", i + 1),
                              fmt::format("{} (share standard error {:.2f} %)", plot::basin_attractor_label(map, i),
                                          100.0 * map.attractors[i].share_standard_error)});
  report.summary.push_back({"basin-boundary fraction", fmt::format("{:.4f}", map.boundary_fraction)});
  std::vector<plot::Figure> figures;
  if (def.x.count >= 2 && def.y.count >= 2) figures.push_back(plot::basin_map_figure(file.machine, def, map));
  else w.warnings.push_back("no basin-map figure: it needs at least two cells along each axis");
  report.warnings = w.warnings;
  write_figures_and_report(dir, figures, out.plot, std::move(report), w);
  return w;
}

}  // namespace vibroimpact
