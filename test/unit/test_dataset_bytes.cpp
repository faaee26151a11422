// A dataset read in an isolated child reaches its parent as bytes (src/io/dataset_bytes.h): every
// field comes back, every value bit for bit (NaN payloads, -0.0, denormals included), empty
// matrices and vectors stay empty, and a truncated or padded answer is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "../../src/io/dataset_bytes.h"

namespace synil {
namespace {

bool sameBits(const double* a, const double* b, Eigen::Index n) {
  return n == 0 || std::memcmp(a, b, static_cast<size_t>(n) * sizeof(double)) == 0;
}

Dataset example() {
  Dataset d;
  d.stateDim = 3;
  d.actionDim = 2;
  d.stateNames = {"s_0", "", "joint \"x\"\n"};
  d.actionNames = {"a_0", "a_1"};
  Episode e;
  e.name = std::string("demo_\0_7", 8);  // an embedded NUL survives
  e.states = RowMatrix(4, 3);
  e.actions = RowMatrix(4, 2);
  for (Eigen::Index i = 0; i < e.states.size(); ++i) e.states.data()[i] = 0.1 * i - 0.55;
  for (Eigen::Index i = 0; i < e.actions.size(); ++i) e.actions.data()[i] = std::sin(i);
  e.states(1, 1) = -0.0;
  e.states(2, 2) = std::numeric_limits<double>::denorm_min();
  e.actions(3, 0) = std::numeric_limits<double>::quiet_NaN();
  e.firstLine = 17;
  e.info = {"worse_operator_2", "worse", "arm_square", 4000000000u, true, 3};
  e.finalState = Eigen::RowVectorXd::LinSpaced(3, -1.0, 1.0);
  e.rewards = Eigen::VectorXd::Constant(4, 0.25);
  e.actionLogProbs = Eigen::VectorXd::LinSpaced(4, -3.5, 0.5);
  e.modelXml = "<mujoco/>";
  d.episodes.push_back(e);
  Episode empty;  // nothing but a name: every size 0
  empty.name = "empty";
  empty.states = RowMatrix(0, 3);
  empty.actions = RowMatrix(0, 2);
  d.episodes.push_back(empty);
  return d;
}

TEST(DatasetBytes, EveryFieldComesBackBitForBit) {
  const Dataset d = example();
  const Dataset r = detail::datasetFromBytes(detail::datasetToBytes(d));
  EXPECT_EQ(r.stateDim, d.stateDim);
  EXPECT_EQ(r.actionDim, d.actionDim);
  EXPECT_EQ(r.stateNames, d.stateNames);
  EXPECT_EQ(r.actionNames, d.actionNames);
  ASSERT_EQ(r.episodes.size(), d.episodes.size());
  for (size_t k = 0; k < d.episodes.size(); ++k) {
    const Episode &a = d.episodes[k], &b = r.episodes[k];
    EXPECT_EQ(b.name, a.name);
    ASSERT_EQ(b.states.rows(), a.states.rows());
    ASSERT_EQ(b.states.cols(), a.states.cols());
    ASSERT_EQ(b.actions.rows(), a.actions.rows());
    ASSERT_EQ(b.actions.cols(), a.actions.cols());
    EXPECT_TRUE(sameBits(a.states.data(), b.states.data(), a.states.size()));
    EXPECT_TRUE(sameBits(a.actions.data(), b.actions.data(), a.actions.size()));
    EXPECT_EQ(b.firstLine, a.firstLine);
    EXPECT_EQ(b.info.operatorId, a.info.operatorId);
    EXPECT_EQ(b.info.tier, a.info.tier);
    EXPECT_EQ(b.info.task, a.info.task);
    EXPECT_EQ(b.info.seed, a.info.seed);
    EXPECT_EQ(b.info.success, a.info.success);
    EXPECT_EQ(b.info.dropped, a.info.dropped);
    ASSERT_EQ(b.finalState.size(), a.finalState.size());
    EXPECT_TRUE(sameBits(a.finalState.data(), b.finalState.data(), a.finalState.size()));
    ASSERT_EQ(b.rewards.size(), a.rewards.size());
    EXPECT_TRUE(sameBits(a.rewards.data(), b.rewards.data(), a.rewards.size()));
    ASSERT_EQ(b.actionLogProbs.size(), a.actionLogProbs.size());
    EXPECT_TRUE(
        sameBits(a.actionLogProbs.data(), b.actionLogProbs.data(), a.actionLogProbs.size()));
    EXPECT_EQ(b.modelXml, a.modelXml);
  }
  EXPECT_TRUE(std::signbit(r.episodes[0].states(1, 1)));
  EXPECT_TRUE(std::isnan(r.episodes[0].actions(3, 0)));
}

TEST(DatasetBytes, ATruncatedOrPaddedAnswerIsRefused) {
  const std::string bytes = detail::datasetToBytes(example());
  for (size_t cut : {size_t{0}, size_t{3}, bytes.size() / 2, bytes.size() - 1})
    EXPECT_THROW(detail::datasetFromBytes(bytes.substr(0, cut)), std::runtime_error) << cut;
  EXPECT_THROW(detail::datasetFromBytes(bytes + "x"), std::runtime_error);
  EXPECT_NO_THROW(detail::datasetFromBytes(bytes));
}

}  // namespace
}  // namespace synil
