// SPDX-License-Identifier: MIT
#pragma once
// Single-sided amplitude spectrum of a uniformly sampled signal, with a Hann window.
//
//   X_j = sum_n w_n (x_n - mean(x)) e^{-2 pi i j n / N},   w_n = 0.5 (1 - cos(2 pi n / N))
//   amplitude_j = 2 |X_j| / sum_n w_n                       (j = 1 .. N/2)
//
// so that a sinusoid a sin(2 pi f t) whose frequency f falls on a bin (the record holds a whole
// number of its periods) shows amplitude a at that bin. The mean is removed first (bin 0 is
// reported as 0). The periodic Hann window (denominator N) makes the bins of a record of
// whole periods exact; spectral leakage of off-bin frequencies spreads over the neighbours.
#include <cstddef>
#include <vector>

namespace vibroimpact {

struct AmplitudeSpectrum {
  std::vector<double> frequency_hz;  // j / (N dt), j = 0 .. N/2
  std::vector<double> amplitude;     // in the signal's unit (peak, not RMS)

  /// Largest amplitude among the bins within half_width_hz of f (0 when none): reads the
  /// spectral line of a harmonic whose frequency may fall between bins.
  double amplitude_near(double f_hz, double half_width_hz) const;
};

/// The spectrum of `samples` taken every `sample_interval_s` seconds. Fewer than 4 samples or
/// a non-positive interval: an empty spectrum.
AmplitudeSpectrum hann_amplitude_spectrum(const std::vector<double>& samples, double sample_interval_s);

}  // namespace vibroimpact
