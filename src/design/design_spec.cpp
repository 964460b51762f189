// SPDX-License-Identifier: MIT
#include "vibroimpact/design/design_spec.hpp"

#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/formats/case_keys.hpp"
#include "vibroimpact/formats/key_suggestion.hpp"
#include "vibroimpact/formats/units.hpp"

namespace vibroimpact {
namespace {

using namespace dimensions;

long line_of(const toml::node& n) { return static_cast<long>(n.source().begin.line); }

constexpr Dimension kStress{1, -1, -2};          // Pa
constexpr Dimension kStressPerForce{0, -2, 0};   // Pa/N

/// A number that is a force (N) or a stress (Pa), or a bare number (either, in SI).
struct ForceOrStress {
  double value = 0.0;
  std::optional<bool> is_stress;  // unset: bare number
  long line = 0;
};

struct FatigueEntry {
  BasquinCurve curve;
  bool given = false;
  bool stress_per_load_given = false;
  std::map<std::string, ForceOrStress> ranges;  // reference_range, endurance_range, ultimate_mean
  long line = 0;
};

class SpecParser {
 public:
  SpecParser(std::string source, const Case& c) : source_(std::move(source)), case_(c) {}

  [[noreturn]] void fail(long line, const std::string& key, const std::string& why) const {
    throw CaseFileError(source_, line, key, why);
  }

  double number(const toml::node& n, const std::string& key, const Dimension& dim) const {
    if (const auto* s = n.as_string()) {
      try {
        return parse_value_as(s->get(), dim);
      } catch (const InputError& e) {
        fail(line_of(n), key, e.what());
      }
    }
    if (const auto v = n.value<double>()) return *v;
    fail(line_of(n), key, fmt::format("expected a number or a quantity string in {}", si_unit(dim).empty() ? "1" : si_unit(dim)));
  }
  int integer(const toml::node& n, const std::string& key) const {
    if (const auto* i = n.as_integer()) return static_cast<int>(i->get());
    if (const auto* d = n.as_floating_point(); d && d->get() == std::floor(d->get())) return static_cast<int>(d->get());
    fail(line_of(n), key, "expected an integer");
  }
  bool boolean(const toml::node& n, const std::string& key) const {
    if (const auto* b = n.as_boolean()) return b->get();
    fail(line_of(n), key, "expected true or false");
  }
  std::string text(const toml::node& n, const std::string& key) const {
    if (const auto* s = n.as_string()) return s->get();
    fail(line_of(n), key, "expected a string");
  }
  ForceOrStress force_or_stress(const toml::node& n, const std::string& key) const {
    ForceOrStress r;
    r.line = line_of(n);
    if (const auto* s = n.as_string()) {
      Quantity q;
      try {
        q = parse_quantity(s->get());
      } catch (const InputError& e) {
        fail(r.line, key, e.what());
      }
      if (q.dimension.same_as(kForce)) r.is_stress = false;
      else if (q.dimension.same_as(kStress)) r.is_stress = true;
      else if (!q.dimension.same_as(kDimensionless))
        fail(r.line, key, fmt::format("\"{}\" has dimension {}, expected a force (N) or a stress (Pa)", s->get(),
                                      dimension_name(q.dimension)));
      r.value = q.value;
      return r;
    }
    r.value = number(n, key, kDimensionless);
    return r;
  }

  const std::string& source() const { return source_; }
  const Case& design_case() const { return case_; }

 private:
  std::string source_;
  const Case& case_;
};

using Setter = std::function<void(DesignSpec&, const toml::node&, const SpecParser&, const std::string& key)>;

/// The envelope keys, shared by [envelope] and [design.envelope].
std::vector<std::pair<std::string, std::function<void(OperatingEnvelope&, const toml::node&, const SpecParser&, const std::string&)>>>
envelope_fields() {
  using E = OperatingEnvelope;
  using F = std::function<void(E&, const toml::node&, const SpecParser&, const std::string&)>;
  return {
      {"min_mass", F([](E& e, const toml::node& n, const SpecParser& p, const std::string& k) { e.min_mass_kg = p.number(n, k, dimensions::kMass); })},
      {"max_mass", F([](E& e, const toml::node& n, const SpecParser& p, const std::string& k) { e.max_mass_kg = p.number(n, k, dimensions::kMass); })},
      {"mass_points", F([](E& e, const toml::node& n, const SpecParser& p, const std::string& k) { e.mass_points = p.integer(n, k); })},
      {"frequency_tolerance", F([](E& e, const toml::node& n, const SpecParser& p, const std::string& k) {
         e.frequency_tolerance_hz = p.number(n, k, kFrequency);
       })},
      {"frequency_points", F([](E& e, const toml::node& n, const SpecParser& p, const std::string& k) { e.frequency_points = p.integer(n, k); })},
      {"contact_stiffness_spread", F([](E& e, const toml::node& n, const SpecParser& p, const std::string& k) {
         e.contact_stiffness_spread = p.number(n, k, kDimensionless);
       })},
      {"contact_stiffness_points", F([](E& e, const toml::node& n, const SpecParser& p, const std::string& k) {
         e.contact_stiffness_points = p.integer(n, k);
       })},
      {"contact_damping_spread", F([](E& e, const toml::node& n, const SpecParser& p, const std::string& k) {
         e.contact_damping_spread = p.number(n, k, kDimensionless);
       })},
      {"contact_damping_points", F([](E& e, const toml::node& n, const SpecParser& p, const std::string& k) {
         e.contact_damping_points = p.integer(n, k);
       })},
  };
}

/// Every key but the envelope's, design.envelope.* and design.variable.
std::map<std::string, Setter> spec_fields() {
  std::map<std::string, Setter> f;
  auto add = [&](std::string key, Setter s) { f.emplace(std::move(key), std::move(s)); };
  using N = const toml::node;
  using P = const SpecParser;
  using K = const std::string;
  add("case", [](DesignSpec&, N&, P&, K&) {});  // read by design_spec_case_file / parse_design_spec_toml
  // Initial-condition set.
  add("envelope.starts.zero", [](DesignSpec& s, N& n, P& p, K& k) { s.check.envelope_check.search.starts.zero = p.boolean(n, k); });
  add("envelope.starts.static_equilibrium",
      [](DesignSpec& s, N& n, P& p, K& k) { s.check.envelope_check.search.starts.static_equilibrium = p.boolean(n, k); });
  add("envelope.starts.random", [](DesignSpec& s, N& n, P& p, K& k) { s.check.envelope_check.search.starts.random_starts = p.integer(n, k); });
  add("envelope.starts.seed", [](DesignSpec& s, N& n, P& p, K& k) {
    s.check.envelope_check.search.starts.seed = static_cast<std::uint64_t>(p.integer(n, k));
  });
  add("envelope.starts.displacement_box",
      [](DesignSpec& s, N& n, P& p, K& k) { s.check.envelope_check.search.starts.displacement_box_m = p.number(n, k, kLength); });
  add("envelope.starts.velocity_box",
      [](DesignSpec& s, N& n, P& p, K& k) { s.check.envelope_check.search.starts.velocity_box_mps = p.number(n, k, kVelocity); });
  // Regime analysis.
  add("regime.max_multiplicity", [](DesignSpec& s, N& n, P& p, K& k) { s.check.envelope_check.search.regime.max_multiplicity = p.integer(n, k); });
  add("regime.min_transient_periods",
      [](DesignSpec& s, N& n, P& p, K& k) { s.check.envelope_check.search.regime.min_transient_periods = p.integer(n, k); });
  add("regime.max_transient_periods",
      [](DesignSpec& s, N& n, P& p, K& k) { s.check.envelope_check.search.regime.max_transient_periods = p.integer(n, k); });
  add("regime.analysis_periods", [](DesignSpec& s, N& n, P& p, K& k) { s.check.envelope_check.search.regime.analysis_periods = p.integer(n, k); });
  add("regime.chaos_test_periods",
      [](DesignSpec& s, N& n, P& p, K& k) { s.check.envelope_check.search.regime.chaos_test_periods = p.integer(n, k); });
  add("regime.tolerance", [](DesignSpec& s, N& n, P& p, K& k) { s.check.envelope_check.search.regime.tolerance = p.number(n, k, kDimensionless); });
  add("regime.single_spring_sigma_reference",
      [](DesignSpec& s, N& n, P& p, K& k) { s.check.envelope_check.single_spring_sigma_reference = p.boolean(n, k); });
  // Limits.
  add("limits.require_harmonic", [](DesignSpec& s, N& n, P& p, K& k) { s.check.limits.require_harmonic = p.boolean(n, k); });
  add("limits.allow_no_impacts", [](DesignSpec& s, N& n, P& p, K& k) { s.check.limits.allow_no_impacts = p.boolean(n, k); });
  add("limits.max_impact_force", [](DesignSpec& s, N& n, P& p, K& k) { s.check.limits.max_impact_force_n = p.number(n, k, kForce); });
  add("limits.max_support_force", [](DesignSpec& s, N& n, P& p, K& k) { s.check.limits.max_support_force_n = p.number(n, k, kForce); });
  add("limits.max_sigma", [](DesignSpec& s, N& n, P& p, K& k) { s.check.limits.max_sigma = p.number(n, k, kDimensionless); });
  add("limits.max_frame_amplitude", [](DesignSpec& s, N& n, P& p, K& k) { s.check.limits.max_frame_amplitude_m = p.number(n, k, kLength); });
  add("limits.max_startup_support_force",
      [](DesignSpec& s, N& n, P& p, K& k) { s.check.limits.max_startup_support_force_n = p.number(n, k, kForce); });
  add("limits.max_startup_displacement",
      [](DesignSpec& s, N& n, P& p, K& k) { s.check.limits.max_startup_displacement_m = p.number(n, k, kLength); });
  add("limits.max_damage_per_hour", [](DesignSpec& s, N& n, P& p, K& k) { s.check.limits.max_damage_per_hour = p.number(n, k, kDimensionless); });
  // Start-up.
  add("startup.enabled", [](DesignSpec& s, N& n, P& p, K& k) { s.check.check_startup = p.boolean(n, k); });
  add("startup.start", [](DesignSpec& s, N& n, P& p, K& k) { s.check.startup.start_hz = p.number(n, k, kFrequency); });
  add("startup.rate", [](DesignSpec& s, N& n, P& p, K& k) { s.check.startup.rate_hz_per_s = p.number(n, k, kFrequencyRate); });
  add("startup.settle", [](DesignSpec& s, N& n, P& p, K& k) { s.check.startup.settle_s = p.number(n, k, kTime); });
  add("startup.run_down", [](DesignSpec& s, N& n, P& p, K& k) { s.check.startup.run_down = p.boolean(n, k); });
  add("startup.run_down_end", [](DesignSpec& s, N& n, P& p, K& k) { s.check.startup.run_down_end_hz = p.number(n, k, kFrequency); });
  add("startup.force_scales_with_frequency",
      [](DesignSpec& s, N& n, P& p, K& k) { s.check.startup.force_scales_with_frequency = p.boolean(n, k); });
  add("startup.run_up_mass", [](DesignSpec& s, N& n, P& p, K& k) { s.check.startup.run_up_mass_kg = p.number(n, k, dimensions::kMass); });
  add("startup.run_down_mass", [](DesignSpec& s, N& n, P& p, K& k) { s.check.startup.run_down_mass_kg = p.number(n, k, dimensions::kMass); });
  add("startup.samples_per_period",
      [](DesignSpec& s, N& n, P& p, K& k) { s.check.startup.samples_per_period = p.number(n, k, kDimensionless); });
  add("startup.resonance_window",
      [](DesignSpec& s, N& n, P& p, K& k) { s.check.startup.resonance_window_factor = p.number(n, k, kDimensionless); });
  // Loads.
  add("loads.enabled", [](DesignSpec& s, N& n, P& p, K& k) { s.check.check_loads = p.boolean(n, k); });
  add("loads.cycle_duration", [](DesignSpec& s, N& n, P& p, K& k) { s.check.loads.cycle_duration_s = p.number(n, k, kTime); });
  add("loads.samples_per_period", [](DesignSpec& s, N& n, P& p, K& k) { s.check.loads.samples_per_period = p.number(n, k, kDimensionless); });
  add("loads.histogram_bins", [](DesignSpec& s, N& n, P& p, K& k) {
    const int b = p.integer(n, k);
    if (b < 1) p.fail(line_of(n), k, "must be at least 1");
    s.check.loads.histogram_bins = static_cast<std::size_t>(b);
  });
  add("loads.hysteresis", [](DesignSpec& s, N& n, P& p, K& k) { s.check.loads.hysteresis_fraction = p.number(n, k, kDimensionless); });
  // Design search (design.envelope.* and design.variable are handled apart).
  add("design.choice", [](DesignSpec& s, N& n, P& p, K& k) {
    const std::string c = p.text(n, k);
    if (c == "largest_margin") s.search->choice = RecommendationChoice::LargestMargin;
    else if (c == "nearest_to_current") s.search->choice = RecommendationChoice::NearestToCurrent;
    else p.fail(line_of(n), k, fmt::format("unknown choice '{}' (known: largest_margin, nearest_to_current)", c));
  });
  add("design.max_verifications", [](DesignSpec& s, N& n, P& p, K& k) { s.search->max_verifications = p.integer(n, k); });
  add("design.check_startup", [](DesignSpec& s, N& n, P& p, K& k) { s.search->check_startup = p.boolean(n, k); });
  add("design.random_starts", [](DesignSpec& s, N& n, P& p, K& k) {
    InitialConditionSet set = s.search->starts.value_or(s.check.envelope_check.search.starts);
    set.random_starts = p.integer(n, k);
    s.search->starts = set;
  });
  return f;
}

const std::vector<std::string>& fatigue_fields() {
  static const std::vector<std::string> f = {"stress_per_load", "reference_range", "reference_cycles",
                                             "exponent",        "endurance_range", "ultimate_mean"};
  return f;
}

std::vector<std::string> all_known_keys() {
  std::vector<std::string> keys;
  for (const auto& [k, s] : spec_fields()) keys.push_back(k);
  for (const auto& [k, s] : envelope_fields()) {
    keys.push_back("envelope." + k);
    keys.push_back("design.envelope." + k);
  }
  for (const char* comp : {"springs", "grid"})
    for (const auto& k : fatigue_fields()) keys.push_back(fmt::format("fatigue.{}.{}", comp, k));
  for (const char* k : {"key", "min", "max", "points"}) keys.push_back(std::string("design.variable.") + k);
  return keys;
}

/// Calls `leaf` for every non-table node below `t` with its dotted key; arrays of tables at
/// `design.variable` are handed over whole.
void walk(const toml::table& t, const std::string& prefix,
          const std::function<void(const std::string&, const toml::node&)>& leaf) {
  for (const auto& [k, node] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = node.as_table()) walk(*sub, key, leaf);
    else leaf(key, node);
  }
}

void parse_fatigue(FatigueEntry& entry, const std::string& component, const std::string& field, const toml::node& n,
                   const SpecParser& p, const std::string& key) {
  entry.given = true;
  entry.curve.component = component;
  if (entry.line == 0) entry.line = line_of(n);
  if (field == "stress_per_load") {
    entry.curve.stress_per_load = p.number(n, key, kStressPerForce);
    entry.stress_per_load_given = true;
  } else if (field == "reference_cycles") {
    entry.curve.reference_cycles = p.number(n, key, kDimensionless);
  } else if (field == "exponent") {
    entry.curve.exponent = p.number(n, key, kDimensionless);
  } else {
    entry.ranges[field] = p.force_or_stress(n, key);
  }
}

BasquinCurve finish_fatigue(FatigueEntry& entry, const std::string& component, const SpecParser& p) {
  const std::string base = "fatigue." + component;
  if (!entry.ranges.count("reference_range")) p.fail(entry.line, base + ".reference_range", "is required for an S-N curve");
  for (const auto& [field, r] : entry.ranges) {
    if (r.is_stress && *r.is_stress != entry.stress_per_load_given)
      p.fail(r.line, base + "." + field,
             entry.stress_per_load_given ? "is a force, but stress_per_load is given: give a stress (Pa)"
                                         : "is a stress: give stress_per_load (Pa/N) to convert the force to stress, or give a force (N)");
    if (field == "reference_range") entry.curve.reference_range = r.value;
    else if (field == "endurance_range") entry.curve.endurance_range = r.value;
    else entry.curve.ultimate_mean = r.value;
  }
  try {
    entry.curve.validate();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    const auto colon = msg.find(": ");
    p.fail(entry.line, msg.substr(0, colon), msg.substr(colon + 2));
  }
  return entry.curve;
}

DesignVariable parse_variable(const toml::table& t, const SpecParser& p, long line) {
  DesignVariable v;
  const toml::node* key = t.get("key");
  if (!key) p.fail(line, "design.variable.key", "every [[design.variable]] needs a key (a numeric case key, e.g. \"support.offset\")");
  v.key = p.text(*key, "design.variable.key");
  const KeyInfo* info = find_case_key(v.key);
  if (!info) {
    std::vector<std::string> names;
    for (const auto& k : numeric_case_keys()) names.push_back(k.key);
    p.fail(line_of(*key), "design.variable.key", fmt::format("unknown case key '{}'{}", v.key, did_you_mean(v.key, names)));
  }
  const Dimension dim = case_key_applies(p.design_case(), v.key) ? case_key_dimension(p.design_case(), v.key) : info->dimension;
  const std::string prefix = "design.variable." + v.key;
  for (const auto& [k, node] : t) {
    const std::string field(k.str());
    const std::string name = prefix + "." + field;
    if (field == "key") continue;
    if (field == "min") v.min = p.number(node, name, dim);
    else if (field == "max") v.max = p.number(node, name, dim);
    else if (field == "points") v.points = p.integer(node, name);
    else {
      const std::vector<std::string> known = {"key", "min", "max", "points"};
      p.fail(line_of(node), name, "unknown key" + did_you_mean(field, known));
    }
  }
  if (!t.get("min") || !t.get("max")) p.fail(line, prefix, "needs min and max");
  try {
    v.validate(p.design_case());
  } catch (const InvalidCase& e) {
    p.fail(line, e.key(), std::string(e.what()).substr(e.key().size() + 2));
  }
  return v;
}

toml::table parse_document(std::string_view text, const std::string& source_name) {
  try {
    return toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw CaseFileError(source_name, static_cast<long>(e.source().begin.line), "", std::string(e.description()));
  }
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("cannot read design spec '{}'", path.string()));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::optional<std::filesystem::path> case_entry(const toml::table& doc, const std::string& source_name) {
  const toml::node* n = doc.get("case");
  if (!n) return std::nullopt;
  const auto* s = n->as_string();
  if (!s) throw CaseFileError(source_name, line_of(*n), "case", "expected a string (the case file, relative to this file)");
  std::filesystem::path p(s->get());
  if (p.is_relative()) p = std::filesystem::path(source_name).parent_path() / p;
  return p;
}

/// Rethrows an InvalidCase of a validate() as a CaseFileError at the key's line, if found.
[[noreturn]] void rethrow_at_line(const InvalidCase& e, const std::map<std::string, long>& lines, const SpecParser& p) {
  std::string key = e.key();
  long line = 1;
  // "envelope.mass_points" etc. map directly; "startup.rate" too; fall back to the table.
  for (std::string k = key; !k.empty();) {
    if (const auto it = lines.find(k); it != lines.end()) { line = it->second; break; }
    const auto dot = k.rfind('.');
    if (dot == std::string::npos) break;
    k = k.substr(0, dot);
  }
  const std::string what = e.what();
  p.fail(line, key, what.size() > key.size() + 2 ? what.substr(key.size() + 2) : what);
}

}  // namespace

std::optional<std::filesystem::path> design_spec_case_file(const std::filesystem::path& spec_file) {
  const std::string text = read_text(spec_file);
  return case_entry(parse_document(text, spec_file.string()), spec_file.string());
}

DesignSpec read_design_spec(const std::filesystem::path& spec_file, const Case& c) {
  return parse_design_spec_toml(read_text(spec_file), spec_file.string(), c);
}

DesignSpec parse_design_spec_toml(std::string_view text, std::string source_name, const Case& c) {
  const toml::table doc = parse_document(text, source_name);
  SpecParser p(source_name, c);
  DesignSpec spec;
  spec.source = source_name;
  spec.case_file = case_entry(doc, source_name);
  // The search exists when [[design.variable]] is given; create it first so design.* keys
  // have somewhere to go (and complain if they come without variables).
  const toml::node* variables = doc.at_path("design.variable").node();
  if (variables) spec.search.emplace();
  const auto fields = spec_fields();
  const auto env_fields = envelope_fields();
  const std::vector<std::string> known = all_known_keys();
  std::vector<std::pair<std::string, const toml::node*>> search_envelope;
  std::map<std::string, FatigueEntry> fatigue;
  std::map<std::string, long> lines;
  walk(doc, "", [&](const std::string& key, const toml::node& n) {
    lines[key] = line_of(n);
    for (std::string k = key; k.find('.') != std::string::npos;) {
      k = k.substr(0, k.rfind('.'));
      lines.emplace(k, line_of(n));
    }
    if (key == "design.variable") return;
    if (key.starts_with("design.envelope.")) {
      search_envelope.emplace_back(key, &n);
      return;
    }
    if (key.starts_with("envelope.") && key.find('.', 9) == std::string::npos) {
      const std::string field = key.substr(9);
      for (const auto& [name, set] : env_fields)
        if (name == field) { set(spec.check.envelope, n, p, key); return; }
    }
    if (key.starts_with("fatigue.")) {
      const std::string rest = key.substr(8);
      const auto dot = rest.find('.');
      const std::string comp = rest.substr(0, dot);
      const std::string field = dot == std::string::npos ? "" : rest.substr(dot + 1);
      if ((comp == "springs" || comp == "grid") &&
          std::find(fatigue_fields().begin(), fatigue_fields().end(), field) != fatigue_fields().end()) {
        parse_fatigue(fatigue[comp], comp, field, n, p, key);
        return;
      }
    }
    const auto it = fields.find(key);
    if (it == fields.end()) p.fail(line_of(n), key, "unknown key" + did_you_mean(key, known));
    if (key.starts_with("design.") && !spec.search)
      p.fail(line_of(n), key, "design options need at least one [[design.variable]]");
    it->second(spec, n, p, key);
  });
  for (auto& [comp, entry] : fatigue) {
    const BasquinCurve curve = finish_fatigue(entry, comp, p);
    (comp == "springs" ? spec.check.loads.springs : spec.check.loads.grid) = curve;
  }
  if (spec.search) {
    spec.search->envelope = spec.check.envelope;
    for (const auto& [key, node] : search_envelope) {
      const std::string field = key.substr(16);
      bool found = false;
      for (const auto& [name, set] : env_fields)
        if (name == field) { set(spec.search->envelope, *node, p, key); found = true; }
      if (!found) p.fail(line_of(*node), key, "unknown key" + did_you_mean(key, known));
    }
    const auto* array = variables->as_array();
    if (!array || !array->is_array_of_tables())
      p.fail(line_of(*variables), "design.variable", "expected [[design.variable]] tables");
    for (const auto& v : *array) spec.search->variables.push_back(parse_variable(*v.as_table(), p, line_of(v)));
  } else if (!search_envelope.empty()) {
    p.fail(line_of(*search_envelope.front().second), search_envelope.front().first,
           "design options need at least one [[design.variable]]");
  }
  try {
    spec.check.validate(c);
    if (spec.search) spec.search->validate(c);
  } catch (const InvalidCase& e) {
    rethrow_at_line(e, lines, p);
  }
  return spec;
}

}  // namespace vibroimpact
