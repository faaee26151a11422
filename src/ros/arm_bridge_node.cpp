#include "synil/ros/arm_bridge_node.h"

#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <visualization_msgs/Marker.h>

#include <boost/make_shared.hpp>

#include "synil/ArmObservation.h"
#include "synil/StateAction.h"
#include "synil/core/errors.h"
#include "synil/core/package_paths.h"
#include "synil/ros/master_watch.h"
#include "synil/ros/ros_params.h"
#include "synil/sim/square_task.h"

namespace synil {

ArmBridgeParams readArmBridgeParams(const ros::NodeHandle& pnh) {
  ArmBridgeParams p;
  std::string mode = "lockstep", badCommand = "reject", problem;
  readParam(pnh, "task", p.task, &problem);
  if (problem.empty() && p.task != "can" && p.task != "square")
    throw InputError("parameter ~task is '" + p.task + "'; use 'can' or 'square'");
  p.modelPath = defaultTaskModelPath(p.task);
  readParam(pnh, "model_path", p.modelPath, &problem);
  readParam(pnh, "mode", mode, &problem);
  readParam(pnh, "bad_command", badCommand, &problem);
  readParam(pnh, "command_timeout", p.commandTimeout, &problem);
  readParam(pnh, "initial_seed", p.initialSeed, &problem);
  readParam(pnh, "rate", p.rateHz, &problem);
  ros::param::param("/use_sim_time", p.publishClock, false);
  if (!problem.empty()) throw InputError(problem);
  if (mode == "lockstep")
    p.mode = ArmBridgeMode::kLockstep;
  else if (mode == "realtime")
    p.mode = ArmBridgeMode::kRealtime;
  else
    throw InputError("parameter ~mode is '" + mode + "'; use 'lockstep' or 'realtime'");
  if (!parseOutOfRangePolicy(badCommand, &p.outOfRange))
    throw InputError("parameter ~bad_command is '" + badCommand + "'; use 'reject' or 'clamp'");
  if (!(p.commandTimeout > 0.0))
    throw InputError("parameter ~command_timeout must be > 0 s, got " +
                     std::to_string(p.commandTimeout));
  if (!(p.rateHz > 0.0) || p.rateHz > 1000.0)
    throw InputError("parameter ~rate must be in (0, 1000] Hz, got " + std::to_string(p.rateHz));
  if (p.initialSeed < 0)
    throw InputError("parameter ~initial_seed must be >= 0, got " + std::to_string(p.initialSeed));
  return p;
}

ArmBridgeNode::ArmBridgeNode(ros::NodeHandle& nh, const ArmBridgeParams& params)
    : params_(params), taskOwner_(makeTask(params.task, params.modelPath)), task_(*taskOwner_) {
  observationPub_ = nh.advertise<ArmObservation>("arm/observation", 10);
  stateActionPub_ = nh.advertise<StateAction>("arm/state_action", 100);
  jointStatePub_ = nh.advertise<sensor_msgs::JointState>("joint_states", 10);
  canMarkerPub_ = nh.advertise<visualization_msgs::Marker>("arm/can_marker", 2);
  if (params_.publishClock) clockPub_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 10);
  updater_.setHardwareID("synil_mujoco_arm");
  updater_.add("arm bridge", this, &ArmBridgeNode::diagnose);
  reset(static_cast<uint32_t>(params_.initialSeed));
  commandSub_ = nh.subscribe("arm/command", 100, &ArmBridgeNode::onCommand, this,
                             ros::TransportHints().tcpNoDelay());
  resetService_ = nh.advertiseService("arm/reset", &ArmBridgeNode::onReset, this);
  if (params_.mode == ArmBridgeMode::kRealtime)
    timer_ =
        nh.createSteadyTimer(ros::WallDuration(1.0 / params_.rateHz), &ArmBridgeNode::onTick, this);
  masterWatch_ = std::make_unique<MasterWatch>(
      nh, "arm_bridge", MasterWatch::Handlers{nullptr, [this, nh](double) mutable {
                                                resetService_.shutdown();
                                                resetService_ = nh.advertiseService(
                                                    "arm/reset", &ArmBridgeNode::onReset, this);
                                              }});
  // force_update: in lockstep with sim time, ros::Time stands still while no client steps.
  diagnosticsTimer_ = nh.createSteadyTimer(
      ros::WallDuration(1.0), [this](const ros::SteadyTimerEvent&) { updater_.force_update(); });
  ROS_INFO("arm_bridge: %s mode, model %s, out-of-range commands %s",
           params_.mode == ArmBridgeMode::kLockstep
               ? "lockstep"
               : ("realtime (" + std::to_string(params_.rateHz) + " Hz)").c_str(),
           params_.modelPath.c_str(),
           params_.outOfRange == OutOfRangePolicy::kReject ? "rejected" : "clamped");
}

void ArmBridgeNode::onCommand(const ArmCommand::ConstPtr& msg) {
  ++received_;
  Action action{};
  const CommandCheck check =
      checkCommand(msg->action, kActionDim, params_.outOfRange, action.data());
  switch (check.verdict) {
    case CommandCheck::Verdict::kOk:
      break;
    case CommandCheck::Verdict::kClamped:
      ++clamped_;
      break;
    case CommandCheck::Verdict::kRejectedLength:
      ++rejectedLength_;
      break;
    case CommandCheck::Verdict::kRejectedNonFinite:
      ++rejectedNonFinite_;
      break;
    case CommandCheck::Verdict::kRejectedRange:
      ++rejectedRange_;
      break;
  }
  if (!check.reason.empty()) {
    lastProblem_ = check.reason;
    ROS_WARN_THROTTLE(1.0, "arm_bridge: %s command: %s", check.accepted() ? "clamped" : "dropped",
                      check.reason.c_str());
  }
  if (!check.accepted()) return;
  lastCommand_ = action;
  haveCommand_ = true;
  lastCommandTime_ = ros::SteadyTime::now();
  if (params_.mode == ArmBridgeMode::kLockstep) step(action);
}

void ArmBridgeNode::onTick(const ros::SteadyTimerEvent&) {
  Action action = lastCommand_;
  const bool stale =
      !haveCommand_ || (ros::SteadyTime::now() - lastCommandTime_).toSec() > params_.commandTimeout;
  if (stale) {
    // Hold position: no end-effector motion, the gripper as last commanded (open if never).
    const double gripper = haveCommand_ ? lastCommand_[6] : -1.0;
    action.fill(0.0);
    action[6] = gripper;
    ++holdSteps_;
  }
  step(action);
}

void ArmBridgeNode::step(const Action& action) {
  const Observation before = current_;
  current_ = task_.step(action);
  simTime_ += 1.0 / kControlHz;
  publishClock();
  // Published as a shared pointer: a subscriber in the same nodelet manager gets it uncopied.
  const auto sa = boost::make_shared<StateAction>();
  sa->header.stamp = stamp();
  sa->episode_id = episodeId_;
  sa->step = static_cast<uint32_t>(task_.stepCount() - 1);
  sa->state.assign(before.begin(), before.end());
  sa->action.assign(action.begin(), action.end());
  stateActionPub_.publish(sa);
  publishObservation();
}

void ArmBridgeNode::reset(uint32_t seed) {
  current_ = task_.reset(seed);
  ++episodeId_;
  seed_ = seed;
  haveCommand_ = false;
  lastCommand_.fill(0.0);
  publishClock();
  publishObservation();
}

bool ArmBridgeNode::onReset(ResetArm::Request& req, ResetArm::Response& res) {
  reset(req.seed);
  res.success = true;
  res.message = "episode " + std::to_string(episodeId_) + ", seed " + std::to_string(req.seed);
  res.observation.assign(current_.begin(), current_.end());
  res.episode_id = episodeId_;
  return true;
}

ros::Time ArmBridgeNode::stamp() const {
  return params_.publishClock ? ros::Time(simTime_) : ros::Time::now();
}

void ArmBridgeNode::publishClock() {
  if (!params_.publishClock) return;
  rosgraph_msgs::Clock clock;
  clock.clock = ros::Time(simTime_);
  clockPub_.publish(clock);
}

void ArmBridgeNode::publishObservation() {
  const auto obs = boost::make_shared<ArmObservation>();
  obs->header.stamp = stamp();
  obs->episode_id = episodeId_;
  obs->step = static_cast<uint32_t>(task_.stepCount());
  obs->observation.assign(current_.begin(), current_.end());
  obs->success = task_.success();
  obs->sparse_reward = task_.sparseReward();
  obs->sim_warnings = static_cast<uint32_t>(task_.simulationWarnings());
  observationPub_.publish(obs);
  sensor_msgs::JointState joints;
  joints.header.stamp = obs->header.stamp;
  joints.name = ArmTask::jointNames();
  joints.position = task_.jointPositions();
  jointStatePub_.publish(joints);
  if (canMarkerPub_.getNumSubscribers() > 0) publishCanMarker(obs->header.stamp);
}

// The object (can or nut) is a free body, not part of robot_description: rviz gets it as a
// marker, a cylinder for the can, the nut's outline as a flat box.
void ArmBridgeNode::publishCanMarker(const ros::Time& stamp) {
  const bool nut = params_.task == "square";
  visualization_msgs::Marker m;
  m.header.frame_id = "world";
  m.header.stamp = stamp;
  m.ns = nut ? "nut" : "can";
  m.type = nut ? visualization_msgs::Marker::CUBE : visualization_msgs::Marker::CYLINDER;
  m.pose.position.x = current_[obs::kCanPos + 0];
  m.pose.position.y = current_[obs::kCanPos + 1];
  m.pose.position.z = current_[obs::kCanPos + 2];
  m.pose.orientation.w = current_[obs::kCanQuat + 0];
  m.pose.orientation.x = current_[obs::kCanQuat + 1];
  m.pose.orientation.y = current_[obs::kCanQuat + 2];
  m.pose.orientation.z = current_[obs::kCanQuat + 3];
  m.scale.x = m.scale.y = nut ? 2.0 * kNutOuterHalfWidth : 2.0 * kCanRadius;
  m.scale.z = nut ? 2.0 * kNutHalfThickness : 2.0 * kCanHalfHeight;
  m.color.r = 0.8f;
  m.color.g = 0.1f;
  m.color.b = 0.1f;
  m.color.a = 1.0f;
  canMarkerPub_.publish(m);
}

void ArmBridgeNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  const long rejected = rejectedLength_ + rejectedNonFinite_ + rejectedRange_;
  if (rejected > 0 || clamped_ > 0)
    status.summaryf(diagnostic_msgs::DiagnosticStatus::WARN,
                    "%ld commands dropped, %ld clamped (last: %s)", rejected, clamped_,
                    lastProblem_.c_str());
  else
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "ok");
  status.add("mode", params_.mode == ArmBridgeMode::kLockstep ? "lockstep" : "realtime");
  status.add("episode_id", episodeId_);
  status.add("seed", seed_);
  status.add("step", task_.stepCount());
  status.add("success", task_.success());
  status.add("commands_received", received_);
  status.add("commands_dropped_wrong_length", rejectedLength_);
  status.add("commands_dropped_non_finite", rejectedNonFinite_);
  status.add("commands_dropped_out_of_range", rejectedRange_);
  status.add("commands_clamped", clamped_);
  status.add("hold_steps_after_timeout", holdSteps_);
}

}  // namespace synil
