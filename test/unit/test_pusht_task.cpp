// PushTTask (Chipmunk2D) against hand-derived cases, NumPy's RandomState, the coverage geometry
// and the recorded human demonstrations (bounds: docs/pusht.md, "Fidelity").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "pusht_replay.h"
#include "synil/io/hdf5_io.h"
#include "synil/sim/numpy_random_state.h"
#include "synil/sim/pusht_task.h"
#include "synil/sim/pusht_task_reward.h"

namespace {

using synil::PushTState;
using synil::PushTTask;
using synil::PushTVelocity;

const std::string kHumanData =
    std::string(SYNIL_SOURCE_DIR) + "/data/real_human/pusht_human/pusht-human.hdf5";

// The agent alone: a block far from its path, zero velocities.
PushTTask agentAt(double x, double y) {
  PushTTask task;
  task.setState({x, y, 420.0, 120.0, 0.0}, PushTVelocity{});
  return task;
}

TEST(PushTTask, PdStepMatchesTheHandDerivedRecurrence) {
  // Per physics step (dt = 0.01, k_p = 100, k_v = 20) the error e = x - target and velocity v
  // follow v' = v + (-k_p e - k_v v) dt, e' = e + v' dt, i.e. [e', v'] = M [e, v] with
  // M = [[1 - k_p dt^2, dt (1 - k_v dt)], [-k_p dt, 1 - k_v dt]] = [[0.99, 0.008], [-1, 0.8]].
  // Its eigenvalues are (1.79 +- sqrt(1.79^2 - 4 * 0.8)) / 2 = (1.79 +- sqrt(0.0041)) / 2, so
  // from e_0 = -100, v_0 = 0 (e_1 = 0.99 e_0 = -99): e_n = c1 l1^n + c2 l2^n with
  // c1 + c2 = e_0 and c1 l1 + c2 l2 = e_1.
  const double r = std::sqrt(0.0041), l1 = (1.79 + r) / 2, l2 = (1.79 - r) / 2;
  const double e0 = -100.0, e1 = -99.0;
  const double c2 = (e1 - l1 * e0) / (l2 - l1), c1 = e0 - c2;
  auto e = [&](int n) { return c1 * std::pow(l1, n) + c2 * std::pow(l2, n); };
  // The first two physics steps by hand: v_1 = 100, x_1 = 101; v_2 = 100 + (9900 - 2000) 0.01
  // = 179, x_2 = 102.79; the closed form agrees.
  EXPECT_NEAR(e(1), -99.0, 1e-9);
  EXPECT_NEAR(e(2), -97.21, 1e-9);

  PushTTask task = agentAt(100.0, 200.0);
  for (int control = 1; control <= 5; ++control) {
    const auto s = task.step({200.0, 200.0});
    const int n = control * synil::pusht::kSubsteps;
    EXPECT_NEAR(s[0], 200.0 + e(n), 1e-9) << "after " << n << " physics steps";
    EXPECT_NEAR(s[1], 200.0, 1e-12);  // no error in y, no motion in y
    EXPECT_NEAR(task.velocity().agent_vx, (e(n) - e(n - 1)) / synil::pusht::kPhysicsDt, 1e-6);
  }
  // Overdamped (both eigenvalues real, in (0, 1)): it approaches the target without passing it.
  for (int k = 0; k < 40; ++k) EXPECT_LE(task.step({200.0, 200.0})[0], 200.0);
  EXPECT_NEAR(task.state()[0], 200.0, 1e-3);
}

TEST(PushTTask, BlockMassPropertiesAreAddTees) {
  PushTTask task;
  // moment_for_poly of the 120 x 30 bar about the body origin, its centroid at (0, 15):
  // m (w^2 + h^2) / 12 + m d^2 = (14400 + 900) / 12 + 225 = 1500; add_tee adds it twice.
  EXPECT_DOUBLE_EQ(task.blockMass(), 1.0);
  EXPECT_NEAR(task.blockMoment(), 3000.0, 1e-9);
  // The mean of the bar's centroid (0, 15) and the stem's (0, 75).
  EXPECT_NEAR(task.blockCenterOfGravity()[0], 0.0, 1e-12);
  EXPECT_NEAR(task.blockCenterOfGravity()[1], 45.0, 1e-12);
}

TEST(PushTTask, StateConventionPutsTheBodyOriginAtXY) {
  PushTTask task;
  task.setState({50.0, 50.0, 300.0, 250.0, 1.0}, PushTVelocity{});
  const PushTState s = task.state();
  EXPECT_NEAR(s[2], 300.0, 1e-9);
  EXPECT_NEAR(s[3], 250.0, 1e-9);
  EXPECT_NEAR(s[4], 1.0, 1e-12);
  // Chipmunk's polygons are add_tee's vertices placed by (x, y) + R(angle) v, the same map the
  // coverage uses: the bar's corner (60, 30) and the stem's (15, 120).
  const auto polys = task.blockPolygonsWorld();
  ASSERT_EQ(polys.size(), 2u);
  auto placed = [&](double vx, double vy) {
    return std::array<double, 2>{300.0 + std::cos(1.0) * vx - std::sin(1.0) * vy,
                                 250.0 + std::sin(1.0) * vx + std::cos(1.0) * vy};
  };
  auto contains = [](const std::vector<std::array<double, 2>>& poly, std::array<double, 2> p) {
    for (const auto& v : poly)
      if (std::hypot(v[0] - p[0], v[1] - p[1]) < 1e-9) return true;
    return false;
  };
  EXPECT_TRUE(contains(polys[0], placed(60, 30)));
  EXPECT_TRUE(contains(polys[0], placed(-60, 0)));
  EXPECT_TRUE(contains(polys[1], placed(15, 120)));
  EXPECT_TRUE(contains(polys[1], placed(-15, 30)));
  // The observation's angle is taken mod 2 pi, the state's is not.
  task.setState({50.0, 50.0, 300.0, 250.0, -1.0}, PushTVelocity{});
  EXPECT_NEAR(task.observation()[4], 2 * M_PI - 1.0, 1e-12);
  EXPECT_NEAR(task.state()[4], -1.0, 1e-12);
}

TEST(PushTTask, BlockPushedAlongTheBottomWallSlidesWithoutPassingIt) {
  // The bar lies 3 px above the bottom wall's surface (segment y = 5, radius 2: y = 7), the
  // agent touches the bar's left end below its centre of gravity and pushes along +x. The push
  // turns the block so that its lower left corner presses on the wall; frictionless contacts
  // let it slide.
  PushTTask task;
  task.setState({180.0, 25.0, 256.0, 10.0, 0.0}, PushTVelocity{});
  double prevX = task.state()[2];
  double lowest = 1e9;
  for (int k = 0; k < 15; ++k) {
    task.step({task.state()[0] + 20.0, 25.0});
    for (const auto& poly : task.blockPolygonsWorld())
      for (const auto& v : poly) lowest = std::min(lowest, v[1]);
    EXPECT_GE(task.state()[2], prevX - 1e-9) << "control step " << k;
    prevX = task.state()[2];
  }
  EXPECT_GT(task.state()[2] - 256.0, 100.0);  // it moved with the pusher
  // Chipmunk lets contacts overlap by its collision slop (0.1 px) before it pushes apart.
  EXPECT_GE(lowest, 7.0 - 0.5);
  EXPECT_GT(task.state()[4], 0.0);  // turned counter-clockwise, as the push's torque says
}

TEST(PushTTask, TheAgentPassesThroughWallsButTheBlockDoesNot) {
  // Kinematic: contacts never move the agent, so it follows its PD target past a wall; the
  // block pushed straight down into the bottom wall stays above it.
  PushTTask task;
  task.setState({256.0, 100.0, 256.0, 20.0, 0.0}, PushTVelocity{});  // bar y in [20, 50]
  for (int k = 0; k < 20; ++k) task.step({256.0, 0.0});
  double lowest = 1e9;
  for (const auto& poly : task.blockPolygonsWorld())
    for (const auto& v : poly) lowest = std::min(lowest, v[1]);
  EXPECT_GE(lowest, 7.0 - 0.5);
}

TEST(PushTTask, RewardIsPushTCoverageOfTheBlockPose) {
  // 10 px along the goal's bar: bars overlap 110 x 30, stems 20 x 90 (test_pusht_coverage).
  const double c = std::cos(synil::pusht::kGoalAngle), s = std::sin(synil::pusht::kGoalAngle);
  const PushTState shifted{50.0, 50.0, 256.0 + 10 * c, 256.0 + 10 * s, synil::pusht::kGoalAngle};
  PushTTask task;
  task.setState(shifted, PushTVelocity{});
  const synil::PushTOutcome o = synil::pushTOutcome(task.state());
  const double expected = (110 * 30 + 20 * 90) / 6300.0;
  EXPECT_NEAR(o.coverage, expected, 1e-9);
  EXPECT_NEAR(o.reward, expected / 0.95, 1e-9);
  EXPECT_FALSE(o.success);
  const PushTState held = task.state();  // shifted, up to Chipmunk's transform round-off
  EXPECT_DOUBLE_EQ(o.coverage, synil::pushTCoverage({held[2], held[3], held[4]}));
  task.setState({50.0, 50.0, 256.0, 256.0, synil::pusht::kGoalAngle}, PushTVelocity{});
  const synil::PushTOutcome atGoal = synil::pushTOutcome(task.state());
  EXPECT_NEAR(atGoal.coverage, 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(atGoal.reward, 1.0);
  EXPECT_TRUE(atGoal.success);
}

TEST(PushTTask, NumpyRandomStateMatchesNumpy) {
  // NumPy on this machine is the reference: randint and randn (both values of a polar pair).
  const std::string cmd = std::string(SYNIL_PYTHON) +
                          " -c \"import numpy as np\n"
                          "for s in (0, 7, 123456, 4294967295):\n"
                          "  r = np.random.RandomState(s)\n"
                          "  print(*[r.randint(50, 450) for _ in range(3)], r.randint(0, 7), "
                          "*['%.17g' % r.randn() for _ in range(3)])\"";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
  ASSERT_TRUE(pipe);
  for (uint32_t seed : {0u, 7u, 123456u, 4294967295u}) {
    long i0, i1, i2, i3;
    double g0, g1, g2;
    ASSERT_EQ(
        std::fscanf(pipe.get(), "%ld %ld %ld %ld %lf %lf %lf", &i0, &i1, &i2, &i3, &g0, &g1, &g2),
        7)
        << "numpy did not answer for seed " << seed;
    synil::NumpyRandomState rs(seed);
    EXPECT_EQ(rs.randint(50, 450), i0);
    EXPECT_EQ(rs.randint(50, 450), i1);
    EXPECT_EQ(rs.randint(50, 450), i2);
    EXPECT_EQ(rs.randint(0, 7), i3);
    EXPECT_DOUBLE_EQ(rs.randn(), g0);
    EXPECT_DOUBLE_EQ(rs.randn(), g1);
    EXPECT_DOUBLE_EQ(rs.randn(), g2);
  }
}

TEST(PushTTask, SeededResetIsReproducibleAndDiffersAcrossSeeds) {
  PushTTask a, b;
  const auto s1 = a.reset(42), s2 = b.reset(42);
  for (int k = 0; k < 5; ++k) EXPECT_DOUBLE_EQ(s1[k], s2[k]);
  const auto s3 = b.reset(43);
  EXPECT_NE(s1, s3);
  // reset() draws the agent in [50, 450), the block in [100, 400) (integers).
  for (uint32_t seed = 0; seed < 50; ++seed) {
    const PushTState s = a.reset(seed), st = a.state();
    EXPECT_GE(st[0], 50.0);
    EXPECT_LT(st[0], 450.0);
    EXPECT_GE(st[2], 100.0);
    EXPECT_LT(st[2], 400.0);
    EXPECT_GE(s[4], 0.0);
    EXPECT_LT(s[4], 2 * M_PI);
  }
}

TEST(PushTTask, ResetsAreTheRecordedDemosFirstStates) {
  // demo_pusht.py records episode N with seed N; the first recorded state is the reset's.
  synil::RobomimicReadOptions read;
  read.obsKeys = {"agent_pos", "block_pose"};
  const auto demos = synil::pushTDemos(synil::readRobomimicHdf5(kHumanData, read), kHumanData);
  ASSERT_EQ(demos.size(), 151u);
  for (const auto& d : demos) {
    ASSERT_GE(d.seed, 0) << d.name;
    PushTTask task;
    task.reset(static_cast<uint32_t>(d.seed));
    for (int k = 0; k < 5; ++k) EXPECT_NEAR(task.state()[k], d.states[0][k], 1e-4) << d.name;
  }
}

// Bounds from the measurement over all 151 demos (docs/pusht.md, "Fidelity"): open loop,
// block position max 0.0137 px, angle max 5.0e-5 rad, agent max 2.1e-5 px; one step (agent
// pd, block fd) block position pooled median 1.3e-5 px, pooled p95 0.155 px, largest p95 of
// one demo 0.643 px.
constexpr double kOpenLoopBlockPx = 0.02, kOpenLoopAngleRad = 1e-4, kOpenLoopAgentPx = 1e-4;
constexpr double kOneStepMedianBlockPx = 1e-4, kOneStepP95BlockPx = 0.25;
constexpr double kOneStepDemoP95BlockPx = 0.7;

TEST(PushTTask, OpenLoopReplayOfRecordedDemosStaysWithinTheMeasuredBounds) {
  synil::RobomimicReadOptions read;
  read.obsKeys = {"agent_pos", "block_pose"};
  auto demos = synil::pushTDemos(synil::readRobomimicHdf5(kHumanData, read), kHumanData);
  demos.resize(10);  // demo_0 .. demo_9
  synil::PushTStateErrors pooled;
  for (const auto& d : demos) {
    const synil::PushTOpenLoop r = synil::replayOpenLoop(d);
    for (size_t t = 0; t < r.errors.block_position.size(); ++t) {
      ASSERT_LE(r.errors.block_position[t], kOpenLoopBlockPx) << d.name << " step " << t + 1;
      ASSERT_LE(r.errors.block_angle[t], kOpenLoopAngleRad) << d.name << " step " << t + 1;
      ASSERT_LE(r.errors.agent_position[t], kOpenLoopAgentPx) << d.name << " step " << t + 1;
    }
    const synil::PushTStateErrors one = synil::replayOneStep(d, {});
    EXPECT_LE(synil::quantile(one.block_position, 0.95), kOneStepDemoP95BlockPx) << d.name;
    pooled.append(one);
  }
  EXPECT_LE(synil::quantile(pooled.block_position, 0.5), kOneStepMedianBlockPx);
  EXPECT_LE(synil::quantile(pooled.block_position, 0.95), kOneStepP95BlockPx);
}

TEST(PushTTask, ReplayDetectsAWrongAction) {
  // The bounds can fail: the same replay with demo_0's actions shifted by 5 px leaves them.
  synil::RobomimicReadOptions read;
  read.obsKeys = {"agent_pos", "block_pose"};
  auto demos = synil::pushTDemos(synil::readRobomimicHdf5(kHumanData, read), kHumanData);
  synil::PushTDemo d = demos.front();
  for (auto& a : d.actions) a[0] += 5.0;
  const synil::PushTOpenLoop r = synil::replayOpenLoop(d);
  EXPECT_GT(synil::quantile(r.errors.agent_position, 1.0), kOpenLoopAgentPx);
  EXPECT_GT(synil::quantile(r.errors.block_position, 1.0), kOpenLoopBlockPx);
}

TEST(PushTTask, NonFiniteInputIsRejected) {
  PushTTask task;
  EXPECT_THROW(task.step({NAN, 1.0}), std::invalid_argument);
  EXPECT_THROW(task.resetToState({1, 2, 3, 4, INFINITY}), std::invalid_argument);
}

}  // namespace
