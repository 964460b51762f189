// SPDX-License-Identifier: MIT
#pragma once
// The 0-1 test for chaos (Gottwald & Melbourne, Proc. R. Soc. A 460 (2004); SIAM J. Appl.
// Dyn. Syst. 8 (2009)) on a scalar series phi_j:
//   p_c(n) = sum_{j<n} phi_j cos(j c),  q_c(n) = sum_{j<n} phi_j sin(j c),
//   M_c(n) = mean_j [(p_c(j+n) - p_c(j))^2 + (q_c(j+n) - q_c(j))^2],
//   K_c = corr(n, M_c(n)) over n = 1..n_cut,   K = median over c in (pi/5, 4 pi/5).
// K near 1: chaotic; K near 0: regular (periodic or quasi-periodic).
#include <cstdint>
#include <vector>

namespace vibroimpact {

struct ZeroOneTestOptions {
  int frequencies = 32;        // number of c values
  std::uint64_t seed = 12345;  // c values are drawn deterministically from this seed
};

/// K in [-1, 1] (typically [0, 1]); needs at least ~100 samples to be meaningful.
double zero_one_test_k(const std::vector<double>& series, const ZeroOneTestOptions& options = {});

}  // namespace vibroimpact
