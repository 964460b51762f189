// SPDX-License-Identifier: MIT
#include "vibroimpact/output/basin_store.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "store_file.hpp"
#include "vibroimpact/errors.hpp"

namespace vibroimpact {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace store_file;

constexpr const char* kFormatLine = "# vibroimpact basin store, format 2";

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double number_of(const json& j) { return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>(); }

RegimeClass regime_of(const std::string& s) {
  for (RegimeClass c : {RegimeClass::Periodic, RegimeClass::QuasiPeriodic, RegimeClass::Chaotic, RegimeClass::NoImpacts,
                        RegimeClass::Diverged, RegimeClass::Failed})
    if (s == to_string(c)) return c;
  throw std::runtime_error("unknown regime class " + s);
}

json points_json(const std::vector<StroboscopicPoint>& points) {
  json a = json::array();
  for (const auto& p : points) a.push_back({number(p.w1), number(p.v1), number(p.w2), number(p.v2)});
  return a;
}

std::vector<StroboscopicPoint> points_of(const json& j) {
  std::vector<StroboscopicPoint> points;
  for (const auto& p : j) {
    if (p.size() != 4) throw std::runtime_error("stroboscopic point size");
    points.push_back({number_of(p[0]), number_of(p[1]), number_of(p[2]), number_of(p[3])});
  }
  return points;
}

json cell_json(const BasinCell& c) {
  json strobe = points_json(c.stroboscope);
  json cell{{"regime", to_string(c.regime)},
              {"k", c.multiplicity},
              {"captured_by", c.captured_by},
              {"fmax_n", number(c.max_impact_force_n)},
              {"support_max_n", number(c.max_support_force_n)},
              {"frame_amplitude_m", number(c.frame_amplitude_m)},
              {"impacts_per_cycle", number(c.impacts_per_cycle)},
              {"residual", number(c.period_residual)},
              {"transient_periods", c.transient_periods},
              {"settled", c.settled},
              {"strobe", strobe}};
  if (!c.transient.empty()) cell["transient"] = points_json(c.transient);  // seed cells only
  return cell;
}

BasinCell cell_of(const json& j) {
  BasinCell c;
  c.regime = regime_of(j.at("regime").get<std::string>());
  c.multiplicity = j.at("k").get<int>();
  c.captured_by = j.at("captured_by").get<int>();
  c.max_impact_force_n = number_of(j.at("fmax_n"));
  c.max_support_force_n = number_of(j.at("support_max_n"));
  c.frame_amplitude_m = number_of(j.at("frame_amplitude_m"));
  c.impacts_per_cycle = number_of(j.at("impacts_per_cycle"));
  c.period_residual = number_of(j.at("residual"));
  c.transient_periods = j.at("transient_periods").get<int>();
  c.settled = j.at("settled").get<bool>();
  c.stroboscope = points_of(j.at("strobe"));
  if (j.contains("transient")) c.transient = points_of(j.at("transient"));
  return c;
}

json cells_json(const std::vector<BasinCell>& cells) {
  json a = json::array();
  for (const auto& c : cells) a.push_back(cell_json(c));
  return a;
}
std::vector<BasinCell> cells_of(const json& j) {
  std::vector<BasinCell> cells;
  for (const auto& c : j) cells.push_back(cell_of(c));
  return cells;
}

json record_json(const BasinRecord& r) {
  if (r.seeds) {
    json tracks = json::array();
    for (const KnownTrack& t : r.seeds->tracks) tracks.push_back({{"attractor", t.attractor}, {"points", points_json(t.points)}});
    return json{{"type", "seeds"}, {"attractors", cells_json(r.seeds->attractors)}, {"tracks", tracks}};
  }
  return json{{"type", "row"}, {"row", r.row.value().row}, {"cells", cells_json(r.row->cells)}};
}

BasinRecord record_of(const json& j) {
  BasinRecord r;
  const std::string type = j.at("type").get<std::string>();
  if (type == "seeds") {
    r.seeds = BasinSeeds{cells_of(j.at("attractors")), {}};
    for (const auto& t : j.at("tracks")) {
      const int attractor = t.at("attractor").get<int>();
      if (attractor < 0 || static_cast<std::size_t>(attractor) >= r.seeds->attractors.size())
        throw std::runtime_error("track of an unknown attractor");
      r.seeds->tracks.push_back({attractor, points_of(t.at("points"))});
    }
  } else if (type == "row") {
    r.row = BasinRow{j.at("row").get<std::size_t>(), cells_of(j.at("cells"))};
  } else {
    throw std::runtime_error("unknown record type " + type);
  }
  return r;
}

Header header_for(const CaseFile& base, const BasinDefinition& def) {
  Header h;
  h.format_line = kFormatLine;
  const std::string case_text = case_to_toml(base);
  const std::string study_text = basin_definition_text(def);
  h.case_hash = fnv1a64(case_text);
  h.study_hash = fnv1a64(study_text);
  h.points = def.y.count;
  h.case_lines = lines_of(case_text);
  h.study_lines = lines_of(study_text);
  return h;
}

/// The records of the file for `def`: the first valid seeds record, the first valid record of
/// each row that has x.count cells.
BasinResults parse_records(const FileContent& fc, const BasinDefinition& def, SweepStoreReadReport& report) {
  BasinResults results = BasinResults::empty_for(def);
  for (const auto& line : fc.record_lines) {
    BasinRecord r;
    if (!parse_basin_record_line(line, r)) {
      ++report.invalid_lines;
      continue;
    }
    if (r.seeds) {
      if (results.seeds) ++report.duplicates;
      else results.seeds = std::move(r.seeds), ++report.records;
      continue;
    }
    if (r.row->row >= results.rows.size() || r.row->cells.size() != def.x.count) {
      ++report.out_of_study;
    } else if (results.rows[r.row->row]) {
      ++report.duplicates;
    } else {
      const std::size_t iy = r.row->row;
      results.rows[iy] = std::move(r.row);
      ++report.records;
    }
  }
  report.torn_tail = fc.torn_tail;
  report.valid_bytes = fc.valid_bytes;
  return results;
}

}  // namespace

std::string basin_record_line(const BasinRecord& record) {
  return store_file::checksummed_line(record_json(record).dump());
}

bool parse_basin_record_line(std::string_view line, BasinRecord& record) {
  return store_file::parse_json_record_line(line, record, record_of);
}

const StoreKind kBasinStoreKind{
    .format_line = kFormatLine,
    .noun = "basin store",
    .exists_message = "{} already holds a basin map: resume it to continue it, or overwrite it to start again",
    .no_header_message = "{} has no valid basin-store header; start the map again, overwriting it",
    .other_case_message = "refused: {} was started with a different case: {}",
    .other_study_message = "refused: {} was started with a different basin map (plane, grid, range or options): {}",
    .other_definition_message = "{} holds a different basin map",
};

BasinStore::BasinStore(RecordFile records) : records_(std::move(records)) {}

BasinStore BasinStore::create(const fs::path& file, const CaseFile& base, const BasinDefinition& def, bool overwrite,
                              Durability durability) {
  BasinStore store(create_store_file(file, header_for(base, def), overwrite, durability, kBasinStoreKind));
  store.loaded_ = BasinResults::empty_for(def);
  return store;
}

BasinStore BasinStore::resume(const fs::path& file, const CaseFile& base, const BasinDefinition& def,
                              Durability durability) {
  ResumedStoreFile opened = resume_store_file(file, header_for(base, def), durability, kBasinStoreKind);
  BasinStore store(std::move(opened.file));
  store.loaded_ = parse_records(opened.content, def, store.report_);
  return store;
}

BasinResults BasinStore::read(const fs::path& file, const BasinDefinition& def, SweepStoreReadReport* report) {
  const FileContent fc = read_store_file(file, fnv1a64(basin_definition_text(def)), kBasinStoreKind);
  SweepStoreReadReport r;
  BasinResults results = parse_records(fc, def, r);
  if (report) *report = r;
  return results;
}

void BasinStore::append(const BasinRecord& record) { records_.append(basin_record_line(record)); }

void BasinStore::append_all(std::span<const BasinRecord> records) {
  std::string lines;
  for (const auto& r : records) lines += basin_record_line(r);
  records_.append(lines);
}

}  // namespace vibroimpact
