// SPDX-License-Identifier: MIT
#include "vibroimpact/analysis/amplitude_spectrum.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <numeric>

#include <unsupported/Eigen/FFT>

namespace vibroimpact {

double AmplitudeSpectrum::amplitude_near(double f_hz, double half_width_hz) const {
  double best = 0.0;
  for (std::size_t j = 0; j < frequency_hz.size(); ++j)
    if (std::abs(frequency_hz[j] - f_hz) <= half_width_hz) best = std::max(best, amplitude[j]);
  return best;
}

AmplitudeSpectrum hann_amplitude_spectrum(const std::vector<double>& samples, double sample_interval_s) {
  AmplitudeSpectrum spectrum;
  const std::size_t n = samples.size();
  if (n < 4 || !(sample_interval_s > 0.0)) return spectrum;
  const double mean = std::accumulate(samples.begin(), samples.end(), 0.0) / static_cast<double>(n);
  std::vector<double> windowed(n);
  double window_sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n)));
    windowed[i] = w * (samples[i] - mean);
    window_sum += w;
  }
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> transform;
  fft.fwd(transform, windowed);
  const std::size_t bins = n / 2 + 1;
  spectrum.frequency_hz.resize(bins);
  spectrum.amplitude.resize(bins);
  const double record_s = static_cast<double>(n) * sample_interval_s;
  for (std::size_t j = 0; j < bins; ++j) {
    spectrum.frequency_hz[j] = static_cast<double>(j) / record_s;
    // The Nyquist bin (even n) and bin 0 appear once in the two-sided spectrum: no factor 2.
    const double factor = (j == 0 || (2 * j == n)) ? 1.0 : 2.0;
    spectrum.amplitude[j] = j == 0 ? 0.0 : factor * std::abs(transform[j]) / window_sum;
  }
  return spectrum;
}

}  // namespace vibroimpact
