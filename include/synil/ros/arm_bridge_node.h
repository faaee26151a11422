// The arm_bridge node as a class: the simulated arm (synil::ArmTask, MuJoCo) on ROS.
//
// Subscribes arm/command (synil/ArmCommand); publishes arm/observation (synil/ArmObservation),
// arm/state_action (synil/StateAction: the observation a command was applied to, and the command),
// joint_states, arm/can_marker, /clock when /use_sim_time is true, and /diagnostics; serves
// arm/reset (ResetArm). lockstep mode steps once per command; realtime mode steps at ~rate (20 Hz),
// holding the last command and, after ~command_timeout without one, holding position.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <memory>
#include <string>

#include "synil/ArmCommand.h"
#include "synil/ResetArm.h"
#include "synil/ros/master_watch.h"
#include "synil/sim/arm_task.h"
#include "synil/sim/command_check.h"

namespace synil {

enum class ArmBridgeMode { kLockstep, kRealtime };

struct ArmBridgeParams {
  std::string task = "can";  // ~task: a makeTask() name, "can" or "square"
  std::string modelPath;     // ~model_path; default: the package's MJCF of that task
  ArmBridgeMode mode = ArmBridgeMode::kLockstep;
  OutOfRangePolicy outOfRange = OutOfRangePolicy::kReject;
  double commandTimeout = 0.5;
  int initialSeed = 0;
  // ~rate: realtime steps per wall second. The task's control rate (20 Hz) runs the simulation
  // at wall-clock speed; a higher rate runs it faster (a soak test's load), a lower one slower.
  double rateHz = kControlHz;
  bool publishClock = false;  // /use_sim_time
};

// Reads the private parameters (and /use_sim_time) once; throws InputError naming the first bad
// one.
ArmBridgeParams readArmBridgeParams(const ros::NodeHandle& pnh);

class ArmBridgeNode {
 public:
  // Advertises, subscribes and serves on `nh`; throws on a model that cannot be loaded.
  ArmBridgeNode(ros::NodeHandle& nh, const ArmBridgeParams& params);

 private:
  void onCommand(const ArmCommand::ConstPtr& msg);
  void onTick(const ros::SteadyTimerEvent&);
  void step(const Action& action);
  void reset(uint32_t seed);
  bool onReset(ResetArm::Request& req, ResetArm::Response& res);
  ros::Time stamp() const;
  void publishClock();
  void publishObservation();
  void publishCanMarker(const ros::Time& stamp);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  ArmBridgeParams params_;
  std::unique_ptr<ArmTask> taskOwner_;
  ArmTask& task_;
  Observation current_{};
  Action lastCommand_{};
  bool haveCommand_ = false;
  ros::SteadyTime lastCommandTime_;
  uint32_t episodeId_ = 0;
  uint32_t seed_ = 0;
  double simTime_ = 0.0;
  long received_ = 0, clamped_ = 0, rejectedLength_ = 0, rejectedNonFinite_ = 0, rejectedRange_ = 0,
       holdSteps_ = 0;
  std::string lastProblem_;
  ros::Publisher observationPub_, stateActionPub_, jointStatePub_, clockPub_, canMarkerPub_;
  ros::Subscriber commandSub_;
  ros::ServiceServer resetService_;
  ros::SteadyTimer timer_, diagnosticsTimer_;
  std::unique_ptr<MasterWatch> masterWatch_;
  diagnostic_updater::Updater updater_;
};

}  // namespace synil
