// SPDX-License-Identifier: MIT
#include "vibroimpact/identification/identification_option_fields.hpp"

namespace vibroimpact {
namespace {

using namespace dimensions;

OptionFieldList<SamplingOptions> build_sampling() {
  using S = SamplingOptions;
  OptionFieldList<S> f;
  f.push_back(choice_field("sampling.method", &S::method, {"dense", "restart"},
                           "model at the sample times: dense (one run) or restart (exact, slower)"));
  f.push_back(field("sampling.oversampling", &S::oversampling, kDimensionless,
                    "dense output, non-uniform data: output rate / mean data rate, 1", at_least(1)));
  return f;
}

OptionFieldList<IdentificationOptions> build() {
  using O = IdentificationOptions;
  OptionFieldList<O> f;
  f.push_back(field("identification.starts", &O::starts, kDimensionless,
                    "number of starts; the first is the given start values, 1", at_least(1)));
  f.push_back(field("identification.seed", &O::seed, kDimensionless, "std::mt19937 seed of the further starts"));
  f.push_back(field("identification.start_spread", &O::start_spread, kDimensionless,
                    "further starts: the first times exp(u), |u| <= ln(1 + spread), 1", at_least(0)));
  f.push_back(field("identification.starts_within_bounds", &O::starts_within_bounds, kDimensionless,
                    "further starts drawn between finite bounds instead"));
  f.push_back(field("identification.simulation_relative_tolerance", &O::simulation_relative_tolerance, kDimensionless,
                    "solver rtol of the simulations inside the fit, 1", in_open_range(0, 1)));
  f.push_back(field("identification.simulation_absolute_tolerance", &O::simulation_absolute_tolerance_m, kLength,
                    "solver atol of the simulations inside the fit, m", positive()));
  append_nested(f, &O::sampling, build_sampling(), "identification.");
  f.push_back(choice_field("identification.finite_difference", &O::finite_difference, {"forward", "central"},
                           "finite differences of the Jacobian: forward (n runs) or central (2n runs)"));
  f.push_back(field("identification.relative_step", &O::relative_step, kDimensionless,
                    "finite-difference step relative to the scaled parameter, 1", in_open_range(0, 0.1)));
  f.push_back(field("identification.max_iterations", &O::max_iterations, kDimensionless,
                    "Levenberg-Marquardt iterations per start, 1", at_least(1)));
  f.push_back(field("identification.cost_tolerance", &O::cost_tolerance, kDimensionless,
                    "stop when a step changes the cost by less than this x the residual variance, 1", positive()));
  f.push_back(field("identification.max_reduced_chi_square", &O::max_reduced_chi_square, kDimensionless,
                    "a converged fit with a larger reduced chi-square is a lack of fit, 1", at_least(1)));
  f.push_back(field("identification.parameter_tolerance", &O::parameter_tolerance, kDimensionless,
                    "Ceres: stop when |delta x| / (|x| + tol) < this, 1", at_least(0)));
  f.push_back(field("identification.gradient_tolerance", &O::gradient_tolerance, kDimensionless,
                    "Ceres: stop when max |projected gradient| < this, 1", at_least(0)));
  f.push_back(choice_field("identification.velocity_estimate", &O::velocity_estimate, {"none", "savitzky-golay"},
                           "velocities not measured: none, or derived from w by Savitzky-Golay"));
  f.push_back(field("identification.flat_direction_tolerance", &O::flat_direction_tolerance, kDimensionless,
                    "singular value / largest one below this: a flat direction, 1", in_open_range(0, 1)));
  f.push_back(field("identification.max_relative_standard_error", &O::max_relative_standard_error, kDimensionless,
                    "std error / max(|value|, scale) above this: a warning, 1", positive()));
  f.push_back(field("identification.max_correlation", &O::max_correlation, kDimensionless,
                    "|correlation| above this: a warning, 1", in_half_open_range(0, 1)));
  f.push_back(field("identification.bound_tolerance", &O::bound_tolerance, kDimensionless,
                    "|value - bound| / scale below this: at the bound, 1", at_least(0)));
  f.push_back(field("identification.threads", &O::threads, kDimensionless,
                    "simulations run at once (0: hardware threads), 1", at_least(0)));
  return f;
}

}  // namespace

const OptionFieldList<IdentificationOptions>& identification_option_fields() {
  static const auto list = build();
  return list;
}

}  // namespace vibroimpact
