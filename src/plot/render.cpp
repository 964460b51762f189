// SPDX-License-Identifier: MIT
#include "vibroimpact/plot/render.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <random>
#include <sstream>

#include "vibroimpact/plot/decimation.hpp"
#include "vibroimpact/plot/gnuplot.hpp"

namespace vibroimpact::plot {
namespace {

constexpr double nan_value = std::numeric_limits<double>::quiet_NaN();

bool is_colour(const std::string& c) {
  if (c.size() != 7 || c[0] != '#') return false;
  return std::all_of(c.begin() + 1, c.end(),
                     [](char ch) { return std::isxdigit(static_cast<unsigned char>(ch)) != 0; });
}

bool is_file_stem(const std::string& name) {
  if (name.empty() || name == "." || name == ".." || name.size() > 200) return false;
  return std::all_of(name.begin(), name.end(), [](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) != 0 || ch == '_' || ch == '-' || ch == '.';
  });
}

bool strictly_increasing(const std::vector<double>& v) {
  for (std::size_t i = 1; i < v.size(); ++i)
    if (!(v[i] > v[i - 1])) return false;
  return std::all_of(v.begin(), v.end(), [](double d) { return std::isfinite(d); });
}

void validate_figure(const Figure& f) {
  const std::string where = "figure '" + f.name + "'";
  if (!is_file_stem(f.name))
    throw InvalidFigure("figure name '" + f.name + "' is not a file stem (letters, digits, '_', '-', '.')");
  if (f.panels.empty()) throw InvalidFigure(where + ": no panels");
  if (f.columns < 0) throw InvalidFigure(where + ": columns must be >= 0");
  if (f.size.width_px < 0 || f.size.height_px < 0) throw InvalidFigure(where + ": negative size");
  for (std::size_t p = 0; p < f.panels.size(); ++p) {
    const Panel& panel = f.panels[p];
    const std::string pw = where + " panel " + std::to_string(p);
    if (!(panel.width_weight > 0.0)) throw InvalidFigure(pw + ": width_weight must be > 0");
    for (const Axis* axis : {&panel.x, &panel.y})
      if (axis->min && axis->max && !(*axis->min < *axis->max))
        throw InvalidFigure(pw + ": axis '" + axis->quantity + "' has min >= max");
    for (const Series& s : panel.series) {
      if (s.x.size() != s.y.size()) throw InvalidFigure(pw + " series '" + s.label + "': x and y differ in length");
      if (!s.colour.empty() && !is_colour(s.colour))
        throw InvalidFigure(pw + " series '" + s.label + "': colour '" + s.colour + "' is not #rrggbb");
      if (!(s.line_width > 0.0) || !(s.point_size > 0.0) || s.point_type < 0 || s.point_type > 15)
        throw InvalidFigure(pw + " series '" + s.label + "': bad line width, point size or type");
    }
    if (panel.heat_map) {
      const HeatMap& h = *panel.heat_map;
      if (h.x_centres.empty() || h.y_centres.empty()) throw InvalidFigure(pw + ": heat map without cells");
      if (!strictly_increasing(h.x_centres) || !strictly_increasing(h.y_centres))
        throw InvalidFigure(pw + ": heat-map centres must be finite and strictly increasing");
      if (h.values.size() != h.x_centres.size() * h.y_centres.size())
        throw InvalidFigure(pw + ": heat-map values must have x_centres.size() * y_centres.size() entries");
      if (const auto* d = std::get_if<DiscreteLegend>(&h.legend))
        for (const ColourClass& c : d->classes)
          if (!is_colour(c.colour)) throw InvalidFigure(pw + ": class '" + c.label + "' colour is not #rrggbb");
      if (const auto* bar = std::get_if<ColourBar>(&h.legend))
        if (bar->axis.min && bar->axis.max && !(*bar->axis.min < *bar->axis.max))
          throw InvalidFigure(pw + ": colour bar has min >= max");
    }
  }
}

// A number of a script: 9 significant digits, printf's "%.9g" (std::to_chars with a precision
// is that conversion, byte for byte, at a quarter of snprintf's cost), "NaN" when not finite.
// Writes at most 16 characters ("-1.23456789e-308") at `out`; returns the end.
char* write_number(char* out, double v) {
  if (!std::isfinite(v)) {
    std::memcpy(out, "NaN", 3);
    return out + 3;
  }
  return std::to_chars(out, out + 32, v, std::chars_format::general, 9).ptr;
}

std::string number(double v) {
  char buffer[32];
  return std::string(buffer, write_number(buffer, v));
}

std::string range(std::optional<double> lo, std::optional<double> hi, double factor) {
  std::string r(1, '[');
  r.append(lo ? number(*lo * factor) : std::string(1, '*'));
  r.push_back(':');
  r.append(hi ? number(*hi * factor) : std::string(1, '*'));
  r.push_back(']');
  return r;
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  return (std::tolower(static_cast<unsigned char>(c)) - 'a') + 10;
}
void colour_rgb(const std::string& c, int& r, int& g, int& b) {
  r = hex_digit(c[1]) * 16 + hex_digit(c[2]);
  g = hex_digit(c[3]) * 16 + hex_digit(c[4]);
  b = hex_digit(c[5]) * 16 + hex_digit(c[6]);
}

// Characters (UTF-8 code points) of a figure title that fit in one line of width_px at the
// title's font (font_pt + 2; a glyph is about 0.75 pt wide in px at the renderers' 96 dpi).
std::size_t title_chars_per_line(int width_px, int font_pt) {
  return static_cast<std::size_t>(std::max(20.0, width_px / (0.75 * (font_pt + 2))));
}

std::size_t code_points(std::string_view s) {
  return static_cast<std::size_t>(std::count_if(s.begin(), s.end(), [](char c) { return (c & 0xC0) != 0x80; }));
}

// The figure title wrapped at spaces into lines that fit the figure's width.
std::vector<std::string> title_lines(const std::string& title, int width_px, int font_pt) {
  const std::size_t fit = title_chars_per_line(width_px, font_pt);
  std::vector<std::string> lines(1);
  std::size_t at = 0;
  while (at < title.size()) {
    std::size_t end = title.find(' ', at);
    if (end == std::string::npos) end = title.size();
    const std::string word = title.substr(at, end - at);
    if (!lines.back().empty() && code_points(lines.back()) + 1 + code_points(word) > fit) lines.emplace_back();
    lines.back() += (lines.back().empty() ? "" : " ") + word;
    at = end + 1;
  }
  return lines;
}

// A gnuplot double-quoted string of the lines joined by newlines (enhanced text off: no
// markup characters are special in the title).
std::string gnuplot_lines_literal(const std::vector<std::string>& lines) {
  if (lines.size() == 1) return gnuplot_string_literal(lines.front());
  std::string out = "\"";
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (i) out += "\\n";
    for (char ch : lines[i]) {
      const auto u = static_cast<unsigned char>(ch);
      if (ch == '"' || ch == '\\') out += '\\';
      out += (u < 0x20 || u == 0x7f) ? ' ' : ch;
    }
  }
  return out + "\"";
}

struct PanelBox {
  double x = 0, y = 0, w = 1, h = 1;  // screen fractions
  int width_px = 0;
  double figure_key_y = 1.0;  // screen fraction of the top of a KeyPlacement::AboveFigure key
  // Figure::aligned_plot_areas: the plot area's left and right edges (screen fractions).
  std::optional<double> left_edge, right_edge;
};

std::vector<PanelBox> layout(const Figure& f, int width_px, int height_px, int font_pt) {
  const std::size_t n = f.panels.size();
  const std::size_t columns = f.columns > 0 ? static_cast<std::size_t>(f.columns) : n;
  const std::size_t rows = (n + columns - 1) / columns;
  const double title_rows = static_cast<double>(title_lines(f.title, width_px, font_pt).size());
  const double title_px = f.title.empty() ? 0.4 * font_pt : (2.8 + 2.2 * (title_rows - 1.0)) * font_pt;
  const bool figure_key =
      std::any_of(f.panels.begin(), f.panels.end(), [](const Panel& p) { return p.key == KeyPlacement::AboveFigure; });
  const double key_px = figure_key ? 1.9 * font_pt : 0.0;
  const double top = 1.0 - (title_px + key_px) / height_px;
  const double row_h = top / static_cast<double>(rows);
  std::vector<PanelBox> boxes(n);
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t begin = r * columns, end = std::min(n, begin + columns);
    double total = 0.0;
    for (std::size_t i = begin; i < end; ++i) total += f.panels[i].width_weight;
    double x = 0.0;
    for (std::size_t i = begin; i < end; ++i) {
      const double w = f.panels[i].width_weight / total;
      boxes[i] = {x,
                  top - static_cast<double>(r + 1) * row_h,
                  w,
                  row_h,
                  static_cast<int>(w * width_px),
                  1.0 - (title_px - 0.3 * font_pt) / height_px,
                  std::nullopt,
                  std::nullopt};
      x += w;
    }
  }
  return boxes;
}

// ---- aligned plot areas (Figure::aligned_plot_areas) ----
// Text widths are estimated at about 0.75 pt per glyph in px (the renderers' 96 dpi).
double glyph_px(int font_pt) { return 0.75 * font_pt; }

// Glyphs of the widest y tic label: the %g text of the extreme y values in display units,
// one more for a finer tic step.
std::size_t y_tic_chars(const Panel& p) {
  const double f = si_to_display_factor(p.y.unit);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  auto take = [&](double v) {
    if (std::isfinite(v)) lo = std::min(lo, v * f), hi = std::max(hi, v * f);
  };
  if (p.heat_map)
    for (double v : p.heat_map->y_centres) take(v);
  for (const Series& s : p.series)
    for (double v : s.y) take(v);
  if (p.y.min) take(*p.y.min);
  if (p.y.max) take(*p.y.max);
  if (!(lo <= hi)) return 3;
  auto chars = [](double v) { return static_cast<std::size_t>(std::max(0, std::snprintf(nullptr, 0, "%g", v))); };
  return std::max(chars(lo), chars(hi)) + 1;
}

// Room right of the plot area (px): an outside key (a discrete heat-map legend is one), a
// colour bar with its tic labels and label, or a small pad.
double right_room_px(const Panel& p, int width_px, int font_pt) {
  const bool discrete = p.heat_map && std::holds_alternative<DiscreteLegend>(p.heat_map->legend);
  if (discrete || p.key == KeyPlacement::OutsideRight) {
    std::size_t chars = 0;
    if (discrete)
      for (const ColourClass& c : std::get<DiscreteLegend>(p.heat_map->legend).classes)
        chars = std::max(chars, code_points(c.label));
    for (const Series& s : p.series) chars = std::max(chars, code_points(s.label));
    // gnuplot sizes the key by its own, wider glyph estimate plus the sample and spacing; with
    // less room it overlaps the plot area (seen at 6 glyphs of room).
    return (static_cast<double>(chars) + 12.0) * glyph_px(font_pt);
  }
  if (p.heat_map) return 0.11 * width_px;  // write_colour_bar_settings: bar, tics and label
  return 2.0 * glyph_px(font_pt);
}

// The shared plot-area edges of every panel: the most room any panel needs on each side.
void align_plot_areas(const Figure& f, int width_px, int font_pt, std::vector<PanelBox>& boxes) {
  double left_px = 0.0, right_px = 0.0;
  for (const Panel& p : f.panels) {
    left_px = std::max(left_px, (static_cast<double>(y_tic_chars(p)) + 4.5) * glyph_px(font_pt));
    right_px = std::max(right_px, right_room_px(p, width_px, font_pt));
  }
  for (PanelBox& b : boxes) {
    b.left_edge = b.x + left_px / width_px;
    b.right_edge = b.x + b.w - right_px / width_px;
  }
}

std::string key_command(KeyPlacement key, double figure_key_y) {
  const std::string style = " opaque box lc rgb '#bbbbbb' samplen 2 spacing 1.15 width 1";
  switch (key) {
    case KeyPlacement::TopRight: return "set key top right" + style;
    case KeyPlacement::TopLeft: return "set key top left Left reverse" + style;
    case KeyPlacement::BottomRight: return "set key bottom right" + style;
    case KeyPlacement::BottomLeft: return "set key bottom left Left reverse" + style;
    case KeyPlacement::OutsideRight: return "set key outside right top vertical Left reverse samplen 2";
    case KeyPlacement::Below: return "set key below horizontal samplen 2";
    case KeyPlacement::AboveFigure:
      return "set key horizontal center top at screen 0.5, screen " + number(figure_key_y) +
             " samplen 2.5 width 2 maxrows 1 noopaque nobox";
    case KeyPlacement::Hidden: return "unset key";
  }
  return "unset key";
}

// Cell edges for centres c (display units): half way to the neighbours (geometric mean on
// log axes). The outer cells end at the first and last centres: the map spans exactly the
// values computed, and shows none outside them (half a cell past a 2 x 2 design grid's edge is
// a negative spring stiffness; docs/plotting.md "Maps").
std::vector<double> cell_edges(const std::vector<double>& c, bool log_axis) {
  const std::size_t n = c.size();
  std::vector<double> e(n + 1);
  auto mid = [&](double a, double b) { return log_axis ? std::sqrt(a * b) : 0.5 * (a + b); };
  if (n == 1) {
    e[0] = log_axis ? c[0] / 1.5 : c[0] - 0.5 * std::max(std::abs(c[0]), 1.0) * 0.1;
    e[1] = log_axis ? c[0] * 1.5 : c[0] + 0.5 * std::max(std::abs(c[0]), 1.0) * 0.1;
    return e;
  }
  for (std::size_t i = 1; i < n; ++i) e[i] = mid(c[i - 1], c[i]);
  e[0] = c[0];
  e[n] = c[n - 1];
  return e;
}

// Cell [lo, hi] of a grid whose edges are `edges` widened on one side (side -1: new lo, +1: new
// hi), so that neighbouring boxes overlap and antialiasing leaves no light seams between them:
// by 3 % of the cell, at most 0.1 % of the grid's span (about a pixel), so that the boxes drawn
// later do not visibly move the edges of big cells.
double widen(double lo, double hi, const std::vector<double>& edges, bool log_axis, int side) {
  const auto to_axis = [log_axis](double v) { return log_axis ? std::log(v) : v; };
  const auto from_axis = [log_axis](double v) { return log_axis ? std::exp(v) : v; };
  const double a = to_axis(lo), b = to_axis(hi);
  const double overlap = std::min(0.03 * (b - a), 1e-3 * std::abs(to_axis(edges.back()) - to_axis(edges.front())));
  return from_axis(side < 0 ? a - overlap : b + overlap);
}

bool evenly_spaced(const std::vector<double>& c) {
  if (c.size() < 3) return true;
  const double step = (c.back() - c.front()) / static_cast<double>(c.size() - 1);
  for (std::size_t i = 1; i < c.size(); ++i)
    if (std::abs((c[i] - c[i - 1]) - step) > 1e-6 * std::abs(step)) return false;
  return true;
}

const ColourClass* find_class(const DiscreteLegend& legend, double v) {
  const ColourClass* best = nullptr;
  for (const ColourClass& c : legend.classes)
    if (std::abs(c.value - v) < 0.5 && (!best || std::abs(c.value - v) < std::abs(best->value - v))) best = &c;
  return best;
}

constexpr const char* other_class_colour = "#dcdcdc";

struct PanelScript {
  std::string data;         // data blocks
  std::string raster_body;  // settings and the plot command for the PNG
  std::string vector_body;  // the same for the SVG (heat maps as vector boxes)
};

// Stands in the clause list for the heat map, whose clause differs between PNG and SVG.
constexpr const char* heat_placeholder = "<heat map>";

// What the parts of a panel script add to as they are written, in plot order.
struct PanelParts {
  std::ostringstream data;           // data blocks
  std::ostringstream body;           // settings before the plot command
  std::vector<std::string> clauses;  // plot clauses, heat_placeholder for the heat map
  std::string raster_heat_clause, vector_heat_clause;
  bool discrete_key = false;  // a discrete heat-map legend: key entries outside right
};

void write_axes_settings(const Panel& panel, const PanelBox& box, std::ostream& body) {
  body << "reset\n";
  body << "set origin " << number(box.x) << "," << number(box.y) << "\n";
  body << "set size " << number(box.w) << "," << number(box.h) << "\n";
  if (box.left_edge) body << "set lmargin at screen " << number(*box.left_edge) << "\n";
  if (box.right_edge) body << "set rmargin at screen " << number(*box.right_edge) << "\n";
  if (!panel.title.empty()) body << "set title " << gnuplot_string_literal(panel.title) << "\n";
  body << "set xlabel " << gnuplot_string_literal(axis_label(panel.x.quantity, panel.x.unit)) << "\n";
  body << "set ylabel " << gnuplot_string_literal(axis_label(panel.y.quantity, panel.y.unit)) << "\n";
  body << "set grid xtics ytics back lt 1 lc rgb '#e3e3e3' lw 1\n";
  body << "set border lw 1 lc rgb '#404040'\n";
  body << "set tics textcolor rgb '#202020'\n";
  body << "set format x '%g'\nset format y '%g'\n";
  if (panel.x.log) body << "set logscale x\n";
  if (panel.y.log) body << "set logscale y\n";
}

// A heat map's cell centres and edges in display units, and whether it is drawn as an image.
struct HeatGrid {
  std::vector<double> cx, cy, ex, ey;
  bool image = false;         // the PNG draws it as an image
  bool vector_image = false;  // the SVG draws it as an image too
};

HeatGrid heat_grid(const Panel& panel, double fx, double fy) {
  HeatGrid g;
  g.cx = panel.heat_map->x_centres;
  g.cy = panel.heat_map->y_centres;
  for (double& v : g.cx) v *= fx;
  for (double& v : g.cy) v *= fy;
  // Regular grids on linear axes are drawn as an image in the PNG (compact, crisp); the SVG
  // gets one vector box per cell (crisp in every viewer and at every zoom), except for very
  // large maps, where the SVG embeds the image too. Uneven grids and log axes: boxes always.
  g.image = !panel.x.log && !panel.y.log && evenly_spaced(g.cx) && evenly_spaced(g.cy);
  g.ex = cell_edges(g.cx, panel.x.log);
  g.ey = cell_edges(g.cy, panel.y.log);
  g.vector_image = g.image && g.cx.size() * g.cy.size() > 20000;
  return g;
}

// The legend classes that occur in a discrete heat map, in order of first occurrence.
struct ClassesPresent {
  std::vector<const ColourClass*> classes;
  bool other = false;  // a value that matches no class
};

// One cell's value as an image pixel and as a vector box; box_value empty: no box for this cell.
struct CellText {
  std::string image_value, box_value;
};

CellText discrete_cell(const DiscreteLegend& legend, double v, ClassesPresent& present) {
  CellText cell;
  int r = 255, g = 255, b = 255;
  if (!std::isnan(v)) {
    const ColourClass* c = find_class(legend, v);
    if (c) {
      colour_rgb(c->colour, r, g, b);
      if (std::find(present.classes.begin(), present.classes.end(), c) == present.classes.end())
        present.classes.push_back(c);
    } else {
      colour_rgb(other_class_colour, r, g, b);
      present.other = true;
    }
    cell.box_value = std::to_string((r << 16) | (g << 8) | b);
  }
  cell.image_value = std::to_string(r) + " " + std::to_string(g) + " " + std::to_string(b);
  return cell;
}

CellText colour_bar_cell(const ColourBar& bar, double colour_factor, double v) {
  CellText cell;
  const double d = v * colour_factor;
  const bool drawable = std::isfinite(d) && !(bar.axis.log && d <= 0);
  cell.image_value = number(drawable ? d : nan_value);
  if (drawable) cell.box_value = number(d);
  return cell;
}

// The rows of a heat map's image block and box block.
struct HeatRows {
  std::string image, boxes;
  ClassesPresent present;
  // The drawable colour-bar values, display units (lowest > highest: none).
  double lowest = std::numeric_limits<double>::infinity();
  double highest = -std::numeric_limits<double>::infinity();
};

HeatRows heat_rows(const Panel& panel, const HeatGrid& g, double colour_factor) {
  const HeatMap& h = *panel.heat_map;
  const auto* discrete = std::get_if<DiscreteLegend>(&h.legend);
  const auto* bar = std::get_if<ColourBar>(&h.legend);
  const std::size_t nx = g.cx.size(), ny = g.cy.size();
  HeatRows out;
  std::ostringstream image_rows, box_rows;
  for (std::size_t iy = 0; iy < ny; ++iy) {
    for (std::size_t ix = 0; ix < nx; ++ix) {
      const double v = h.values[iy * nx + ix];
      const CellText cell =
          discrete ? discrete_cell(*discrete, v, out.present) : colour_bar_cell(*bar, colour_factor, v);
      if (g.image) image_rows << number(g.cx[ix]) << " " << number(g.cy[iy]) << " " << cell.image_value << "\n";
      if (bar && !cell.box_value.empty()) {
        out.lowest = std::min(out.lowest, v * colour_factor);
        out.highest = std::max(out.highest, v * colour_factor);
      }
      if (!cell.box_value.empty())
        box_rows << number(g.cx[ix]) << " " << number(g.cy[iy]) << " "
                 << number(widen(g.ex[ix], g.ex[ix + 1], g.ex, panel.x.log, -1)) << " "
                 << number(widen(g.ex[ix], g.ex[ix + 1], g.ex, panel.x.log, +1)) << " "
                 << number(widen(g.ey[iy], g.ey[iy + 1], g.ey, panel.y.log, -1)) << " "
                 << number(widen(g.ey[iy], g.ey[iy + 1], g.ey, panel.y.log, +1)) << " " << cell.box_value << "\n";
    }
    if (g.image) image_rows << "\n";
  }
  out.image = image_rows.str();
  out.boxes = box_rows.str();
  return out;
}

// Key entries in the order of the legend, only for classes that occur.
void add_class_key_entries(const DiscreteLegend& legend, const ClassesPresent& present,
                           std::vector<std::string>& clauses) {
  for (const ColourClass& c : legend.classes)
    if (std::find(present.classes.begin(), present.classes.end(), &c) != present.classes.end())
      clauses.push_back("keyentry with boxes fs solid 1.0 border lc rgb '#707070' fc rgb '" + c.colour + "' title " +
                        gnuplot_string_literal(c.label));
  if (present.other)
    clauses.push_back(std::string("keyentry with boxes fs solid 1.0 border lc rgb '#707070' fc rgb '") +
                      other_class_colour + "' title 'other'");
}

// The colour range: the bar's fixed ends, the data's for the ends left open. gnuplot leaves a
// box that reaches past the plot's x or y range out of the colour autoscale (the edge cells'
// boxes do, by the hair they are widened), which gave the SVG's boxes the default [-10:10].
std::string colour_range(const ColourBar& bar, double colour_factor, const HeatRows& rows) {
  if (rows.lowest > rows.highest) return range(bar.axis.min, bar.axis.max, colour_factor);
  double lo = bar.axis.min ? *bar.axis.min * colour_factor : rows.lowest;
  double hi = bar.axis.max ? *bar.axis.max * colour_factor : rows.highest;
  if (lo == hi) {  // one value: a range around it (gnuplot warns about an empty one)
    const double half_width = lo == 0 ? 1.0 : 0.01 * std::abs(lo);
    if (!bar.axis.min) lo -= half_width;
    if (!bar.axis.max) hi += half_width;
  }
  return "[" + number(lo) + ":" + number(hi) + "]";
}

void write_colour_bar_settings(const ColourBar& bar, double colour_factor, const HeatRows& rows, const PanelBox& box,
                               std::ostream& body) {
  body << "set palette defined (0 '#440154', 0.13 '#482878', 0.25 '#3e4989', 0.38 '#31688e', "
          "0.5 '#26828e', 0.63 '#1f9e89', 0.75 '#35b779', 0.88 '#6ece58', 1 '#fde725')\n";
  // The bar, its tic labels and its rotated label must fit inside the panel's box (they ran
  // into the next panel and were clipped at the figure's edge): fixed room in screen units.
  // Aligned plot areas: the bar follows the shared right edge of the plot area.
  const double bar_x = box.right_edge ? *box.right_edge + 0.025 : box.x + box.w - 0.085;
  body << "set colorbox vertical user origin screen " << number(bar_x) << ", screen " << number(box.y + 0.15 * box.h)
       << " size screen 0.015, screen " << number(0.7 * box.h) << "\n";
  if (!box.right_edge) body << "set rmargin at screen " << number(bar_x - 0.025) << "\n";
  body << "set cblabel " << gnuplot_string_literal(axis_label(bar.axis.quantity, bar.axis.unit)) << "\n";
  if (bar.axis.log) body << "set logscale cb\n";
  body << "set cbrange " << colour_range(bar, colour_factor, rows) << "\n";
}

// The heat map's data blocks, its clauses for PNG and SVG, its ranges and its legend.
void add_heat_map(const Panel& panel, const std::string& prefix, const PanelBox& box, double fx, double fy,
                  PanelParts& parts) {
  const HeatMap& h = *panel.heat_map;
  const auto* discrete = std::get_if<DiscreteLegend>(&h.legend);
  const auto* bar = std::get_if<ColourBar>(&h.legend);
  const double colour_factor = bar ? si_to_display_factor(bar->axis.unit) : 1.0;
  const HeatGrid grid = heat_grid(panel, fx, fy);
  const HeatRows rows = heat_rows(panel, grid, colour_factor);
  const std::string image_block = prefix + "H", box_block = prefix + "B";
  if (grid.image) parts.data << image_block << " << EOD\n" << rows.image << "EOD\n";
  if (!grid.vector_image && !rows.boxes.empty()) parts.data << box_block << " << EOD\n" << rows.boxes << "EOD\n";
  const std::string image_clause =
      image_block + (discrete ? " using 1:2:3:4:5 with rgbimage notitle" : " using 1:2:3 with image notitle");
  const std::string box_clause = rows.boxes.empty()
                                     ? std::string()
                                     : box_block + " using 1:2:3:4:5:6:7 with boxxyerror fs solid 1.0 noborder " +
                                           (discrete ? "lc rgb variable notitle" : "lc palette notitle");
  parts.raster_heat_clause = grid.image ? image_clause : box_clause;
  parts.vector_heat_clause = grid.vector_image ? image_clause : box_clause;
  parts.clauses.push_back(heat_placeholder);
  std::ostream& body = parts.body;
  if (!panel.x.min && !panel.x.max)
    body << "set xrange [" << number(grid.ex.front()) << ":" << number(grid.ex.back()) << "]\n";
  if (!panel.y.min && !panel.y.max)
    body << "set yrange [" << number(grid.ey.front()) << ":" << number(grid.ey.back()) << "]\n";
  if (discrete) {
    parts.discrete_key = true;
    add_class_key_entries(*discrete, rows.present, parts.clauses);
  } else {
    write_colour_bar_settings(*bar, colour_factor, rows, box, body);
  }
}

// Long sorted lines thinned to the min and max of each pixel column over the visible x range.
void decimate_long_line(const Series& series, const Panel& panel, int columns, std::vector<double>& x,
                        std::vector<double>& y) {
  if (series.style != SeriesStyle::Lines || !series.decimate || x.empty() || !is_non_decreasing(x)) return;
  double lo = panel.x.min.value_or(x.front()), hi = panel.x.max.value_or(x.back());
  if (hi < lo) std::swap(lo, hi);
  auto d = decimate_min_max(x, y, lo, hi, columns);
  x = std::move(d.x);
  y = std::move(d.y);
}

// A series' rows in display units: points off a log axis dropped in x, undrawable y as NaN.
struct SeriesRows {
  std::string text;
  std::size_t finite = 0;  // rows with a drawable y
  double lowest_y = std::numeric_limits<double>::infinity();
};

SeriesRows series_rows(const Panel& panel, const std::vector<double>& x, const std::vector<double>& y, double fx,
                       double fy) {
  SeriesRows out;
  out.text.reserve(x.size() * 24);
  for (std::size_t i = 0; i < x.size(); ++i) {
    double dx = x[i] * fx, dy = y[i] * fy;
    if (!std::isfinite(dx)) continue;
    if (panel.x.log && dx <= 0) continue;
    if (!std::isfinite(dy) || (panel.y.log && dy <= 0)) {
      dy = nan_value;
    } else {
      ++out.finite;
      out.lowest_y = std::min(out.lowest_y, dy);
    }
    char row[72];
    char* end = write_number(row, dx);
    *end++ = ' ';
    end = write_number(end, dy);
    *end++ = '\n';
    out.text.append(row, end);
  }
  return out;
}

std::string series_clause(const Series& series, const std::string& block, const std::string& colour) {
  std::string clause = block + " using 1:2 with ";
  switch (series.style) {
    case SeriesStyle::Lines: clause += "lines"; break;
    case SeriesStyle::Points: clause += "points"; break;
    case SeriesStyle::LinesPoints: clause += "linespoints"; break;
    case SeriesStyle::Impulses: clause += "impulses"; break;
    case SeriesStyle::Steps: clause += "steps"; break;
  }
  clause += " lw " + number(series.line_width) + " lc rgb '" + colour + "'";
  if (series.style == SeriesStyle::Points || series.style == SeriesStyle::LinesPoints)
    clause += " pt " + std::to_string(series.point_type) + " ps " + number(series.point_size);
  if (series.dashed) clause += " dt 2";
  clause += series.label.empty() ? " notitle" : " title " + gnuplot_string_literal(series.label);
  return clause;
}

// What the drawn series tell the range settings.
struct SeriesSummary {
  bool all_time_like = false;  // every series a sorted line over x (and no heat map)
  bool any_series = false;
  double lowest_y = std::numeric_limits<double>::infinity();
};

// Series: display units, log-axis filtering, decimation of long sorted lines.
SeriesSummary add_series(const Panel& panel, const std::string& prefix, const PanelBox& box, double fx, double fy,
                         PanelParts& parts) {
  const int columns = std::max(100, box.width_px);
  std::size_t next_colour = 0;
  SeriesSummary summary;
  summary.all_time_like = !panel.heat_map;
  for (std::size_t s = 0; s < panel.series.size(); ++s) {
    const Series& series = panel.series[s];
    const std::string colour =
        series.colour.empty() ? std::string(colours::cycle[next_colour++ % std::size(colours::cycle)]) : series.colour;
    std::vector<double> x = series.x, y = series.y;
    const bool sorted = is_non_decreasing(x);
    decimate_long_line(series, panel, columns, x, y);
    const SeriesRows rows = series_rows(panel, x, y, fx, fy);
    summary.lowest_y = std::min(summary.lowest_y, rows.lowest_y);
    if (rows.finite == 0) continue;  // nothing drawable: gnuplot would stop with an error
    summary.any_series = true;
    if (!sorted || series.style == SeriesStyle::Points) summary.all_time_like = false;
    const std::string block = prefix + "S" + std::to_string(s);
    parts.data << block << " << EOD\n" << rows.text << "EOD\n";
    parts.clauses.push_back(series_clause(series, block, colour));
  }
  return summary;
}

void write_range_settings(const Panel& panel, const SeriesSummary& series, double fx, double fy, std::ostream& body) {
  // Ranges: given ones; time-like x axes run tight to the data.
  if (series.all_time_like && series.any_series) body << "set autoscale xfix\n";
  // Autoscaled curves keep a little air to the frame (peaks do not vanish into the border).
  if (!panel.heat_map) {
    const char* x_offset = series.all_time_like ? "0" : "graph 0.03";
    // A quantity that bottoms out at exactly zero (a force, an energy) keeps zero on the frame.
    const char* bottom = series.lowest_y == 0.0 ? "0" : "graph 0.05";
    body << "set offsets " << x_offset << ", " << x_offset << ", graph 0.05, " << bottom << "\n";
  }
  if (panel.x.min || panel.x.max) body << "set xrange " << range(panel.x.min, panel.x.max, fx) << "\n";
  if (panel.y.min || panel.y.max) body << "set yrange " << range(panel.y.min, panel.y.max, fy) << "\n";
}

void write_shaded_intervals(const Panel& panel, double fx, std::ostream& body) {
  int object = 1;
  for (const auto& [a, b] : panel.shaded_x_intervals)
    body << "set object " << object++ << " rect from " << number(a * fx) << ", graph 0 to " << number(b * fx)
         << ", graph 1 back fc rgb '#ececec' fs solid 1.0 noborder\n";
}

void write_key_setting(const Panel& panel, const PanelBox& box, PanelParts& parts) {
  const bool has_key_entries = std::any_of(parts.clauses.begin(), parts.clauses.end(), [](const std::string& c) {
    return c.find(" title '") != std::string::npos;
  });
  if (parts.discrete_key) parts.body << key_command(KeyPlacement::OutsideRight, box.figure_key_y) << "\n";
  else if (has_key_entries) parts.body << key_command(panel.key, box.figure_key_y) << "\n";
  else parts.body << "unset key\n";
}

// An empty panel still shows its axes and says why it is empty.
void write_empty_panel(const Panel& panel, PanelParts& parts) {
  std::ostream& body = parts.body;
  if (!panel.x.min && !panel.x.max) body << (panel.x.log ? "set xrange [1:10]\n" : "set xrange [0:1]\n");
  if (!panel.y.min && !panel.y.max) body << (panel.y.log ? "set yrange [1:10]\n" : "set yrange [0:1]\n");
  body << "set label 1 'no data' at graph 0.5, graph 0.5 center textcolor rgb '#808080'\n";
  parts.clauses.push_back("NaN notitle");
}

std::string plot_command(const std::vector<std::string>& clauses, const std::string& heat_clause) {
  std::string command = "plot ";
  for (std::size_t i = 0; i < clauses.size(); ++i) {
    std::string clause = clauses[i] == heat_placeholder ? heat_clause : clauses[i];
    if (clause.empty()) clause = "NaN notitle";  // a heat map without a single drawable cell
    command += (i ? ", \\\n     " : "") + clause;
  }
  return command + "\n";
}

PanelScript panel_script(const Panel& panel, std::size_t index, const PanelBox& box, const PlotOptions& o) {
  const double fx = si_to_display_factor(panel.x.unit), fy = si_to_display_factor(panel.y.unit);
  const std::string prefix = "$P" + std::to_string(index);
  PanelParts parts;
  write_axes_settings(panel, box, parts.body);
  // Heat map first, so that series are drawn over it.
  if (panel.heat_map) add_heat_map(panel, prefix, box, fx, fy, parts);
  const SeriesSummary series = add_series(panel, prefix, box, fx, fy, parts);
  write_range_settings(panel, series, fx, fy, parts.body);
  write_shaded_intervals(panel, fx, parts.body);
  write_key_setting(panel, box, parts);
  if (parts.clauses.empty()) write_empty_panel(panel, parts);
  (void)o;
  PanelScript out;
  out.data = parts.data.str();
  const std::string settings = parts.body.str();
  out.raster_body = settings + plot_command(parts.clauses, parts.raster_heat_clause);
  out.vector_body = settings + plot_command(parts.clauses, parts.vector_heat_clause);
  return out;
}

// Heat maps drawn `with image` are embedded in the SVG as small PNGs; viewers smooth them when
// scaling up, which blurs the cell borders of a map. Ask for pixelated scaling instead.
void make_svg_images_crisp(const std::filesystem::path& svg) {
  std::string text;
  {
    std::ifstream in(svg, std::ios::binary);
    std::ostringstream whole;  // read in blocks: a character iterator costs ~18 instructions a byte
    whole << in.rdbuf();
    text = std::move(whole).str();
  }
  const std::string tag = "<image ";
  if (text.find(tag) == std::string::npos) return;
  const std::string crisp = tag + "image-rendering='optimizeSpeed' style='image-rendering:pixelated' ";
  for (std::size_t at = 0; (at = text.find(tag, at)) != std::string::npos; at += crisp.size())
    text.replace(at, tag.size(), crisp);
  std::ofstream out(svg, std::ios::binary | std::ios::trunc);
  out << text;
}

}  // namespace

void PlotOptions::validate() const {
  if (width_px < 100 || width_px > 10000) throw InvalidFigure("plot option width_px must be in 100..10000");
  if (height_px < 100 || height_px > 10000) throw InvalidFigure("plot option height_px must be in 100..10000");
  if (font_size_pt < 4 || font_size_pt > 72) throw InvalidFigure("plot option font_size_pt must be in 4..72");
  if (font.empty()) throw InvalidFigure("plot option font must not be empty");
  if (gnuplot_executable.empty()) throw InvalidFigure("plot option gnuplot_executable must not be empty");
  if (!(gnuplot_timeout_s > 0)) throw InvalidFigure("plot option gnuplot_timeout_s must be > 0");
  if (!(zoom_periods > 0)) throw InvalidFigure("plot option zoom_periods must be > 0");
  if (!(steady_fraction > 0 && steady_fraction <= 1))
    throw InvalidFigure("plot option steady_fraction must be in (0, 1]");
  if (!(mass_zoom_s > 0)) throw InvalidFigure("plot option mass_zoom_s must be > 0");
  if (!(comparison_zoom_s > 0)) throw InvalidFigure("plot option comparison_zoom_s must be > 0");
}

void PlotResult::append(PlotResult other) {
  for (auto& f : other.figures) figures.push_back(std::move(f));
  for (auto& f : other.files) files.push_back(std::move(f));
  for (auto& w : other.warnings) warnings.push_back(std::move(w));
  gnuplot_found = gnuplot_found && other.gnuplot_found;
}

std::string gnuplot_string_literal(std::string_view text) {
  std::string out = "'";
  for (char ch : text) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '\'') out += "''";
    else if (u < 0x20 || u == 0x7f) out += ' ';
    else out += ch;
  }
  out += "'";
  return out;
}

std::string gnuplot_script(const Figure& figure, const PlotOptions& options) {
  validate_figure(figure);
  options.validate();
  const int width = figure.size.width_px > 0 ? figure.size.width_px : options.width_px;
  const int height = figure.size.height_px > 0 ? figure.size.height_px : options.height_px;
  auto boxes = layout(figure, width, height, options.font_size_pt);
  if (figure.aligned_plot_areas) align_plot_areas(figure, width, options.font_size_pt, boxes);

  std::string data, raster_body, vector_body;
  for (std::size_t i = 0; i < figure.panels.size(); ++i) {
    auto p = panel_script(figure.panels[i], i, boxes[i], options);
    data += p.data;
    raster_body += p.raster_body;
    vector_body += p.vector_body;
  }
  auto multiplot = [&](const std::string& panels, int font_pt) {
    std::string m = "set multiplot";
    if (!figure.title.empty())
      m += " title " + gnuplot_lines_literal(title_lines(figure.title, width, options.font_size_pt)) + " font '," +
           std::to_string(font_pt) + "'";
    return m + "\n" + panels + "unset multiplot\n";
  };

  const std::string font = gnuplot_string_literal(options.font + "," + std::to_string(options.font_size_pt));
  const std::string size = std::to_string(width) + "," + std::to_string(height);
  std::string script;
  script +=
      "# " + figure.name + ": written by vibroimpact; re-run with `gnuplot " + figure.name + ".gp` in this folder.\n";
  script += "set encoding utf8\n";
  script += data;
  if (options.png) {
    script += "set terminal pngcairo noenhanced size " + size + " font " + font + " background '#ffffff'\n";
    script += "set output " + gnuplot_string_literal(figure.name + ".png") + "\n" +
              multiplot(raster_body, options.font_size_pt + 2) + "unset output\n";
  }
  if (options.svg) {
    // SVG viewers draw gnuplot's svg font sizes smaller than cairo does in the PNG; scale them
    // so that both read alike.
    const std::string svg_font = gnuplot_string_literal(
        options.font + "," + std::to_string(static_cast<int>(std::lround(options.font_size_pt * 1.2))));
    script += "set terminal svg noenhanced size " + size + " font " + svg_font + " background '#ffffff'\n";
    script += "set output " + gnuplot_string_literal(figure.name + ".svg") + "\n" +
              multiplot(vector_body, static_cast<int>(std::lround((options.font_size_pt + 2) * 1.2))) +
              "unset output\n";
  }
  return script;
}

namespace {

// What one gnuplot process said about each figure of a batch: its marker line
// "@@vibroimpact figure I ERRNO@@" (GPVAL_ERRNO: 0 when the figure's commands ran cleanly),
// and the output printed while it was drawn.
struct BatchFigureOutcome {
  bool reached = false;
  bool ok = false;
  std::string output;
};

std::vector<BatchFigureOutcome> batch_outcomes(const std::string& output, std::size_t first, std::size_t count) {
  std::vector<BatchFigureOutcome> outcomes(count);
  std::size_t begin = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const std::string marker = "@@vibroimpact figure " + std::to_string(first + i) + " ";
    const std::size_t at = output.find(marker, begin);
    if (at == std::string::npos) {
      outcomes[i].output = output.substr(begin);
      break;
    }
    outcomes[i].reached = true;
    outcomes[i].ok = output.compare(at + marker.size(), 3, "0@@") == 0;
    outcomes[i].output = output.substr(begin, at - begin);
    const std::size_t end = output.find('\n', at);
    begin = end == std::string::npos ? output.size() : end + 1;
  }
  return outcomes;
}

// gnuplot reads a script on its standard input one byte per read() call (about 250 000 system
// calls for the figures of one run); a file it loads is read buffered. The batch goes to a
// temporary file in the output folder, removed afterwards.
GnuplotRun run_gnuplot_batch(const std::filesystem::path& gnuplot, const std::string& batch,
                             const std::filesystem::path& dir, double timeout_s) {
  std::random_device rd;
  char name[64];
  std::snprintf(name, sizeof name, ".vibroimpact-figures-%08x.gp", static_cast<unsigned>(rd()));
  const std::filesystem::path file = dir / name;
  {
    std::ofstream out(file, std::ios::binary);
    out << batch;
    if (!out.good()) return run_gnuplot(gnuplot, batch, dir, timeout_s);  // stdin, then
  }
  GnuplotRun run = run_gnuplot(gnuplot, std::string("load '") + name + "'\n", dir, timeout_s);
  std::error_code ec;
  std::filesystem::remove(file, ec);
  return run;
}

std::string gnuplot_failure(const std::string& name, bool timed_out, int exit_code, std::string detail) {
  std::string message = "figure " + name + ": gnuplot ";
  message += timed_out ? "timed out" : "failed (exit code " + std::to_string(exit_code) + ")";
  detail = detail.substr(0, 600);
  std::replace(detail.begin(), detail.end(), '\n', ' ');
  if (!detail.empty()) message += ": " + detail;
  return message;
}

}  // namespace

PlotResult write_figures(std::span<const Figure> figures, const std::filesystem::path& dir,
                         const PlotOptions& options) {
  options.validate();
  // All scripts first: a malformed figure throws before anything is drawn.
  std::vector<std::string> scripts;
  scripts.reserve(figures.size());
  for (const Figure& f : figures) scripts.push_back(gnuplot_script(f, options));

  PlotResult result;
  std::filesystem::create_directories(dir);
  const auto gnuplot = find_executable(options.gnuplot_executable);
  result.gnuplot_found = gnuplot.has_value();
  if (!gnuplot) result.warnings.emplace_back(gnuplot_missing_message);

  for (std::size_t i = 0; i < figures.size(); ++i) {
    const Figure& f = figures[i];
    // Without gnuplot the scripts are kept, so the figures can be drawn once it is installed.
    if (options.keep_scripts || !gnuplot) {
      const auto script_path = dir / (f.name + ".gp");
      std::ofstream out(script_path, std::ios::binary);
      out << scripts[i];
      if (out.good()) result.files.push_back(script_path);
      else result.warnings.push_back("could not write " + script_path.string());
    }
    std::error_code ec;
    std::filesystem::remove(dir / (f.name + ".png"), ec);
    std::filesystem::remove(dir / (f.name + ".svg"), ec);
  }
  if (!gnuplot) return result;

  // One gnuplot process draws all the figures (starting gnuplot and its fonts costs more than
  // most figures): each figure's script after `reset session`, then a marker with its error
  // state. A figure that fails or times out is reported; the ones after it are drawn by a new
  // process (each figure gets at most one timeout).
  std::size_t next = 0;
  while (next < figures.size()) {
    std::string batch;
    for (std::size_t i = next; i < figures.size(); ++i)
      batch += "reset session\nreset errors\n" + scripts[i] + "print sprintf('@@vibroimpact figure " +
               std::to_string(i) + " %d@@', GPVAL_ERRNO)\n";
    const GnuplotRun run = run_gnuplot_batch(*gnuplot, batch, dir, options.gnuplot_timeout_s);
    const auto outcomes = batch_outcomes(run.error_output, next, figures.size() - next);
    std::size_t i = next;
    for (; i < figures.size(); ++i) {
      const Figure& f = figures[i];
      const BatchFigureOutcome& outcome = outcomes[i - next];
      if (!outcome.reached) break;
      const auto png = dir / (f.name + ".png"), svg = dir / (f.name + ".svg");
      std::error_code ec;
      if (!outcome.ok) {
        result.warnings.push_back(gnuplot_failure(f.name, false, 1, outcome.output));
        // A partly written image is worse than none.
        std::filesystem::remove(png, ec);
        std::filesystem::remove(svg, ec);
        continue;
      }
      WrittenFigure written{f.name, f.title, f.caption, {}, {}};
      if (options.png && std::filesystem::exists(png)) written.png = png;
      if (options.svg && std::filesystem::exists(svg)) written.svg = svg;
      if (!written.svg.empty()) make_svg_images_crisp(written.svg);
      if (!written.png.empty()) result.files.push_back(written.png);
      if (!written.svg.empty()) result.files.push_back(written.svg);
      if (written.png.empty() && written.svg.empty()) {
        result.warnings.push_back("figure " + f.name + ": gnuplot wrote no file");
        continue;
      }
      result.figures.push_back(std::move(written));
    }
    if (i == figures.size()) break;
    // Figure i never reached its marker: gnuplot timed out, died or could not start on it.
    const Figure& f = figures[i];
    std::error_code ec;
    std::filesystem::remove(dir / (f.name + ".png"), ec);
    std::filesystem::remove(dir / (f.name + ".svg"), ec);
    const std::string detail = outcomes[i - next].output.empty() ? run.error_output : outcomes[i - next].output;
    result.warnings.push_back(gnuplot_failure(f.name, run.timed_out, run.exit_code, detail));
    if (!run.started) {
      for (std::size_t j = i + 1; j < figures.size(); ++j)
        result.warnings.push_back(gnuplot_failure(figures[j].name, false, run.exit_code, run.error_output));
      break;
    }
    next = i + 1;
  }
  return result;
}

PlotResult write_figure(const Figure& figure, const std::filesystem::path& dir, const PlotOptions& options) {
  return write_figures(std::span<const Figure>(&figure, 1), dir, options);
}

}  // namespace vibroimpact::plot
