// SPDX-License-Identifier: MIT
#include "vibroimpact/design/design_recommendation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numeric>

#include <fmt/format.h>

#include "vibroimpact/errors.hpp"
#include "vibroimpact/formats/case_keys.hpp"
#include "vibroimpact/util/parallel_for.hpp"

namespace vibroimpact {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<double> normalised(std::span<const DesignVariable> vars, std::span<const double> values) {
  std::vector<double> u(vars.size());
  for (std::size_t i = 0; i < vars.size(); ++i) u[i] = (values[i] - vars[i].min) / (vars[i].max - vars[i].min);
  return u;
}

double distance(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

std::string first_failure(const std::vector<Finding>& findings) {
  if (findings.empty()) return {};
  return findings.front().where + ": " + findings.front().what;
}

bool has_startup_limits(const DesignLimits& l) {
  return l.max_startup_support_force_n.has_value() || l.max_startup_displacement_m.has_value();
}

}  // namespace

const char* to_string(RecommendationChoice c) {
  return c == RecommendationChoice::LargestMargin ? "largest_margin" : "nearest_to_current";
}

void DesignVariable::validate(const Case& c) const {
  const std::string field = "design.variable." + key;
  if (!find_case_key(key)) {
    try {
      (void)get_case_value(c, key);  // throws with the nearest key name
    } catch (const InvalidCase& e) {
      throw InvalidCase(field, e.what());
    }
  }
  if (is_run_setting_key(key)) throw InvalidCase(field, "is a run setting, not a property of the machine");
  if (!case_key_applies(c, key))
    throw InvalidCase(field, "does not apply to this case (" + find_case_key(key)->applies_to + " needed)");
  if (!(std::isfinite(min) && std::isfinite(max) && min < max))
    throw InvalidCase(field, fmt::format("needs min < max, got min = {}, max = {}", min, max));
  if (points < 2) throw InvalidCase(field, fmt::format("needs at least 2 points, got {}", points));
}

void DesignSearchOptions::validate(const Case& c) const {
  if (variables.empty() || variables.size() > 3)
    throw InvalidCase("design.variable", fmt::format("give 1 to 3 design variables, got {}", variables.size()));
  for (std::size_t i = 0; i < variables.size(); ++i) {
    variables[i].validate(c);
    for (std::size_t j = 0; j < i; ++j)
      if (variables[j].key == variables[i].key)
        throw InvalidCase("design.variable." + variables[i].key, "is given twice");
  }
  envelope.validate(c);
  if (max_verifications < 1) throw InvalidCase("design.max_verifications", "must be at least 1");
}

Case apply_design(const Case& c, std::span<const DesignVariable> variables, std::span<const double> values) {
  Case d = c;
  for (std::size_t i = 0; i < variables.size(); ++i) set_case_value(d, variables[i].key, values[i]);
  return d;
}

DesignRecommendation recommend_design(const Case& current, const DesignSearchOptions& search,
                                      const DesignCheckOptions& check_options) {
  const DesignCheckOptions check = check_options.with_solver_everywhere();
  search.validate(current);
  check.validate(current);
  const auto wall0 = std::chrono::steady_clock::now();
  DesignRecommendation rec;
  rec.variables = search.variables;
  const std::span<const DesignVariable> vars(rec.variables);
  for (const auto& v : vars) {
    rec.grid_shape.push_back(static_cast<std::size_t>(v.points));
    rec.current_values.push_back(get_case_value(current, v.key));
  }
  const std::vector<double> u_current = normalised(vars, rec.current_values);

  // The grid of designs (first variable fastest); designs that are not valid cases fail.
  const std::size_t n =
      std::accumulate(rec.grid_shape.begin(), rec.grid_shape.end(), std::size_t{1}, std::multiplies<>());
  std::vector<Case> designs;
  std::vector<std::size_t> design_of(n, n);  // candidate -> index into designs
  rec.candidates.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    DesignCandidate& cand = rec.candidates[i];
    std::size_t rest = i;
    for (std::size_t v = 0; v < vars.size(); ++v) {
      const std::size_t j = rest % rec.grid_shape[v];
      rest /= rec.grid_shape[v];
      cand.values.push_back(design_grid_value(vars[v], j));
    }
    cand.distance_to_current = distance(normalised(vars, cand.values), u_current);
    Case d = apply_design(current, vars, cand.values);
    try {
      validate(d);
      search.envelope.validate(d);
      design_of[i] = designs.size();
      designs.push_back(std::move(d));
    } catch (const InvalidCase& e) {
      cand.first_failure = std::string("invalid design: ") + e.what();
    }
  }

  EnvelopeCheckOptions eo = check.envelope_check;
  if (search.starts) eo.search.starts = *search.starts;
  const std::vector<EnvelopeCheck> checks = check_envelopes(designs, search.envelope, check.limits, eo);
  const bool startup = search.check_startup && check.check_startup && has_startup_limits(check.limits);
  std::vector<std::vector<Finding>> startup_found(designs.size());
  std::vector<double> startup_peak(designs.size(), 0.0);
  if (startup)
    parallel_for(designs.size(), eo.threads, [&](std::size_t d) {
      const StartupTransient s = simulate_startup(designs[d], check.startup);
      startup_found[d] = startup_findings(s, check.limits);
      startup_peak[d] = s.run_up.peak_support_force.value;
      if (s.run_down) startup_peak[d] = std::max(startup_peak[d], s.run_down->peak_support_force.value);
    });

  for (std::size_t i = 0; i < n; ++i) {
    DesignCandidate& cand = rec.candidates[i];
    if (design_of[i] == n) continue;
    const std::size_t d = design_of[i];
    const EnvelopeCheck& e = checks[d];
    cand.failing_points = e.failing_points;
    cand.max_impact_force_n = e.max_impact_force_n;
    cand.max_support_force_n = e.max_support_force_n;
    cand.max_sigma = e.max_sigma;
    // Worst map code: divergence, then irregular, then the largest k.
    auto severity = [](double code) { return code == -2.0 ? 1e9 : code == 0.0 ? 1e8 : code == -1.0 ? 1e7 : code; };
    cand.worst_code = 1.0;
    for (const auto& p : e.points) {
      const double code = multiplicity_code(p);
      if (severity(code) > severity(cand.worst_code)) cand.worst_code = code;
    }
    std::vector<Finding> findings;
    for (const auto& p : e.points) findings.insert(findings.end(), p.findings.begin(), p.findings.end());
    if (startup) {
      cand.startup_peak_support_force_n = startup_peak[d];
      findings.insert(findings.end(), startup_found[d].begin(), startup_found[d].end());
    }
    cand.passes = findings.empty();
    cand.first_failure = first_failure(findings);
  }

  // Margins: normalised distance from each passing design to the nearest failing one.
  std::vector<std::vector<double>> u(n);
  for (std::size_t i = 0; i < n; ++i) u[i] = normalised(vars, rec.candidates[i].values);
  for (std::size_t i = 0; i < n; ++i) {
    DesignCandidate& cand = rec.candidates[i];
    if (!cand.passes) continue;
    ++rec.passing;
    cand.margin = kInf;
    for (std::size_t j = 0; j < n; ++j)
      if (!rec.candidates[j].passes) cand.margin = std::min(cand.margin, distance(u[i], u[j]));
  }

  // Rank the passing designs and verify them in that order.
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < n; ++i)
    if (rec.candidates[i].passes) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const DesignCandidate& x = rec.candidates[a];
    const DesignCandidate& y = rec.candidates[b];
    if (search.choice == RecommendationChoice::LargestMargin) {
      if (x.margin != y.margin) return x.margin > y.margin;
      if (x.distance_to_current != y.distance_to_current) return x.distance_to_current < y.distance_to_current;
    } else {
      if (x.distance_to_current != y.distance_to_current) return x.distance_to_current < y.distance_to_current;
      if (x.margin != y.margin) return x.margin > y.margin;
    }
    return x.max_impact_force_n < y.max_impact_force_n;
  });
  if (order.empty()) {
    rec.message = fmt::format("no design of the {} in the grid passes the check", n);
  }
  for (std::size_t tried = 0; tried < order.size() && tried < static_cast<std::size_t>(search.max_verifications);
       ++tried) {
    const std::size_t i = order[tried];
    const Case d = apply_design(current, vars, rec.candidates[i].values);
    DesignCheck full = check_design(d, check);
    if (full.verdict.safe) {
      rec.recommended = i;
      rec.recommended_case = d;
      rec.verification = std::move(full);
      rec.message = fmt::format("recommended design {} of {} passing ({}), verified on the full envelope", i,
                                rec.passing, to_string(search.choice));
      break;
    }
    rec.rejected_by_verification.push_back(
        {i, full.verdict.summary +
                (full.verdict.findings.empty() ? std::string() : "; " + first_failure(full.verdict.findings))});
    if (tried + 1 == order.size() || tried + 1 == static_cast<std::size_t>(search.max_verifications)) {
      rec.verification = std::move(full);
      rec.message = fmt::format("{} passing design(s) of the search failed the full check; none recommended",
                                rec.rejected_by_verification.size());
    }
  }
  rec.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return rec;
}

double design_grid_value(const DesignVariable& v, std::size_t j) {
  const auto last = static_cast<std::size_t>(v.points - 1);
  if (j == 0) return v.min;
  if (j >= last) return v.max;
  const double exact = v.min + (v.max - v.min) * static_cast<double>(j) / static_cast<double>(last);
  char text[32];
  std::snprintf(text, sizeof text, "%.12g", exact);
  return std::strtod(text, nullptr);
}

}  // namespace vibroimpact
