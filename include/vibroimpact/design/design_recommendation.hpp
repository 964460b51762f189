// SPDX-License-Identifier: MIT
#pragma once
// The nearest safe design: over the design variables the user names (any numeric case key,
// e.g. support.offset and support.extra_stiffness, or support.stiffness, or
// excitation.frequency) and their allowed ranges, every design of a grid is checked over the
// (search) operating envelope, and over the start-up when start-up limits are given; the
// designs that pass form the safe region.
//
// Margin of a passing design: the distance to the nearest failing design of the grid, in
// coordinates where every variable's range is [0, 1] (so a margin of 0.1 is a tenth of the
// range); +infinity when no design of the grid fails. The grid cannot see failures between
// its points or outside the ranges: the margin is at most as good as the grid spacing.
//
// The recommended design is the passing design with the largest margin (ties: the one nearest
// the current design), or the one nearest the current design (ties: the larger margin), as
// chosen. It is then verified by a full design check (design_check.hpp) on the full envelope;
// if that fails, the next candidate in the same order is verified, up to max_verifications.
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "vibroimpact/design/design_check.hpp"

namespace vibroimpact {

struct DesignVariable {
  std::string key;   // numeric case key (formats/case_keys.hpp)
  double min = 0.0;  // SI, < max
  double max = 0.0;  // SI
  int points = 5;    // grid points over [min, max], >= 2

  /// Throws InvalidCase ("design.variable.<key>: ...") for an unknown key, one that does not
  /// apply to the case, or a bad range.
  void validate(const Case& c) const;
};

/// Grid point j of a variable: min + (max - min) j / (points - 1), rounded to 12 significant
/// digits so that a grid from "20 mm" to "50 mm" holds 0.036, not 0.036000000000000004 (the
/// values are design choices written into recommended_case.toml; the ends are exact).
double design_grid_value(const DesignVariable& v, std::size_t j);

enum class RecommendationChoice { LargestMargin, NearestToCurrent };
const char* to_string(RecommendationChoice c);

struct DesignSearchOptions {
  std::vector<DesignVariable> variables;  // 1 to 3
  RecommendationChoice choice = RecommendationChoice::LargestMargin;
  /// Envelope used while searching (a coarser one keeps the search affordable); the verification
  /// uses DesignCheckOptions::envelope.
  OperatingEnvelope envelope;
  /// Initial-condition set while searching (unset: the check's).
  std::optional<InitialConditionSet> starts;
  bool check_startup = true;  // check the start-up of every design (only with start-up limits)
  int max_verifications = 3;  // full checks tried before giving up (>= 1)

  void validate(const Case& c) const;
};

struct DesignCandidate {
  std::vector<double> values;  // one per variable, SI
  bool passes = false;
  double margin = 0.0;               // normalised distance to the nearest failing design (passing designs)
  double distance_to_current = 0.0;  // normalised
  int failing_points = 0;            // of the search envelope
  double max_impact_force_n = 0.0;
  double max_support_force_n = 0.0;
  double max_sigma = 0.0;
  double worst_code = 1.0;  // worst multiplicity_code over the envelope (k, or 0 / -1 / -2)
  std::optional<double> startup_peak_support_force_n;
  std::string first_failure;  // first finding, "where: what" ("" when it passes)
};

struct DesignRecommendation {
  std::vector<DesignVariable> variables;
  std::vector<DesignCandidate> candidates;  // grid order, first variable fastest
  std::vector<std::size_t> grid_shape;      // points per variable
  std::vector<double> current_values;       // of the current design
  int passing = 0;
  std::optional<std::size_t> recommended;  // index into candidates
  std::optional<Case> recommended_case;
  std::optional<DesignCheck> verification;  // full check of the recommended design
  /// Passing designs of the search that failed the full check, in the order tried.
  struct Rejection {
    std::size_t candidate = 0;  // index into candidates
    std::string reason;         // the verdict's summary and its first finding
  };
  std::vector<Rejection> rejected_by_verification;
  std::string message;  // what happened, one line
  double wall_time_s = 0.0;
};

/// The design with the variables set to `values` (SI).
Case apply_design(const Case& c, std::span<const DesignVariable> variables, std::span<const double> values);

/// Searches the design grid around `current` and verifies the recommended design.
DesignRecommendation recommend_design(const Case& current, const DesignSearchOptions& search,
                                      const DesignCheckOptions& check);

}  // namespace vibroimpact
