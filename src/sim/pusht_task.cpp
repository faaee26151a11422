#include "synil/sim/pusht_task.h"

#include <chipmunk/chipmunk.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "synil/sim/numpy_random_state.h"

namespace synil {

using namespace pusht;

std::array<std::array<double, 2>, 4> pushTBarVertices() {
  // add_tee: vertices1 = [(-length*scale/2, scale), (length*scale/2, scale),
  //                       (length*scale/2, 0), (-length*scale/2, 0)]
  const double half = kTeeLength * kTeeScale / 2;
  return {{{-half, kTeeScale}, {half, kTeeScale}, {half, 0.0}, {-half, 0.0}}};
}

std::array<std::array<double, 2>, 4> pushTStemVertices() {
  // add_tee: vertices2 = [(-scale/2, scale), (-scale/2, length*scale),
  //                       (scale/2, length*scale), (scale/2, scale)]
  const double half = kTeeScale / 2, top = kTeeLength * kTeeScale;
  return {{{-half, kTeeScale}, {-half, top}, {half, top}, {half, kTeeScale}}};
}

namespace {

std::array<cpVect, 4> toCp(const std::array<std::array<double, 2>, 4>& v) {
  return {
      {cpv(v[0][0], v[0][1]), cpv(v[1][0], v[1][1]), cpv(v[2][0], v[2][1]), cpv(v[3][0], v[3][1])}};
}

// Python's float modulo (the sign of the divisor), which _get_obs's `angle % (2 * np.pi)` is.
double pythonMod(double x, double y) {
  double r = std::fmod(x, y);
  if (r != 0.0 && ((r < 0.0) != (y < 0.0))) r += y;
  return r;
}

}  // namespace

// The space and its objects, created in PushTEnv._setup()'s order (walls, agent, block), so
// that Chipmunk's shape ids and spatial-index insertion order are pymunk's.
struct PushTTask::Impl {
  cpSpace* space = nullptr;
  std::array<cpShape*, 4> walls{};
  cpBody* agent = nullptr;
  cpShape* agent_shape = nullptr;
  cpBody* block = nullptr;
  std::array<cpShape*, 2> tee{};

  Impl() {
    space = cpSpaceNew();
    cpSpaceSetGravity(space, cpv(kGravity, kGravity));
    cpSpaceSetDamping(space, kDamping);

    // _setup(): the four _add_segment calls, in this order.
    const std::array<std::array<cpVect, 2>, 4> ends{{
        {cpv(kWallLow, kWallHigh), cpv(kWallLow, kWallLow)},
        {cpv(kWallLow, kWallLow), cpv(kWallHigh, kWallLow)},
        {cpv(kWallHigh, kWallLow), cpv(kWallHigh, kWallHigh)},
        {cpv(kWallLow, kWallHigh), cpv(kWallHigh, kWallHigh)},
    }};
    cpBody* ground = cpSpaceGetStaticBody(space);
    for (int i = 0; i < 4; ++i) {
      walls[i] = cpSegmentShapeNew(ground, ends[i][0], ends[i][1], kWallRadius);
      setSurface(walls[i]);
      cpSpaceAddShape(space, walls[i]);
    }

    // add_circle(): a kinematic body with one circle at its origin.
    agent = cpBodyNewKinematic();
    cpBodySetPosition(agent, cpv(kAgentStartX, kAgentStartY));
    agent_shape = cpCircleShapeNew(agent, kAgentRadius, cpvzero);
    setSurface(agent_shape);
    cpSpaceAddBody(space, agent);
    cpSpaceAddShape(space, agent_shape);

    // add_tee(): the moment is `moment_for_poly(mass, vertices=vertices1)` taken twice (add_tee
    // computes inertia2 from vertices1 too), about the body origin; the centre of gravity is the
    // plain mean of the two polygons' centroids (not area-weighted).
    const auto bar = toCp(pushTBarVertices()), stem = toCp(pushTStemVertices());
    const double moment = cpMomentForPoly(kTeeMass, 4, bar.data(), cpvzero, 0.0) +
                          cpMomentForPoly(kTeeMass, 4, bar.data(), cpvzero, 0.0);
    block = cpBodyNew(kTeeMass, moment);
    tee[0] = cpPolyShapeNew(block, 4, bar.data(), cpTransformIdentity, 0.0);
    tee[1] = cpPolyShapeNew(block, 4, stem.data(), cpTransformIdentity, 0.0);
    for (cpShape* s : tee) setSurface(s);
    cpBodySetCenterOfGravity(
        block,
        cpvmult(cpvadd(cpShapeGetCenterOfGravity(tee[0]), cpShapeGetCenterOfGravity(tee[1])), 0.5));
    cpBodySetPosition(block, cpv(kBlockStartX, kBlockStartY));
    cpBodySetAngle(block, kBlockStartAngle);
    cpSpaceAddBody(space, block);
    cpSpaceAddShape(space, tee[0]);
    cpSpaceAddShape(space, tee[1]);
  }

  ~Impl() {
    // cpSpaceFree touches the bodies (it wakes them), so they go after it.
    cpSpaceFree(space);
    for (cpShape* s : walls) cpShapeFree(s);
    for (cpShape* s : tee) cpShapeFree(s);
    cpShapeFree(agent_shape);
    cpBodyFree(block);
    cpBodyFree(agent);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  static void setSurface(cpShape* shape) {
    cpShapeSetFriction(shape, kShapeFriction);
    cpShapeSetElasticity(shape, kShapeElasticity);
  }

  // _set_state(): the agent's position; the block's angle first, then its position (the
  // non-legacy order: setting the angle turns the body about its centre of gravity, so the
  // position set after it puts the body origin exactly at (x, y)).
  void place(const PushTState& s) {
    cpBodySetPosition(agent, cpv(s[0], s[1]));
    cpBodySetAngle(block, s[4]);
    cpBodySetPosition(block, cpv(s[2], s[3]));
  }
};

PushTTask::PushTTask() : impl_(std::make_unique<Impl>()) {}
PushTTask::~PushTTask() = default;
PushTTask::PushTTask(PushTTask&&) noexcept = default;
PushTTask& PushTTask::operator=(PushTTask&&) noexcept = default;

void PushTTask::rebuild() {
  impl_ = std::make_unique<Impl>();
  steps_ = 0;
}

std::array<double, kStateDim> PushTTask::reset(uint32_t seed) {
  NumpyRandomState rs(seed);
  PushTState s;
  // The draws in reset()'s order; Python evaluates the list left to right.
  s[0] = static_cast<double>(rs.randint(kAgentResetLow, kAgentResetHigh));
  s[1] = static_cast<double>(rs.randint(kAgentResetLow, kAgentResetHigh));
  s[2] = static_cast<double>(rs.randint(kBlockResetLow, kBlockResetHigh));
  s[3] = static_cast<double>(rs.randint(kBlockResetLow, kBlockResetHigh));
  s[4] = rs.randn() * 2 * M_PI - M_PI;
  return resetToState(s);
}

std::array<double, kStateDim> PushTTask::resetToState(const PushTState& state) {
  for (double v : state)
    if (!std::isfinite(v)) throw std::invalid_argument("PushTTask: non-finite state");
  rebuild();
  impl_->place(state);
  cpSpaceStep(impl_->space, kPhysicsDt);
  return observation();
}

void PushTTask::setState(const PushTState& state, const PushTVelocity& v) {
  for (double x : state)
    if (!std::isfinite(x)) throw std::invalid_argument("PushTTask: non-finite state");
  rebuild();
  impl_->place(state);
  cpBodySetVelocity(impl_->agent, cpv(v.agent_vx, v.agent_vy));
  cpBodySetVelocity(impl_->block, cpv(v.block_vx, v.block_vy));
  cpBodySetAngularVelocity(impl_->block, v.block_w);
}

std::array<double, kStateDim> PushTTask::step(const PushTAction& target) {
  if (!std::isfinite(target[0]) || !std::isfinite(target[1]))
    throw std::invalid_argument("PushTTask::step: non-finite target (" + std::to_string(target[0]) +
                                ", " + std::to_string(target[1]) + ")");
  cpBody* agent = impl_->agent;
  for (int i = 0; i < kSubsteps; ++i) {
    // step(): acceleration = k_p (action - position) + k_v (Vec2d(0, 0) - velocity);
    // velocity += acceleration * dt; then space.step(dt). Same operations in the same order.
    const cpVect p = cpBodyGetPosition(agent), v = cpBodyGetVelocity(agent);
    const double ax = kKp * (target[0] - p.x) + kKv * (0.0 - v.x);
    const double ay = kKp * (target[1] - p.y) + kKv * (0.0 - v.y);
    cpBodySetVelocity(agent, cpv(v.x + ax * kPhysicsDt, v.y + ay * kPhysicsDt));
    cpSpaceStep(impl_->space, kPhysicsDt);
  }
  ++steps_;
  return observation();
}

std::array<double, kStateDim> PushTTask::observation() const {
  PushTState s = state();
  s[4] = pythonMod(s[4], 2 * M_PI);
  return s;
}

PushTState PushTTask::state() const {
  const cpVect a = cpBodyGetPosition(impl_->agent), b = cpBodyGetPosition(impl_->block);
  return {a.x, a.y, b.x, b.y, cpBodyGetAngle(impl_->block)};
}

PushTVelocity PushTTask::velocity() const {
  const cpVect a = cpBodyGetVelocity(impl_->agent), b = cpBodyGetVelocity(impl_->block);
  return {a.x, a.y, b.x, b.y, cpBodyGetAngularVelocity(impl_->block)};
}

double PushTTask::blockMass() const { return cpBodyGetMass(impl_->block); }
double PushTTask::blockMoment() const { return cpBodyGetMoment(impl_->block); }
std::array<double, 2> PushTTask::blockCenterOfGravity() const {
  const cpVect c = cpBodyGetCenterOfGravity(impl_->block);
  return {c.x, c.y};
}

std::vector<std::vector<std::array<double, 2>>> PushTTask::blockPolygonsWorld() const {
  std::vector<std::vector<std::array<double, 2>>> out;
  for (cpShape* shape : impl_->tee) {
    std::vector<std::array<double, 2>> poly;
    for (int i = 0; i < cpPolyShapeGetCount(shape); ++i) {
      const cpVect w = cpBodyLocalToWorld(impl_->block, cpPolyShapeGetVert(shape, i));
      poly.push_back({w.x, w.y});
    }
    out.push_back(std::move(poly));
  }
  return out;
}

}  // namespace synil
