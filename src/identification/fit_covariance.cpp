// SPDX-License-Identifier: MIT
#include "fit_covariance.hpp"

#include <cmath>
#include <limits>

#include <Eigen/SVD>
#include <fmt/format.h>
#include <fmt/ranges.h>

namespace vibroimpact {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// The covariance of the scaled parameters over the determined directions, and which
/// parameters take part in a flat direction.
struct ScaledCovariance {
  Eigen::MatrixXd matrix;
  std::vector<bool> undetermined;
};

/// The FlatDirection warning for column k of V (relative singular value `rel`): the keys
/// with a component of at least 0.1, which are marked undetermined.
IdentificationWarning flat_direction_warning(const Eigen::MatrixXd& V, Eigen::Index k, double rel,
                                             const ScaledParameters& p, const IdentificationOptions& o,
                                             std::vector<bool>& undetermined) {
  IdentificationWarning w;
  w.issue = IdentifiabilityIssue::FlatDirection;
  std::string combo;
  for (std::size_t j = 0; j < p.keys.size(); ++j) {
    const double comp = V(static_cast<Eigen::Index>(j), k);
    if (std::abs(comp) < 0.1) continue;
    undetermined[j] = true;
    w.keys.push_back(p.keys[j]);
    combo += fmt::format("{}{:+.3f} {}", combo.empty() ? "" : " ", comp, p.keys[j]);
  }
  w.message = fmt::format(
      "the data do not determine {}: the mismatch is flat along ({}) in scaled "
      "parameters (relative singular value {:.2g} < {:.2g}); its standard error is unbounded",
      fmt::join(w.keys, ", "), combo, rel, o.flat_direction_tolerance);
  return w;
}

/// s^2 (J^T J)^+ by the SVD J = U S V^T, without the flat directions (warned of in `result`).
ScaledCovariance scaled_covariance(const std::vector<double>& jacobian, std::size_t m, const ScaledParameters& p,
                                   const IdentificationOptions& o, IdentificationResult& result) {
  const auto n = static_cast<Eigen::Index>(p.keys.size());
  const Eigen::Map<const RowMajorMatrix> J(jacobian.data(), static_cast<Eigen::Index>(m), n);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  const Eigen::MatrixXd V = svd.matrixV();
  const double smax = sv.size() > 0 ? sv(0) : 0.0;
  ScaledCovariance out{Eigen::MatrixXd::Zero(n, n), std::vector<bool>(p.keys.size(), false)};
  for (Eigen::Index k = 0; k < sv.size(); ++k) {
    const double rel = smax > 0.0 ? sv(k) / smax : 0.0;
    result.relative_singular_values.push_back(rel);
    if (rel > o.flat_direction_tolerance) out.matrix += V.col(k) * V.col(k).transpose() / (sv(k) * sv(k));
    else result.warnings.push_back(flat_direction_warning(V, k, rel, p, o, out.undetermined));
  }
  out.matrix *= result.residual_variance;
  return out;
}

/// The SI covariance, the standard errors and the correlation from the scaled covariance.
void fill_covariance(const ScaledCovariance& c, const ScaledParameters& p, IdentificationResult& result) {
  const std::size_t n = p.keys.size();
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < n; ++b) {
      const auto ia = static_cast<Eigen::Index>(a), ib = static_cast<Eigen::Index>(b);
      if (c.undetermined[a] || c.undetermined[b]) {
        result.covariance(ia, ib) = a == b ? std::numeric_limits<double>::infinity() : kNaN;
      } else {
        result.covariance(ia, ib) = c.matrix(ia, ib) * p.scales[a] * p.scales[b];
      }
    }
  }
  for (std::size_t a = 0; a < n; ++a) {
    const auto ia = static_cast<Eigen::Index>(a);
    result.parameters[a].standard_error = std::sqrt(result.covariance(ia, ia));
    for (std::size_t b = 0; b < n; ++b) {
      const auto ib = static_cast<Eigen::Index>(b);
      if (c.undetermined[a] || c.undetermined[b]) continue;
      const double d = std::sqrt(c.matrix(ia, ia) * c.matrix(ib, ib));
      result.correlation(ia, ib) = a == b ? 1.0 : (d > 0.0 ? c.matrix(ia, ib) / d : kNaN);
    }
  }
}

/// LargeStandardError for the determined parameters whose standard error exceeds
/// max_relative_standard_error times max(|value|, scale).
void add_standard_error_warnings(const std::vector<bool>& undetermined, const IdentificationOptions& o,
                                 IdentificationResult& result) {
  for (std::size_t j = 0; j < result.parameters.size(); ++j) {
    const auto& e = result.parameters[j];
    if (undetermined[j]) continue;
    const double reference = std::max(std::abs(e.value), e.scale);
    if (e.standard_error > o.max_relative_standard_error * reference) {
      result.warnings.push_back(
          {IdentifiabilityIssue::LargeStandardError,
           {e.key},
           fmt::format("{} = {:.6g} +- {:.3g} {}: the standard error is {:.3g} times max(|value|, scale) = {:.3g} "
                       "(limit {:.3g}): the data hardly determine it",
                       e.key, e.value, e.standard_error, e.unit, e.standard_error / reference, reference,
                       o.max_relative_standard_error)});
    }
  }
}

/// StrongCorrelation for each pair with |rho| above max_correlation.
void add_correlation_warnings(const ScaledParameters& p, const IdentificationOptions& o, IdentificationResult& result) {
  const std::size_t n = p.keys.size();
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      const double rho = result.correlation(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
      if (std::isfinite(rho) && std::abs(rho) > o.max_correlation)
        result.warnings.push_back(
            {IdentifiabilityIssue::StrongCorrelation,
             {p.keys[a], p.keys[b]},
             fmt::format("{} and {} are correlated (rho = {:.4f}): the data determine mainly a combination of them",
                         p.keys[a], p.keys[b], rho)});
    }
}

}  // namespace

void estimate_covariance(const std::vector<double>& jacobian, std::size_t m, const ScaledParameters& p,
                         const IdentificationOptions& o, IdentificationResult& result) {
  const auto n = static_cast<Eigen::Index>(p.keys.size());
  result.covariance = Eigen::MatrixXd::Constant(n, n, kNaN);
  result.correlation = result.covariance;
  if (jacobian.empty()) return;
  const ScaledCovariance c = scaled_covariance(jacobian, m, p, o, result);
  fill_covariance(c, p, result);
  add_standard_error_warnings(c.undetermined, o, result);
  add_correlation_warnings(p, o, result);
}

void add_bound_warnings(IdentificationResult& result) {
  for (const auto& e : result.parameters) {
    if (!e.at_bound) continue;
    const bool low = std::abs(e.value - e.lower) <= std::abs(e.value - e.upper);
    result.warnings.push_back(
        {IdentifiabilityIssue::AtBound,
         {e.key},
         fmt::format("{} = {:.6g} {} is at its {} bound: the optimum may lie beyond it, and its standard error "
                     "treats it as free",
                     e.key, e.value, e.unit, low ? "lower" : "upper")});
  }
}

}  // namespace vibroimpact
