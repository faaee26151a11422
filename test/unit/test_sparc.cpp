// SPARC against the values the authors' reference code gives (siva82kb/SPARC,
// scripts/smoothness.py: the Gaussian is its published doctest; the minimum-jerk values were
// computed with that code on the same profiles), more sub-movements scoring lower, invariance to
// amplitude and duration, the Nyquist cap, and the speed profile of named dimensions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "synil/eval/sparc.h"

namespace synil {
namespace {

// The reference's test profile: exp(−5 t²) on t = −1, −0.99, …, 0.99, scaled in time by s.
Eigen::VectorXd gaussianProfile(double s, double step = 0.01) {
  const long n = std::lround(2.0 * s / step);
  Eigen::VectorXd v(n);
  for (long i = 0; i < n; ++i) {
    const double t = -s + step * static_cast<double>(i);
    v[i] = std::exp(-5.0 * (t / s) * (t / s));
  }
  return v;
}

// movements.py's mjt_discrete_movement: the minimum-jerk speed profile 30u⁴ − 60u³ + 30u²,
// u = clip((t + dur/2 − loc) / dur, 0, 1).
double minimumJerk(double t, double dur, double loc) {
  const double u = std::clamp((t + 0.5 * dur - loc) / dur, 0.0, 1.0);
  return 30 * std::pow(u, 4) - 60 * std::pow(u, 3) + 30 * u * u;
}

TEST(Sparc, GaussianMatchesThePublishedValue) {
  // smoothness.py's doctest: '%.5f' % sal == '-1.41403'
  EXPECT_NEAR(sparc(gaussianProfile(1.0), 100.0), -1.41403, 5e-6);
}

TEST(Sparc, MinimumJerkMatchesTheReferenceCode) {
  Eigen::VectorXd one(100);
  for (long i = 0; i < 100; ++i) one[i] = minimumJerk(-0.5 + 0.01 * i, 1.0, 0.0);
  EXPECT_NEAR(sparc(one, 100.0), -1.4058293244214646, 1e-9);
}

TEST(Sparc, TwoSubmovementsScoreLowerThanOne) {
  Eigen::VectorXd one(250), two(250);
  for (long i = 0; i < 250; ++i) {
    const double t = 0.01 * i;
    one[i] = minimumJerk(t, 1.0, 0.5);
    two[i] = one[i] + minimumJerk(t, 1.0, 1.8);
  }
  const double single = sparc(one, 100.0), pair = sparc(two, 100.0);
  EXPECT_NEAR(single, -1.4059164642943422, 1e-9);  // the reference code on the same profiles
  EXPECT_NEAR(pair, -2.8338335238167227, 1e-9);
  EXPECT_LT(pair, single - 1.0);
}

TEST(Sparc, InvariantToAmplitudeAndDuration) {
  const double base = sparc(gaussianProfile(1.0), 100.0);
  EXPECT_NEAR(sparc(7.3 * gaussianProfile(1.0), 100.0), base, 1e-12);
  EXPECT_NEAR(sparc(0.002 * gaussianProfile(1.0), 100.0), base, 1e-12);
  // Duration: the adaptive cut-off follows the spectrum as it narrows (the reference code moves
  // by under 3e-4 over these scales).
  for (double s : {0.5, 2.0, 3.7}) EXPECT_NEAR(sparc(gaussianProfile(s), 100.0), base, 1e-3) << s;
}

// At 10 Hz (Push-T's rate) f_c = 10 Hz lies beyond Nyquist: the arc must stop at 5 Hz. The same
// shape, 10 times longer and sampled 10 times slower, is the 100 Hz case.
TEST(Sparc, ArcStopsAtNyquist) {
  EXPECT_NEAR(sparc(gaussianProfile(10.0, 0.1), 10.0), -1.41403, 1e-3);
}

TEST(Sparc, RejectsWhatItCannotMeasure) {
  EXPECT_THROW(sparc(Eigen::VectorXd::Zero(50), 20.0), std::invalid_argument);
  EXPECT_THROW(sparc(Eigen::VectorXd::Ones(1), 20.0), std::invalid_argument);
  EXPECT_THROW(sparc(gaussianProfile(1.0), 0.0), std::invalid_argument);
}

TEST(SpeedProfile, NamedDimensionsOrAll) {
  Episode e;
  e.states.resize(3, 3);
  e.states << 0, 0, 9, 3, 4, 9, 3, 4, 7;
  const Eigen::VectorXd all = speedProfile(e, {}, 2.0);
  ASSERT_EQ(all.size(), 2);
  EXPECT_DOUBLE_EQ(all[0], 10.0);
  EXPECT_DOUBLE_EQ(all[1], 4.0);
  const Eigen::VectorXd first = speedProfile(e, {0, 1}, 2.0);
  EXPECT_DOUBLE_EQ(first[0], 10.0);
  EXPECT_DOUBLE_EQ(first[1], 0.0);
}

}  // namespace
}  // namespace synil
