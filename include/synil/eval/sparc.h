// SPARC, the spectral arc length of a speed profile (Balasubramanian, Melendez-Calderon, Burdet
// 2012, "A robust and sensitive metric for quantifying movement smoothness", IEEE TBME 59(8);
// the adaptive cut-off of Balasubramanian et al. 2015, "On the analysis of movement smoothness",
// J. NeuroEng. Rehabil. 12:112; reference code siva82kb/SPARC, scripts/smoothness.py). Higher
// (closer to 0) is smoother (docs/peer_scorers.md).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "synil/core/dataset.h"

namespace synil {

// The 2015 paper's values, the reference code's defaults.
struct SparcParams {
  int padLevel = 4;                  // FFT length 2^(ceil(log2 T) + padLevel)
  double maxCutoffHz = 10.0;         // f_c: the arc never reaches beyond this (nor beyond Nyquist)
  double amplitudeThreshold = 0.05;  // … nor beyond the last bin whose normalised magnitude ≥ it
};

// SPARC of a speed profile sampled at `rateHz`. Throws std::invalid_argument for fewer than 2
// samples, a non-positive rate, or a profile whose spectrum is zero (no motion).
double sparc(const Eigen::VectorXd& speed, double rateHz, const SparcParams& params = {});

// The speed profile of an episode over the given state dimensions: |s_{t+1} − s_t| · rateHz
// (Euclidean over the dimensions), T − 1 values. All dimensions when `dims` is empty.
Eigen::VectorXd speedProfile(const Episode& episode, const std::vector<int>& dims, double rateHz);

}  // namespace synil
