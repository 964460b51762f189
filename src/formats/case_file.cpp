// SPDX-License-Identifier: MIT
#include "vibroimpact/formats/case_file.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "vibroimpact/formats/case_enum_names.hpp"
#include "vibroimpact/formats/case_keys.hpp"
#include "vibroimpact/formats/key_suggestion.hpp"
#include "vibroimpact/formats/mass_table_csv.hpp"
#include "vibroimpact/formats/text_file.hpp"
#include "vibroimpact/formats/units.hpp"
#include "toml_document.hpp"

namespace vibroimpact {
namespace {

// The non-numeric keys of the schema (numeric keys come from the registry).
const std::vector<std::string>& choice_keys() {
  static const std::vector<std::string> keys = {"name",         "load.law",      "load.reactive_term",
                                                "load.table",   "contact.law",   "excitation.kind",
                                                "initial.kind", "solver.method", "output.timeseries"};
  return keys;
}

const std::vector<std::string>& all_known_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k = choice_keys();
    for (const auto& info : numeric_case_keys()) k.push_back(info.key);
    // Tables (an empty one is a leaf) and the arrays of an inline mass table.
    for (const char* t : {"frame", "load", "support", "support.stage", "contact", "excitation", "excitation.ramp",
                          "initial", "solver", "output", "load.table.t", "load.table.m2"})
      k.push_back(t);
    return k;
  }();
  return keys;
}

bool is_stage_key(std::string_view key) { return key.starts_with("support.stage."); }

// "support.stage.3.offset" -> {3, "offset"}
std::optional<std::pair<std::size_t, std::string>> split_stage_key(std::string_view key) {
  if (!is_stage_key(key)) return std::nullopt;
  const std::string_view rest = key.substr(std::string_view("support.stage.").size());
  const auto dot = rest.find('.');
  if (dot == std::string_view::npos) return std::nullopt;
  std::size_t k = 0;
  for (char ch : rest.substr(0, dot)) {
    if (ch < '0' || ch > '9') return std::nullopt;
    k = k * 10 + static_cast<std::size_t>(ch - '0');
  }
  return std::make_pair(k, std::string(rest.substr(dot + 1)));
}

std::string_view node_type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
  }
}

long line_of(const toml::node& n) { return static_cast<long>(n.source().begin.line); }

// Reads one case file. Holds the parsed document and remembers which keys were used, so
// every leftover key can be reported as unknown.
class CaseReader {
 public:
  CaseReader(toml::table doc, std::string source) : doc_(std::move(doc)), source_(std::move(source)) {}

  CaseFile read() {
    CaseFile f;
    read_support_layout(f.machine);
    report_unknown_keys();
    read_choices(f);
    read_numeric_keys(f);
    read_mass_table(f.machine);
    validate_at_lines(f);
    return f;
  }

 private:
  [[noreturn]] void fail(long line, std::string key, std::string why) const {
    throw CaseFileError(source_, line, std::move(key), std::move(why));
  }
  [[noreturn]] void fail_at(const toml::node& n, std::string key, std::string why) const {
    fail(line_of(n), std::move(key), std::move(why));
  }

  // The node at a dotted path ("excitation.ramp.start"), or nullptr. Stage keys
  // ("support.stage.K.x") address the (K-1)-th [[support.stage]] table.
  const toml::node* find(std::string_view key) const {
    if (auto stage = split_stage_key(key)) {
      const toml::array* stages = doc_.at_path("support.stage").as_array();
      if (!stages || stage->first < 2 || stage->first - 2 >= stages->size()) return nullptr;
      const toml::table* t = stages->get(stage->first - 2)->as_table();
      return t ? t->get(stage->second) : nullptr;
    }
    const toml::node* n = &doc_;
    std::size_t start = 0;
    for (;;) {
      const std::size_t dot = key.find('.', start);
      const std::string_view part =
          key.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start);
      const toml::table* t = n->as_table();
      if (!t) return nullptr;
      n = t->get(part);
      if (!n) return nullptr;
      if (dot == std::string_view::npos) return n;
      start = dot + 1;
    }
  }

  // Best line for a key that is absent: its table's header, else line 1.
  long line_for_missing(std::string_view key) const {
    std::string_view k = key;
    while (true) {
      const auto dot = k.rfind('.');
      if (dot == std::string_view::npos) return 1;
      k = k.substr(0, dot);
      if (const toml::node* t = find(k); t && line_of(*t) > 0) return line_of(*t);
    }
  }

  long line_for(std::string_view key) const {
    if (const toml::node* n = find(key)) return line_of(*n);
    return line_for_missing(key);
  }

  // A string-valued choice; nullopt when absent.
  std::optional<std::string> choice(const std::string& key) {
    const toml::node* n = find(key);
    if (!n) return std::nullopt;
    if (!n->is_string()) fail_at(*n, key, fmt::format("expected a string, got {}", node_type_name(*n)));
    return n->as_string()->get();
  }

  template <class T>
  T choose(const std::string& key, std::optional<T> (*from_name)(std::string_view), std::string names, T fallback) {
    const auto name = choice(key);
    if (!name) return fallback;
    if (auto v = from_name(*name)) return *v;
    std::vector<std::string> options;
    std::stringstream ss(names);
    for (std::string item; std::getline(ss, item, '|');) {
      item.erase(0, item.find_first_not_of(' '));
      item.erase(item.find_last_not_of(' ') + 1);
      options.push_back(item);
    }
    fail_at(*find(key), key,
            fmt::format("unknown value \"{}\"{}; expected one of: {}", *name, did_you_mean(*name, options), names));
  }

  void read_choices(CaseFile& f) {
    Case& c = f.machine;
    if (const auto name = choice("name")) c.name = *name;
    c.load_mass = choose<MassLaw>("load.law", &mass_law_from_name, mass_law_names(), c.load_mass);
    c.reactive_term =
        choose<ReactiveTerm>("load.reactive_term", &reactive_term_from_name, reactive_term_names(), c.reactive_term);
    c.contact = choose<ContactLaw>("contact.law", &contact_law_from_name, contact_law_names(), c.contact);
    c.excitation.kind = choose<ExcitationKind>("excitation.kind", &excitation_kind_from_name, excitation_kind_names(),
                                               c.excitation.kind);
    c.initial.kind = choose<InitialConditionKind>("initial.kind", &initial_condition_kind_from_name,
                                                  initial_condition_kind_names(), c.initial.kind);
    f.solver.method = choose<IntegrationMethod>("solver.method", &integration_method_from_name,
                                                integration_method_names(), f.solver.method);
    if (const toml::node* n = find("output.timeseries")) {
      if (!n->is_boolean())
        fail_at(*n, "output.timeseries", fmt::format("expected true or false, got {}", node_type_name(*n)));
      f.output.timeseries = n->as_boolean()->get();
    }
    if (const toml::node* ramp = find("excitation.ramp")) {
      if (!ramp->is_table())
        fail_at(*ramp, "excitation.ramp",
                fmt::format("expected a table [excitation.ramp], got {}", node_type_name(*ramp)));
      c.excitation.ramp.enabled = true;
    }
  }

  // Dual-spring shorthand or [[support.stage]] tables: decides how many extra stages exist.
  void read_support_layout(Case& c) {
    const toml::node* stages = find("support.stage");
    const toml::node* shorthand_c2 = find("support.extra_stiffness");
    const toml::node* shorthand_offset = find("support.offset");
    shorthand_ = shorthand_c2 || shorthand_offset;
    if (stages) {
      const toml::array* arr = stages->as_array();
      if (!arr || !arr->is_array_of_tables())
        fail_at(*stages, "support.stage", "expected [[support.stage]] tables with stiffness and offset");
      if (shorthand_)
        fail_at(shorthand_c2 ? *shorthand_c2 : *shorthand_offset,
                shorthand_c2 ? "support.extra_stiffness" : "support.offset",
                "give either the dual-spring shorthand (support.extra_stiffness, support.offset) or "
                "[[support.stage]] tables, not both");
      if (arr->size() > MultiStageSpring::kMaxStages)
        fail_at(*arr->get(MultiStageSpring::kMaxStages), "support.stage",
                fmt::format("at most {} [[support.stage]] tables", MultiStageSpring::kMaxStages));
      c.support.extra_count = arr->size();
    } else if (shorthand_) {
      c.support.extra_count = 1;
    }
  }

  double read_number(const toml::node& n, const std::string& key, const Dimension& dimension) const {
    if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
    if (const auto* f = n.as_floating_point()) return f->get();
    if (const auto* s = n.as_string()) {
      try {
        return parse_value_as(s->get(), dimension);
      } catch (const InputError& e) {
        fail_at(n, key, e.what());
      }
    }
    fail_at(n, key,
            fmt::format("expected a number (SI, {}) or a quantity string such as \"{}\", got {}", si_unit(dimension),
                        example_quantity(dimension), node_type_name(n)));
  }

  static std::string example_quantity(const Dimension& d) {
    const std::string unit = si_unit(d);
    return unit == "1" ? "0.5" : "1 " + unit;
  }

  void read_numeric_keys(CaseFile& c) {
    for (const KeyInfo& info : numeric_case_keys()) {
      const std::string& key = info.key;
      // The shorthand and stage 2 are one field: read whichever spelling the file uses.
      const bool shorthand_key = key == "support.extra_stiffness" || key == "support.offset";
      if (shorthand_key && !shorthand_) continue;
      if (shorthand_ && is_stage_key(key)) continue;
      const toml::node* n = find(key);
      const bool applies = case_key_applies(c, key);
      if (!n) {
        if (applies && info.required)
          fail(line_for_missing(key), key,
               info.applies_to.empty() ? "missing required value"
                                       : fmt::format("missing required value (needed with {})", info.applies_to));
        continue;
      }
      const double v = read_number(*n, key, case_key_dimension(c, key));
      try {
        set_case_value(c, key, v);
      } catch (const InvalidCase& e) {
        fail_at(*n, key, e.why());
      }
    }
  }

  void read_mass_table(Case& c) {
    const toml::node* n = find("load.table");
    auto* table = std::get_if<TabulatedMass>(&c.load_mass);
    if (!table) {
      if (n)
        fail_at(*n, "load.table",
                fmt::format("does not apply to this case: it needs load.law = table, the case has "
                            "load.law = {}",
                            mass_law_name(c.load_mass)));
      return;
    }
    if (!n) fail(line_for_missing("load.table"), "load.table", "missing required value (needed with load.law = table)");
    if (const auto* path = n->as_string()) {
      std::filesystem::path csv = path->get();
      if (csv.is_relative()) csv = std::filesystem::path(source_).parent_path() / csv;
      try {
        *table = read_mass_table_csv(csv);
      } catch (const InputError& e) {
        fail_at(*n, "load.table", e.what());
      }
      return;
    }
    const toml::table* inline_table = n->as_table();
    if (!inline_table)
      fail_at(*n, "load.table",
              fmt::format("expected a CSV file name or a table with arrays t and m2, got {}", node_type_name(*n)));
    table->time_s = number_array(*inline_table, "t", "load.table.t", dimensions::kTime, *n);
    table->mass_kg = number_array(*inline_table, "m2", "load.table.m2", dimensions::kMass, *n);
    if (table->time_s.size() != table->mass_kg.size())
      fail_at(*n, "load.table",
              fmt::format("t has {} values but m2 has {}", table->time_s.size(), table->mass_kg.size()));
  }

  std::vector<double> number_array(const toml::table& t, std::string_view name, const std::string& key,
                                   const Dimension& d, const toml::node& parent) const {
    const toml::node* n = t.get(name);
    if (!n) fail_at(parent, key, "missing required value");
    const toml::array* arr = n->as_array();
    if (!arr) fail_at(*n, key, fmt::format("expected an array of numbers, got {}", node_type_name(*n)));
    std::vector<double> values;
    for (const toml::node& item : *arr) values.push_back(read_number(item, key, d));
    return values;
  }

  // Every key of the document must be a schema key (whether it applies is checked later).
  void report_unknown_keys() const {
    const auto& known = all_known_keys();
    std::vector<std::pair<std::string, const toml::node*>> leaves;
    collect_leaves(doc_, "", leaves);
    std::sort(leaves.begin(), leaves.end(),
              [](const auto& a, const auto& b) { return line_of(*a.second) < line_of(*b.second); });
    for (const auto& [key, node] : leaves) {
      if (std::find(known.begin(), known.end(), key) != known.end()) continue;
      fail_at(*node, key, "unknown key" + did_you_mean(key, all_known_keys()));
    }
  }

  void collect_leaves(const toml::table& t, const std::string& prefix,
                      std::vector<std::pair<std::string, const toml::node*>>& out) const {
    for (const auto& [k, v] : t) {
      const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      if (const toml::table* sub = v.as_table()) {
        if (sub->empty()) out.emplace_back(key, &v);
        else collect_leaves(*sub, key, out);
      } else if (const toml::array* arr = v.as_array(); arr && key == "support.stage" && arr->is_array_of_tables()) {
        for (std::size_t i = 0; i < arr->size(); ++i)
          collect_leaves(*arr->get(i)->as_table(), fmt::format("support.stage.{}", i + 2), out);
      } else {
        out.emplace_back(key, &v);
      }
    }
  }

  // validate(), with each InvalidCase placed at the line of its key.
  void validate_at_lines(const CaseFile& c) const {
    try {
      validate(c);
    } catch (const InvalidCase& e) {
      std::string key = e.key();
      if (shorthand_ && key == "support.stage.2.stiffness") key = "support.extra_stiffness";
      if (shorthand_ && key == "support.stage.2.offset") key = "support.offset";
      fail(line_for(key), key, e.why());
    }
  }

 public:
 private:
  toml::table doc_;
  std::string source_;
  bool shorthand_ = false;
};

// ---- writing ----

std::string toml_string(std::string_view s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '"') out += "\\\"";
    else if (ch == '\\') out += "\\\\";
    else if (ch == '\n') out += "\\n";
    else if (ch == '\t') out += "\\t";
    else if (u < 0x20 || u == 0x7F) out += fmt::format("\\u{:04X}", u);
    else out += ch;
  }
  return out + "\"";
}

// Shortest text that reads back to the same double; TOML spells the non-finite ones.
std::string toml_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{}", v);
}

class TomlWriter {
 public:
  explicit TomlWriter(const CaseFile& c) : c_(c) {}

  void line(const std::string& text) { out_ += text + "\n"; }
  void table(const std::string& name) { out_ += "\n[" + name + "]\n"; }
  void choice(std::string_view leaf, std::string_view value, std::string_view comment) {
    out_ += fmt::format("{} = {}  # {}\n", leaf, toml_string(value), comment);
  }
  void number(std::string_view leaf, const KeyInfo& info) {
    const double v = get_case_value(c_, info.key);
    const std::string unit = si_unit(case_key_dimension(c_, info.key));
    // The doc names the unit; a law-dependent unit (contact.stiffness) is spelled out first.
    const std::string prefix = unit == info.unit ? std::string() : "[" + unit + "] ";
    out_ += fmt::format("{} = {}  # {}{}\n", leaf,
                        info.integer ? fmt::format("{}", static_cast<long long>(v)) : toml_number(v), prefix, info.doc);
  }
  // Every applicable numeric key directly in `table` ("load" -> "load.final_mass", ...).
  void numbers_in(std::string_view table) {
    for (const KeyInfo& info : numeric_case_keys()) {
      const std::string_view key = info.key;
      const auto dot = key.rfind('.');
      const std::string_view parent = dot == std::string_view::npos ? std::string_view() : key.substr(0, dot);
      if (parent != table || is_stage_key(key)) continue;
      if (key == "support.extra_stiffness" || key == "support.offset") continue;
      if (!case_key_applies(c_, key)) continue;
      number(dot == std::string_view::npos ? key : key.substr(dot + 1), info);
    }
  }
  void number_key(std::string_view leaf, std::string_view key) { number(leaf, *find_case_key(key)); }
  std::string str() && { return std::move(out_); }

 private:
  const CaseFile& c_;
  std::string out_;
};

std::string number_list(const std::vector<double>& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    out += i == 0 ? "" : (i % 8 == 0 ? ",\n  " : ", ");
    out += toml_number(v[i]);
  }
  return out + "]";
}

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(b, e - b + 1));
}

}  // namespace

CaseFile parse_case_toml(std::string_view text, std::string source_name) {
  toml::table doc = parse_toml_document(text, source_name);
  return CaseReader(std::move(doc), std::move(source_name)).read();
}

CaseFile read_case_file(const std::filesystem::path& path) {
  return parse_case_toml(read_input_file(path, "case file"), path.string());
}

void apply_override(CaseFile& c, std::string_view assignment) {
  const auto eq = assignment.find('=');
  const auto fail = [&assignment](const std::string& key, const std::string& why) {
    throw InputError::about_text("case.overrides", std::string(assignment),
                                 key.empty() ? why : fmt::format("key '{}': {}", key, why));
  };
  if (eq == std::string_view::npos) fail("", "expected key=value, e.g. support.offset=30 mm");
  const std::string key = trim(assignment.substr(0, eq));
  std::string value = trim(assignment.substr(eq + 1));
  if (value.size() >= 2 && (value.front() == '"' || value.front() == '\'') && value.back() == value.front())
    value = value.substr(1, value.size() - 2);
  if (key.empty()) fail("", "the key is empty");
  if (!find_case_key(key)) {
    const auto& choices = choice_keys();
    if (std::find(choices.begin(), choices.end(), key) != choices.end())
      fail(key, "only numeric keys can be set on the command line; change it in the case file");
    fail(key, "unknown numeric key" + did_you_mean(key, all_known_keys()));
  }
  try {
    const double v = parse_value_as(value, case_key_dimension(c, key));
    set_case_value(c, key, v);
  } catch (const InvalidCase& e) {
    fail(key, e.why());
  } catch (const InputError& e) {
    fail(key, e.why());
  }
}

void apply_overrides(CaseFile& c, std::span<const std::string> assignments) {
  for (const auto& a : assignments) apply_override(c, a);
  try {
    validate(c);
  } catch (const InvalidCase& e) {
    for (const auto& a : assignments) {
      const auto eq = a.find('=');
      if (trim(std::string_view(a).substr(0, eq)) == e.key())
        throw InputError::about_text("case.overrides", a, fmt::format("key '{}': {}", e.key(), e.why()));
    }
    throw InputError("case.overrides",
                     fmt::format("the case after the overrides is not valid: key '{}': {}", e.key(), e.why()));
  }
}

void validate(const CaseFile& file) {
  validate(file.machine);
  validate(file.solver);
  validate(file.output);
}

std::string case_to_toml(const CaseFile& file) {
  const Case& c = file.machine;
  TomlWriter w(file);
  w.line("# vibroimpact case: every value in SI units (see docs/case-file-schema.md)");
  w.line("name = " + toml_string(c.name));
  w.numbers_in("");

  w.table("frame");
  w.numbers_in("frame");

  w.table("load");
  w.choice("law", mass_law_name(c.load_mass), mass_law_names());
  w.numbers_in("load");
  w.choice("reactive_term", reactive_term_name(c.reactive_term), reactive_term_names());

  w.table("support");
  w.numbers_in("support");
  if (c.support.extra_count == 1) {
    w.number_key("extra_stiffness", "support.extra_stiffness");
    w.number_key("offset", "support.offset");
  }

  w.table("contact");
  w.choice("law", contact_law_name(c.contact), contact_law_names());
  w.numbers_in("contact");

  w.table("excitation");
  w.choice("kind", excitation_kind_name(c.excitation.kind), excitation_kind_names());
  w.numbers_in("excitation");
  if (c.excitation.ramp.enabled) {
    w.table("excitation.ramp");
    w.numbers_in("excitation.ramp");
  }

  w.table("initial");
  w.choice("kind", initial_condition_kind_name(c.initial.kind), initial_condition_kind_names());
  w.numbers_in("initial");

  w.table("solver");
  w.choice("method", integration_method_name(file.solver.method), integration_method_names());
  w.numbers_in("solver");

  w.table("output");
  w.numbers_in("output");
  w.line(fmt::format("timeseries = {}", file.output.timeseries ? "true" : "false"));

  if (c.support.extra_count > 1) {
    for (std::size_t i = 0; i < c.support.extra_count; ++i) {
      w.line("\n[[support.stage]]");
      w.number_key("stiffness", fmt::format("support.stage.{}.stiffness", i + 2));
      w.number_key("offset", fmt::format("support.stage.{}.offset", i + 2));
    }
  }
  if (const auto* table = std::get_if<TabulatedMass>(&c.load_mass)) {
    w.table("load.table");
    w.line("t = " + number_list(table->time_s) + "  # [s]");
    w.line("m2 = " + number_list(table->mass_kg) + "  # [kg]");
  }
  return std::move(w).str();
}

}  // namespace vibroimpact
