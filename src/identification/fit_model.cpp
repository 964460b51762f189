// SPDX-License-Identifier: MIT
#include "fit_model.hpp"

#include <algorithm>

#include "vibroimpact/util/parallel_for.hpp"

namespace vibroimpact {

bool finite_difference_jacobian(const ResidualModel& model, const DifferenceScheme& scheme, const double* x,
                                const double* r0, double* jacobian) {
  const std::size_t n = model.parameter_count(), m = model.residual_count();
  struct Perturbation {
    std::size_t j;  // parameter perturbed
    double step;    // scaled step, signed
    bool central;   // one of a +h / -h pair
    std::vector<double> r{};
    bool ok = false;
  };
  std::vector<Perturbation> plan;
  for (std::size_t j = 0; j < n; ++j) {
    double h = scheme.relative_step * std::max(std::abs(x[j]), 1.0);
    const bool fits_up = x[j] + h <= scheme.upper[j], fits_down = x[j] - h >= scheme.lower[j];
    if (scheme.method == FiniteDifference::Central && fits_up && fits_down) {
      plan.push_back({j, h, true});
      plan.push_back({j, -h, true});
      continue;
    }
    if (!fits_up && fits_down) {
      h = -h;
    } else if (!fits_up && !fits_down) {
      // Bounds narrower than the step: half way to the farther bound.
      const double room_up = scheme.upper[j] - x[j], room_down = x[j] - scheme.lower[j];
      h = room_up >= room_down ? 0.5 * room_up : -0.5 * room_down;
    }
    plan.push_back({j, h, false});
  }
  auto run = [&](Perturbation& p) {
    std::vector<double> xp(x, x + n);
    xp[p.j] = x[p.j] + p.step;
    p.step = xp[p.j] - x[p.j];  // the step actually taken, after rounding
    p.r.resize(m);
    p.ok = p.step != 0.0 && model.evaluate(xp.data(), p.r.data());
  };
  parallel_for(plan.size(), static_cast<unsigned>(std::max(scheme.threads, 1)), [&](std::size_t i) { run(plan[i]); });
  // A failed one-sided step is retried on the other side (e.g. a case invalid beyond the
  // start); a central pair with one failure falls back to the one-sided difference it has.
  for (auto& p : plan) {
    if (p.ok || p.central) continue;
    const double other = -p.step;
    if (x[p.j] + other > scheme.upper[p.j] || x[p.j] + other < scheme.lower[p.j]) continue;
    p.step = other;
    run(p);
  }
  for (std::size_t j = 0; j < n; ++j) {
    std::vector<const Perturbation*> done;
    for (const auto& p : plan)
      if (p.j == j && p.ok) done.push_back(&p);
    if (done.empty()) return false;
    for (std::size_t i = 0; i < m; ++i)
      jacobian[i * n + j] = done.size() == 2 ? (done[0]->r[i] - done[1]->r[i]) / (done[0]->step - done[1]->step)
                                             : (done[0]->r[i] - r0[i]) / done[0]->step;
  }
  return true;
}

}  // namespace vibroimpact
