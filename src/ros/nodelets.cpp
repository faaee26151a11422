// Nodelet versions of the state/action pairing, the scoring node and the recorder: the same
// classes as the executables (state_action_pairing_node.h, scoring_node.h, episode_recorder.h),
// constructed in a nodelet manager so StateAction reaches them without serialisation when the
// producer runs in the same manager (launch/live_nodelets.launch).
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "synil/ros/episode_recorder.h"
#include "synil/ros/scoring_node.h"
#include "synil/ros/state_action_pairing_node.h"

namespace synil {

class ScoringNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    // A bad parameter is logged and the nodelet stays inert: an exception or ros::shutdown()
    // here would take down the manager and every other nodelet in it.
    try {
      node_ = std::make_unique<ScoringNode>(
          getNodeHandle(), readScoringParams(getPrivateNodeHandle()),
          [this] { NODELET_ERROR("scoring stopped; fix the parameters and reload the nodelet"); });
    } catch (const std::exception& e) {
      NODELET_FATAL("scoring: %s", e.what());
    }
  }

  std::unique_ptr<ScoringNode> node_;
};

class StateActionPairingNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      node_ = std::make_unique<StateActionPairingNode>(
          getNodeHandle(), readStateActionPairingParams(getPrivateNodeHandle()));
    } catch (const std::exception& e) {
      NODELET_FATAL("state_action_pairing: %s", e.what());
    }
  }

  std::unique_ptr<StateActionPairingNode> node_;
};

class RecorderNodelet : public nodelet::Nodelet {
 public:
  // The manager unloading the nodelet (or shutting down) ends an episode in progress as the
  // executable does on SIGINT: the bag is closed, indexed and kept.
  ~RecorderNodelet() override {
    if (recorder_) recorder_->closeOnShutdown();
  }

 private:
  void onInit() override {
    // The multi-threaded queue: the messages of several topics side by side, as the executable's
    // three spinner threads (the services run on a thread of the recorder's own).
    try {
      recorder_ = std::make_unique<EpisodeRecorder>(getMTNodeHandle(),
                                                    readRecorderParams(getMTPrivateNodeHandle()));
    } catch (const std::exception& e) {
      NODELET_FATAL("recorder: %s", e.what());
    }
  }

  std::unique_ptr<EpisodeRecorder> recorder_;
};

}  // namespace synil

PLUGINLIB_EXPORT_CLASS(synil::ScoringNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(synil::RecorderNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(synil::StateActionPairingNodelet, nodelet::Nodelet)
