// SPDX-License-Identifier: MIT
#include "vibroimpact/output/sweep_store.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <sys/file.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <utility>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/atomic_file.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "store_file.hpp"

namespace vibroimpact {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kFormatLine = "# vibroimpact sweep store, format 1";
constexpr const char* kEndLine = "# end of header";

// ----- JSON of records (NaN <-> null, exact doubles) -----

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double number_of(const json& j) { return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>(); }

json numbers(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(number(x));
  return a;
}
std::vector<double> numbers_of(const json& j) {
  std::vector<double> v;
  for (const auto& x : j) v.push_back(number_of(x));
  return v;
}

RegimeClass regime_of(const std::string& s) {
  for (RegimeClass c : {RegimeClass::Periodic, RegimeClass::QuasiPeriodic, RegimeClass::Chaotic, RegimeClass::NoImpacts,
                        RegimeClass::Diverged, RegimeClass::Failed})
    if (s == to_string(c)) return c;
  throw std::runtime_error("unknown regime class " + s);
}

const char* mode_name(ContactMode m) {
  switch (m) {
    case ContactMode::Separated: return "separated";
    case ContactMode::Pressing: return "pressing";
    case ContactMode::Sticking: return "sticking";
  }
  return "separated";
}
ContactMode mode_of(const std::string& s) {
  if (s == "pressing") return ContactMode::Pressing;
  if (s == "sticking") return ContactMode::Sticking;
  if (s == "separated") return ContactMode::Separated;
  throw std::runtime_error("unknown contact mode " + s);
}

json state_json(const MachineState& s);
MachineState state_of(const json& j);

json attractor_json(const SweepAttractor& a) {
  json j{{"regime", to_string(a.regime)},
              {"k", a.multiplicity},
              {"basin_share", number(a.basin_share)},
              {"starts_reached", a.starts_reached},
              {"impacts_per_cycle", number(a.impacts_per_cycle)},
              {"fmax_n", number(a.max_impact_force_n)},
              {"support_max_n", number(a.max_support_force_n)},
              {"frame_amplitude_m", number(a.frame_amplitude_m)},
              {"load_amplitude_m", number(a.load_amplitude_m)},
              {"mean_impact_velocity_mps", number(a.mean_impact_velocity_mps)},
              {"sigma", number(a.sigma)},
              {"sigma_reference", a.sigma_reference},
              {"method", a.method},
              {"transient_periods", a.transient_periods},
              {"settled", a.settled},
              {"strobe_w1_m", numbers(a.stroboscope_w1_m)},
              {"lyapunov_per_s", number(a.largest_lyapunov_per_s)}};
  if (a.end_state) j["end"] = state_json(*a.end_state);  // a neighbour's seed
  return j;
}

SweepAttractor attractor_of(const json& j) {
  SweepAttractor a;
  a.regime = regime_of(j.at("regime").get<std::string>());
  a.multiplicity = j.at("k").get<int>();
  a.basin_share = number_of(j.at("basin_share"));
  a.starts_reached = j.at("starts_reached").get<int>();
  a.impacts_per_cycle = number_of(j.at("impacts_per_cycle"));
  a.max_impact_force_n = number_of(j.at("fmax_n"));
  a.max_support_force_n = number_of(j.at("support_max_n"));
  a.frame_amplitude_m = number_of(j.at("frame_amplitude_m"));
  a.load_amplitude_m = number_of(j.at("load_amplitude_m"));
  a.mean_impact_velocity_mps = number_of(j.at("mean_impact_velocity_mps"));
  a.sigma = number_of(j.at("sigma"));
  a.sigma_reference = j.at("sigma_reference").get<std::string>();
  a.method = j.at("method").get<std::string>();
  a.transient_periods = j.at("transient_periods").get<int>();
  a.settled = j.at("settled").get<bool>();
  a.stroboscope_w1_m = numbers_of(j.at("strobe_w1_m"));
  if (j.contains("lyapunov_per_s")) a.largest_lyapunov_per_s = number_of(j.at("lyapunov_per_s"));  // not in old stores
  if (j.contains("end")) a.end_state = state_of(j.at("end"));
  return a;
}

json state_json(const MachineState& s) {
  json x = json::array();
  for (double v : s.x) x.push_back(number(v));
  return json{{"t", number(s.t_s)}, {"x", x}, {"mode", mode_name(s.mode)}, {"floor", s.mass_at_floor}};
}

MachineState state_of(const json& j) {
  MachineState s;
  s.t_s = number_of(j.at("t"));
  const auto& x = j.at("x");
  if (x.size() != s.x.size()) throw std::runtime_error("state size");
  for (std::size_t i = 0; i < s.x.size(); ++i) s.x[i] = number_of(x[i]);
  s.mode = mode_of(j.at("mode").get<std::string>());
  s.mass_at_floor = j.at("floor").get<bool>();
  return s;
}

json coverage_json(const SearchCoverage& c) {
  return json{{"random_starts", c.random_starts},       {"stated_share", number(c.stated_share)},
              {"miss_probability", number(c.miss_probability)}, {"singletons", c.singletons},
              {"unseen_share", number(c.unseen_share_estimate)}, {"share_found_at_95", number(c.share_found_at_95)},
              {"continuation_only", c.found_by_continuation_only}};
}

/// Stores written before the coverage was kept lack it: they read as no random starts.
SearchCoverage coverage_of(const json& point) {
  SearchCoverage c;
  if (!point.contains("coverage")) return c;
  const json& j = point.at("coverage");
  c.random_starts = j.at("random_starts").get<int>();
  c.stated_share = number_of(j.at("stated_share"));
  c.miss_probability = number_of(j.at("miss_probability"));
  c.singletons = j.at("singletons").get<int>();
  c.unseen_share_estimate = number_of(j.at("unseen_share"));
  c.share_found_at_95 = number_of(j.at("share_found_at_95"));
  c.found_by_continuation_only = j.at("continuation_only").get<int>();
  return c;
}

json record_json(const SweepRecord& r) {
  if (r.point) {
    const SweepPointResult& p = *r.point;
    json a = json::array();
    for (const auto& at : p.attractors) a.push_back(attractor_json(at));
    json j{{"type", "point"},
           {"index", p.index},
           {"values", numbers(p.values)},
           {"harmonic_force_n", p.harmonic_force_n ? number(*p.harmonic_force_n) : json(nullptr)},
           {"note", p.note},
           {"coverage", coverage_json(p.coverage)},
           {"attractors", a}};
    if (p.harmonic_state) j["harmonic_state"] = state_json(*p.harmonic_state);
    return j;
  }
  const BifurcationStep& s = r.step.value();
  return json{{"type", "step"},
              {"direction", to_string(s.direction)},
              {"step", s.step},
              {"value_index", s.value_index},
              {"value", number(s.value)},
              {"regime", to_string(s.regime)},
              {"k", s.multiplicity},
              {"strobe_w1_m", numbers(s.stroboscope_w1_m)},
              {"impact_peaks_n", numbers(s.impact_peaks_n)},
              {"impact_velocities_mps", numbers(s.impact_velocities_mps)},
              {"fmax_n", number(s.max_impact_force_n)},
              {"frame_amplitude_m", number(s.frame_amplitude_m)},
              {"transient_periods", s.transient_periods},
              {"end", state_json(s.end_state)}};
}

SweepRecord record_of(const json& j) {
  SweepRecord r;
  const std::string type = j.at("type").get<std::string>();
  if (type == "point") {
    SweepPointResult p;
    p.index = j.at("index").get<std::size_t>();
    p.values = numbers_of(j.at("values"));
    if (!j.at("harmonic_force_n").is_null()) p.harmonic_force_n = j.at("harmonic_force_n").get<double>();
    p.note = j.at("note").get<std::string>();
    p.coverage = coverage_of(j);
    for (const auto& a : j.at("attractors")) p.attractors.push_back(attractor_of(a));
    if (j.contains("harmonic_state")) p.harmonic_state = state_of(j.at("harmonic_state"));
    r.point = std::move(p);
  } else if (type == "step") {
    BifurcationStep s;
    const std::string d = j.at("direction").get<std::string>();
    if (d != "up" && d != "down") throw std::runtime_error("direction");
    s.direction = d == "up" ? BranchDirection::Up : BranchDirection::Down;
    s.step = j.at("step").get<std::size_t>();
    s.value_index = j.at("value_index").get<std::size_t>();
    s.value = number_of(j.at("value"));
    s.regime = regime_of(j.at("regime").get<std::string>());
    s.multiplicity = j.at("k").get<int>();
    s.stroboscope_w1_m = numbers_of(j.at("strobe_w1_m"));
    s.impact_peaks_n = numbers_of(j.at("impact_peaks_n"));
    s.impact_velocities_mps = numbers_of(j.at("impact_velocities_mps"));
    s.max_impact_force_n = number_of(j.at("fmax_n"));
    s.frame_amplitude_m = number_of(j.at("frame_amplitude_m"));
    s.transient_periods = j.at("transient_periods").get<int>();
    s.end_state = state_of(j.at("end"));
    r.step = std::move(s);
  } else {
    throw std::runtime_error("unknown record type " + type);
  }
  return r;
}

}  // namespace

// ----- header (shared with the basin store: store_file.hpp) -----
namespace store_file {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

}  // namespace store_file

namespace {

using namespace store_file;

Header header_for(const CaseFile& base, const SweepDefinition& def) {
  Header h;
  h.format_line = kFormatLine;
  const std::string case_text = case_to_toml(base);
  const std::string study_text = sweep_definition_text(def);
  h.case_hash = fnv1a64(case_text);
  h.study_hash = fnv1a64(study_text);
  h.points = def.point_count();
  for (const auto& a : def.axes) h.vary.push_back(a.spec);
  h.case_lines = lines_of(case_text);
  h.study_lines = lines_of(study_text);
  return h;
}

}  // namespace

namespace store_file {

std::string header_text(const Header& h) {
  std::string s = h.format_line + "\n";
  s += fmt::format("# case_hash {:016x}\n# study_hash {:016x}\n# points {}\n", h.case_hash, h.study_hash, h.points);
  for (const auto& v : h.vary) s += "# vary " + v + "\n";
  for (const auto& l : h.case_lines) s += "# case | " + l + "\n";
  for (const auto& l : h.study_lines) s += "# study | " + l + "\n";
  s += std::string(kEndLine) + "\n";
  return s;
}

bool parse_unsigned(std::string_view text, int base, std::uint64_t& out) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out, base);
  return ec == std::errc() && end == text.data() + text.size();
}

FileContent read_file_content(const fs::path& file, std::string_view format_line) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(fmt::format("cannot read the store {}", file.string()));
  std::string all{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  FileContent fc;
  std::size_t pos = 0;
  bool in_header = true;
  Header h;
  bool saw_format = false, saw_end = false;
  while (pos < all.size()) {
    const std::size_t nl = all.find('\n', pos);
    if (nl == std::string::npos) {
      fc.torn_tail = true;
      break;
    }
    const std::string_view line(all.data() + pos, nl - pos);
    if (in_header) {
      if (!saw_format) {
        if (line != format_line) break;
        h.format_line = std::string(format_line);
        saw_format = true;
      } else if (line == kEndLine) {
        saw_end = true;
        in_header = false;
      } else if (line.starts_with("# case_hash ")) {
        if (!parse_unsigned(line.substr(12), 16, h.case_hash)) break;
      } else if (line.starts_with("# study_hash ")) {
        if (!parse_unsigned(line.substr(13), 16, h.study_hash)) break;
      } else if (line.starts_with("# points ")) {
        std::uint64_t n = 0;
        if (!parse_unsigned(line.substr(9), 10, n)) break;
        h.points = static_cast<std::size_t>(n);
      } else if (line.starts_with("# vary ")) {
        h.vary.emplace_back(line.substr(7));
      } else if (line.starts_with("# case | ")) {
        h.case_lines.emplace_back(line.substr(9));
      } else if (line.starts_with("# study | ")) {
        h.study_lines.emplace_back(line.substr(10));
      }
    } else {
      fc.record_lines.emplace_back(all.substr(pos, nl + 1 - pos));
    }
    pos = nl + 1;
    fc.valid_bytes = pos;
  }
  if (saw_format && saw_end) fc.header = std::move(h);
  return fc;
}

/// The case text without its comments (case_to_toml writes them as "  # ..."): the values.
std::vector<std::string> without_comments(const std::vector<std::string>& lines) {
  std::vector<std::string> out;
  for (const auto& l : lines) {
    if (l.starts_with("#")) continue;
    const auto at = l.rfind("  # ");
    out.push_back(at == std::string::npos ? l : l.substr(0, at));
  }
  return out;
}

/// Whether the stored case is the current one: the same text, or the same values with other
/// comments (a corrected doc line, e.g. solver.max_step's default, must not make a store
/// written before unresumable).
bool same_case(const Header& stored, const Header& now) {
  return stored.case_hash == now.case_hash || without_comments(stored.case_lines) == without_comments(now.case_lines);
}

/// The first few lines that differ between the stored and the current text.
std::string describe_differences(const std::vector<std::string>& was, const std::vector<std::string>& now) {
  std::vector<std::string> out;
  const std::size_t n = std::max(was.size(), now.size());
  for (std::size_t i = 0; i < n && out.size() < 4; ++i) {
    const std::string a = i < was.size() ? was[i] : "(nothing)";
    const std::string b = i < now.size() ? now[i] : "(nothing)";
    if (a != b) out.push_back(fmt::format("'{}' is now '{}'", a, b));
  }
  std::string s;
  for (std::size_t i = 0; i < out.size(); ++i) s += (i ? "; " : "") + out[i];
  return s;
}

}  // namespace store_file

namespace {

/// Parses the record lines into results for `def`.
SweepResults parse_records(const FileContent& fc, const SweepDefinition& def, SweepStoreReadReport& report) {
  SweepResults results = SweepResults::empty_for(def);
  std::map<std::size_t, BifurcationStep> up, down;
  const std::size_t branch_length = def.bifurcation.enabled ? def.axes.at(0).values.size() : 0;
  for (const auto& line : fc.record_lines) {
    SweepRecord r;
    if (!parse_sweep_record_line(line, r)) {
      ++report.invalid_lines;
      continue;
    }
    if (r.point) {
      const std::size_t p = r.point->index;
      if (p >= results.points.size() || r.point->values != def.point_values(p)) {
        ++report.out_of_study;
        continue;
      }
      if (results.points[p]) {
        ++report.duplicates;
        continue;
      }
      results.points[p] = std::move(*r.point);
      ++report.records;
    } else if (r.step) {
      auto& branch = r.step->direction == BranchDirection::Up ? up : down;
      if (r.step->step >= branch_length) {
        ++report.out_of_study;
        continue;
      }
      if (!branch.emplace(r.step->step, std::move(*r.step)).second) {
        ++report.duplicates;
        continue;
      }
      ++report.records;
    }
  }
  // A branch is a chain: keep its contiguous prefix 0, 1, 2, ...
  for (auto [map, out] : {std::pair{&up, &results.up}, std::pair{&down, &results.down}}) {
    for (std::size_t j = 0;; ++j) {
      auto it = map->find(j);
      if (it == map->end()) break;
      out->push_back(std::move(it->second));
    }
  }
  report.torn_tail = fc.torn_tail;
  report.valid_bytes = fc.valid_bytes;
  return results;
}

}  // namespace

namespace store_file {

void write_all(int fd, std::string_view data, const fs::path& file) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throw OutputError(fmt::format("cannot write the sweep store {}: {}", file.string(), std::strerror(errno)));
    }
    data.remove_prefix(static_cast<std::size_t>(n));
  }
}

void sync_directory(const fs::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

/// Opens the store for appending (the study's lock, lock_study(), is held by then).
int open_for_append(const fs::path& file) {
  const int fd = ::open(file.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0) throw OutputError(fmt::format("cannot open the sweep store {}: {}", file.string(), std::strerror(errno)));
  return fd;
}

/// Takes the study's exclusive lock, FILE.lock beside the store, before the store is looked
/// at: of two studies started at once on one folder exactly one gets it, and only the holder
/// checks, creates, resumes or writes the store. The lock file is never removed (removing it
/// would let a third study lock a new file while the first still holds the old one); the
/// lock ends with the process.
int lock_study(const fs::path& file) {
  const fs::path lock = file.string() + ".lock";
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    throw OutputError(fmt::format("cannot create the study lock {}: {}", lock.string(), std::strerror(errno)));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    ::close(fd);
    if (error == EWOULDBLOCK)
      throw InputError(fmt::format(
          "{} is being written by another running study; wait for it or use another output folder", file.string()));
    throw OutputError(fmt::format("cannot lock {}: {}", lock.string(), std::strerror(error)));
  }
  return fd;
}

namespace {
/// A temporary name beside `file` no other process uses: FILE.tmp.PID.COUNTER.
fs::path unique_temporary(const fs::path& file) {
  static std::atomic<unsigned> counter{0};
  return file.string() + fmt::format(".tmp.{}.{}", ::getpid(), counter.fetch_add(1));
}
}  // namespace

void replace_file(const fs::path& file, std::string_view text, bool sync) {
  std::error_code ec;
  const fs::path tmp = unique_temporary(file);
  {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) throw OutputError(fmt::format("cannot create {}: {}", tmp.string(), std::strerror(errno)));
    try {
      write_all(fd, text, tmp);
    } catch (...) {
      ::close(fd);
      fs::remove(tmp, ec);
      throw;
    }
    if (sync) ::fsync(fd);
    ::close(fd);
  }
  fs::rename(tmp, file, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw OutputError(fmt::format("cannot rename {} to {}: {}", tmp.string(), file.string(), ec.message()));
  }
  if (sync) sync_directory(file.parent_path());
}

}  // namespace store_file

std::uint64_t fnv1a64(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string sweep_record_line(const SweepRecord& record) {
  return store_file::checksummed_line(record_json(record).dump());
}

bool parse_sweep_record_line(std::string_view line, SweepRecord& record) {
  return store_file::parse_json_record_line(line, record, record_of);
}

const StoreKind kSweepStoreKind{
    .format_line = kFormatLine,
    .noun = "sweep store",
    .exists_message = "{} already holds a study: resume it to continue it, or create the store with overwrite to "
                      "discard it and start again",
    .no_header_message = "{} has no valid sweep-store header; start the study again, overwriting it",
    .other_case_message = "refused: {} was started with a different case (the case file or an override changed): {}. "
                          "Resume with the case it was started with, or start a new study (another folder, or "
                          "overwrite this one)",
    .other_study_message = "refused: {} was started with a different study definition (the axes or analysis options "
                           "changed): {}. Resume with the options it was started with, or start a new study",
    .other_definition_message = "{} holds a different study definition",
};

SweepStore::SweepStore(RecordFile records) : records_(std::move(records)) {}

SweepStore SweepStore::create(const fs::path& file, const CaseFile& base, const SweepDefinition& def, bool overwrite,
                              Durability durability) {
  SweepStore store(create_store_file(file, header_for(base, def), overwrite, durability, kSweepStoreKind));
  store.loaded_ = SweepResults::empty_for(def);
  return store;
}

SweepStore SweepStore::resume(const fs::path& file, const CaseFile& base, const SweepDefinition& def,
                              Durability durability) {
  ResumedStoreFile opened = resume_store_file(file, header_for(base, def), durability, kSweepStoreKind);
  SweepStore store(std::move(opened.file));
  store.loaded_ = parse_records(opened.content, def, store.report_);
  return store;
}

SweepResults SweepStore::read(const fs::path& file, const SweepDefinition& def, SweepStoreReadReport* report) {
  const FileContent fc = read_store_file(file, fnv1a64(sweep_definition_text(def)), kSweepStoreKind);
  SweepStoreReadReport r;
  SweepResults results = parse_records(fc, def, r);
  if (report) *report = r;
  return results;
}

void SweepStore::append(const SweepRecord& record) { records_.append(sweep_record_line(record)); }

void SweepStore::append_all(std::span<const SweepRecord> records) {
  std::string lines;
  for (const auto& r : records) lines += sweep_record_line(r);
  records_.append(lines);
}

}  // namespace vibroimpact
