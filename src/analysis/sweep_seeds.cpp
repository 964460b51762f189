// SPDX-License-Identifier: MIT
// Neighbour seeds of a study (sweep.hpp): the passes of the grid and the seeds of a point.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "vibroimpact/analysis/sweep.hpp"

namespace vibroimpact {
namespace {

/// Passes of a study with seeds: pass 0 is every second point along each axis (a quarter of
/// a map), pass 1 the rest, seeded from its pass-0 neighbours.
constexpr int kSeedPasses = 2;

struct GridIndex {
  std::size_t i0 = 0, i1 = 0;
};

GridIndex grid_index(const SweepDefinition& def, std::size_t p) {
  const std::vector<std::size_t> ix = def.axis_indices(p);
  return {ix.at(0), ix.size() > 1 ? ix[1] : 0};
}

std::size_t spacing_of_pass(int pass) { return std::size_t{1} << (kSeedPasses - 1 - pass); }

/// Whether two neighbours' attractors are likely one attractor continued over the grid, so
/// that one seed stands for both: periodic ones of one k with Fmax within 2 %, irregular or
/// impact-free ones of one class (an irregular Fmax is too noisy to tell them apart by).
bool same_family(const SweepAttractor& a, const SweepAttractor& b) {
  if (a.regime != b.regime) return false;
  if (a.regime != RegimeClass::Periodic) return true;
  const double fa = a.max_impact_force_n, fb = b.max_impact_force_n;
  return a.multiplicity == b.multiplicity && std::abs(fa - fb) <= 0.02 * std::max({fa, fb, 1.0});
}

}  // namespace

int seed_passes(const SweepDefinition& def) { return def.search.neighbour_seeds ? kSeedPasses : 1; }

int seed_pass(const SweepDefinition& def, std::size_t p) {
  if (!def.search.neighbour_seeds) return 0;
  const GridIndex g = grid_index(def, p);
  for (int pass = 0; pass < kSeedPasses; ++pass) {
    const std::size_t s = spacing_of_pass(pass);
    if (g.i0 % s == 0 && g.i1 % s == 0) return pass;
  }
  return kSeedPasses - 1;  // spacing 1 divides everything: not reached
}

std::vector<std::size_t> seed_sources(const SweepDefinition& def, std::size_t p) {
  const int pass = seed_pass(def, p);
  if (pass == 0) return {};
  const GridIndex g = grid_index(def, p);
  const std::size_t s = spacing_of_pass(pass);
  const std::size_t n0 = def.axes.at(0).values.size();
  const std::size_t n1 = def.axes.size() > 1 ? def.axes[1].values.size() : 1;
  std::vector<std::size_t> sources;
  for (std::size_t j1 = g.i1 >= s ? g.i1 - s : 0; j1 <= std::min(n1 - 1, g.i1 + s); ++j1)
    for (std::size_t j0 = g.i0 >= s ? g.i0 - s : 0; j0 <= std::min(n0 - 1, g.i0 + s); ++j0) {
      const std::size_t q = j0 + n0 * j1;
      if (q != p && seed_pass(def, q) < pass) sources.push_back(q);
    }
  return sources;  // ascending: j1 outer, j0 inner, p = j0 + n0 j1
}

SearchSeeds neighbour_seeds(const SweepDefinition& def, const SweepResults& done, std::size_t p) {
  SearchSeeds seeds;
  std::vector<const SweepAttractor*> taken;
  for (std::size_t q : seed_sources(def, p)) {
    if (q >= done.points.size() || !done.points[q])
      throw std::logic_error(fmt::format("neighbour_seeds: point {} seeds point {} but is not done", q, p));
    const SweepPointResult& source = *done.points[q];
    ++seeds.source_points;
    for (const SweepAttractor& a : source.attractors) {
      const bool usable = a.regime != RegimeClass::Diverged && a.regime != RegimeClass::Failed;
      if (!usable || !a.end_state) continue;
      if (std::any_of(taken.begin(), taken.end(), [&](const SweepAttractor* t) { return same_family(*t, a); })) continue;
      taken.push_back(&a);
      seeds.starts.push_back(*a.end_state);
    }
    if (source.harmonic_state) seeds.harmonic_guesses.push_back(*source.harmonic_state);
  }
  return seeds;
}

}  // namespace vibroimpact
