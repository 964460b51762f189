// SPDX-License-Identifier: MIT
// The field list of BasinOptions (basins.hpp): one list for validation, flags, identity, docs.
#include <fmt/format.h>

#include "vibroimpact/analysis/basins.hpp"
#include "vibroimpact/analysis/study_option_fields.hpp"

namespace vibroimpact {
namespace {

FieldIdentity<BasinOptions> line(std::string label) { return FieldIdentity<BasinOptions>{std::move(label), {}, "", ""}; }

OptionFieldList<BasinOptions> build_basin_fields() {
  using B = BasinOptions;
  using namespace dimensions;
  OptionFieldList<B> f;
  append_nested(f, &B::regime, regime_option_fields());
  f.push_back(field("basins.seed_grid", &B::seed_grid, kDimensionless,
                    "seed pass: the cells of a seed_grid x seed_grid sub-grid (at most a quarter of each axis, at "
                    "least 4), whose attractors and transients capture the others, 1",
                    in_range(1, 64), line("seed grid")));
  f.push_back(field("basins.identity_tolerance", &B::identity_tolerance, kDimensionless,
                    "scaled stroboscopic distance under which two cells reached one attractor, 1", positive(),
                    line("identity tolerance")));
  f.push_back(field("basins.force_tolerance", &B::force_tolerance, kDimensionless,
                    "relative Fmax difference allowed within one periodic attractor, 1", positive(),
                    line("force tolerance")));
  f.push_back(field("basins.track_tolerance", &B::track_tolerance, kDimensionless,
                    "scaled distance within which a cell follows a seed cell's transient and takes its attractor "
                    "(0: capture by the seeds' orbits only), 1",
                    at_least(0), line("track tolerance")));
  f.push_back(field("basins.track_periods", &B::track_periods, kDimensionless,
                    "consecutive periods a cell must follow one seed transient within track_tolerance, 1",
                    in_range(1, 10000), line("track periods")));
  return f;
}

}  // namespace

RegimeOptions basin_regime_defaults() {
  RegimeOptions o;
  o.max_transient_periods = 5000;
  o.capture_tolerance = 0.1;
  o.chaos_test_periods = 0;
  o.record_portrait = false;
  return o;
}

const OptionFieldList<BasinOptions>& basin_option_fields() {
  static const auto list = build_basin_fields();
  return list;
}

void BasinOptions::validate() const {
  regime.validate();
  validate_fields(basin_option_fields(), *this);
}

}  // namespace vibroimpact
