// SPDX-License-Identifier: MIT
#include "vibroimpact/plot/run_measure_figures.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "vibroimpact/model/mass_laws.hpp"

namespace vibroimpact::plot {
namespace {

Panel panel(std::string title, Axis x, Axis y) {
  Panel p;
  p.title = std::move(title);
  p.x = std::move(x);
  p.y = std::move(y);
  return p;
}

Series no_decimation(Series s) {
  s.decimate = false;
  return s;
}

// Samples of (t, y) with t in [t0, t1].
Series time_window(std::string label, const std::vector<double>& t, const std::vector<double>& y, double t0,
                   double t1, const char* colour) {
  const auto b = std::lower_bound(t.begin(), t.end(), t0) - t.begin();
  const auto e = std::upper_bound(t.begin(), t.end(), t1) - t.begin();
  return line(std::move(label), std::vector<double>(t.begin() + b, t.begin() + e),
              std::vector<double>(y.begin() + b, y.begin() + e), colour);
}

std::optional<Figure> accelerations_figure(const Case& c, const TimeSeries& series, const SteadyStateMeasures& m) {
  const AccelerationSeries a = accelerations_of(c, series);
  if (a.t_s.size() < 2) return std::nullopt;
  const double t_end = a.t_s.back();
  const int periods = zoom_periods_for(m.multiplicity);
  const double t_zoom = std::max(a.t_s.front(), t_end - periods * c.excitation.period_s());
  const Axis y = axis("acceleration (positive down)", DisplayUnit::StandardGravity);
  Panel whole = panel(fmt::format("whole run, {:.4g} s", t_end - a.t_s.front()), time_axis(), y);
  whole.x.min = a.t_s.front();
  whole.x.max = t_end;
  whole.series = {line("frame a₁", a.t_s, a.frame_mps2, colours::blue), line("load a₂", a.t_s, a.load_mps2, colours::orange)};
  whole.key = KeyPlacement::Hidden;
  whole.width_weight = 1.75;
  whole.shaded_x_intervals.push_back({t_zoom, t_end});
  Panel zoom = panel(fmt::format("last {} excitation periods{}", periods,
                                 m.multiplicity ? fmt::format(" ({} cycles of k = {})", periods / *m.multiplicity,
                                                              *m.multiplicity)
                                                : std::string()),
                     time_axis(), y);
  zoom.x.min = t_zoom;
  zoom.x.max = t_end;
  zoom.series = {time_window("frame a₁", a.t_s, a.frame_mps2, t_zoom, t_end, colours::blue),
                 time_window("load a₂", a.t_s, a.load_mps2, t_zoom, t_end, colours::orange)};
  zoom.key = KeyPlacement::AboveFigure;
  Figure f;
  f.name = "accelerations";
  f.title = "Accelerations of frame and load — " + c.name;
  f.caption = fmt::format(
      "Frame (grid) and load accelerations from the equations of motion at the recorded samples, in g = 9.80665 m/s². "
      "Steady grid acceleration amplitude {:.3g} g (peak {:.3g} g).",
      m.frame_acceleration_amplitude_mps2 / kStandardGravity_mps2, m.frame_acceleration_peak_mps2 / kStandardGravity_mps2);
  f.panels = {whole, zoom};
  return f;
}

// Markers at the drive's harmonics and subharmonics on a spectrum panel.
void mark_lines(Panel& p, const std::vector<SpectralLine>& lines) {
  Series harmonics = points("harmonics n·f", {}, {}, colours::red);
  Series subharmonics = points("subharmonics f/k", {}, {}, colours::green);
  harmonics.point_size = subharmonics.point_size = 1.2;
  subharmonics.point_type = 9;
  for (const SpectralLine& l : lines) {
    Series& s = l.order >= 1 ? harmonics : subharmonics;
    s.x.push_back(l.frequency_hz);
    s.y.push_back(l.amplitude);
  }
  p.series.push_back(harmonics);
  p.series.push_back(subharmonics);
}

std::optional<Figure> spectra_figure(const Case& c, const SteadyStateMeasures& m) {
  const AmplitudeSpectrum& a = m.frame_acceleration_spectrum;
  const AmplitudeSpectrum& s = m.foundation_force_spectrum;
  if (a.frequency_hz.size() < 4) return std::nullopt;
  const double f = c.excitation.frequency_hz;
  const double f_max = std::min(a.frequency_hz.back(), (static_cast<double>(m.frame_acceleration_lines.size()) + 0.5) * f);
  auto spectrum_panel = [&](std::string title, std::string quantity, DisplayUnit unit, const AmplitudeSpectrum& sp,
                            const std::vector<SpectralLine>& lines) {
    Panel p = panel(std::move(title), axis("frequency", DisplayUnit::Hertz), axis(std::move(quantity), unit));
    p.x.min = 0.0;
    p.x.max = f_max;
    p.y.min = 0.0;
    p.series.push_back(no_decimation(line("spectrum", sp.frequency_hz, sp.amplitude, colours::blue)));
    mark_lines(p, lines);
    return p;
  };
  Panel left = spectrum_panel("frame (grid) acceleration", "amplitude", DisplayUnit::StandardGravity, a,
                              m.frame_acceleration_lines);
  left.key = KeyPlacement::AboveFigure;
  Panel right = spectrum_panel("force to the foundation", "amplitude", DisplayUnit::Kilonewton, s, m.foundation_force_lines);
  right.key = KeyPlacement::Hidden;
  Figure fig;
  fig.name = "spectra";
  fig.title = "Amplitude spectra of the steady state — " + c.name;
  fig.caption = fmt::format(
      "Single-sided amplitude spectra (Hann window) over the steady window, {}; drive frequency {:.4g} Hz, its "
      "harmonics n·f and subharmonics f/k (k = 2..{}) marked. A subharmonic line is the signature of a regime of "
      "multiplicity k.",
      m.note, f, static_cast<int>(std::count_if(m.frame_acceleration_lines.begin(), m.frame_acceleration_lines.end(),
                                                [](const SpectralLine& l) { return l.order < 0; })) + 1);
  fig.panels = {left, right};
  return fig;
}

std::optional<Figure> transmissibility_figure(const Case& c, const SteadyStateMeasures& m) {
  if (!m.transmissibility || c.excitation.kind == ExcitationKind::PrescribedMotion) return std::nullopt;
  const double mass = c.frame_mass_kg + initial_mass(c.load_mass);
  const double k = c.support.base_stiffness_n_per_m, h = c.support.damping_n_s_per_m;
  const double f_n = std::sqrt(k / mass) / (2.0 * std::numbers::pi);
  const double f = c.excitation.frequency_hz;
  const double lo = 0.1 * std::min(f_n, f), hi = 3.0 * std::max(f_n, f);
  Series curve = line("linear model, m₁ + m₂ on C₁ with H", {}, {}, colours::blue);
  curve.decimate = false;
  for (int i = 0; i <= 400; ++i) {
    const double fi = lo * std::pow(hi / lo, i / 400.0);
    curve.x.push_back(fi);
    curve.y.push_back(linear_transmissibility(fi, mass, k, h));
  }
  Series run = points(fmt::format("this run: {:.3g} at {:.4g} Hz", *m.transmissibility, f), {f}, {*m.transmissibility},
                      colours::red);
  run.point_size = 1.6;
  Panel p = panel("force to the foundation / drive force", axis("frequency", DisplayUnit::Hertz, true),
                  axis("transmissibility", DisplayUnit::None, true));
  p.x.min = lo;
  p.x.max = hi;
  p.series = {curve, run};
  p.key = KeyPlacement::TopRight;
  Figure fig;
  fig.name = "transmissibility";
  fig.title = "Transmissibility to the foundation — " + c.name;
  fig.caption = fmt::format(
      "Linear transmissibility of the suspension (natural frequency {:.3g} Hz) and the run's ratio of the foundation "
      "force's line at the drive frequency to the drive force amplitude {:.4g} kN.",
      f_n, m.excitation_force_amplitude_n * 1e-3);
  fig.panels = {p};
  fig.size = ImageSize{900, 650};
  return fig;
}

}  // namespace

int zoom_periods_for(std::optional<int> multiplicity, int min_periods) {
  const int k = multiplicity && *multiplicity > 0 ? *multiplicity : 1;
  return k * std::max(2, (min_periods + k - 1) / k);
}

std::vector<Figure> run_measure_figures(const Case& c, const SimulationResult& result, const SteadyStateMeasures& m) {
  return run_measure_figures(c, result.series, m);
}

std::vector<Figure> run_measure_figures(const Case& c, const TimeSeries& series, const SteadyStateMeasures& m) {
  std::vector<Figure> out;
  if (!m.available) return out;
  for (auto f : {accelerations_figure(c, series, m), spectra_figure(c, m), transmissibility_figure(c, m)})
    if (f) out.push_back(std::move(*f));
  return out;
}

}  // namespace vibroimpact::plot
