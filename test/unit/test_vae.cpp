// DemInf's β-VAE does its job: on data that lie near a 2-D surface in 6-D, it reconstructs rows
// it never trained on better than the training mean does (measured here in the original units,
// independently of the fit it reports), and the same seed gives the same weights.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "synil/core/portable_random.h"
#include "synil/learning/vae.h"

namespace synil {
namespace {

RowMatrix surfaceRows(long n, std::uint32_t seed) {
  std::mt19937 g(seed);
  RowMatrix m(n, 6);
  for (long i = 0; i < n; ++i) {
    const double u = detail::normal(g), v = detail::normal(g);
    m.row(i) << u, v, std::sin(u) + 0.5 * v, u * v, 3.0 * std::tanh(u - v), 10.0 + 2.0 * u;
    for (int c = 0; c < 6; ++c) m(i, c) += 0.05 * detail::normal(g);
  }
  return m;
}

VaeParams smallParams() {
  VaeParams p;
  p.latentDim = 2;
  p.hidden = 64;
  p.maxSteps = 3000;
  p.evalEvery = 250;
  p.patience = 3;
  p.learningRate = 1e-3;
  p.seed = 7;
  return p;
}

TEST(Vae, ReconstructsHeldOutRowsBetterThanTheMean) {
  const RowMatrix train = surfaceRows(2000, 1), heldOut = surfaceRows(400, 2);
  VaeFit fit;
  const Vae vae = Vae::train(train, heldOut, smallParams(), &fit);
  EXPECT_EQ(vae.inputDim(), 6);
  EXPECT_EQ(vae.latentDim(), 2);
  EXPECT_GT(fit.steps, 0);
  EXPECT_LT(fit.heldOutReconstruction, fit.heldOutMeanBaseline);

  // Independently: squared error per column in the original units, over the column's variance.
  const RowMatrix rec = vae.reconstruct(heldOut);
  const Eigen::RowVectorXd mean = train.colwise().mean();
  double vaeError = 0.0, meanError = 0.0;
  for (int c = 0; c < 6; ++c) {
    const double var = (train.col(c).array() - mean[c]).square().mean();
    vaeError += (heldOut.col(c) - rec.col(c)).squaredNorm() / var;
    meanError += (heldOut.col(c).array() - mean[c]).square().sum() / var;
  }
  EXPECT_LT(vaeError, 0.5 * meanError) << vaeError << " vs " << meanError;
  EXPECT_NEAR(vaeError / heldOut.rows(), fit.heldOutReconstruction, 1e-3 * fit.heldOutMeanBaseline);

  const RowMatrix z = vae.encodeMean(heldOut);
  EXPECT_EQ(z.rows(), 400);
  EXPECT_EQ(z.cols(), 2);
  EXPECT_TRUE(z.allFinite());
}

TEST(Vae, SameSeedSameBits) {
  const RowMatrix train = surfaceRows(500, 3), heldOut = surfaceRows(100, 4);
  VaeParams p = smallParams();
  p.maxSteps = 300;
  p.evalEvery = 100;
  const RowMatrix a = Vae::train(train, heldOut, p).encodeMean(heldOut);
  const RowMatrix b = Vae::train(train, heldOut, p).encodeMean(heldOut);
  EXPECT_EQ((a - b).cwiseAbs().maxCoeff(), 0.0);
  p.seed = 8;
  const RowMatrix c = Vae::train(train, heldOut, p).encodeMean(heldOut);
  EXPECT_GT((a - c).cwiseAbs().maxCoeff(), 0.0);
}

TEST(Vae, BadSizesThrow) {
  const RowMatrix train = surfaceRows(50, 5);
  VaeParams p = smallParams();
  EXPECT_THROW(Vae::train(train, RowMatrix(0, 6), p), std::invalid_argument);
  EXPECT_THROW(Vae::train(train, RowMatrix::Zero(3, 5), p), std::invalid_argument);
  p.latentDim = 0;
  EXPECT_THROW(Vae::train(train, train, p), std::invalid_argument);
}

}  // namespace
}  // namespace synil
