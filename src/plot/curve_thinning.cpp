// SPDX-License-Identifier: MIT
#include "vibroimpact/plot/curve_thinning.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace vibroimpact::plot {

CurveThinner::CurveThinner(CurveThinningOptions options) : options_(options) {
  if (options_.grid_cells < 16 || options_.grid_cells > 16384)
    throw std::invalid_argument("CurveThinner: grid_cells must be in [16, 16384]");
  calibration_x_.reserve(options_.calibration_points);
  calibration_y_.reserve(options_.calibration_points);
}

void CurveThinner::add(double x, double y) {
  ++samples_;
  if (grid_fixed_) {
    process(x, y);
    return;
  }
  calibration_x_.push_back(x);
  calibration_y_.push_back(y);
  if (calibration_x_.size() >= options_.calibration_points) fix_grid();
}

void CurveThinner::fix_grid() {
  double xlo = std::numeric_limits<double>::infinity(), xhi = -xlo, ylo = xlo, yhi = -xlo;
  for (std::size_t i = 0; i < calibration_x_.size(); ++i) {
    if (!std::isfinite(calibration_x_[i]) || !std::isfinite(calibration_y_[i])) continue;
    xlo = std::min(xlo, calibration_x_[i]);
    xhi = std::max(xhi, calibration_x_[i]);
    ylo = std::min(ylo, calibration_y_[i]);
    yhi = std::max(yhi, calibration_y_[i]);
  }
  if (!(xhi >= xlo)) xlo = xhi = ylo = yhi = 0.0;
  // A flat direction still gets cells of a sensible size.
  auto span = [](double lo, double hi) { return hi > lo ? hi - lo : std::max(1e-12, 1e-9 * std::abs(lo)); };
  const double sx = span(xlo, xhi), sy = span(ylo, yhi);
  x0_ = xlo - options_.margin * sx;
  y0_ = ylo - options_.margin * sy;
  cell_w_ = sx * (1.0 + 2.0 * options_.margin) / options_.grid_cells;
  cell_h_ = sy * (1.0 + 2.0 * options_.margin) / options_.grid_cells;
  const auto cells = static_cast<std::size_t>(options_.grid_cells) * static_cast<std::size_t>(options_.grid_cells);
  inked_.assign((cells + 63) / 64, 0);
  grid_fixed_ = true;
  for (std::size_t i = 0; i < calibration_x_.size(); ++i) process(calibration_x_[i], calibration_y_[i]);
  calibration_x_ = {};
  calibration_y_ = {};
}

CurveThinner::Cell CurveThinner::cell_of(double x, double y) const {
  constexpr double limit = 1e9;  // far off the grid: clamped, still off the grid
  return {static_cast<long>(std::clamp(std::floor((x - x0_) / cell_w_), -limit, limit)),
          static_cast<long>(std::clamp(std::floor((y - y0_) / cell_h_), -limit, limit))};
}

bool CurveThinner::ink(Cell c) {
  const long n = options_.grid_cells;
  if (c.x < 0 || c.y < 0 || c.x >= n || c.y >= n) return true;
  const auto index = static_cast<std::size_t>(c.y * n + c.x);
  std::uint64_t& word = inked_[index / 64];
  const std::uint64_t bit = std::uint64_t{1} << (index % 64);
  const bool fresh = (word & bit) == 0;
  word |= bit;
  return fresh;
}

bool CurveThinner::ink_segment(Cell a, Cell b) {
  // The cells along the segment, one step per cell of its longer extent (capped: a segment
  // longer than the grid is kept anyway).
  const long dx = b.x - a.x, dy = b.y - a.y;
  const long steps = std::max(std::labs(dx), std::labs(dy));
  if (steps > 2L * options_.grid_cells) return true;
  bool fresh = false;
  for (long k = 0; k <= steps; ++k) {
    const double f = steps > 0 ? static_cast<double>(k) / static_cast<double>(steps) : 0.0;
    const Cell c{a.x + std::lround(f * static_cast<double>(dx)), a.y + std::lround(f * static_cast<double>(dy))};
    fresh = ink(c) || fresh;
  }
  return fresh;
}

void CurveThinner::emit(double x, double y) {
  out_.x.push_back(x);
  out_.y.push_back(y);
}

void CurveThinner::process(double x, double y) {
  if (!std::isfinite(x) || !std::isfinite(y)) {
    have_previous_ = pen_down_ = false;
    return;
  }
  const Cell c = cell_of(x, y);
  if (have_previous_ && !(c == previous_cell_)) {
    if (ink_segment(previous_cell_, c)) {
      // Continue the drawn line when it ends in the cell this segment starts from.
      if (!(pen_down_ && pen_cell_ == previous_cell_)) {
        if (!out_.x.empty()) emit(out_.x.back(), std::numeric_limits<double>::quiet_NaN());
        emit(previous_x_, previous_y_);
      }
      emit(x, y);
      pen_down_ = true;
      pen_cell_ = c;
    } else {
      pen_down_ = false;
    }
  } else if (!have_previous_) {
    pen_down_ = false;
  }
  have_previous_ = true;
  previous_x_ = x;
  previous_y_ = y;
  previous_cell_ = c;
}

DecimatedSeries CurveThinner::finish() {
  if (!grid_fixed_) fix_grid();
  // A curve that never left its first cell is still drawn (as that one point).
  if (out_.x.empty() && have_previous_) emit(previous_x_, previous_y_);
  return std::move(out_);
}

}  // namespace vibroimpact::plot
