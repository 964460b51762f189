// SPDX-License-Identifier: MIT
#pragma once
// Thinning of a long x-y curve (a phase portrait over thousands of periods) for drawing.
//
// min/max per column (decimation.hpp) needs a sorted x; a phase portrait winds over the same
// closed curve again and again. Here the plane is cut into a grid of cells finer than the
// pixels (grid_cells per axis over the curve's range plus a margin on each side), with one
// bit per cell saying "already inked". A segment between consecutive samples is kept only
// when it crosses at least one cell not inked yet (it then inks the cells it crosses); a
// skipped segment lies on cells other segments already cover, so the drawing covers the same
// cells as the full curve. Skipped stretches break the line (a row with y = NaN). The number
// of kept segments is therefore bounded by the number of cells, whatever the curve's length,
// and a periodic orbit costs about one period's worth of points.
//
// The grid is fixed from the first `calibration_points` samples (their bounding box widened
// by `margin` of its size on each side); later samples outside the grid are always kept.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "vibroimpact/plot/decimation.hpp"

namespace vibroimpact::plot {

struct CurveThinningOptions {
  int grid_cells = 2048;                 // cells per axis over the grid's range (about 2 per pixel)
  std::size_t calibration_points = 4096;  // samples that fix the grid
  double margin = 0.25;                   // grid range: data box widened by this fraction per side
};

class CurveThinner {
 public:
  explicit CurveThinner(CurveThinningOptions options = {});
  /// Next sample of the curve; a non-finite x or y breaks the curve.
  void add(double x, double y);
  /// The kept polyline (breaks as rows with y = NaN). Call once, after the last add().
  DecimatedSeries finish();
  std::size_t samples() const { return samples_; }

 private:
  struct Cell {
    long x = 0, y = 0;
    bool operator==(const Cell&) const = default;
  };
  void fix_grid();
  void process(double x, double y);
  Cell cell_of(double x, double y) const;
  bool ink(Cell c);                     // true when the cell was not inked (or is off the grid)
  bool ink_segment(Cell a, Cell b);     // inks the cells from a to b; true when any was new
  void emit(double x, double y);

  CurveThinningOptions options_;
  std::vector<double> calibration_x_, calibration_y_;
  bool grid_fixed_ = false;
  double x0_ = 0.0, y0_ = 0.0, cell_w_ = 1.0, cell_h_ = 1.0;
  std::vector<std::uint64_t> inked_;
  bool have_previous_ = false, pen_down_ = false;
  double previous_x_ = 0.0, previous_y_ = 0.0;
  Cell previous_cell_, pen_cell_;
  std::size_t samples_ = 0;
  DecimatedSeries out_;
};

}  // namespace vibroimpact::plot
