#include "synil/eval/sparc.h"

#include <unsupported/Eigen/FFT>

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

namespace synil {

double sparc(const Eigen::VectorXd& speed, double rateHz, const SparcParams& params) {
  const long t = speed.size();
  if (t < 2)
    throw std::invalid_argument("SPARC needs at least 2 speed samples, got " + std::to_string(t));
  if (!(rateHz > 0.0)) throw std::invalid_argument("SPARC needs a positive sampling rate");
  if (params.padLevel < 0 || !(params.maxCutoffHz > 0.0) || !(params.amplitudeThreshold > 0.0))
    throw std::invalid_argument("SPARC: pad level >= 0, cut-off > 0 and threshold > 0 needed");
  long nfft = 1;
  while (nfft < t) nfft *= 2;
  for (int p = 0; p < params.padLevel; ++p) nfft *= 2;

  std::vector<double> padded(static_cast<std::size_t>(nfft), 0.0);
  for (long i = 0; i < t; ++i) padded[static_cast<std::size_t>(i)] = speed[i];
  Eigen::FFT<double> fft;
  std::vector<std::complex<double>> spectrum;
  fft.fwd(spectrum, padded);
  std::vector<double> magnitude(spectrum.size());
  for (std::size_t i = 0; i < spectrum.size(); ++i) magnitude[i] = std::abs(spectrum[i]);
  const double peak = *std::max_element(magnitude.begin(), magnitude.end());
  if (!(peak > 0.0)) throw std::invalid_argument("SPARC: the speed profile is zero (no motion)");

  // Bins up to f_c, and never past Nyquist: the reference selects f <= f_c over the whole
  // two-sided spectrum, which for a rate below 2 f_c would take in its mirrored half.
  const double step = rateHz / static_cast<double>(nfft);
  const double cutoff = std::min(params.maxCutoffHz, rateHz / 2.0);
  long lastBin = 0;
  while (lastBin + 1 < nfft && static_cast<double>(lastBin + 1) * step <= cutoff) ++lastBin;
  long first = -1, last = -1;
  for (long k = 0; k <= lastBin; ++k)
    if (magnitude[k] / peak >= params.amplitudeThreshold) {
      if (first < 0) first = k;
      last = k;
    }
  if (first < 0 || last == first) return 0.0;
  const double span = static_cast<double>(last - first) * step;
  double arc = 0.0;
  for (long k = first; k < last; ++k) {
    const double df = step / span;
    const double dm = (magnitude[k + 1] - magnitude[k]) / peak;
    arc += std::sqrt(df * df + dm * dm);
  }
  return -arc;
}

Eigen::VectorXd speedProfile(const Episode& episode, const std::vector<int>& dims, double rateHz) {
  const long t = episode.steps();
  if (t < 2) return Eigen::VectorXd();
  Eigen::VectorXd speed(t - 1);
  for (long i = 0; i + 1 < t; ++i) {
    double squared = 0.0;
    if (dims.empty()) {
      squared = (episode.states.row(i + 1) - episode.states.row(i)).squaredNorm();
    } else {
      for (int d : dims) {
        const double delta = episode.states(i + 1, d) - episode.states(i, d);
        squared += delta * delta;
      }
    }
    speed[i] = std::sqrt(squared) * rateHz;
  }
  return speed;
}

}  // namespace synil
