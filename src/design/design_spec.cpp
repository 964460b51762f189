// SPDX-License-Identifier: MIT
#include "vibroimpact/design/design_spec.hpp"

#include "vibroimpact/formats/text_file.hpp"

#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "vibroimpact/design/design_option_fields.hpp"
#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/formats/case_keys.hpp"
#include "../formats/toml_document.hpp"
#include "vibroimpact/formats/key_suggestion.hpp"
#include "vibroimpact/formats/units.hpp"

namespace vibroimpact {
namespace {

using namespace dimensions;

long line_of(const toml::node& n) { return static_cast<long>(n.source().begin.line); }

constexpr Dimension kStress{1, -1, -2};         // Pa
constexpr Dimension kStressPerForce{0, -2, 0};  // Pa/N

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
    fail(line_of(n), key,
         fmt::format("expected a number or a quantity string in {}", si_unit(dim).empty() ? "1" : si_unit(dim)));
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
        fail(r.line, key,
             fmt::format("\"{}\" has dimension {}, expected a force (N) or a stress (Pa)", s->get(),
                         dimension_name(q.dimension)));
      r.value = q.value;
      return r;
    }
    r.value = number(n, key, kDimensionless);
    return r;
  }

  /// A value of an options field (formats/option_fields.hpp) from its TOML node.
  template <class S>
  FieldValue field_value(const toml::node& n, const std::string& key, const OptionField<S>& f) const {
    switch (f.kind) {
      case FieldKind::Boolean: return boolean(n, key);
      case FieldKind::Integer: return static_cast<long long>(integer(n, key));
      case FieldKind::Real:
      case FieldKind::OptionalReal: return number(n, key, f.dimension);
      case FieldKind::Choice: {
        const std::string c = text(n, key);
        for (std::size_t i = 0; i < f.choices.size(); ++i)
          if (f.choices[i] == c) return static_cast<long long>(i);
        fail(line_of(n), key, fmt::format("unknown choice '{}'{}", c, did_you_mean(c, f.choices)));
      }
    }
    fail(line_of(n), key, "unsupported field kind");
  }

  const std::string& source() const { return source_; }
  const Case& design_case() const { return case_; }

 private:
  std::string source_;
  const Case& case_;
};

using Setter = std::function<void(DesignSpec&, const toml::node&, const SpecParser&, const std::string& key)>;

/// Sets an options field from its node; the field's bounds are checked here, at its line.
template <class S>
void set_from_node(const OptionField<S>& field, S& options, const toml::node& n, const SpecParser& p,
                   const std::string& key) {
  const FieldValue v = p.field_value(n, key, field);
  if (const std::string why = field_bounds_violation(field.bounds, field.kind, v); !why.empty())
    p.fail(line_of(n), key, why);
  field.set(options, v);
}

/// Every key but design.envelope.*, fatigue.* and design.variable.
std::map<std::string, Setter> spec_fields() {
  std::map<std::string, Setter> f;
  auto add = [&](std::string key, Setter s) { f.emplace(std::move(key), std::move(s)); };
  using N = const toml::node;
  using P = const SpecParser;
  using K = const std::string;
  add("case", [](DesignSpec&, N&, P&, K&) {});  // read by design_spec_case_file / parse_design_spec_toml
  // The check's options (envelope, starts, regime, limits, start-up, loads): their list.
  for (const auto& field : design_check_option_fields())
    add(field.name, [&field](DesignSpec& s, N& n, P& p, K& k) { set_from_node(field, s.check, n, p, k); });
  // Design search (design.envelope.* and design.variable are handled apart).
  add("design.choice", [](DesignSpec& s, N& n, P& p, K& k) {
    const std::string c = p.text(n, k);
    if (c == "largest_margin") s.search->choice = RecommendationChoice::LargestMargin;
    else if (c == "nearest_to_current") s.search->choice = RecommendationChoice::NearestToCurrent;
    else p.fail(line_of(n), k, fmt::format("unknown choice '{}' (known: largest_margin, nearest_to_current)", c));
  });
  add("design.max_verifications",
      [](DesignSpec& s, N& n, P& p, K& k) { s.search->max_verifications = p.integer(n, k); });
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
  for (const auto& field : operating_envelope_fields()) keys.push_back("design." + field.name);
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
  if (!entry.ranges.count("reference_range"))
    p.fail(entry.line, base + ".reference_range", "is required for an S-N curve");
  for (const auto& [field, r] : entry.ranges) {
    if (r.is_stress && *r.is_stress != entry.stress_per_load_given)
      p.fail(r.line, base + "." + field,
             entry.stress_per_load_given
                 ? "is a force, but stress_per_load is given: give a stress (Pa)"
                 : "is a stress: give stress_per_load (Pa/N) to convert the force to stress, or give a force (N)");
    if (field == "reference_range") entry.curve.reference_range = r.value;
    else if (field == "endurance_range") entry.curve.endurance_range = r.value;
    else entry.curve.ultimate_mean = r.value;
  }
  try {
    entry.curve.validate();
  } catch (const InvalidCase& e) {
    p.fail(entry.line, e.key(), e.why());
  }
  return entry.curve;
}

DesignVariable parse_variable(const toml::table& t, const SpecParser& p, long line) {
  DesignVariable v;
  const toml::node* key = t.get("key");
  if (!key)
    p.fail(line, "design.variable.key",
           "every [[design.variable]] needs a key (a numeric case key, e.g. \"support.offset\")");
  v.key = p.text(*key, "design.variable.key");
  const KeyInfo* info = find_case_key(v.key);
  if (!info) {
    std::vector<std::string> names;
    for (const auto& k : numeric_case_keys()) names.push_back(k.key);
    p.fail(line_of(*key), "design.variable.key",
           fmt::format("unknown case key '{}'{}", v.key, did_you_mean(v.key, names)));
  }
  const Dimension dim =
      case_key_applies(p.design_case(), v.key) ? case_key_dimension(p.design_case(), v.key) : info->dimension;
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
    p.fail(line, e.key(), e.why());
  }
  return v;
}

toml::table parse_document(std::string_view text, const std::string& source_name) {
  return parse_toml_document(text, source_name);
}

std::string read_text(const std::filesystem::path& path) { return read_input_file(path, "design spec"); }

std::optional<std::filesystem::path> case_entry(const toml::table& doc, const std::string& source_name) {
  const toml::node* n = doc.get("case");
  if (!n) return std::nullopt;
  const auto* s = n->as_string();
  if (!s)
    throw CaseFileError(source_name, line_of(*n), "case", "expected a string (the case file, relative to this file)");
  std::filesystem::path p(s->get());
  if (p.is_relative()) p = std::filesystem::path(source_name).parent_path() / p;
  return p;
}

/// Rethrows a field's error of a validate() as a CaseFileError at the key's line, if found.
[[noreturn]] void rethrow_at_line(const UserError& e, const std::map<std::string, long>& lines, const SpecParser& p) {
  std::string key = e.key();
  long line = 1;
  // "envelope.mass_points" etc. map directly; "startup.rate" too; fall back to the table.
  for (std::string k = key; !k.empty();) {
    if (const auto it = lines.find(k); it != lines.end()) {
      line = it->second;
      break;
    }
    const auto dot = k.rfind('.');
    if (dot == std::string::npos) break;
    k = k.substr(0, dot);
  }
  p.fail(line, key, e.why());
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
      const auto* field = find_field(operating_envelope_fields(), key.substr(7));  // without "design."
      if (!field) p.fail(line_of(*node), key, "unknown key" + did_you_mean(key, known));
      set_from_node(*field, spec.search->envelope, *node, p, key);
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
    try {  // the envelope's starts, by their keys in the spec (an empty set is refused here)
      spec.check.envelope_check.search.starts.validate();
    } catch (const InvalidOption& e) {
      std::string why = e.why();
      for (std::size_t at = why.find("starts."); at != std::string::npos; at = why.find("starts.", at + 16))
        why.insert(at, "envelope.");
      throw InvalidOption("envelope." + e.key(), why);
    }
  } catch (const CaseFileError&) {
    throw;
  } catch (const UserError& e) {
    rethrow_at_line(e, lines, p);
  }
  return spec;
}

}  // namespace vibroimpact
