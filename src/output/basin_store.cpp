// SPDX-License-Identifier: MIT
#include "vibroimpact/output/basin_store.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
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

constexpr const char* kFormatLine = "# vibroimpact basin store, format 1";

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double number_of(const json& j) { return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>(); }

RegimeClass regime_of(const std::string& s) {
  for (RegimeClass c : {RegimeClass::Periodic, RegimeClass::QuasiPeriodic, RegimeClass::Chaotic, RegimeClass::NoImpacts,
                        RegimeClass::Diverged, RegimeClass::Failed})
    if (s == to_string(c)) return c;
  throw std::runtime_error("unknown regime class " + s);
}

json cell_json(const BasinCell& c) {
  json strobe = json::array();
  for (const auto& p : c.stroboscope) strobe.push_back({number(p.w1), number(p.v1), number(p.w2), number(p.v2)});
  return json{{"regime", to_string(c.regime)},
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
  for (const auto& p : j.at("strobe")) {
    if (p.size() != 4) throw std::runtime_error("stroboscopic point size");
    c.stroboscope.push_back({number_of(p[0]), number_of(p[1]), number_of(p[2]), number_of(p[3])});
  }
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
  if (r.seeds) return json{{"type", "seeds"}, {"attractors", cells_json(r.seeds->attractors)}};
  return json{{"type", "row"}, {"row", r.row.value().row}, {"cells", cells_json(r.row->cells)}};
}

BasinRecord record_of(const json& j) {
  BasinRecord r;
  const std::string type = j.at("type").get<std::string>();
  if (type == "seeds") {
    r.seeds = BasinSeeds{cells_of(j.at("attractors"))};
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
  const std::string body = record_json(record).dump();
  return fmt::format("{} #{:016x}\n", body, fnv1a64(body));
}

bool parse_basin_record_line(std::string_view line, BasinRecord& record) {
  if (line.empty() || line.back() != '\n') return false;
  line.remove_suffix(1);
  if (line.size() < 19 || line[line.size() - 18] != ' ' || line[line.size() - 17] != '#') return false;
  const std::string_view body = line.substr(0, line.size() - 18);
  if (fmt::format("{:016x}", fnv1a64(body)) != line.substr(line.size() - 16)) return false;
  try {
    record = record_of(json::parse(body));
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

BasinStore::BasinStore(fs::path file, int fd, int lock_fd, Durability durability)
    : file_(std::move(file)), fd_(fd), lock_fd_(lock_fd), durability_(durability) {}

BasinStore::BasinStore(BasinStore&& other) noexcept
    : file_(std::move(other.file_)),
      fd_(other.fd_),
      lock_fd_(other.lock_fd_),
      durability_(other.durability_),
      loaded_(std::move(other.loaded_)),
      report_(other.report_) {
  other.fd_ = -1;
  other.lock_fd_ = -1;
}

BasinStore::~BasinStore() {
  if (fd_ >= 0) ::close(fd_);
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

BasinStore BasinStore::create(const fs::path& file, const CaseFile& base, const BasinDefinition& def, bool overwrite,
                              Durability durability) {
  std::error_code ec;
  if (file.has_parent_path()) {
    fs::create_directories(file.parent_path(), ec);
    if (ec) throw OutputError(fmt::format("cannot create folder {}: {}", file.parent_path().string(), ec.message()));
  }
  LockGuard lock{lock_study(file)};  // lock first: the checks below are then not racing anyone
  if (fs::exists(file, ec) && !overwrite)
    throw InputError("basin_store.overwrite",
                     fmt::format("{} already holds a basin map: resume it to continue it, or overwrite it to "
                                 "start again",
                                 file.string()));
  replace_file(file, header_text(header_for(base, def)), durability == Durability::SyncEveryRecord);
  const int fd = open_for_append(file);
  BasinStore store(file, fd, lock.release(), durability);
  store.loaded_ = BasinResults::empty_for(def);
  return store;
}

BasinStore BasinStore::resume(const fs::path& file, const CaseFile& base, const BasinDefinition& def,
                              Durability durability) {
  std::error_code ec;
  if (!fs::exists(file, ec))
    throw InputError("basin_store.resume", fmt::format("there is no basin store {} to resume", file.string()));
  LockGuard lock{lock_study(file)};  // lock first: a map still being written is not read or cut
  const int fd = open_for_append(file);
  BasinStore store(file, fd, lock.release(), durability);
  const FileContent fc = read_file_content(file, kFormatLine);
  if (!fc.header)
    throw InputError("basin_store.resume",
                     fmt::format("{} has no valid basin-store header; start the map again, overwriting it", file.string()));
  const Header now = header_for(base, def);
  if (!same_case(*fc.header, now))
    throw InputError("basin_store.resume",
                     fmt::format("refused: {} was started with a different case: {}", file.string(),
                                 describe_differences(fc.header->case_lines, now.case_lines)));
  if (fc.header->study_hash != now.study_hash)
    throw InputError("basin_store.resume",
                     fmt::format("refused: {} was started with a different basin map (plane, grid, range or "
                                 "options): {}",
                                 file.string(), describe_differences(fc.header->study_lines, now.study_lines)));
  SweepStoreReadReport report;
  BasinResults loaded = parse_records(fc, def, report);
  if (fc.torn_tail && ::ftruncate(store.fd_, static_cast<off_t>(fc.valid_bytes)) != 0)
    throw OutputError(fmt::format("cannot cut the torn last line of {}: {}", file.string(), std::strerror(errno)));
  store.loaded_ = std::move(loaded);
  store.report_ = report;
  return store;
}

BasinResults BasinStore::read(const fs::path& file, const BasinDefinition& def, SweepStoreReadReport* report) {
  const FileContent fc = read_file_content(file, kFormatLine);
  if (!fc.header) throw InputError(fmt::format("{} is not a basin store (no valid header)", file.string()));
  if (fc.header->study_hash != fnv1a64(basin_definition_text(def)))
    throw InputError(fmt::format("{} holds a different basin map", file.string()));
  SweepStoreReadReport r;
  BasinResults results = parse_records(fc, def, r);
  if (report) *report = r;
  return results;
}

void BasinStore::append(const BasinRecord& record) {
  const std::string line = basin_record_line(record);
  {
    std::lock_guard lock(mutex_);
    write_all(fd_, line, file_);
  }
  if (durability_ == Durability::SyncEveryRecord && ::fdatasync(fd_) != 0)
    throw OutputError(fmt::format("cannot sync the basin store {}: {}", file_.string(), std::strerror(errno)));
}

}  // namespace vibroimpact
