// SPDX-License-Identifier: MIT
#include "vibroimpact/output/identification_report.hpp"

#include <cmath>
#include <iterator>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "vibroimpact/formats/atomic_file.hpp"
#include "vibroimpact/formats/case_file.hpp"
#include "vibroimpact/output/html_report.hpp"
#include "json_number.hpp"

namespace vibroimpact {
namespace {

using Json = nlohmann::ordered_json;


const char* to_string(FiniteDifference d) { return d == FiniteDifference::Central ? "central" : "forward"; }
const char* to_string(SamplingMethod m) { return m == SamplingMethod::Restart ? "restart" : "dense_output"; }
const char* to_string(VelocityEstimate v) { return v == VelocityEstimate::SavitzkyGolay ? "savitzky_golay" : "none"; }

Json values_by_key(const IdentificationResult& r, const std::vector<double>& values) {
  Json j = Json::object();
  for (std::size_t k = 0; k < r.parameters.size() && k < values.size(); ++k) j[r.parameters[k].key] = json_number(values[k]);
  return j;
}

Json matrix(const Eigen::MatrixXd& m) {
  Json rows = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    Json row = Json::array();
    for (Eigen::Index k = 0; k < m.cols(); ++k) row.push_back(json_number(m(i, k)));
    rows.push_back(std::move(row));
  }
  return rows;
}

plot::DisplayUnit display_unit(MeasuredChannel ch) {
  switch (ch) {
    case MeasuredChannel::W1:
    case MeasuredChannel::W2: return plot::DisplayUnit::Millimetre;
    case MeasuredChannel::V1:
    case MeasuredChannel::V2: return plot::DisplayUnit::MetrePerSecond;
    case MeasuredChannel::M2: return plot::DisplayUnit::Kilogram;
  }
  return plot::DisplayUnit::None;
}

std::string quantity_name(MeasuredChannel ch) {
  switch (ch) {
    case MeasuredChannel::W1: return "frame displacement w₁";
    case MeasuredChannel::W2: return "load displacement w₂";
    case MeasuredChannel::V1: return "frame velocity v₁";
    case MeasuredChannel::V2: return "load velocity v₂";
    case MeasuredChannel::M2: return "load mass m₂";
  }
  return "?";
}

}  // namespace

std::string identification_json(const IdentificationProblem& problem, const IdentificationResult& r) {
  Json j;
  j["status"] = to_string(r.status);
  j["message"] = r.message;
  j["case"] = problem.base_case.name;
  j["measured"] = {{"source", problem.measured.source},
                   {"samples", problem.measured.size()},
                   {"t_first_s", json_number(problem.measured.t_s.empty() ? NAN : problem.measured.t_s.front())},
                   {"t_last_s", json_number(problem.measured.t_s.empty() ? NAN : problem.measured.t_s.back())}};
  Json params = Json::array();
  for (const auto& p : r.parameters) {
    const double reference = std::max(std::abs(p.value), p.scale);
    params.push_back({{"key", p.key},
                      {"unit", p.unit},
                      {"value", json_number(p.value)},
                      {"standard_error", json_number(p.standard_error)},
                      {"relative_standard_error", json_number(p.standard_error / reference)},
                      {"start", json_number(p.start)},
                      {"lower", json_number(p.lower)},
                      {"upper", json_number(p.upper)},
                      {"scale", json_number(p.scale)},
                      {"at_bound", p.at_bound},
                      {"identifiable", r.identifiable(p.key)}});
  }
  j["parameters"] = std::move(params);
  Json keys = Json::array();
  for (const auto& p : r.parameters) keys.push_back(p.key);
  j["correlation"] = {{"keys", keys}, {"matrix", matrix(r.correlation)}};
  j["covariance"] = {{"keys", keys}, {"matrix", matrix(r.covariance)}, {"note", "SI units of the keys"}};
  Json sv = Json::array();
  for (double v : r.relative_singular_values) sv.push_back(json_number(v));
  j["relative_singular_values"] = std::move(sv);
  Json channels = Json::array();
  for (const auto& c : r.channels)
    channels.push_back({{"channel", std::string(channel_name(c.channel))},
                        {"unit", std::string(channel_si_unit(c.channel))},
                        {"samples", c.samples},
                        {"velocity_estimated", c.estimated},
                        {"noise_std", json_number(c.noise_std)},
                        {"noise_std_estimated", c.noise_estimated},
                        {"rms_residual", json_number(c.rms_residual)},
                        {"rms_measured", json_number(c.rms_measured)}});
  j["channels"] = std::move(channels);
  j["cost"] = json_number(r.cost);
  j["residual_count"] = r.residual_count;
  j["degrees_of_freedom"] = r.residual_count > r.parameters.size() ? r.residual_count - r.parameters.size() : 0;
  j["residual_variance"] = json_number(r.residual_variance);
  j["impacts_in_window"] = r.impacts_in_window;
  Json warnings = Json::array();
  for (const auto& w : r.warnings)
    warnings.push_back({{"issue", to_string(w.issue)}, {"keys", w.keys}, {"message", w.message}});
  j["warnings"] = std::move(warnings);
  Json starts = Json::array();
  for (const auto& s : r.starts)
    starts.push_back({{"start", values_by_key(r, s.start)},
                      {"end", values_by_key(r, s.end)},
                      {"cost", json_number(s.cost)},
                      {"iterations", s.iterations},
                      {"converged", s.converged},
                      {"usable", s.usable},
                      {"message", s.message}});
  const auto& o = problem.options;
  j["solver"] = {{"method", "Ceres Levenberg-Marquardt, dense QR, bounds by projection"},
                 {"finite_difference", to_string(o.finite_difference)},
                 {"relative_step", o.relative_step},
                 {"cost_tolerance", o.cost_tolerance},
                 {"simulation_relative_tolerance", o.simulation_relative_tolerance},
                 {"simulation_absolute_tolerance_m", o.simulation_absolute_tolerance_m},
                 {"sampling", to_string(o.sampling.method)},
                 {"velocity_estimate", to_string(o.velocity_estimate)},
                 {"seed", o.seed},
                 {"simulations", r.simulations},
                 {"failed_simulations", r.failed_simulations},
                 {"iterations", r.iterations},
                 {"wall_time_s", json_number(r.wall_time_s)},
                 {"best_start", r.best_start + 1},
                 {"starts", std::move(starts)}};
  return j.dump(2) + "\n";
}

std::vector<plot::Figure> identification_figures(const IdentificationResult& r) {
  std::vector<plot::Figure> figures;
  const auto& t = r.measured.t_s;
  for (const auto& c : r.channels) {
    const MeasuredChannel ch = c.channel;
    if (!r.measured.has(ch) || !r.fitted.has(ch)) continue;
    const auto& meas = r.measured[ch];
    const auto& fit = r.fitted[ch];
    std::vector<double> residual(t.size());
    for (std::size_t i = 0; i < t.size(); ++i) residual[i] = fit[i] - meas[i];

    plot::Panel top;
    top.title = "measured and fitted";
    top.x = plot::time_axis();
    top.y = plot::axis(quantity_name(ch), display_unit(ch));
    plot::Series measured_series = plot::line(
        c.estimated ? "estimated from the displacement (Savitzky-Golay)" : "measured", t, meas, plot::colours::grey);
    measured_series.line_width = 1.0;
    top.series.push_back(std::move(measured_series));
    top.series.push_back(plot::line("fitted model", t, fit, plot::colours::blue));

    // Zoom on the last few excitation periods, where single samples can be seen.
    const double period = r.fitted_case.excitation.period_s();
    const double zoom_start = std::max(t.front(), t.back() - 4.0 * (period > 0.0 ? period : 0.0625));
    std::vector<double> tz, mz, fz;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] >= zoom_start) {
        tz.push_back(t[i]);
        mz.push_back(meas[i]);
        fz.push_back(fit[i]);
      }
    plot::Panel zoom;
    zoom.title = "last 4 excitation periods";
    zoom.x = plot::time_axis();
    if (!tz.empty()) {
      zoom.x.min = tz.front();
      zoom.x.max = tz.back();
    }
    zoom.y = top.y;
    plot::Series zoom_measured = plot::points(c.estimated ? "estimated" : "measured", tz, mz, plot::colours::grey);
    zoom_measured.point_size = 0.4;
    zoom.series.push_back(std::move(zoom_measured));
    zoom.series.push_back(plot::line("fitted model", tz, fz, plot::colours::blue));
    top.width_weight = 2.0;

    plot::Panel bottom;
    bottom.title = "residual: fitted − measured";
    bottom.x = plot::time_axis();
    bottom.y = plot::axis("residual", display_unit(ch));
    bottom.series.push_back(plot::line("residual", t, residual, plot::colours::red));
    plot::Series band_hi =
        plot::line("±1 noise std", {t.front(), t.back()}, {c.noise_std, c.noise_std}, plot::colours::black);
    band_hi.dashed = true;
    band_hi.decimate = false;
    plot::Series band_lo = plot::line("", {t.front(), t.back()}, {-c.noise_std, -c.noise_std}, plot::colours::black);
    band_lo.dashed = true;
    band_lo.decimate = false;
    bottom.series.push_back(std::move(band_hi));
    bottom.series.push_back(std::move(band_lo));

    plot::Figure f;
    f.name = fmt::format("identify_{}", channel_name(ch));
    f.title = fmt::format("{} — {}: measured vs fitted", r.fitted_case.name, channel_name(ch));
    f.caption = fmt::format(
        "{}: measured ({} samples) and the fitted model; residual RMS {:.4g} {} against a noise "
        "std of {:.4g} {}{}.",
        quantity_name(ch), c.samples, c.rms_residual, channel_si_unit(ch), c.noise_std, channel_si_unit(ch),
        c.noise_estimated ? " (estimated from the data)" : "");
    f.panels = {std::move(top), std::move(zoom), std::move(bottom)};
    f.columns = 2;
    figures.push_back(std::move(f));
  }
  return figures;
}

WrittenOutput write_identification_result(const std::filesystem::path& dir, const IdentificationProblem& problem,
                                          const IdentificationResult& r, const CaseFile& base_file,
                                          const IdentificationOutputOptions& options) {
  WrittenOutput out;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError(fmt::format("{}: cannot create the output folder: {}", dir.string(), ec.message()));

  write_file_atomically(dir / "identify.json", identification_json(problem, r));
  out.files.push_back(dir / "identify.json");

  const std::string toml = case_to_toml(CaseFile{r.fitted_case, base_file.solver, base_file.output});
  write_file_atomically(dir / "fitted_case.toml",
                        fmt::format(
                            "# Fitted by `vibroimpact identify` ({}): {}\n{}", to_string(r.status),
                            [&] {
                              std::string s;
                              for (const auto& p : r.parameters)
                                s += fmt::format("{}{} = {:.9g} {}", s.empty() ? "" : ", ", p.key, p.value, p.unit);
                              return s;
                            }(),
                            toml));
  out.files.push_back(dir / "fitted_case.toml");

  fmt::memory_buffer csv;
  fmt::format_to(std::back_inserter(csv), "t [s]");
  for (const auto& c : r.channels) {
    const auto name = channel_name(c.channel);
    const auto unit = channel_si_unit(c.channel);
    fmt::format_to(std::back_inserter(csv), ",{0}_measured [{1}],{0}_fitted [{1}],{0}_residual [{1}]", name, unit);
  }
  csv.push_back('\n');
  for (std::size_t i = 0; i < r.measured.size(); ++i) {
    fmt::format_to(std::back_inserter(csv), "{}", r.measured.t_s[i]);
    for (const auto& c : r.channels) {
      const double m = r.measured[c.channel][i];
      const double f = r.fitted.has(c.channel) ? r.fitted[c.channel][i] : NAN;
      fmt::format_to(std::back_inserter(csv), ",{},{},{}", m, f, f - m);
    }
    csv.push_back('\n');
  }
  write_file_atomically(dir / "fit.csv", std::string_view(csv.data(), csv.size()));
  out.files.push_back(dir / "fit.csv");

  if (!options.plots || !r.fitted.has(r.channels.empty() ? MeasuredChannel::W1 : r.channels.front().channel))
    return out;
  ReportContent report;
  report.title = fmt::format("Identification — {}", problem.base_case.name);
  report.case_toml_text = toml;
  report.summary.emplace_back("status", fmt::format("{}: {}", to_string(r.status), r.message));
  report.summary.emplace_back(
      "measured", fmt::format("{} ({} samples, {:.6g} to {:.6g} s)", problem.measured.source, problem.measured.size(),
                              problem.measured.t_s.front(), problem.measured.t_s.back()));
  for (const auto& p : r.parameters)
    report.summary.emplace_back(
        p.key, fmt::format("{:.7g} ± {:.3g} {} (start {:.6g})", p.value, p.standard_error, p.unit, p.start));
  for (const auto& c : r.channels)
    report.summary.emplace_back(
        fmt::format("RMS residual {}", channel_name(c.channel)),
        fmt::format("{:.4g} {} (noise std {:.4g}{})", c.rms_residual, channel_si_unit(c.channel), c.noise_std,
                    c.noise_estimated ? ", estimated" : ""));
  report.summary.emplace_back("reduced chi-square", fmt::format("{:.4g}", r.residual_variance));
  report.summary.emplace_back("impacts in the window", fmt::format("{}", r.impacts_in_window));
  report.summary.emplace_back("simulations", fmt::format("{} ({} iterations, {} starts, {:.3g} s)", r.simulations,
                                                         r.iterations, r.starts.size(), r.wall_time_s));
  for (const auto& w : r.warnings) report.warnings.push_back(w.message);
  write_figures_and_report(dir, identification_figures(r), options.plot, std::move(report), out);
  return out;
}

}  // namespace vibroimpact
