#include "synil/ros/reward_service_node.h"

#include <cmath>

#include "synil/core/errors.h"
#include "synil/ros/ros_params.h"

namespace synil {

RewardServiceParams readRewardServiceParams(const ros::NodeHandle& pnh) {
  RewardServiceParams p;
  std::string problem;
  readParam(pnh, "reward_model", p.rewardModelPath, &problem);
  readParam(pnh, "threads", p.threads, &problem);
  if (!problem.empty()) throw InputError(problem);
  if (p.rewardModelPath.empty())
    throw InputError("~reward_model is required (a file from synil_train_reward)");
  if (p.threads < 1 || p.threads > 64)
    throw InputError("~threads must be in [1, 64], got " + std::to_string(p.threads));
  return p;
}

RewardServiceNode::RewardServiceNode(ros::NodeHandle& nh, const RewardServiceParams& params)
    : model_(RewardModel::load(params.rewardModelPath)), path_(params.rewardModelPath) {
  setRewardInferenceThreads(params.threads);
  stateDim_ = model_.stats().stateDim;
  actionDim_ = model_.stats().actionDim;
  advertiseServices(nh);
  masterWatch_ = std::make_unique<MasterWatch>(
      nh, "reward_service",
      MasterWatch::Handlers{nullptr, [this, nh](double) mutable { advertiseServices(nh); }});
  updater_.setHardwareID("synil_reward_service");
  updater_.add("reward service", this, &RewardServiceNode::diagnose);
  timer_ = nh.createSteadyTimer(ros::WallDuration(1.0),
                                [this](const ros::SteadyTimerEvent&) { updater_.force_update(); });
  ROS_INFO("reward_service: %s (state %d, action %d)", path_.c_str(), stateDim_, actionDim_);
}

void RewardServiceNode::advertiseServices(ros::NodeHandle& nh) {
  service_.shutdown();
  batchService_.shutdown();
  service_ = nh.advertiseService("annotate_transitions", &RewardServiceNode::onAnnotate, this);
  batchService_ =
      nh.advertiseService("annotate_transitions_batch", &RewardServiceNode::onAnnotateBatch, this);
}

// Names the first problem of the request, or returns "".
std::string RewardServiceNode::validate(const std::vector<Transition>& transitions) const {
  for (size_t i = 0; i < transitions.size(); ++i) {
    const Transition& t = transitions[i];
    const std::string where = "transition " + std::to_string(i) + ": ";
    if (static_cast<int>(t.state.size()) != stateDim_)
      return where + "state has " + std::to_string(t.state.size()) + " values, the model takes " +
             std::to_string(stateDim_);
    if (static_cast<int>(t.action.size()) != actionDim_)
      return where + "action has " + std::to_string(t.action.size()) + " values, the model takes " +
             std::to_string(actionDim_);
    for (size_t k = 0; k < t.state.size(); ++k)
      if (!std::isfinite(t.state[k]))
        return where + "state[" + std::to_string(k) + "] is not finite";
    for (size_t k = 0; k < t.action.size(); ++k)
      if (!std::isfinite(t.action[k]))
        return where + "action[" + std::to_string(k) + "] is not finite";
  }
  return "";
}

bool RewardServiceNode::onAnnotate(AnnotateTransitions::Request& req,
                                   AnnotateTransitions::Response& res) {
  ++requests_;
  const std::string problem = validate(req.transitions);
  if (!problem.empty()) {
    ++rejected_;
    res.success = false;
    res.message = problem;
    return true;  // a bad request is answered, not a failed call
  }
  const long n = static_cast<long>(req.transitions.size());
  RowMatrix states(n, stateDim_), actions(n, actionDim_);
  for (long i = 0; i < n; ++i) {
    for (int k = 0; k < stateDim_; ++k) states(i, k) = req.transitions[i].state[k];
    for (int k = 0; k < actionDim_; ++k) actions(i, k) = req.transitions[i].action[k];
  }
  const Eigen::VectorXd r = n > 0 ? model_.predict(states, actions) : Eigen::VectorXd();
  res.rewards.assign(r.data(), r.data() + r.size());
  res.success = true;
  res.message = std::to_string(n) + " transitions annotated";
  annotated_ += n;
  return true;
}

// Names the first problem of a batch request, or returns "".
std::string RewardServiceNode::validateBatch(const AnnotateTransitionsBatch::Request& req) const {
  if (static_cast<int>(req.state_dim) != stateDim_)
    return "state_dim is " + std::to_string(req.state_dim) + ", the model takes " +
           std::to_string(stateDim_);
  if (static_cast<int>(req.action_dim) != actionDim_)
    return "action_dim is " + std::to_string(req.action_dim) + ", the model takes " +
           std::to_string(actionDim_);
  if (req.states.size() % stateDim_ != 0)
    return "states has " + std::to_string(req.states.size()) + " values, not a multiple of " +
           "state_dim " + std::to_string(stateDim_);
  const size_t n = req.states.size() / stateDim_;
  if (req.actions.size() != n * actionDim_)
    return "actions has " + std::to_string(req.actions.size()) + " values; " + std::to_string(n) +
           " transitions of action_dim " + std::to_string(actionDim_) + " need " +
           std::to_string(n * actionDim_);
  for (size_t i = 0; i < req.states.size(); ++i)
    if (!std::isfinite(req.states[i]))
      return "transition " + std::to_string(i / stateDim_) + ": state[" +
             std::to_string(i % stateDim_) + "] is not finite";
  for (size_t i = 0; i < req.actions.size(); ++i)
    if (!std::isfinite(req.actions[i]))
      return "transition " + std::to_string(i / actionDim_) + ": action[" +
             std::to_string(i % actionDim_) + "] is not finite";
  return "";
}

bool RewardServiceNode::onAnnotateBatch(AnnotateTransitionsBatch::Request& req,
                                        AnnotateTransitionsBatch::Response& res) {
  ++requests_;
  const std::string problem = validateBatch(req);
  if (!problem.empty()) {
    ++rejected_;
    res.success = false;
    res.message = problem;
    return true;  // a bad request is answered, not a failed call
  }
  const long n = static_cast<long>(req.states.size()) / stateDim_;
  using FloatRows = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const RowMatrix states =
      Eigen::Map<const FloatRows>(req.states.data(), n, stateDim_).cast<double>();
  const RowMatrix actions =
      Eigen::Map<const FloatRows>(req.actions.data(), n, actionDim_).cast<double>();
  const Eigen::VectorXd r = n > 0 ? model_.predict(states, actions) : Eigen::VectorXd();
  res.rewards.resize(r.size());
  for (long i = 0; i < r.size(); ++i) res.rewards[i] = static_cast<float>(r[i]);
  res.success = true;
  res.message = std::to_string(n) + " transitions annotated";
  annotated_ += n;
  return true;
}

void RewardServiceNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  status.summary(rejected_ > 0 ? diagnostic_msgs::DiagnosticStatus::WARN
                               : diagnostic_msgs::DiagnosticStatus::OK,
                 rejected_ > 0 ? "some requests were rejected" : "serving");
  status.add("model", path_);
  status.add("requests", requests_);
  status.add("rejected_requests", rejected_);
  status.add("transitions_annotated", annotated_);
}

}  // namespace synil
