// SPDX-License-Identifier: MIT
#include "vibroimpact/output/continuation_store.hpp"

#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "store_file.hpp"
#include "vibroimpact/errors.hpp"

namespace vibroimpact {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace store_file;

constexpr const char* kFormatLine = "# vibroimpact continuation store, format 1";

// ----- exact doubles: shortest round trip, non-finite values as strings -----

json number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}
double number_of(const json& j) {
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
    if (s == "inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
    throw std::runtime_error("not a number: " + s);
  }
  return j.get<double>();
}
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

int mode_code(ContactMode m) { return static_cast<int>(m); }
ContactMode mode_of(int code) {
  if (code < 0 || code > static_cast<int>(ContactMode::Sticking)) throw std::runtime_error("contact mode");
  return static_cast<ContactMode>(code);
}

json state_json(const MachineState& s) {
  json x = json::array();
  for (double v : s.x) x.push_back(number(v));
  return json{{"t", number(s.t_s)}, {"x", x}, {"mode", mode_code(s.mode)}, {"floor", s.mass_at_floor}};
}
MachineState state_of(const json& j) {
  MachineState s;
  s.t_s = number_of(j.at("t"));
  const auto& x = j.at("x");
  if (x.size() != s.x.size()) throw std::runtime_error("state size");
  for (std::size_t i = 0; i < s.x.size(); ++i) s.x[i] = number_of(x[i]);
  s.mode = mode_of(j.at("mode").get<int>());
  s.mass_at_floor = j.at("floor").get<bool>();
  return s;
}

json events_json(const OrbitEvents& e) {
  return json{{"impacts", e.impacts},
              {"stage_switches", e.stage_switches},
              {"stick_releases", e.stick_releases},
              {"fmax_n", number(e.max_contact_force_n)},
              {"support_max_n", number(e.max_support_force_n)},
              {"min_impact_velocity_mps", number(e.min_impact_velocity_mps)},
              {"min_stage_speed_mps", number(e.min_stage_speed_mps)},
              {"max_stage_reach_m", number(e.max_stage_reach_m)}};
}
OrbitEvents events_of(const json& j) {
  OrbitEvents e;
  e.impacts = j.at("impacts").get<int>();
  e.stage_switches = j.at("stage_switches").get<int>();
  e.stick_releases = j.at("stick_releases").get<int>();
  e.max_contact_force_n = number_of(j.at("fmax_n"));
  e.max_support_force_n = number_of(j.at("support_max_n"));
  e.min_impact_velocity_mps = number_of(j.at("min_impact_velocity_mps"));
  e.min_stage_speed_mps = number_of(j.at("min_stage_speed_mps"));
  e.max_stage_reach_m = number_of(j.at("max_stage_reach_m"));
  return e;
}

/// The orbit as the continuation returns it (the stroboscopic points are not part of a
/// continued orbit: continue_orbit leaves them empty).
json orbit_json(const PeriodicOrbit& o) {
  json mu = json::array();
  for (const auto& m : o.floquet_multipliers) mu.push_back({number(m.real()), number(m.imag())});
  const auto rows = o.monodromy.rows(), cols = o.monodromy.cols();
  std::vector<double> monodromy;
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j) monodromy.push_back(o.monodromy(i, j));
  return json{{"converged", o.converged},
              {"k", o.multiplicity},
              {"iterations", o.iterations},
              {"periods_simulated", o.periods_simulated},
              {"residual", number(o.residual)},
              {"state", state_json(o.state)},
              {"monodromy_rows", rows},
              {"monodromy", numbers(monodromy)},
              {"multipliers", mu},
              {"max_modulus", number(o.max_multiplier_modulus)},
              {"stable", o.stable},
              {"events", events_json(o.events)},
              {"message", o.message}};
}
PeriodicOrbit orbit_of(const json& j) {
  PeriodicOrbit o;
  o.converged = j.at("converged").get<bool>();
  o.multiplicity = j.at("k").get<int>();
  o.iterations = j.at("iterations").get<int>();
  o.periods_simulated = j.at("periods_simulated").get<int>();
  o.residual = number_of(j.at("residual"));
  o.state = state_of(j.at("state"));
  const auto rows = j.at("monodromy_rows").get<Eigen::Index>();
  const std::vector<double> m = numbers_of(j.at("monodromy"));
  if (rows < 0 || static_cast<std::size_t>(rows * rows) != m.size()) throw std::runtime_error("monodromy size");
  o.monodromy.resize(rows, rows);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index c = 0; c < rows; ++c) o.monodromy(i, c) = m[static_cast<std::size_t>(i * rows + c)];
  for (const auto& mu : j.at("multipliers")) {
    if (mu.size() != 2) throw std::runtime_error("multiplier");
    o.floquet_multipliers.emplace_back(number_of(mu[0]), number_of(mu[1]));
  }
  o.max_multiplier_modulus = number_of(j.at("max_modulus"));
  o.stable = j.at("stable").get<bool>();
  o.events = events_of(j.at("events"));
  o.message = j.at("message").get<std::string>();
  return o;
}

BifurcationKind kind_of(const std::string& s) {
  for (BifurcationKind k : {BifurcationKind::Fold, BifurcationKind::BranchPoint, BifurcationKind::PeriodDoubling,
                            BifurcationKind::NeimarkSacker, BifurcationKind::Grazing})
    if (s == to_string(k)) return k;
  throw std::runtime_error("unknown bifurcation " + s);
}

json bifurcation_json(const BifurcationPoint& b) {
  return json{{"kind", to_string(b.kind)},
              {"parameter", number(b.parameter)},
              {"uncertainty", number(b.uncertainty)},
              {"orbit", orbit_json(b.orbit)},
              {"detail", b.detail}};
}
BifurcationPoint bifurcation_of(const json& j) {
  BifurcationPoint b;
  b.kind = kind_of(j.at("kind").get<std::string>());
  b.parameter = number_of(j.at("parameter"));
  b.uncertainty = number_of(j.at("uncertainty"));
  b.orbit = orbit_of(j.at("orbit"));
  b.detail = j.at("detail").get<std::string>();
  return b;
}

json continuation_state_json(const ContinuationState& s) {
  return json{{"u", numbers(s.unknowns)},
              {"tangent", numbers(s.tangent)},
              {"fold_test", number(s.fold_test)},
              {"flip_test", number(s.flip_test)},
              {"outside", s.multipliers_outside},
              {"complex_outside", s.complex_outside},
              {"next_step", number(s.next_step)},
              {"solves", s.solves},
              {"template", state_json(s.templ)}};
}
ContinuationState continuation_state_of(const json& j) {
  ContinuationState s;
  s.unknowns = numbers_of(j.at("u"));
  s.tangent = numbers_of(j.at("tangent"));
  s.fold_test = number_of(j.at("fold_test"));
  s.flip_test = number_of(j.at("flip_test"));
  s.multipliers_outside = j.at("outside").get<int>();
  s.complex_outside = j.at("complex_outside").get<int>();
  s.next_step = number_of(j.at("next_step"));
  s.solves = j.at("solves").get<int>();
  s.templ = state_of(j.at("template"));
  return s;
}

json record_json(const ContinuationRecord& r) {
  if (r.end) return json{{"type", "end"}, {"stop_reason", r.end->stop_reason}, {"orbits_computed", r.end->orbits_computed}};
  const ContinuationCheckpoint& c = r.point.value();
  json bifurcations = json::array();
  for (const auto& b : c.bifurcations) bifurcations.push_back(bifurcation_json(b));
  return json{{"type", "point"},
              {"index", r.index},
              {"parameter", number(c.point.parameter)},
              {"step", number(c.point.step)},
              {"orbit", orbit_json(c.point.orbit)},
              {"bifurcations", bifurcations},
              {"state", continuation_state_json(c.state)}};
}

ContinuationRecord record_of(const json& j) {
  ContinuationRecord r;
  const std::string type = j.at("type").get<std::string>();
  if (type == "end") {
    r.end = ContinuationEnd{j.at("stop_reason").get<std::string>(), j.at("orbits_computed").get<int>()};
  } else if (type == "point") {
    ContinuationCheckpoint c;
    r.index = j.at("index").get<std::size_t>();
    c.point.parameter = number_of(j.at("parameter"));
    c.point.step = number_of(j.at("step"));
    c.point.orbit = orbit_of(j.at("orbit"));
    for (const auto& b : j.at("bifurcations")) c.bifurcations.push_back(bifurcation_of(b));
    c.state = continuation_state_of(j.at("state"));
    r.point = std::move(c);
  } else {
    throw std::runtime_error("unknown record type " + type);
  }
  return r;
}

Header header_for(const CaseFile& base, const std::string& definition_text, std::size_t max_points) {
  Header h;
  h.format_line = kFormatLine;
  const std::string case_text = case_to_toml(base);
  h.case_hash = fnv1a64(case_text);
  h.study_hash = fnv1a64(definition_text);
  h.points = max_points;
  h.case_lines = lines_of(case_text);
  h.study_lines = lines_of(definition_text);
  return h;
}

/// The contiguous run of points 0, 1, ... (the first valid record of each index) and the
/// first valid end record. An end record counts only after the points it ended.
ContinuationStoreContent parse_records(const FileContent& fc, SweepStoreReadReport& report) {
  ContinuationStoreContent content;
  std::map<std::size_t, ContinuationCheckpoint> points;
  for (const auto& line : fc.record_lines) {
    ContinuationRecord r;
    if (!parse_continuation_record_line(line, r)) {
      ++report.invalid_lines;
      continue;
    }
    if (r.end) {
      if (content.end) ++report.duplicates;
      else content.end = std::move(r.end), ++report.records;
    } else if (!points.emplace(r.index, std::move(*r.point)).second) {
      ++report.duplicates;
    } else {
      ++report.records;
    }
  }
  for (std::size_t i = 0;; ++i) {
    auto it = points.find(i);
    if (it == points.end()) break;
    content.points.push_back(std::move(it->second));
  }
  report.out_of_study += points.size() - content.points.size();
  if (content.points.empty()) content.end.reset();
  report.torn_tail = fc.torn_tail;
  report.valid_bytes = fc.valid_bytes;
  return content;
}

}  // namespace

std::string continuation_definition_text(const ContinuationOptions& o, const MachineState& start) {
  const ShootingOptions& s = o.shooting;
  const SolverOptions& v = s.solver;
  std::string t = "# the continuation (exact values, SI)\n";
  t += fmt::format("key = {}\nfrom = {}\nto = {}\nk = {}\n", o.key, o.from, o.to, o.multiplicity);
  t += fmt::format("initial_step = {}\nmin_step = {}\nmax_step = {}\nmax_points = {}\n", o.initial_step, o.min_step,
                   o.max_step, o.max_points);
  t += fmt::format("max_corrector_iterations = {}\nlocation_tolerance = {}\n", o.max_corrector_iterations,
                   o.location_tolerance);
  t += fmt::format("shooting.jacobian = {}\nshooting.max_iterations = {}\nshooting.tolerance = {}\n",
                   s.jacobian == JacobianMethod::Variational ? "variational" : "finite_difference", s.max_iterations,
                   s.tolerance);
  t += fmt::format("shooting.relative_perturbation = {}\nshooting.max_step = {}\n", s.relative_perturbation,
                   s.max_step);
  t += fmt::format("solver = {} {} {} {} {} {} {} {} {}\n", static_cast<int>(v.method), v.relative_tolerance,
                   v.absolute_tolerance_m, v.max_step_s, v.rk4_step_s, v.min_step_s, v.max_steps,
                   v.guard_samples_per_step, v.divergence_bound_m);
  t += fmt::format("start = {} {} {} {} {} {} {} {} {}\n", start.t_s, start.x[0], start.x[1], start.x[2], start.x[3],
                   start.x[4], start.x[5], static_cast<int>(start.mode), start.mass_at_floor ? 1 : 0);
  return t;
}

std::string continuation_record_line(const ContinuationRecord& record) {
  return store_file::checksummed_line(record_json(record).dump());
}

bool parse_continuation_record_line(std::string_view line, ContinuationRecord& record) {
  return store_file::parse_json_record_line(line, record, record_of);
}

const StoreKind kContinuationStoreKind{
    .format_line = kFormatLine,
    .noun = "continuation store",
    .exists_message = "{} already holds a continuation: resume it to continue it, or overwrite it to start again",
    .no_header_message = "{} has no valid continuation-store header; start again, overwriting it",
    .other_case_message = "refused: {} was started with a different case: {}",
    .other_study_message = "refused: {} was started with a different continuation (parameter range, k, options or "
                           "start): {}",
    .other_definition_message = "{} holds a different continuation",
};

ContinuationStore::ContinuationStore(RecordFile records) : records_(std::move(records)) {}

ContinuationStore ContinuationStore::create(const fs::path& file, const CaseFile& base,
                                            const std::string& definition_text, std::size_t max_points, bool overwrite,
                                            Durability durability) {
  return ContinuationStore(create_store_file(file, header_for(base, definition_text, max_points), overwrite,
                                             durability, kContinuationStoreKind));
}

ContinuationStore ContinuationStore::resume(const fs::path& file, const CaseFile& base,
                                            const std::string& definition_text, std::size_t max_points,
                                            Durability durability) {
  ResumedStoreFile opened = resume_store_file(file, header_for(base, definition_text, max_points), durability,
                                              kContinuationStoreKind);
  ContinuationStore store(std::move(opened.file));
  store.loaded_ = parse_records(opened.content, store.report_);
  return store;
}

ContinuationStoreContent ContinuationStore::read(const fs::path& file, const std::string& definition_text,
                                                 SweepStoreReadReport* report) {
  const FileContent fc = read_store_file(file, fnv1a64(definition_text), kContinuationStoreKind);
  SweepStoreReadReport r;
  ContinuationStoreContent content = parse_records(fc, r);
  if (report) *report = r;
  return content;
}

void ContinuationStore::append(const ContinuationRecord& record) { records_.append(continuation_record_line(record)); }

}  // namespace vibroimpact
