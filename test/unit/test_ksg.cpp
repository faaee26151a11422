// The KSG estimator (estimator 1 of Kraskov et al. 2004): ψ against Boost's digamma, a case
// counted by hand, correlated Gaussians against −½ ln(1 − ρ²), independence, and which
// transformations leave the estimate unchanged (exactly, or only in the limit).
#include <gtest/gtest.h>

#include <boost/math/special_functions/digamma.hpp>
#include <cmath>
#include <random>

#include "synil/core/portable_random.h"
#include "synil/eval/ksg.h"

namespace synil {
namespace {

struct Pair {
  RowMatrix x, y;
};

// n draws of (x, y), standard normal marginals with correlation rho.
Pair gaussianPair(long n, double rho, std::uint32_t seed) {
  std::mt19937 g(seed);
  Pair p{RowMatrix(n, 1), RowMatrix(n, 1)};
  for (long i = 0; i < n; ++i) {
    const double a = detail::normal(g), b = detail::normal(g);
    p.x(i, 0) = a;
    p.y(i, 0) = rho * a + std::sqrt(1.0 - rho * rho) * b;
  }
  return p;
}

double meanOverK(const RowMatrix& x, const RowMatrix& y) {
  return (ksgMutualInformation(x, y, 5) + ksgMutualInformation(x, y, 6) +
          ksgMutualInformation(x, y, 7)) /
         3.0;
}

TEST(IntegerDigamma, MatchesBoost) {
  const IntegerDigamma psi(5000);
  for (long m : {1L, 2L, 3L, 7L, 100L, 1023L, 1024L, 4999L, 5000L})
    EXPECT_NEAR(psi(m), boost::math::digamma(static_cast<double>(m)),
                1e-13 * std::max(1.0, std::abs(psi(m))))
        << m;
  EXPECT_THROW(psi(0), std::out_of_range);
  EXPECT_THROW(psi(5001), std::out_of_range);
}

// Four points, k = 1, every ε and count found by hand (max-norm in the joint space, strict
// counts, the point itself not counted).
TEST(Ksg, HandCountedCase) {
  RowMatrix x(4, 1), y(4, 1);
  x << 0, 1, 3, 6;
  y << 0, 2, 1, 5;
  const RowMatrix c = ksgContributions(x, y, {1});
  auto psi = [](double v) { return boost::math::digamma(v); };
  const double base = psi(1) + psi(4);
  // point: ε, n_x, n_y = (0,0): 2, 1, 1; (1,2): 2, 1, 1; (3,1): 2, 0, 2; (6,5): 4, 1, 1
  EXPECT_NEAR(c(0, 0), base - psi(2) - psi(2), 1e-14);
  EXPECT_NEAR(c(1, 0), base - psi(2) - psi(2), 1e-14);
  EXPECT_NEAR(c(2, 0), base - psi(1) - psi(3), 1e-14);
  EXPECT_NEAR(c(3, 0), base - psi(2) - psi(2), 1e-14);
  EXPECT_NEAR(ksgMutualInformation(x, y, 1), c.mean(), 1e-14);
}

// The estimate against the closed form. KSG is nearly unbiased for Gaussians (their Fig. 4);
// the tolerance is 0.02 (the largest mean error a NumPy implementation showed over 12–40
// replicates per case, at ρ = 0.99) plus 4 standard deviations of the estimate over those
// replicates: a fixed seed could only miss it with a probability of order 1e-4, and a wrong
// ψ(k), ψ(n) or a ≤ for < shifts the estimate by far more.
TEST(Ksg, CorrelatedGaussiansMatchTheClosedForm) {
  struct Case {
    long n;
    double rho, sd;
  };
  const Case cases[] = {{500, 0.0, 0.019},  {500, 0.5, 0.029},  {500, 0.9, 0.045},
                        {500, 0.99, 0.052}, {2000, 0.0, 0.009}, {2000, 0.5, 0.018},
                        {2000, 0.9, 0.025}, {2000, 0.99, 0.021}};
  std::uint32_t seed = 11;
  for (const Case& c : cases) {
    const Pair p = gaussianPair(c.n, c.rho, seed++);
    const double exact = -0.5 * std::log(1.0 - c.rho * c.rho);
    EXPECT_NEAR(meanOverK(p.x, p.y), exact, 0.02 + 4.0 * c.sd) << "n " << c.n << " rho " << c.rho;
  }
}

// Independent variables with unlike marginals (uniform, Gaussian): I = 0.
TEST(Ksg, IndependentVariablesGiveAboutZero) {
  std::mt19937 g(5);
  const long n = 2000;
  RowMatrix x(n, 1), y(n, 2);
  for (long i = 0; i < n; ++i) {
    x(i, 0) = detail::uniform01(g);
    y(i, 0) = detail::normal(g);
    y(i, 1) = detail::normal(g);
  }
  EXPECT_NEAR(meanOverK(x, y), 0.0, 0.04);
}

// Exact invariances of the estimator itself: it sees only the order of distances, so what keeps
// every distance (a reflection) or scales all of them alike (a power of two, exact in floating
// point) gives the same bits, and a rotation of a multi-dimensional X (Euclidean within X) the
// same up to rounding.
TEST(Ksg, ReflectionCommonScalingAndRotationLeaveTheEstimateUnchanged) {
  const Pair p = gaussianPair(800, 0.7, 3);
  const double base = ksgMutualInformation(p.x, p.y, 6);
  EXPECT_EQ(ksgMutualInformation(-p.x, p.y, 6), base);
  EXPECT_EQ(ksgMutualInformation(4.0 * p.x, 4.0 * p.y, 6), base);
  EXPECT_NEAR(ksgMutualInformation((p.x.array() + 3.0).matrix(), p.y, 6), base, 1e-12);

  std::mt19937 g(8);
  RowMatrix x2(800, 2);
  for (long i = 0; i < 800; ++i) x2(i, 0) = p.x(i, 0), x2(i, 1) = detail::normal(g);
  const double angle = 0.6;
  Eigen::Matrix2d rotation;
  rotation << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  const RowMatrix rotated = x2 * rotation.transpose();
  EXPECT_NEAR(ksgMutualInformation(rotated, p.y, 6), ksgMutualInformation(x2, p.y, 6), 1e-12);
}

// A strictly monotone map of one variable keeps the true MI but not the estimate: distances
// change, so neighbours change. Both estimates stay within the closed form's tolerance and close
// to each other (a NumPy run over 10 replicates at n = 1000 moved them by 0.02–0.06 nats).
TEST(Ksg, MonotoneMapsKeepTheEstimateOnlyApproximately) {
  const double rho = 0.7, exact = -0.5 * std::log(1.0 - rho * rho);
  const Pair p = gaussianPair(2000, rho, 21);
  const double base = meanOverK(p.x, p.y);
  const RowMatrix cubic = (p.x.array().cube() + p.x.array()).matrix();
  const RowMatrix exponential = p.x.array().exp().matrix();
  for (const RowMatrix* mapped : {&cubic, &exponential}) {
    const double estimate = meanOverK(*mapped, p.y);
    EXPECT_NE(estimate, base);         // not invariant …
    EXPECT_NEAR(estimate, base, 0.1);  // … but consistent: the same limit
    EXPECT_NEAR(estimate, exact, 0.02 + 4.0 * 0.025);
  }
}

TEST(Ksg, CoincidentSamplesAreUndefinedNotCounted) {
  RowMatrix x(6, 1), y(6, 1);
  x << 0, 0, 0, 1, 2, 3;
  y << 0, 0, 0, 2, 1, 4;
  const RowMatrix c = ksgContributions(x, y, {2});
  EXPECT_TRUE(std::isnan(c(0, 0)));  // two copies of (0, 0) besides itself: ε = 0
  EXPECT_TRUE(std::isfinite(c(3, 0)));
  EXPECT_TRUE(std::isfinite(ksgMutualInformation(x, y, 2)));
}

TEST(Ksg, BadArgumentsThrow) {
  RowMatrix x(5, 1), y(4, 1);
  x.setRandom();
  y.setRandom();
  EXPECT_THROW(ksgContributions(x, y, {1}), std::invalid_argument);
  EXPECT_THROW(ksgContributions(x, x, {5}), std::invalid_argument);
  EXPECT_THROW(ksgContributions(x, x, {0}), std::invalid_argument);
  EXPECT_THROW(ksgContributions(x, x, {}), std::invalid_argument);
}

}  // namespace
}  // namespace synil
