#include "synil/ros/demonstrator_node.h"

#include <chrono>
#include <iomanip>
#include <sstream>

#include "synil/ArmCommand.h"
#include "synil/ResetArm.h"
#include "synil/StartEpisode.h"
#include "synil/StopEpisode.h"
#include "synil/core/errors.h"
#include "synil/core/package_paths.h"
#include "synil/ros/ros_params.h"
#include "synil/sim/arm_dataset.h"

namespace synil {

DemonstratorParams readDemonstratorParams(const ros::NodeHandle& pnh) {
  DemonstratorParams params;
  DemonstratorParams* p = &params;
  std::string which = "all", problem;
  p->operatorsFile = defaultOperatorsPath();
  readParam(pnh, "operators_file", p->operatorsFile, &problem);
  readParam(pnh, "operator", which, &problem);
  readParam(pnh, "episodes", p->episodes, &problem);
  p->maxAttemptsPerOperator = 3 * p->episodes;
  readParam(pnh, "max_attempts_per_operator", p->maxAttemptsPerOperator, &problem);
  readParam(pnh, "max_steps", p->maxSteps, &problem);
  readParam(pnh, "first_seed", p->firstSeed, &problem);
  readParam(pnh, "use_recorder", p->useRecorder, &problem);
  readParam(pnh, "observation_timeout", p->observationTimeout, &problem);
  readParam(pnh, "task", p->simTask, &problem);
  if (which == "all") {
    p->operators = operatorNames();
  } else {
    std::stringstream list(which);
    for (std::string name; std::getline(list, name, ',');) p->operators.push_back(name);
  }
  if (!problem.empty()) {
    // a parameter of the wrong type, already named
  } else if (p->episodes < 1)
    problem = "~episodes must be >= 1, got " + std::to_string(p->episodes);
  else if (p->maxAttemptsPerOperator < p->episodes)
    problem = "~max_attempts_per_operator (" + std::to_string(p->maxAttemptsPerOperator) +
              ") must be >= ~episodes (" + std::to_string(p->episodes) + ")";
  else if (p->maxSteps < 1)
    problem = "~max_steps must be >= 1";
  else if (p->firstSeed < 0)
    problem = "~first_seed must be >= 0";
  else if (p->useRecorder != "auto" && p->useRecorder != "true" && p->useRecorder != "false")
    problem = "~use_recorder is '" + p->useRecorder + "'; use auto, true or false";
  else if (!(p->observationTimeout > 0.0))
    problem = "~observation_timeout must be > 0 s";
  else if (p->operators.empty())
    problem = "~operator names no operator";
  else if (p->simTask != "can" && p->simTask != "square")
    problem = "~task must be 'can' or 'square', got '" + p->simTask + "'";
  if (!problem.empty()) throw InputError(problem);
  p->task = datasetTaskName(p->simTask);
  return params;
}

DemonstratorNode::DemonstratorNode(ros::NodeHandle& nh, DemonstratorParams params)
    : params_(std::move(params)) {
  queue_ = dynamic_cast<ros::CallbackQueue*>(nh.getCallbackQueue());
  if (!queue_) queue_ = ros::getGlobalCallbackQueue();
  commandPub_ = nh.advertise<ArmCommand>("arm/command", 10);
  observationSub_ = nh.subscribe("arm/observation", 10, &DemonstratorNode::onObservation, this,
                                 ros::TransportHints().tcpNoDelay());
  resetClient_ = nh.serviceClient<ResetArm>("arm/reset");
  startClient_ = nh.serviceClient<StartEpisode>("recorder/start_episode");
  stopClient_ = nh.serviceClient<StopEpisode>("recorder/stop_episode");
}

int DemonstratorNode::run() {
  const auto all = loadOperatorParams(params_.operatorsFile);
  for (const std::string& name : params_.operators) findOperator(all, name);  // validate
  if (!resetClient_.waitForExistence(ros::Duration(15.0))) {
    ROS_FATAL("demonstrator: no arm bridge: service %s not available after 15 s",
              resetClient_.getService().c_str());
    return 1;
  }
  // Commands published before the bridge has connected would be lost.
  const ros::WallTime connectDeadline = ros::WallTime::now() + ros::WallDuration(15.0);
  while (ros::ok() &&
         (commandPub_.getNumSubscribers() == 0 || observationSub_.getNumPublishers() == 0)) {
    if (ros::WallTime::now() > connectDeadline) {
      ROS_FATAL("demonstrator: the arm bridge did not connect to %s / %s within 15 s",
                commandPub_.getTopic().c_str(), observationSub_.getTopic().c_str());
      return 1;
    }
    queue_->callAvailable(ros::WallDuration(0.01));
  }
  recorder_ = params_.useRecorder == "true" ||
              (params_.useRecorder == "auto" && startClient_.waitForExistence(ros::Duration(2.0)));
  if (params_.useRecorder == "true" && !startClient_.waitForExistence(ros::Duration(15.0))) {
    ROS_FATAL("demonstrator: ~use_recorder is true but %s is not available",
              startClient_.getService().c_str());
    return 1;
  }
  if (recorder_ && !probeRecorder(static_cast<uint32_t>(params_.firstSeed))) return 1;
  ROS_INFO("demonstrator: %zu operator(s) x %d kept demos, recorder %s", params_.operators.size(),
           params_.episodes, recorder_ ? "in use" : "absent (not recording)");
  const auto start = std::chrono::steady_clock::now();
  CollectOptions options;
  options.operators = params_.operators;
  options.keptPerOperator = params_.episodes;
  options.maxAttemptsPerOperator = params_.maxAttemptsPerOperator;
  options.firstSeed = static_cast<uint32_t>(params_.firstSeed);
  options.task = params_.simTask;
  bool aborted = false;
  const auto tallies = collectKeptAttempts(
      all, options,
      [&](ScriptedOperator& op, uint32_t seed) {
        AttemptOutcome result;
        int steps = 0;
        int outcome = ros::ok() ? attempt(op, seed, &steps) : -1;
        // A success the recorder could not record whole is repeated from the same seed (the
        // same demonstration, since operator and task are deterministic), never kept truncated.
        for (int repeat = 1; outcome == kIncomplete && repeat <= kMaxRepeats; ++repeat) {
          ROS_WARN("[%s] seed %u: the recorder dropped steps; repeating it (%d/%d)",
                   op.name().c_str(), seed, repeat, kMaxRepeats);
          outcome = attempt(op, seed, &steps);
        }
        if (outcome == kIncomplete)
          ROS_FATAL(
              "demonstrator: [%s] seed %u: the recorder dropped steps in %d repeats; is it "
              "keeping up with %s?",
              op.name().c_str(), seed, kMaxRepeats + 1, observationSub_.getTopic().c_str());
        result.abort = outcome < 0 || outcome == kIncomplete;
        result.kept = outcome == 1;
        result.steps = steps;
        return result;
      },
      [&](const OperatorCollectStats& s, const AttemptOutcome& last, int kept, int wanted) {
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const double eta = kept > 0 ? elapsed / kept * (wanted - kept) : 0.0;
        ROS_INFO(
            "[%s] attempt %d: %s in %ld steps | kept %d/%d (%.0f%% success) | all %d/%d, "
            "%.0f s elapsed, ETA %.0f s",
            s.name.c_str(), s.attempts, last.kept ? "success" : "failed", last.steps, s.kept,
            params_.episodes, 100.0 * s.kept / s.attempts, kept, wanted, elapsed, eta);
      },
      &aborted);
  if (aborted) return 1;
  int totalKept = 0;
  const int totalWanted = params_.episodes * static_cast<int>(params_.operators.size());
  std::ostringstream table;
  table << "\noperator             attempts  kept  success  mean_length\n";
  for (const OperatorCollectStats& t : tallies) {
    totalKept += t.kept;
    table << std::left << std::setw(20) << t.name << std::right << std::setw(9) << t.attempts
          << std::setw(6) << t.kept << std::setw(8) << std::fixed << std::setprecision(0)
          << (t.attempts ? 100.0 * t.kept / t.attempts : 0.0) << "%" << std::setw(13)
          << std::setprecision(1) << t.meanLength << "\n";
  }
  ROS_INFO("demonstrator: done%s", table.str().c_str());
  return totalKept == totalWanted ? 0 : 2;
}

// Waits for an observation of `episode` at step >= minStep. False on timeout or shutdown.
bool DemonstratorNode::waitObservation(uint32_t episode, uint32_t minStep) {
  const ros::WallTime deadline =
      ros::WallTime::now() + ros::WallDuration(params_.observationTimeout);
  while (ros::ok() && ros::WallTime::now() < deadline) {
    if (latest_ && latest_->episode_id == episode && latest_->step >= minStep &&
        latest_->observation.size() == kObservationDim)
      return true;
    queue_->callAvailable(ros::WallDuration(0.002));
  }
  return false;
}

bool DemonstratorNode::startRecording(const std::string& operatorId, uint32_t seed) {
  StartEpisode start;
  start.request.operator_id = operatorId;
  start.request.task = params_.task;
  start.request.seed = seed;
  start.request.first_step = 0;  // begun by the arm/reset that follows
  if (!startClient_.call(start) || !start.response.success) {
    ROS_FATAL("demonstrator: the recorder refused to start an episode: %s",
              start.response.message.c_str());
    return false;
  }
  return true;
}

// The recorder's subscription to the bridge connects on its own time: until it has, steps are
// lost. One probe step, recorded and discarded, proves the whole path before the first episode.
bool DemonstratorNode::probeRecorder(uint32_t seed) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(kProbeSeconds);
  for (int probe = 1; ros::ok(); ++probe) {
    if (!startRecording("probe", seed)) return false;
    ResetArm reset;
    reset.request.seed = seed;
    if (!resetClient_.call(reset) || !reset.response.success) {
      ROS_FATAL("demonstrator: arm/reset failed: %s", reset.response.message.c_str());
      return false;
    }
    ArmCommand command;
    command.header.stamp = ros::Time::now();
    command.action.assign(kActionDim, 0.0);
    commandPub_.publish(command);
    const bool stepped = waitObservation(reset.response.episode_id, 1);
    StopEpisode stop;
    stop.request.discard = true;
    stop.request.end_step = 1;
    if (!stopClient_.call(stop) || !stop.response.success) {
      ROS_FATAL("demonstrator: the recorder could not stop the probe episode: %s",
                stop.response.message.c_str());
      return false;
    }
    // >= 1: in realtime mode the bridge keeps stepping after the probe's command.
    if (stepped && stop.response.steps >= 1 && stop.response.dropped == 0) {
      ROS_INFO("demonstrator: recorder connected (probe %d)", probe);
      return true;
    }
    if (ros::WallTime::now() > deadline) {
      ROS_FATAL(
          "demonstrator: the recorder did not record the probe step from the arm bridge "
          "within %.0f s (last probe: %u step(s) recorded, %u dropped); is it "
          "subscribed to the bridge's arm/state_action?",
          kProbeSeconds, stop.response.steps, stop.response.dropped);
      return false;
    }
    ros::WallDuration(0.1).sleep();
  }
  return false;
}

// One attempt; 1 success, 0 failure, kIncomplete success the recorder did not get whole
// (discarded), -1 fatal (bridge gone).
int DemonstratorNode::attempt(ScriptedOperator& op, uint32_t seed, int* steps) {
  if (recorder_ && !startRecording(op.name(), seed)) return -1;
  ResetArm reset;
  reset.request.seed = seed;
  if (!resetClient_.call(reset) || !reset.response.success) {
    ROS_FATAL("demonstrator: arm/reset failed: %s", reset.response.message.c_str());
    return -1;
  }
  op.reset(seed);
  const uint32_t episode = reset.response.episode_id;
  Observation obs{};
  std::copy(reset.response.observation.begin(), reset.response.observation.end(), obs.begin());
  bool success = false;
  uint32_t step = 0;
  for (; static_cast<int>(step) < params_.maxSteps && ros::ok(); ++step) {
    const Action action = op.act(obs);
    ArmCommand command;
    command.header.stamp = ros::Time::now();
    command.action.assign(action.begin(), action.end());
    commandPub_.publish(command);
    if (!waitObservation(episode, step + 1)) {
      ROS_FATAL("demonstrator: no observation of episode %u step %u on %s within %.1f s", episode,
                step + 1, observationSub_.getTopic().c_str(), params_.observationTimeout);
      return -1;
    }
    std::copy(latest_->observation.begin(), latest_->observation.end(), obs.begin());
    if (latest_->success) {
      success = true;
      ++step;
      break;
    }
  }
  *steps = static_cast<int>(step);
  // A success the simulator warned about (contacts blown apart, instability) is not a
  // demonstration: not kept, as synil_collect does in-process.
  if (success && latest_ && latest_->sim_warnings > 0) {
    ROS_WARN("demonstrator: %s seed %u: %u MuJoCo warning(s) in the attempt: not kept",
             op.name().c_str(), seed, latest_->sim_warnings);
    success = false;
  }
  if (recorder_) {
    StopEpisode stop;
    stop.request.task_success = success;
    stop.request.discard = !success;  // only successful demonstrations are kept (Robomimic MH)
    stop.request.end_step = step;     // the bridge published steps 0 .. step-1
    stop.request.discard_if_dropped = true;
    if (!stopClient_.call(stop) || !stop.response.success) {
      ROS_FATAL("demonstrator: the recorder could not stop the episode: %s",
                stop.response.message.c_str());
      return -1;
    }
    if (success && !stop.response.kept) return kIncomplete;
  }
  return success ? 1 : 0;
}

}  // namespace synil
