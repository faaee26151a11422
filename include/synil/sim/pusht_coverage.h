// Push-T's per-step reward (Chi et al., Diffusion Policy, `pusht_env.py`): the share of the goal
// T's area covered by the block's T, reward = clip(coverage / 0.95, 0, 1). Pure geometry, no ROS.
//
// The T, as `add_tee(scale = 30, length = 4)` builds it in body coordinates [px]: a bar
// x in [-60, 60], y in [0, 30] and a stem x in [-15, 15], y in [30, 120] (area 6300). A pose
// (x, y, angle) is what the environment's state stores, `block.position` and `block.angle`, and
// pymunk's local_to_world maps a body point v to (x, y) + R(angle) v: the body origin (not the
// centre of gravity) sits at (x, y). The goal is the same T at (256, 256, pi/4).
#pragma once

#include <array>

namespace synil {

struct PlanarPose {
  double x = 0.0, y = 0.0, angle = 0.0;  // [px], [px], [rad]
};

constexpr PlanarPose kPushTGoalPose{256.0, 256.0, 0.7853981633974483};
constexpr double kPushTSuccessCoverage = 0.95;  // pusht_env.py's success_threshold
constexpr double kPushTArea = 6300.0;           // 120 x 30 + 30 x 90

// The T's outline in body coordinates, counter-clockwise.
std::array<std::array<double, 2>, 8> pushTOutline();
// Area of (block's T ∩ goal's T) / area of the goal's T, in [0, 1].
double pushTCoverage(const PlanarPose& block, const PlanarPose& goal = kPushTGoalPose);
// The environment's reward: clip(coverage / 0.95, 0, 1).
double pushTReward(double coverage);

}  // namespace synil
