// The arm core of the built-in tasks (docs/architecture.md): a MuJoCo 2.2 7-DoF arm with a
// parallel gripper, its differential-IK controller, gripper and observation, shared by the can
// task (can_task.h) and the square nut-on-peg task (square_task.h). ROS-free and headless.
// MuJoCo stays behind a pimpl so that including this header does not pull in <mujoco/mujoco.h>.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace synil {

constexpr double kControlHz = 20.0;      // policy / action rate
constexpr double kPhysicsDt = 0.002;     // MuJoCo timestep [s]; must match the MJCF
constexpr int kSubsteps = 25;            // physics steps per action: 25 × 2 ms = 50 ms
constexpr double kPositionScale = 0.05;  // action[0..2] = 1 asks for 0.05 m of eef motion
constexpr double kRotationScale = 0.5;   // action[3..5] = 1 asks for 0.5 rad (axis-angle)
constexpr int kActionDim = 7;
constexpr int kObservationDim = 23;
constexpr int kArmDof = 7;
constexpr int kHorizon = 500;          // evaluation horizon (Robomimic MH)
constexpr double kFingerOpen = 0.042;  // finger target when open [m] (range 0..0.045)

// Can scene geometry shared with config/mujoco/arm_can.xml (keep in sync).
constexpr double kStartBinX = 0.45, kStartBinY = -0.20;
constexpr double kGoalBinX = 0.45, kGoalBinY = 0.20;
constexpr double kBinInnerHalf = 0.10;  // inner half-width of both bins [m]
constexpr double kBinWallHeight = 0.05;
constexpr double kCanRadius = 0.033, kCanHalfHeight = 0.06;

using Action = std::array<double, kActionDim>;
using Observation = std::array<double, kObservationDim>;

// Observation layout (Robomimic low-dim order). Quaternions are (w, x, y, z), MuJoCo's order.
// Relative terms are expressed in the WORLD frame: obj_pos - eef_pos and q_eef^-1 * q_obj (the
// latter is the object's orientation seen from the eef frame, as Robomimic's "object" block).
// The object is the can (Can) or the nut (Square: robomimic's SquareNut_pos, _quat,
// _to_eef_pos, _to_eef_quat), 14 values in both tasks.
namespace obs {
constexpr int kEefPos = 0;       // 3: grip-site position (between the finger pads) [m]
constexpr int kEefQuat = 3;      // 4: grip-site orientation, world frame
constexpr int kFingers = 7;      // 2: left, right finger slide positions [m] (0 closed, 0.045 open)
constexpr int kCanPos = 9;       // 3
constexpr int kCanQuat = 12;     // 4
constexpr int kCanRelPos = 16;   // 3: can_pos - eef_pos, world axes
constexpr int kCanRelQuat = 19;  // 4: conj(q_eef) * q_can
constexpr int kObjectPos = kCanPos, kObjectQuat = kCanQuat;  // task-neutral names
constexpr int kObjectRelPos = kCanRelPos, kObjectRelQuat = kCanRelQuat;
}  // namespace obs

// The arm and its controller; a task (CanTask, SquareTask) adds the object's placement, success
// and dense progress. makeTask() picks one by name.
class ArmTask {
 public:
  virtual ~ArmTask();
  ArmTask(const ArmTask&) = delete;
  ArmTask& operator=(const ArmTask&) = delete;

  // "can" or "square".
  virtual const char* taskName() const = 0;

  // Arm to its home pose, gripper open, the object at a seed-drawn pose (placeObject). The draw
  // uses std::mt19937 with our own mapping to [0,1), so it is the same on every platform and
  // standard library.
  Observation reset(uint32_t seed);

  // One 20 Hz control step: the action is clamped to [-1, 1] (non-finite entries count as 0),
  // then 25 physics substeps run with the differential-IK controller tracking the goal. The goal
  // is the current eef pose plus the Δ (robosuite OSC "delta" semantics) plus at most 5 mm /
  // 0.05 rad of lead carried over from the previous goal, clamped to a workspace box. The
  // gripper command is continuous: -1 open, +1 closed (squeezing), rate-limited to ~0.2 s per
  // full stroke. Tracking: for |a| <= 0.5 the eef moves a × 0.05 m per step within a few mm;
  // at |a| = 1 the servos are torque-limited. Returns the new observation.
  Observation step(const Action& action);

  Observation observation() const;
  virtual bool success() const = 0;
  // 1 on the step that first reaches success(), else 0 (IQL baseline, docs/method.md §7).
  double sparseReward() const { return sparse_reward_; }
  // Evaluation-only ground truth in [0, 1]: (stage + fraction) / number of stages; 1 exactly at
  // success(). Stages are judged from the state, so a dropped object drops the progress back.
  virtual double denseProgress() const = 0;
  virtual int stageIndex() const = 0;  // the stage denseProgress() is in, 0 first
  virtual int numStages() const = 0;   // stages before success
  // "reach", "grasp", ...; index numStages() is "success". For reports of where rollouts stop.
  virtual const char* stageName(int index) const = 0;

  // 7 arm joints then the 2 finger slides, for sensor_msgs/JointState.
  std::vector<double> jointPositions() const;
  static const std::vector<std::string>& jointNames();

  int stepCount() const { return steps_; }
  double time() const;         // simulated time since reset [s]
  bool objectGripped() const;  // both finger pads touch the object
  // MuJoCo warnings since reset (contact buffer overflow, unstable acceleration, which makes
  // MuJoCo reset the state itself). Non-zero means the episode is not trustworthy.
  int simulationWarnings() const;
  // Active contacts (geom pairs and distances) and the object's speed, for debugging.
  std::string contactSummary() const;

  // Hand-placed states for tests: the object's free-joint pose (x, y, z, qw, qx, qy, qz) with
  // zero velocity, then `settle_substeps` physics substeps with the arm holding still.
  void placeObjectForTest(const std::array<double, 7>& pose, int settle_substeps);

 protected:
  // Loads the MJCF and finds the arm and the object (a body with a free joint); throws
  // std::runtime_error naming the file and MuJoCo's message on failure.
  ArmTask(const std::string& mjcf_path, const char* object_body, const char* object_joint);
  ArmTask(ArmTask&&) noexcept;
  ArmTask& operator=(ArmTask&&) noexcept;

  // The object's initial free-joint pose (x, y, z, qw, qx, qy, qz) drawn from `gen`.
  virtual std::array<double, 7> placeObject(std::mt19937& gen) const = 0;

  // State for the task's success and progress, world frame.
  std::array<double, 3> eefPos() const;
  std::array<double, 3> objectPos() const;
  std::array<double, 4> objectQuat() const;  // (w, x, y, z)
  std::array<double, 6> objectVel() const;   // linear then angular velocity
  std::array<double, 2> fingerPositions() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double sparse_reward_ = 0.0;
  bool succeeded_ = false;
  int steps_ = 0;
};

// The task named `name` ("can" or "square") on the MJCF `mjcf_path`; throws InputError for
// another name (listing the known ones) and std::runtime_error if the model does not load.
std::unique_ptr<ArmTask> makeTask(const std::string& name, const std::string& mjcf_path);
// The known task names, "can" first.
const std::vector<std::string>& taskNames();
// The dataset task name ("arm_can", "arm_square") of a task name, and back: the task of a
// dataset's episodes (Episode::info.task); "can" for an empty or unknown name.
std::string datasetTaskName(const std::string& name);
std::string taskOfDatasetTask(const std::string& dataset_task);

}  // namespace synil
