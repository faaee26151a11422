// The reward_service node as a class: a learned, label-free reward for any transition. Loads a
// reward model (synil_train_reward) and serves annotate_transitions (synil/AnnotateTransitions):
// one reward r(s, a) per transition; and annotate_transitions_batch
// (synil/AnnotateTransitionsBatch): the same for flat float32 arrays, for large batches. A request
// with the wrong dimensions or NaN/Inf gets success = false and a message naming the transition
// index and field; the node keeps serving.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>

#include <memory>
#include <string>
#include <vector>

#include "synil/AnnotateTransitions.h"
#include "synil/AnnotateTransitionsBatch.h"
#include "synil/learning/reward_model.h"
#include "synil/ros/master_watch.h"

namespace synil {

struct RewardServiceParams {
  std::string rewardModelPath;  // ~reward_model, required
  int threads = 1;              // ~threads: torch intra-op threads for the model, >= 1
};

// Reads ~reward_model once; throws InputError when it is missing or empty.
RewardServiceParams readRewardServiceParams(const ros::NodeHandle& pnh);

class RewardServiceNode {
 public:
  // Throws on a reward model that cannot be loaded.
  RewardServiceNode(ros::NodeHandle& nh, const RewardServiceParams& params);

 private:
  std::string validate(const std::vector<Transition>& transitions) const;
  std::string validateBatch(const AnnotateTransitionsBatch::Request& req) const;
  bool onAnnotate(AnnotateTransitions::Request& req, AnnotateTransitions::Response& res);
  bool onAnnotateBatch(AnnotateTransitionsBatch::Request& req,
                       AnnotateTransitionsBatch::Response& res);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);
  void advertiseServices(ros::NodeHandle& nh);  // again after a master restart

  RewardModel model_;
  std::string path_;
  int stateDim_ = 0, actionDim_ = 0;
  long requests_ = 0, rejected_ = 0, annotated_ = 0;
  ros::ServiceServer service_, batchService_;
  ros::SteadyTimer timer_;
  diagnostic_updater::Updater updater_;
  std::unique_ptr<MasterWatch> masterWatch_;
};

}  // namespace synil
