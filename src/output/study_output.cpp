// SPDX-License-Identifier: MIT
#include "vibroimpact/output/study_output.hpp"

#include <cctype>
#include <cmath>
#include <iterator>
#include <map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "vibroimpact/formats/atomic_file.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/formats/case_keys.hpp"
#include "vibroimpact/analysis/study_plausibility.hpp"
#include "vibroimpact/output/html_report.hpp"
#include "vibroimpact/plot/study_figures.hpp"
#include "json_number.hpp"

namespace vibroimpact {
namespace {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;


/// A free-text CSV field that every plain reader splits right (numpy.genfromtxt does not
/// understand quoting): commas become ';', quotes '\'', line breaks spaces; never quoted.
std::string csv_text(const std::string& s) {
  std::string out = s;
  for (char& c : out) {
    if (c == ',') c = ';';
    else if (c == '"') c = '\'';
    else if (c == '\n' || c == '\r') c = ' ';
  }
  return out;
}

std::string num(double v) { return fmt::format("{}", v); }  // shortest round trip; nan, inf

void write_text(const fs::path& file, const std::string& text, WrittenOutput& w) {
  write_file_atomically(file, text);
  w.files.push_back(file);
}

std::string regime_name(const RegimeReport& r) {
  return r.regime == RegimeClass::Periodic ? fmt::format("period {}", r.multiplicity)
                                           : std::string(to_string(r.regime));
}

std::string short_number(double v, const char* fmtspec = "{:.4g}") {
  return std::isfinite(v) ? fmt::format(fmt::runtime(fmtspec), v) : "n/a";
}

// "support.offset" in m -> "support.offset_m"; "N*s/m" -> "_n_s_per_m" (the suffix convention of
// the other columns: SI unit in the name, so plain CSV readers keep it).
std::string axis_column(const SweepAxis& a) {
  const KeyInfo* info = find_case_key(a.key);
  if (!info || info->unit.empty() || info->unit == "1") return a.key;
  std::string suffix;
  for (const char c : info->unit) {
    if (c == '/') suffix += "_per_";
    else if (c == '*' || c == ' ') suffix += '_';
    else if (c == '^') continue;
    else if (c == '.') suffix += 'p';
    else if (c == '-') suffix += "minus";
    else suffix += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return a.key + "_" + suffix;
}

std::string header_keys(const SweepDefinition& def) {
  std::string s;
  for (const auto& a : def.axes) {
    s += ',';
    s += axis_column(a);
  }
  return s;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Regime folder

std::string coverage_text(const SearchCoverage& c) {
  if (c.random_starts == 0) return "no random starts: no estimate of what the search may have missed";
  std::string s = fmt::format(
      "{} random starts: a basin of {:.3g} % share is missed by all with probability {:.3g} (one of {:.3g} % with 5 %); "
      "{} attractor{} reached by one random start only (Good-Turing unseen share {:.3g})",
      c.random_starts, 100.0 * c.stated_share, c.miss_probability, 100.0 * c.share_found_at_95, c.singletons,
      c.singletons == 1 ? "" : "s", c.unseen_share_estimate);
  if (c.found_by_continuation_only > 0)
    s += fmt::format("; {} found only by the continuation starts", c.found_by_continuation_only);
  return s;
}

std::string regime_json(const CaseFile& file, const AttractorSearch& search, const AttractorSearchOptions& options) {
  const Case& c = file.machine;
  ojson j;
  j["case_name"] = c.name;
  const RegimeOptions& r = options.regime;
  j["options"] = {{"max_multiplicity", r.max_multiplicity},
                  {"min_transient_periods", r.min_transient_periods},
                  {"max_transient_periods", r.max_transient_periods},
                  {"tolerance", json_number(r.tolerance)},
                  {"loose_tolerance", json_number(r.loose_tolerance)},
                  {"analysis_periods", r.analysis_periods},
                  {"chaos_test_periods", r.chaos_test_periods},
                  {"mass_handling", r.mass_handling == MassHandling::FrozenMass ? "frozen" : "drift_compensated"},
                  {"frozen_mass_kg", r.frozen_mass_kg ? json_number(*r.frozen_mass_kg) : ojson(nullptr)},
                  {"starts",
                   {{"zero", options.starts.zero},
                    {"static_equilibrium", options.starts.static_equilibrium},
                    {"random", options.starts.random_starts},
                    {"seed", options.starts.seed},
                    {"displacement_box_m", json_number(options.starts.displacement_box_m)},
                    {"velocity_box_mps", json_number(options.starts.velocity_box_mps)}}}};
  // As summary.json's status: "finished", or "stopped_early" with the reason (Ctrl-C, out of
  // memory); the attractors are then those of the `starts` that finished of `planned_starts`.
  j["status"] = search.stopped.empty() ? "finished" : "stopped_early";
  j["status_message"] = search.stopped.empty() ? "every start ran" : search.stopped;
  j["starts"] = search.starts;
  j["planned_starts"] = search.planned_starts;
  j["harmonic_force_n"] = search.harmonic_force_n ? json_number(*search.harmonic_force_n) : ojson(nullptr);
  j["note"] = search.note;
  // The phase of every stroboscopic point below (omega t = 2 pi n + phase): where a start
  // from them (continue --from-regime) must be put in time.
  j["stroboscope_phase_rad"] = json_number(options.regime.stroboscope_phase_rad);
  const SearchCoverage& cov = search.coverage;
  j["coverage"] = {{"random_starts", cov.random_starts},
                   {"continuation_step", json_number(options.starts.continuation_step)},
                   {"stated_share", json_number(cov.stated_share)},
                   {"miss_probability", json_number(cov.miss_probability)},
                   {"share_found_at_95", json_number(cov.share_found_at_95)},
                   {"singletons", cov.singletons},
                   {"unseen_share_estimate", json_number(cov.unseen_share_estimate)},
                   {"found_by_continuation_only", cov.found_by_continuation_only}};
  ojson list = ojson::array();
  for (std::size_t i = 0; i < search.attractors.size(); ++i) {
    const Attractor& a = search.attractors[i];
    const RegimeReport& rep = a.report;
    ojson strobe = ojson::array();
    for (const auto& p : rep.stroboscope) strobe.push_back({json_number(p.w1), json_number(p.v1), json_number(p.w2), json_number(p.v2)});
    list.push_back({{"index", i + 1},
                    {"regime", to_string(rep.regime)},
                    {"multiplicity", rep.multiplicity},
                    {"basin_share", json_number(a.basin_share)},
                    {"starts_reached", a.starts_reached},
                    {"start_indices", a.start_indices},
                    {"impacts_per_cycle", json_number(rep.impacts_per_cycle)},
                    {"max_impact_force_n", json_number(rep.max_impact_force_n)},
                    {"max_support_force_n", json_number(rep.max_support_force_n)},
                    {"frame_amplitude_m", json_number(rep.frame_amplitude_m)},
                    {"load_amplitude_m", json_number(rep.load_amplitude_m)},
                    {"mean_impact_velocity_mps", json_number(rep.mean_impact_velocity_mps)},
                    {"sigma", json_number(a.sigma)},
                    {"sigma_reference", a.sigma_reference},
                    {"method", rep.method},
                    {"detail", rep.detail},
                    {"settled", rep.settled},
                    {"transient_periods", rep.transient_periods},
                    {"period_residual", json_number(rep.period_residual)},
                    {"zero_one_k", json_number(rep.zero_one_k)},
                    {"largest_lyapunov_per_s", json_number(rep.largest_lyapunov_per_s)},
                    {"window_periods", rep.window_periods},
                    {"impacts_in_window", rep.impacts_in_window},
                    {"stroboscope_w1_v1_w2_v2", strobe}});
  }
  j["attractors"] = list;
  // Plausibility of the machine and of its attractors' steady cycles (study_plausibility.hpp).
  ojson warnings = ojson::array();
  for (const PlausibilityWarning& w : search_plausibility(c, search)) warnings.push_back(to_string(w));
  j["plausibility_warnings"] = warnings;
  j["case_toml"] = case_to_toml(file);
  return j.dump(2) + "\n";
}

WrittenOutput write_regime_outputs(const fs::path& dir, const CaseFile& file, const AttractorSearch& search,
                                   const AttractorSearchOptions& options, const StudyOutputOptions& out) {
  WrittenOutput w;
  const Case& c = file.machine;
  write_text(dir / "regime.json", regime_json(file, search, options), w);
  write_text(dir / "case.toml", case_to_toml(file), w);
  for (std::size_t i = 0; i < search.attractors.size(); ++i) {
    const RegimeReport& r = search.attractors[i].report;
    fmt::memory_buffer b;
    fmt::format_to(std::back_inserter(b),
                   "t_s,w1_m,v1_mps,w2_m,v2_mps,rel_m,rel_mps,contact_force_n,support_force_n\n");
    for (std::size_t m = 0; m < r.t_s.size(); ++m)
      fmt::format_to(std::back_inserter(b), "{},{},{},{},{},{},{},{},{}\n", r.t_s[m], r.w1_m[m], r.v1_mps[m], r.w2_m[m],
                     r.v2_mps[m], r.w2_m[m] - r.w1_m[m], r.v2_mps[m] - r.v1_mps[m], r.contact_force_n[m],
                     r.support_force_n[m]);
    write_text(dir / fmt::format("attractor_{}_cycle.csv", i + 1), fmt::to_string(b), w);
    fmt::memory_buffer s;
    fmt::format_to(std::back_inserter(s), "n,w1_m,v1_mps,w2_m,v2_mps\n");
    // Without a period: the 0-1 test's samples, then the window's, in time order.
    std::vector<StroboscopicPoint> all = r.zero_one_samples;
    all.insert(all.end(), r.stroboscope.begin(), r.stroboscope.end());
    for (std::size_t m = 0; m < all.size(); ++m) {
      const auto& p = all[m];
      fmt::format_to(std::back_inserter(s), "{},{},{},{},{}\n", m, p.w1, p.v1, p.w2, p.v2);
    }
    write_text(dir / fmt::format("attractor_{}_stroboscope.csv", i + 1), fmt::to_string(s), w);
  }
  if (!out.plots) return w;
  ReportContent report;
  report.title = "Regimes — " + c.name;
  report.case_toml_text = case_to_toml(file);
  if (!search.stopped.empty())
    report.summary.push_back({"status", fmt::format("stopped early after {} of {} starts: {}", search.starts,
                                                    search.planned_starts, search.stopped)});
  report.summary.push_back({"starts", std::to_string(search.starts)});
  report.summary.push_back({"attractors found", std::to_string(search.attractors.size())});
  if (!search.note.empty()) report.summary.push_back({"note", search.note});
  report.summary.push_back({"coverage", coverage_text(search.coverage)});
  for (std::size_t i = 0; i < search.attractors.size(); ++i) {
    const Attractor& a = search.attractors[i];
    const RegimeReport& r = a.report;
    report.summary.push_back(
        {fmt::format("attractor {}", i + 1),
         fmt::format("{}; basin {:.0f} %; {} impacts per cycle; Fmax {} kN; support force {} kN; "
                     "amplitudes w1 {} mm, w2 {} mm; sigma {} ({}); decided by {}",
                     regime_name(r), 100.0 * a.basin_share, short_number(r.impacts_per_cycle, "{:.3g}"),
                     short_number(r.max_impact_force_n / 1e3), short_number(r.max_support_force_n / 1e3),
                     short_number(r.frame_amplitude_m * 1e3), short_number(r.load_amplitude_m * 1e3),
                     short_number(a.sigma, "{:.3f}"), a.sigma_reference, r.method)});
  }
  report.warnings = w.warnings;
  for (const PlausibilityWarning& pw : search_plausibility(c, search)) report.warnings.push_back(to_string(pw));
  write_figures_and_report(dir, plot::regime_figures(c, search), out.plot, std::move(report), w);
  return w;
}

// ---------------------------------------------------------------------------------------------
// Sweep folder

std::string sweep_csv(const SweepDefinition& def, const SweepResults& results,
                      const std::vector<std::vector<PlausibilityWarning>>& warnings) {
  const auto sigma = resolve_sigma(def, results);
  fmt::memory_buffer b;
  fmt::format_to(std::back_inserter(b),
                 "point{},attractor,regime,k,basin_share,impacts_per_cycle,max_impact_force_n,max_support_force_n,"
                 "sigma,sigma_reference,frame_amplitude_m,load_amplitude_m,mean_impact_velocity_mps,"
                 "transient_periods,settled,method,point_dangerous_basin_share,point_random_starts,point_coverage_share,"
                 "point_miss_probability,point_share_found_at_95,point_unseen_share_good_turing,largest_lyapunov_per_s,plausibility_warnings\n",
                 header_keys(def));
  for (std::size_t p = 0; p < results.points.size(); ++p) {
    if (!results.points[p]) continue;
    const SweepPointResult& pt = *results.points[p];
    std::string prefix = std::to_string(p);
    for (double v : pt.values) {
      prefix += ',';
      prefix += num(v);
    }
    const SearchCoverage& cov = pt.coverage;
    const std::string coverage = fmt::format("{},{},{},{},{}", cov.random_starts, num(cov.stated_share),
                                             num(cov.miss_probability), num(cov.share_found_at_95),
                                             num(cov.unseen_share_estimate));
    for (std::size_t i = 0; i < pt.attractors.size(); ++i) {
      const SweepAttractor& a = pt.attractors[i];
      const ResolvedSigma& s = sigma[p][i];
      fmt::format_to(std::back_inserter(b), "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", prefix, i + 1,
                     to_string(a.regime), a.multiplicity, num(a.basin_share), num(a.impacts_per_cycle),
                     num(a.max_impact_force_n), num(a.max_support_force_n), num(s.sigma), csv_text(s.reference),
                     num(a.frame_amplitude_m), num(a.load_amplitude_m), num(a.mean_impact_velocity_mps),
                     a.transient_periods, a.settled ? 1 : 0, csv_text(a.method), num(dangerous_basin_share(pt)), coverage,
                     num(a.largest_lyapunov_per_s), p < warnings.size() ? warning_keys(warnings[p]) : std::string("none"));
    }
  }
  return fmt::to_string(b);
}

namespace {
template <class Row>
std::string branch_csv(const SweepDefinition& def, const SweepResults& results, const char* columns, Row row) {
  fmt::memory_buffer b;
  fmt::format_to(std::back_inserter(b), "direction,step,{},{}\n", axis_column(def.axes.at(0)), columns);
  for (const auto* branch : {&results.up, &results.down})
    for (const auto& s : *branch) row(b, fmt::format("{},{},{}", to_string(s.direction), s.step, num(s.value)), s);
  return fmt::to_string(b);
}
}  // namespace

std::string bifurcation_csv(const SweepDefinition& def, const SweepResults& results) {
  return branch_csv(def, results, "regime,k,sample,w1_m",
                    [](fmt::memory_buffer& b, const std::string& pre, const BifurcationStep& s) {
                      for (std::size_t i = 0; i < s.stroboscope_w1_m.size(); ++i)
                        fmt::format_to(std::back_inserter(b), "{},{},{},{},{}\n", pre, to_string(s.regime),
                                       s.multiplicity, i, num(s.stroboscope_w1_m[i]));
                    });
}

std::string bifurcation_impacts_csv(const SweepDefinition& def, const SweepResults& results) {
  return branch_csv(def, results, "impact,peak_force_n,impact_velocity_mps",
                    [](fmt::memory_buffer& b, const std::string& pre, const BifurcationStep& s) {
                      for (std::size_t i = 0; i < s.impact_peaks_n.size(); ++i)
                        fmt::format_to(std::back_inserter(b), "{},{},{},{}\n", pre, i, num(s.impact_peaks_n[i]),
                                       num(i < s.impact_velocities_mps.size() ? s.impact_velocities_mps[i] : NAN));
                    });
}

std::string bifurcation_steps_csv(const SweepDefinition& def, const SweepResults& results) {
  return branch_csv(def, results, "regime,k,transient_periods,frame_amplitude_m,max_impact_force_n,impacts",
                    [](fmt::memory_buffer& b, const std::string& pre, const BifurcationStep& s) {
                      fmt::format_to(std::back_inserter(b), "{},{},{},{},{},{},{}\n", pre, to_string(s.regime),
                                     s.multiplicity, s.transient_periods, num(s.frame_amplitude_m),
                                     num(s.max_impact_force_n), s.impact_peaks_n.size());
                    });
}

WrittenOutput write_sweep_outputs(const fs::path& dir, const CaseFile& base, const SweepDefinition& def,
                                  const SweepResults& results, const StudyOutputOptions& out) {
  WrittenOutput w;
  const auto plausibility = sweep_plausibility(base, def, results);
  write_text(dir / "sweep.csv", sweep_csv(def, results, plausibility), w);
  write_text(dir / "case.toml", case_to_toml(base), w);
  if (def.bifurcation.enabled) {
    write_text(dir / "bifurcation.csv", bifurcation_csv(def, results), w);
    write_text(dir / "bifurcation_impacts.csv", bifurcation_impacts_csv(def, results), w);
    write_text(dir / "bifurcation_steps.csv", bifurcation_steps_csv(def, results), w);
  }
  const auto sigma = resolve_sigma(def, results);
  std::size_t neighbour_referenced = 0;
  for (const auto& point : sigma)
    for (const auto& s : point) neighbour_referenced += s.reference_point.has_value() && s.reference.starts_with("warning");
  if (neighbour_referenced > 0)
    w.warnings.push_back(fmt::format("sigma of {} attractors uses another design's harmonic regime (nearest along {}, "
                                     "search.neighbour_sigma_reference): not the paper's sigma",
                                     neighbour_referenced, def.axes[0].key));
  if (!out.plots) return w;
  ReportContent report;
  report.title = "Parameter study — " + base.machine.name;
  report.case_toml_text = case_to_toml(base);
  for (const auto& a : def.axes)
    report.summary.push_back({"varied: " + a.key, fmt::format("{} values ({})", a.values.size(), a.spec)});
  report.summary.push_back({"points", fmt::format("{} of {}", results.points_done(), def.point_count())});
  // Counts of the dominant regime class, and the largest sigma found.
  std::map<std::string, std::size_t> classes;
  double sigma_max = NAN;
  std::string sigma_where;
  for (std::size_t p = 0; p < results.points.size(); ++p) {
    if (!results.points[p] || results.points[p]->attractors.empty()) continue;
    const auto& pt = *results.points[p];
    const auto& a = pt.attractors[dominant_attractor(pt)];
    classes[a.regime == RegimeClass::Periodic ? fmt::format("period {:2}", a.multiplicity) : to_string(a.regime)]++;
    for (std::size_t i = 0; i < pt.attractors.size(); ++i)
      if (std::isfinite(sigma[p][i].sigma) && !(sigma[p][i].sigma <= sigma_max)) {
        sigma_max = sigma[p][i].sigma;
        std::string at;
        for (std::size_t k = 0; k < def.axes.size(); ++k)
          at += fmt::format("{}{} = {:.6g}", k ? ", " : "", def.axes[k].key, pt.values[k]);
        sigma_where = fmt::format("point {} ({}), attractor {}: {}", p, at, i + 1, sigma[p][i].reference);
      }
  }
  for (const auto& [name, count] : classes)
    report.summary.push_back({"dominant regime: " + name, fmt::format("{} points", count)});
  if (std::isfinite(sigma_max))
    report.summary.push_back({"largest sigma", fmt::format("{:.4f} at {}", sigma_max, sigma_where)});
  report.warnings = w.warnings;
  for (const GroupedWarning& g : group_warnings(plausibility))
    report.warnings.push_back(to_string(g, def.point_count()));
  write_figures_and_report(dir, plot::sweep_figures(base.machine, def, results, sigma), out.plot, std::move(report), w);
  return w;
}

}  // namespace vibroimpact
