// SPDX-License-Identifier: MIT
#include "vibroimpact/output/design_report.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "vibroimpact/design/design_plausibility.hpp"
#include "vibroimpact/formats/atomic_file.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/formats/case_keys.hpp"
#include "vibroimpact/output/html_report.hpp"
#include "vibroimpact/output/study_output.hpp"
#include "json_number.hpp"

namespace vibroimpact {
namespace {

using Json = nlohmann::ordered_json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Json numbers(const std::vector<double>& v) {
  Json a = Json::array();
  for (const double x : v) a.push_back(json_number(x));
  return a;
}
std::string kn(double f) { return fmt::format("{:.1f} kN", f / 1e3); }

std::string si_unit_of(const std::string& key) {
  const KeyInfo* info = find_case_key(key);
  return info ? info->unit : "";
}

plot::DisplayUnit display_unit_of(const std::string& key) {
  const std::string u = si_unit_of(key);
  if (u == "m") return plot::DisplayUnit::Millimetre;
  if (u == "N/m") return plot::DisplayUnit::KilonewtonPerMetre;
  if (u == "N") return plot::DisplayUnit::Kilonewton;
  if (u == "Hz") return plot::DisplayUnit::Hertz;
  if (u == "kg") return plot::DisplayUnit::Kilogram;
  if (u == "N*s/m") return plot::DisplayUnit::NewtonSecondPerMetre;
  if (u == "s") return plot::DisplayUnit::Second;
  return plot::DisplayUnit::None;
}

/// Severity order of multiplicity codes: diverged > irregular > no impacts > larger k.
double severity(double code) { return code == -2.0 ? 1e9 : code == 0.0 ? 1e8 : code == -1.0 ? 1e7 : code; }

std::string code_name(double code) {
  if (code == -2.0) return "diverged / failed";
  if (code == 0.0) return "quasi-periodic or chaotic";
  if (code == -1.0) return "no impacts";
  return code == 1.0 ? "harmonic (k = 1)" : fmt::format("k = {:g}", code);
}

Json histogram_json(const LoadHistogram& h) {
  return Json{{"edges", numbers(h.edges)}, {"counts", numbers(h.counts)}, {"total", h.total}};
}

Json peak_json(const TransientPeak& p) {
  return Json{{"value", json_number(p.value)}, {"time_s", json_number(p.time_s)}, {"frequency_hz", json_number(p.frequency_hz)}};
}

Json passage_json(const TransientPassage& p) {
  return Json{{"name", p.name},
              {"status", to_string(p.status)},
              {"status_message", p.status_message},
              {"load_mass_kg", p.load_mass_kg},
              {"from_hz", p.from_hz},
              {"to_hz", p.to_hz},
              {"ramp_duration_s", p.ramp_duration_s},
              {"static_frame_displacement_m", p.static_frame_displacement_m},
              {"static_support_force_n", p.static_support_force_n},
              {"peak_displacement_m", peak_json(p.peak_displacement)},
              {"peak_support_force_n", peak_json(p.peak_support_force)},
              {"resonance_displacement_m", peak_json(p.resonance_displacement)},
              {"resonance_support_force_n", peak_json(p.resonance_support_force)},
              {"max_impact_force_n", json_number(p.max_impact_force_n)},
              {"working_frame_amplitude_m", json_number(p.working_frame_amplitude_m)}};
}

Json component_json(const ComponentLoads& c) {
  Json j{{"component", c.component},
         {"max_force_n", json_number(c.max_force_n)},
         {"min_force_n", json_number(c.min_force_n)},
         {"rainflow_cycles", total_cycles(c.cycles)},
         {"range_histogram_n", histogram_json(c.range_histogram)}};
  if (c.damage_per_cycle) {
    j["damage_per_cycle"] = json_number(c.damage_per_cycle->damage);
    j["damaging_cycles"] = c.damage_per_cycle->damaging_cycles;
    j["damage_per_hour"] = json_number(*c.damage_per_hour);
    j["life_hours"] = json_number(1.0 / *c.damage_per_hour);
  } else {
    j["damage_per_cycle"] = nullptr;
    j["damage_per_hour"] = nullptr;
  }
  return j;
}

Json finding_json(const Finding& f) {
  return Json{{"kind", to_string(f.kind)},
              {"where", f.where},
              {"what", f.what},
              {"value", json_number(f.value)},
              {"limit", json_number(f.limit)},
              {"envelope_point", f.envelope_point ? Json(*f.envelope_point) : Json(nullptr)}};
}

Json verdict_json(const Verdict& v) {
  Json findings = Json::array();
  for (const auto& f : v.findings) findings.push_back(finding_json(f));
  return Json{{"safe", v.safe}, {"summary", v.summary}, {"findings", findings}};
}

/// The point whose search covered least: the largest miss probability, then unseen share.
const EnvelopePointCheck* least_covered_point(const EnvelopeCheck& e) {
  const auto rank = [](const EnvelopePointCheck& q) {
    return std::pair{q.search.coverage.miss_probability, q.search.coverage.unseen_share_estimate};
  };
  const EnvelopePointCheck* least = nullptr;
  for (const auto& p : e.points)
    if (!least || rank(p) > rank(*least)) least = &p;
  return least;
}

/// SearchCoverage (analysis/regime.hpp), the same keys as regime.json's "coverage".
Json coverage_json(const SearchCoverage& c) {
  return Json{{"random_starts", c.random_starts},
              {"stated_share", json_number(c.stated_share)},
              {"miss_probability", json_number(c.miss_probability)},
              {"share_found_at_95", json_number(c.share_found_at_95)},
              {"singletons", c.singletons},
              {"unseen_share_estimate", json_number(c.unseen_share_estimate)},
              {"found_by_continuation_only", c.found_by_continuation_only}};
}

/// What the verdict's attractor search rests on: the attractors checked and the least
/// covered point.
Json search_basis_json(const EnvelopeCheck& e) {
  std::size_t attractors = 0;
  for (const auto& p : e.points) attractors += p.search.attractors.size();
  const EnvelopePointCheck* least = least_covered_point(e);
  return Json{{"attractors_checked", attractors},
              {"points_checked", e.points.size()},
              {"least_covered_point",
               least ? Json{{"index", least->point.index},
                            {"mass_kg", least->point.mass_kg},
                            {"frequency_hz", least->point.frequency_hz},
                            {"coverage", coverage_json(least->search.coverage)}}
                     : Json(nullptr)}};
}

Json envelope_json(const EnvelopeCheck& e) {
  Json points = Json::array();
  for (const auto& p : e.points) {
    Json attractors = Json::array();
    for (const auto& a : p.search.attractors)
      attractors.push_back(Json{{"regime", to_string(a.report.regime)},
                                {"multiplicity", a.report.multiplicity},
                                {"starts_reached", a.starts_reached},
                                {"basin_share", a.basin_share},
                                {"settled", a.report.settled},
                                {"max_impact_force_n", json_number(a.report.max_impact_force_n)},
                                {"max_support_force_n", json_number(a.report.max_support_force_n)},
                                {"frame_amplitude_m", json_number(a.report.frame_amplitude_m)},
                                {"impacts_per_cycle", json_number(a.report.impacts_per_cycle)},
                                {"sigma", json_number(a.sigma)},
                                {"detail", a.report.detail}});
    points.push_back(Json{{"index", p.point.index},
                          {"mass_kg", p.point.mass_kg},
                          {"frequency_hz", p.point.frequency_hz},
                          {"contact_stiffness_factor", p.point.contact_stiffness_factor},
                          {"contact_damping_factor", p.point.contact_damping_factor},
                          {"passes", p.passes()},
                          {"multiplicity_code", multiplicity_code(p)},
                          {"worst_multiplicity", p.worst_multiplicity},
                          {"max_impact_force_n", json_number(p.max_impact_force_n)},
                          {"max_support_force_n", json_number(p.max_support_force_n)},
                          {"max_frame_amplitude_m", json_number(p.max_frame_amplitude_m)},
                          {"max_sigma", json_number(p.max_sigma)},
                          {"sigma_reference_n", json_number(p.sigma_reference_n)},
                          {"sigma_reference", p.sigma_reference},
                          {"attractors_checked", p.search.attractors.size()},
                          {"coverage", coverage_json(p.search.coverage)},
                          {"attractors", attractors}});
  }
  return Json{{"masses_kg", numbers(e.grid.masses_kg)},
              {"frequencies_hz", numbers(e.grid.frequencies_hz)},
              {"contact_stiffness_factors", numbers(e.grid.stiffness_factors)},
              {"contact_damping_factors", numbers(e.grid.damping_factors)},
              {"passes", e.passes},
              {"failing_points", e.failing_points},
              {"regime_runs", e.regime_runs},
              {"max_impact_force_n", json_number(e.max_impact_force_n)},
              {"max_support_force_n", json_number(e.max_support_force_n)},
              {"max_sigma", json_number(e.max_sigma)},
              {"points", points}};
}

/// Fmax of the current design and of the recommended one over the full envelope.
struct FmaxDrop {
  double current = kNaN, recommended = kNaN;
  double relative() const { return (current - recommended) / current; }
};
std::optional<FmaxDrop> fmax_drop(const DesignCheck& check, const DesignRecommendation* rec) {
  if (!rec || !rec->recommended || !rec->verification) return std::nullopt;
  return FmaxDrop{check.envelope.max_impact_force_n, rec->verification->envelope.max_impact_force_n};
}

std::string values_text(const std::vector<DesignVariable>& vars, const std::vector<double>& values) {
  std::string s;
  for (std::size_t i = 0; i < vars.size(); ++i)
    s += fmt::format("{}{} = {}", i ? ", " : "", vars[i].key, format_design_value(vars[i].key, values[i]));
  return s;
}

/// verdict, envelope, startup, loads and wall time of one design check.
Json check_json(const DesignCheck& check) {
  Json j;
  j["verdict"] = verdict_json(check.verdict);
  j["verdict"]["search"] = search_basis_json(check.envelope);
  j["envelope"] = envelope_json(check.envelope);
  if (check.startup) {
    const StartupTransient& s = *check.startup;
    j["startup"] = Json{{"natural_frequency_low_hz", s.natural_frequencies.low_hz},
                        {"natural_frequency_high_hz", s.natural_frequencies.high_hz},
                        {"run_up", passage_json(s.run_up)},
                        {"run_down", s.run_down ? passage_json(*s.run_down) : Json(nullptr)}};
  } else {
    j["startup"] = nullptr;
  }
  if (check.loads) {
    const ShakeOutLoads& l = *check.loads;
    j["loads"] = Json{{"status", to_string(l.status)},
                      {"status_message", l.status_message},
                      {"cycle_duration_s", l.cycle_duration_s},
                      {"initial_mass_kg", l.initial_mass_kg},
                      {"final_mass_kg", l.final_mass_kg},
                      {"impacts", l.impacts},
                      {"max_impact_force_n", json_number(l.max_impact_force_n)},
                      {"impact_peak_histogram_n", histogram_json(l.impact_peak_histogram)},
                      {"springs", component_json(l.springs)},
                      {"grid", component_json(l.grid)}};
  } else {
    j["loads"] = nullptr;
  }
  j["wall_time_s"] = check.wall_time_s;
  return j;
}

Json recommendation_json(const DesignCheck& check, const DesignRecommendation& r) {
  Json vars = Json::array();
  for (const auto& v : r.variables)
    vars.push_back(
        Json{{"key", v.key}, {"unit", si_unit_of(v.key)}, {"min", v.min}, {"max", v.max}, {"points", v.points}});
  Json candidates = Json::array();
  for (const auto& c : r.candidates)
    candidates.push_back(
        Json{{"values", numbers(c.values)},
             {"passes", c.passes},
             {"margin", c.passes ? json_number(c.margin) : Json(nullptr)},
             {"distance_to_current", c.distance_to_current},
             {"failing_points", c.failing_points},
             {"max_impact_force_n", json_number(c.max_impact_force_n)},
             {"max_support_force_n", json_number(c.max_support_force_n)},
             {"max_sigma", json_number(c.max_sigma)},
             {"worst_multiplicity_code", c.worst_code},
             {"startup_peak_support_force_n",
              c.startup_peak_support_force_n ? json_number(*c.startup_peak_support_force_n) : Json(nullptr)},
             {"first_failure", c.first_failure}});
  Json j{{"variables", vars},
         {"current_values", numbers(r.current_values)},
         {"passing", r.passing},
         {"message", r.message},
         {"wall_time_s", r.wall_time_s}};
  if (r.recommended) {
    const DesignCandidate& c = r.candidates[*r.recommended];
    j["recommended"] = Json{{"index", *r.recommended},
                            {"values", numbers(c.values)},
                            {"text", values_text(r.variables, c.values)},
                            {"margin", json_number(c.margin)},
                            {"distance_to_current", c.distance_to_current}};
  } else {
    j["recommended"] = nullptr;
  }
  j["verification"] = r.verification ? check_json(*r.verification) : Json(nullptr);
  if (const auto drop = fmax_drop(check, &r))
    j["fmax_drop"] = Json{{"current_max_impact_force_n", json_number(drop->current)},
                          {"recommended_max_impact_force_n", json_number(drop->recommended)},
                          {"relative", json_number(drop->relative())}};
  else j["fmax_drop"] = nullptr;
  Json rejected = Json::array();
  for (const auto& x : r.rejected_by_verification)
    rejected.push_back(
        Json{{"candidate", x.candidate}, {"values", numbers(r.candidates[x.candidate].values)}, {"reason", x.reason}});
  j["rejected_by_verification"] = rejected;
  j["candidates"] = candidates;
  return j;
}

// ---- figures ---------------------------------------------------------------------------

/// Worst value over the contact factors, per (mass, frequency) cell.
template <class Value, class Worse>
std::vector<double> envelope_map(const EnvelopeCheck& e, Value value, Worse worse) {
  const std::size_t nx = e.grid.masses_kg.size(), ny = e.grid.frequencies_hz.size();
  std::vector<double> v(nx * ny, kNaN);
  for (const auto& p : e.points) {
    double& cell = v[p.point.frequency_index * nx + p.point.mass_index];
    const double x = value(p);
    if (std::isnan(cell) || worse(x, cell)) cell = x;
  }
  return v;
}

plot::Panel envelope_panel(std::string title) {
  plot::Panel p;
  p.title = std::move(title);
  p.x = plot::axis("load mass m₂", plot::DisplayUnit::Kilogram);
  p.y = plot::axis("excitation frequency ν", plot::DisplayUnit::Hertz);
  p.key = plot::KeyPlacement::OutsideRight;
  return p;
}

plot::Figure startup_figure(const Case& c, const StartupTransient& s) {
  plot::Panel disp;
  disp.title = "frame displacement from static equilibrium";
  disp.x = plot::axis("excitation frequency ν", plot::DisplayUnit::Hertz);
  disp.y = plot::axis("w₁ − w₁ static", plot::DisplayUnit::Millimetre);
  plot::Panel force = disp;
  force.title = "support force";
  force.y = plot::axis("support force R", plot::DisplayUnit::Kilonewton);
  auto add = [&](const TransientPassage& p, const char* colour) {
    std::vector<double> d(p.w1_m.size());
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = p.w1_m[i] - p.static_frame_displacement_m;
    const std::string label = fmt::format("{} (m₂ = {:.0f} kg)", p.name, p.load_mass_kg);
    disp.series.push_back(plot::line(label, p.frequency_hz, d, colour));
    force.series.push_back(plot::line(label, p.frequency_hz, p.support_force_n, colour));
  };
  add(s.run_up, plot::colours::blue);
  if (s.run_down) add(*s.run_down, plot::colours::red);
  for (plot::Panel* p : {&disp, &force}) {
    p->shaded_x_intervals.push_back({s.natural_frequencies.low_hz, s.natural_frequencies.high_hz});
    p->key = plot::KeyPlacement::TopRight;
  }
  plot::Figure f;
  f.name = "startup";
  f.title = "Start-up and run-down — " + c.name;
  f.caption = fmt::format(
      "Frame displacement and support force against the excitation frequency during the run-up "
      "(and run-down); shaded: the natural-frequency band {:.2f}–{:.2f} Hz.",
      s.natural_frequencies.low_hz, s.natural_frequencies.high_hz);
  f.panels = {disp, force};
  f.columns = 1;
  return f;
}

plot::Panel histogram_panel(std::string title, const LoadHistogram& h, const char* colour) {
  plot::Panel p;
  p.title = std::move(title);
  p.x = plot::axis(p.title.find("range") != std::string::npos ? "force range ΔF" : "peak force F",
                   plot::DisplayUnit::Kilonewton);
  p.y = plot::axis("count", plot::DisplayUnit::None);
  std::vector<double> x, y;
  for (std::size_t i = 0; i < h.bins(); ++i) {
    x.push_back(h.centre(i));
    y.push_back(h.counts[i]);
  }
  plot::Series s = plot::line("", x, y, colour);
  s.style = plot::SeriesStyle::Impulses;
  s.line_width = 8.0;
  s.decimate = false;
  p.series.push_back(s);
  p.key = plot::KeyPlacement::Hidden;
  return p;
}

plot::Figure loads_figure(const Case& c, const ShakeOutLoads& l) {
  plot::Figure f;
  f.name = "loads";
  f.title = fmt::format("Loads of one shake-out cycle ({:.0f} s) — {}", l.cycle_duration_s, c.name);
  f.caption = fmt::format(
      "Impact-force peaks ({} impacts) and rainflow ranges (ASTM E1049) of the support force "
      "(springs) and of the contact force (grid).",
      l.impacts);
  f.panels = {
      histogram_panel("impact-force peaks", l.impact_peak_histogram, plot::colours::red),
      histogram_panel("springs: rainflow ranges of the support force", l.springs.range_histogram, plot::colours::blue),
      histogram_panel("grid: rainflow ranges of the contact force", l.grid.range_histogram, plot::colours::green)};
  return f;
}

double candidate_class(const DesignCandidate& c) {
  if (c.passes) return 1.0;
  if (c.first_failure.starts_with("invalid design")) return 4.0;
  return c.worst_code != 1.0 ? 2.0 : 3.0;
}

/// A series drawn as markers of gnuplot `point_type` (5 square, 9 triangle) and `point_size`.
plot::Series marker(plot::Series s, int point_type, double point_size) {
  s.point_type = point_type;
  s.point_size = point_size;
  return s;
}

/// Fmax of the grid design at the current value of the single variable (else of the first design),
/// so the current design sits on the force curve.
double current_design_force(const DesignRecommendation& r) {
  double force = kNaN;
  for (const auto& c : r.candidates)
    if (std::abs(c.values[0] - r.current_values[0]) < 1e-12 * std::max(1.0, std::abs(c.values[0])))
      force = c.max_impact_force_n;
  if (std::isnan(force) && !r.candidates.empty()) force = r.candidates.front().max_impact_force_n;
  return force;
}

/// One variable: Fmax of each grid design against the variable, passing and failing apart.
plot::Panel force_over_variable_panel(const DesignRecommendation& r, const plot::Axis& ax) {
  plot::Panel p;
  p.title = "largest impact force over the envelope";
  p.x = ax;
  p.y = plot::axis("Fmax", plot::DisplayUnit::Kilonewton);
  std::vector<double> px, py, fx, fy;
  for (const auto& c : r.candidates) {
    (c.passes ? px : fx).push_back(c.values[0]);
    (c.passes ? py : fy).push_back(c.max_impact_force_n);
  }
  p.series.push_back(plot::points("passes", px, py, plot::colours::green));
  p.series.push_back(plot::points("fails", fx, fy, plot::colours::red));
  p.series.push_back(marker(
      plot::points("current design", {r.current_values[0]}, {current_design_force(r)}, plot::colours::black), 5, 1.4));
  if (r.recommended) {
    const auto& c = r.candidates[*r.recommended];
    p.series.push_back(
        marker(plot::points("recommended", {c.values[0]}, {c.max_impact_force_n}, plot::colours::blue), 9, 1.8));
  }
  p.key = plot::KeyPlacement::OutsideRight;
  return p;
}

/// The first two variables' grid at one value of the others: axes, candidate classes and Fmax.
struct DesignGridSlice {
  std::vector<double> xs, ys, classes, fmax;
};

/// The slice at the recommended (else the first) value of the variables beyond the first two.
DesignGridSlice design_grid_slice(const DesignRecommendation& r) {
  const std::size_t nx = r.grid_shape[0], ny = r.grid_shape[1];
  std::size_t slice = 0;  // linear offset of the higher variables
  if (r.variables.size() > 2) {
    const std::size_t ref = r.recommended.value_or(0);
    slice = ref - ref % (nx * ny);
  }
  DesignGridSlice g{std::vector<double>(nx), std::vector<double>(ny), std::vector<double>(nx * ny),
                    std::vector<double>(nx * ny)};
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const DesignCandidate& c = r.candidates[slice + j * nx + i];
      g.xs[i] = c.values[0];
      g.ys[j] = c.values[1];
      g.classes[j * nx + i] = candidate_class(c);
      g.fmax[j * nx + i] = c.max_impact_force_n > 0.0 ? c.max_impact_force_n : kNaN;
    }
  return g;
}

/// The current and recommended designs marked on a map over the first two variables.
void add_design_markers(plot::Panel& p, const DesignRecommendation& r) {
  p.series.push_back(marker(
      plot::points("current design", {r.current_values[0]}, {r.current_values[1]}, plot::colours::black), 5, 1.6));
  if (r.recommended) {
    const auto& c = r.candidates[*r.recommended];
    p.series.push_back(marker(plot::points("recommended", {c.values[0]}, {c.values[1]}, plot::colours::blue), 9, 2.0));
  }
  p.key = plot::KeyPlacement::Below;
}

/// Two (or more) variables: the pass/fail class map and the Fmax map over the first two.
std::vector<plot::Panel> safe_region_map_panels(const DesignRecommendation& r, const plot::Axis& ax) {
  const DesignGridSlice g = design_grid_slice(r);
  plot::Panel map;
  map.title = "check over the search envelope";
  map.x = ax;
  map.y = plot::axis(r.variables[1].key, display_unit_of(r.variables[1].key));
  map.heat_map = plot::HeatMap{g.xs, g.ys, g.classes,
                               plot::DiscreteLegend{{{1.0, "passes", plot::colours::green},
                                                     {2.0, "fails: subharmonic / irregular regime", plot::colours::red},
                                                     {3.0, "fails: loads or start-up", plot::colours::orange},
                                                     {4.0, "invalid design", plot::colours::grey}}}};
  plot::Panel force = map;
  force.title = "largest impact force Fmax";
  force.heat_map =
      plot::HeatMap{g.xs, g.ys, g.fmax, plot::ColourBar{plot::axis("Fmax", plot::DisplayUnit::Kilonewton)}};
  add_design_markers(map, r);
  add_design_markers(force, r);
  force.key = plot::KeyPlacement::Hidden;
  return {map, force};
}

plot::Figure safe_region_figure(const Case& current, const DesignRecommendation& r) {
  plot::Figure f;
  f.name = "design_safe_region";
  f.title = "Design variables: safe region — " + current.name;
  const plot::Axis ax = plot::axis(r.variables[0].key, display_unit_of(r.variables[0].key));
  if (r.variables.size() == 1) {
    f.panels = {force_over_variable_panel(r, ax)};
    f.caption =
        "Designs of the grid that pass (green) and fail (red) the check over the search envelope; "
        "the current design (black square) and the recommended one (blue triangle).";
    return f;
  }
  f.panels = safe_region_map_panels(r, ax);
  f.columns = 1;
  f.size = {1200, 1200};
  f.aligned_plot_areas = true;  // both maps over the same axes: the designs line up
  f.caption =
      "Safe region of the design grid (green) with the current design (black square) and the recommended "
      "one (blue triangle); below: the largest impact force over the search envelope.";
  return f;
}

// ---- text ------------------------------------------------------------------------------

std::string range_text(double lo, double hi, const char* unit) {
  return lo == hi ? fmt::format("{:.6g} {}", lo, unit) : fmt::format("{:.6g}-{:.6g} {}", lo, hi, unit);
}

/// One line of the text summary: a label column, then the text.
void add_line(std::string& s, const char* label, const std::string& text) {
  s += fmt::format("  {:<13}{}\n", label, text);
}

/// The case, the envelope searched and the verdict.
std::string envelope_and_verdict_text(const Case& current, const DesignCheck& check) {
  const EnvelopeCheck& e = check.envelope;
  const EnvelopeGrid& g = e.grid;
  std::string s = fmt::format("Design check: {}\n", current.name);
  add_line(s, "envelope",
           fmt::format("m2 {} ({}) x nu {} ({}) x contact {}: {} points, {} regime runs",
                       range_text(g.masses_kg.front(), g.masses_kg.back(), "kg"), g.masses_kg.size(),
                       range_text(g.frequencies_hz.front(), g.frequencies_hz.back(), "Hz"), g.frequencies_hz.size(),
                       g.stiffness_factors.size() * g.damping_factors.size(), g.points.size(), e.regime_runs));
  add_line(s, "verdict", check.verdict.summary);
  if (!check.stopped.empty()) add_line(s, "status", "stopped early: " + check.stopped);
  return s;
}

/// The findings of one kind: how many, the mass and frequency ranges they span, the worst one.
struct FindingGroup {
  std::string label;
  int count = 0;
  double m_lo = 1e300, m_hi = -1e300, f_lo = 1e300, f_hi = -1e300;
  double worst = 0.0;
  std::string example;
};

std::string finding_group_label(const Finding& f) {
  if (f.kind != FindingKind::Regime) return to_string(f.kind);
  return "regime " + (f.value > 1.0 ? fmt::format("k = {:g}", f.value) : std::string("quasi-periodic/chaotic"));
}

void add_to_group(FindingGroup& gr, const Finding& f, const EnvelopeGrid& g) {
  ++gr.count;
  if (f.envelope_point) {
    const EnvelopePoint& p = g.points[*f.envelope_point];
    gr.m_lo = std::min(gr.m_lo, p.mass_kg);
    gr.m_hi = std::max(gr.m_hi, p.mass_kg);
    gr.f_lo = std::min(gr.f_lo, p.frequency_hz);
    gr.f_hi = std::max(gr.f_hi, p.frequency_hz);
  }
  if (std::isfinite(f.value) && f.value > gr.worst) {
    gr.worst = f.value;
    gr.example = f.where + ": " + f.what;
  }
  if (gr.example.empty()) gr.example = f.where + ": " + f.what;
}

/// The findings grouped by what fails, groups in the order their first finding appears.
std::vector<FindingGroup> group_findings(const DesignCheck& check) {
  std::vector<FindingGroup> groups;
  std::map<std::string, std::size_t> index;
  for (const auto& f : check.verdict.findings) {
    const std::string label = finding_group_label(f);
    auto [it, inserted] = index.try_emplace(label, groups.size());
    if (inserted) {
      groups.emplace_back();
      groups.back().label = label;
    }
    add_to_group(groups[it->second], f, check.envelope.grid);
  }
  return groups;
}

/// Failing points grouped by what fails, with the mass and frequency ranges.
std::string failures_text(const DesignCheck& check) {
  std::string s;
  for (const FindingGroup& gr : group_findings(check)) {
    std::string where = gr.m_lo <= gr.m_hi ? fmt::format(" at m2 {}, nu {}", range_text(gr.m_lo, gr.m_hi, "kg"),
                                                         range_text(gr.f_lo, gr.f_hi, "Hz"))
                                           : std::string();
    add_line(s, "fails", fmt::format("{} ({} finding{}){}", gr.label, gr.count, gr.count == 1 ? "" : "s", where));
    add_line(s, "", "e.g. " + gr.example);
  }
  return s;
}

/// The attractors the verdict rests on, by kind, and how complete each point's search was
/// (SearchCoverage, analysis/regime.hpp): the worst point's miss probability and unseen share.
std::string attractors_checked_text(const EnvelopeCheck& e) {
  std::map<std::string, std::pair<int, double>> kinds;  // name -> (points, largest Fmax)
  std::size_t attractors = 0;
  for (const auto& p : e.points) {
    std::map<std::string, bool> here;
    for (const auto& a : p.search.attractors) {
      ++attractors;
      const RegimeReport& r = a.report;
      const std::string name =
          r.regime == RegimeClass::Periodic ? fmt::format("k = {}", r.multiplicity) : std::string(to_string(r.regime));
      auto& [points, fmax] = kinds[name];
      if (!here[name]) ++points, here[name] = true;
      fmax = std::max(fmax, r.max_impact_force_n);
    }
  }
  const EnvelopePointCheck* least = least_covered_point(e);
  std::string s = fmt::format("Attractors checked: {} over {} points:", attractors, e.points.size());
  for (const auto& [name, v] : kinds) s += fmt::format(" {} at {} points (Fmax up to {:.1f} kN);", name, v.first, v.second / 1e3);
  s += "\n";
  if (least)
    s += fmt::format("Search coverage (least covered point, {} kg, {} Hz): {}.\n", least->point.mass_kg,
                     least->point.frequency_hz, coverage_text(least->search.coverage));
  return s;
}

/// Extreme loads over the envelope.
std::string extreme_loads_text(const EnvelopeCheck& e) {
  const EnvelopePointCheck* worst = nullptr;
  for (const auto& p : e.points)
    if (!worst || p.max_impact_force_n > worst->max_impact_force_n) worst = &p;
  std::string s;
  if (worst)
    add_line(s, "Fmax",
             fmt::format("{} at {} ({}), max support force {}, max sigma {:.3f}", kn(worst->max_impact_force_n),
                         describe(worst->point), code_name(multiplicity_code(*worst)), kn(e.max_support_force_n),
                         e.max_sigma));
  return s;
}

std::string passage_text(const TransientPassage& p) {
  return fmt::format("{} (m2 {:.0f} kg, {:.3g} s): peak {:.2f} mm at {:.2f} Hz, support force {} at {:.2f} Hz{}",
                     p.name, p.load_mass_kg, p.ramp_duration_s, p.peak_displacement.value * 1e3,
                     p.peak_displacement.frequency_hz, kn(p.peak_support_force.value),
                     p.peak_support_force.frequency_hz,
                     p.status == RunStatus::Finished ? "" : std::string(" [") + to_string(p.status) + "]");
}

/// The passage through resonance at start-up (and run-down).
std::string startup_text(const StartupTransient& st) {
  std::string s;
  add_line(s, "start-up",
           fmt::format("natural frequencies {:.2f}-{:.2f} Hz", st.natural_frequencies.low_hz,
                       st.natural_frequencies.high_hz));
  add_line(s, "", passage_text(st.run_up));
  if (st.run_down) add_line(s, "", passage_text(*st.run_down));
  return s;
}

/// One shake-out cycle: impacts, force ranges and fatigue of the springs and the grid.
std::string shake_out_loads_text(const ShakeOutLoads& l) {
  std::string s;
  add_line(s, "loads",
           fmt::format("one {:.3g} s shake-out cycle ({:.0f} -> {:.0f} kg): {} impacts, Fmax {}", l.cycle_duration_s,
                       l.initial_mass_kg, l.final_mass_kg, l.impacts, kn(l.max_impact_force_n)));
  for (const ComponentLoads* c : {&l.springs, &l.grid}) {
    std::string d = c->damage_per_hour ? fmt::format(", Miner damage {:.3g}/h (life {:.3g} h)", *c->damage_per_hour,
                                                     1.0 / *c->damage_per_hour)
                                       : std::string(", no S-N curve given");
    add_line(s, "",
             fmt::format("{}: force {} to {}, {:.0f} rainflow cycles{}", c->component, kn(c->min_force_n),
                         kn(c->max_force_n), total_cycles(c->cycles), d));
  }
  return s;
}

/// "key min..max, key min..max" of the design variables.
std::string variable_ranges_text(const std::vector<DesignVariable>& variables) {
  std::string v;
  for (const auto& x : variables)
    v += fmt::format("{}{} {}..{}", v.empty() ? "" : ", ", x.key, format_design_value(x.key, x.min),
                     format_design_value(x.key, x.max));
  return v;
}

/// The recommended design with its margin, the Fmax drop and what its verification found.
std::string recommended_design_text(const DesignCheck& check, const DesignRecommendation& rec) {
  std::string s;
  const DesignCandidate& c = rec.candidates[*rec.recommended];
  add_line(
      s, "recommended",
      fmt::format(
          "{} (margin {}, {})", values_text(rec.variables, c.values),
          std::isfinite(c.margin) ? fmt::format("{:.3g}", c.margin) : std::string("no failing design in the grid"),
          rec.verification && rec.verification->verdict.safe ? "verified safe on the full envelope" : "not verified"));
  if (const auto drop = fmax_drop(check, &rec))
    add_line(s, "",
             fmt::format("Fmax over the envelope {} -> {} ({:+.1f} %)", kn(drop->current), kn(drop->recommended),
                         -100.0 * drop->relative()));
  if (rec.verification && rec.verification->startup)
    add_line(s, "",
             fmt::format("start-up peak support force {} (run-up)",
                         kn(rec.verification->startup->run_up.peak_support_force.value)));
  if (rec.verification && rec.verification->loads)
    for (const ComponentLoads* loads : {&rec.verification->loads->springs, &rec.verification->loads->grid})
      if (loads->damage_per_hour)
        add_line(s, "",
                 fmt::format("{}: Miner damage {:.3g}/h (life {:.3g} h)", loads->component, *loads->damage_per_hour,
                             1.0 / *loads->damage_per_hour));
  return s;
}

/// The design search: the grid, the recommendation (or why none) and the designs verification rejected.
std::string recommendation_text(const DesignCheck& check, const DesignRecommendation& rec) {
  std::string s;
  add_line(s, "design grid",
           fmt::format("{} designs over {}, {} pass", rec.candidates.size(), variable_ranges_text(rec.variables),
                       rec.passing));
  if (rec.recommended) s += recommended_design_text(check, rec);
  else add_line(s, "recommended", "none: " + rec.message);
  for (const auto& x : rec.rejected_by_verification)
    add_line(s, "rejected",
             fmt::format("{}: {}", values_text(rec.variables, rec.candidates[x.candidate].values), x.reason));
  return s;
}

}  // namespace

std::string format_design_value(const std::string& key, double v) {
  const std::string u = si_unit_of(key);
  if (u == "m") return fmt::format("{:.6g} mm", v * 1e3);
  if (u == "N/m") return fmt::format("{:.6g} kN/m", v / 1e3);
  if (u == "N") return fmt::format("{:.6g} kN", v / 1e3);
  if (u == "1" || u.empty()) return fmt::format("{:.6g}", v);
  return fmt::format("{:.6g} {}", v, u);
}

std::string design_json(const Case& current, const DesignCheck& check, const DesignRecommendation* rec) {
  Json j;
  j["case"] = current.name;
  // As summary.json's status: "finished", or "stopped_early" with the reason (Ctrl-C, out of
  // memory); the envelope then holds the finished points only.
  j["status"] = check.stopped.empty() ? "finished" : "stopped_early";
  j["status_message"] = check.stopped.empty() ? "every part of the check ran" : check.stopped;
  const Json parts = check_json(check);
  for (const auto& [k, v] : parts.items()) j[k] = v;
  // Plausibility: each distinct warning once, and the keys each envelope point carries.
  const auto plausibility = envelope_plausibility(current, check.envelope);
  Json grouped = Json::array();
  for (const GroupedWarning& g : group_warnings(plausibility))
    grouped.push_back(to_string(g, plausibility.size(), "envelope point"));
  j["plausibility_warnings"] = grouped;
  for (std::size_t i = 0; i < plausibility.size(); ++i)
    j["envelope"]["points"][i]["plausibility_warnings"] = distinct_keys(plausibility[i]);
  j["recommendation"] = rec ? recommendation_json(check, *rec) : Json(nullptr);
  return j.dump(2) + "\n";
}

std::vector<plot::Figure> design_figures(const Case& current, const DesignCheck& check,
                                         const DesignRecommendation* rec) {
  std::vector<plot::Figure> figures;
  const EnvelopeCheck& e = check.envelope;
  {
    plot::Panel p = envelope_panel("worst regime reachable");
    p.heat_map = plot::HeatMap{e.grid.masses_kg, e.grid.frequencies_hz,
                               envelope_map(
                                   e, [](const EnvelopePointCheck& x) { return multiplicity_code(x); },
                                   [](double a, double b) { return severity(a) > severity(b); }),
                               plot::multiplicity_legend()};
    plot::Figure f;
    f.name = "envelope_multiplicity";
    f.title = "Operating envelope: multiplicity — " + current.name;
    f.caption =
        "Worst regime reachable from the initial-condition set at each load mass and excitation frequency "
        "(k = 1: harmonic; worst over the contact spread).";
    f.panels = {p};
    figures.push_back(f);
  }
  {
    plot::Panel s = envelope_panel("σ = Fmax(k) / Fmax(1)");
    s.heat_map = plot::HeatMap{
        e.grid.masses_kg, e.grid.frequencies_hz,
        envelope_map(
            e, [](const EnvelopePointCheck& x) { return x.max_sigma; }, [](double a, double b) { return a > b; }),
        plot::ColourBar{plot::axis("σ", plot::DisplayUnit::None)}};
    plot::Panel fm = envelope_panel("largest impact force Fmax");
    fm.heat_map = plot::HeatMap{e.grid.masses_kg, e.grid.frequencies_hz,
                                envelope_map(
                                    e, [](const EnvelopePointCheck& x) { return x.max_impact_force_n; },
                                    [](double a, double b) { return a > b; }),
                                plot::ColourBar{plot::axis("Fmax", plot::DisplayUnit::Kilonewton)}};
    plot::Figure f;
    f.name = "envelope_sigma";
    f.title = "Operating envelope: σ and Fmax — " + current.name;
    f.caption = "σ = Fmax(k) / Fmax(1) of the worst reachable regime, and the largest impact force, over the envelope.";
    f.panels = {s, fm};
    figures.push_back(f);
  }
  if (rec && !rec->candidates.empty()) figures.push_back(safe_region_figure(current, *rec));
  if (check.startup) figures.push_back(startup_figure(current, *check.startup));
  if (check.loads && check.loads->status == RunStatus::Finished) figures.push_back(loads_figure(current, *check.loads));
  return figures;
}

std::string design_text_summary(const Case& current, const DesignCheck& check, const DesignRecommendation* rec) {
  std::string s = envelope_and_verdict_text(current, check);
  s += failures_text(check);
  s += attractors_checked_text(check.envelope);
  s += extreme_loads_text(check.envelope);
  if (check.startup) s += startup_text(*check.startup);
  if (check.loads) s += shake_out_loads_text(*check.loads);
  if (rec) s += recommendation_text(check, *rec);
  return s;
}

WrittenOutput write_design_result(const std::filesystem::path& dir, const CaseFile& current_file,
                                  const DesignCheck& check, const DesignRecommendation* rec,
                                  const DesignOutputOptions& options) {
  const Case& current = current_file.machine;
  WrittenOutput out;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError(fmt::format("{}: cannot create the output folder: {}", dir.string(), ec.message()));
  write_file_atomically(dir / "design.json", design_json(current, check, rec));
  out.files.push_back(dir / "design.json");
  if (rec && rec->recommended_case) {
    const DesignCandidate& c = rec->candidates[*rec->recommended];
    write_file_atomically(
        dir / "recommended_case.toml",
        fmt::format("# Recommended by `vibroimpact design`: {}\n{}", values_text(rec->variables, c.values),
                    case_to_toml(CaseFile{*rec->recommended_case, current_file.solver, current_file.output})));
    out.files.push_back(dir / "recommended_case.toml");
  }
  if (!options.plots) return out;
  ReportContent report;
  report.title = "Design check — " + current.name;
  report.case_toml_text = case_to_toml(current_file);
  report.summary.emplace_back("verdict", check.verdict.summary);
  std::size_t shown = 0;
  for (const auto& f : check.verdict.findings) {
    if (++shown > 12) {
      report.summary.emplace_back("…",
                                  fmt::format("{} more findings in design.json", check.verdict.findings.size() - 12));
      break;
    }
    report.summary.emplace_back(to_string(f.kind), f.where + ": " + f.what);
  }
  report.summary.emplace_back("summary", design_text_summary(current, check, rec));
  const auto plausibility = envelope_plausibility(current, check.envelope);
  for (const GroupedWarning& g : group_warnings(plausibility))
    report.warnings.push_back(to_string(g, plausibility.size(), "envelope point"));
  write_figures_and_report(dir, design_figures(current, check, rec), options.plot, std::move(report), out);
  return out;
}

}  // namespace vibroimpact
