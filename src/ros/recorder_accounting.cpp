// The recorder's accounting: the samples it refuses, the steps missing from an episode, and
// /diagnostics with what it recorded, dropped, refused and noticed over the node's life.
#include <algorithm>

#include "synil/ros/episode_recorder.h"

namespace synil {

bool EpisodeRecorder::acceptSample(const synil::StateAction& msg) {
  const SampleCheck::Verdict verdict = sampleCheck_.check(msg.state, msg.action);
  if (sampleCheck_.sizesJustLearned())
    ROS_INFO(
        "recorder: %s carries %d state and %d action values (its first message; "
        "~state_dim and ~action_dim fix them)",
        params_.stateActionTopic.c_str(), sampleCheck_.stateDim(), sampleCheck_.actionDim());
  if (verdict == SampleCheck::Verdict::kOk) return true;
  if (recording_) ++rejectedInEpisode_;
  if (verdict == SampleCheck::Verdict::kWrongSize)
    ROS_WARN_THROTTLE(2.0,
                      "recorder: dropped a message with %zu state / %zu action values on %s "
                      "(episode %u, step %u); the stream has %d / %d (%ld such so far)",
                      msg.state.size(), msg.action.size(), params_.stateActionTopic.c_str(),
                      msg.episode_id, msg.step, sampleCheck_.stateDim(), sampleCheck_.actionDim(),
                      sampleCheck_.wrongSize());
  else
    ROS_WARN_THROTTLE(2.0,
                      "recorder: dropped a message with a non-finite value on %s (episode %u, "
                      "step %u; %ld such so far)",
                      params_.stateActionTopic.c_str(), msg.episode_id, msg.step,
                      sampleCheck_.nonFinite());
  return false;
}

long EpisodeRecorder::droppedSoFar() {
  if (!paired_) {
    long dropped = 0;
    for (const auto& kv : droppedPerTopic_) dropped += kv.second;
    return dropped;
  }
  const PairingCounts now = paired_->counts();
  const TopicsConfig& c = paired_->config();
  auto bad = [](const InputCounts& counts) { return counts.missing + counts.stale; };
  std::vector<std::string> inputs;
  for (size_t i = 0; i < c.stateTopics(); ++i) {
    inputs.push_back(c.stateTopic(i).topic);
    droppedPerTopic_[inputs.back()] = bad(now.stateStream(i)) - bad(pairingAtStart_.stateStream(i));
  }
  inputs.push_back(c.action.topic);
  droppedPerTopic_[c.action.topic] = bad(now.action) - bad(pairingAtStart_.action);
  long dropped = now.skipped - pairingAtStart_.skipped;     // a tick with several bad inputs: once
  dropped += paired_->withoutPose() - withoutPoseAtStart_;  // ticks without a state.tf pose
  for (const auto& kv : droppedPerTopic_)
    if (std::find(inputs.begin(), inputs.end(), kv.first) == inputs.end()) dropped += kv.second;
  return dropped;
}

void EpisodeRecorder::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (totalDropped_ > 0)
    status.summaryf(diagnostic_msgs::DiagnosticStatus::WARN, "%ld messages dropped", totalDropped_);
  else if (!lastProblem_.empty())
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, lastProblem_);
  else
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, recording_ ? "recording" : "idle");
  status.add("recording", recording_);
  status.add("episode_id", episodeId_);
  status.add("steps", steps_);
  status.add("episodes_kept", episodesKept_);
  status.add("episodes_discarded", episodesDiscarded_);
  status.add("dropped_total", totalDropped_);
  for (const auto& kv : droppedPerTopic_) status.add("dropped " + kv.first, kv.second);
  for (const auto& kv : messagesPerTopic_) status.add("messages " + kv.first, kv.second);
  status.add("messages_outside_episodes", outsideEpisode_);
  status.add("free_disk_gib", freeBytes(params_.directory) / 1073741824.0);
  status.add("reserve_held", reserve_.held());
  status.add("stalls", stallsTotal_);
  status.add("stalled_seconds", stalledSecondsTotal_);
  status.add("rejected_wrong_size", sampleCheck_.wrongSize());
  status.add("rejected_non_finite", sampleCheck_.nonFinite());
  status.add("master_outages", masterWatch_ ? masterWatch_->outages() : 0L);
  status.add("master_reachable", masterWatch_ ? masterWatch_->reachable() : true);
  status.add("last_bag", lastBag_);
  if (paired_) {
    const PairingCounts c = paired_->counts();
    status.add("paired_ticks", c.ticks);
    status.add("paired_skipped", c.skipped);
    status.add("state_missing", c.state.missing);  // the first state topic
    status.add("state_stale", c.state.stale);
    const TopicsConfig& config = paired_->config();
    for (size_t i = 0; i < config.stateTopics(); ++i) {
      status.add("missing " + config.stateTopic(i).topic, c.stateStream(i).missing);
      status.add("stale " + config.stateTopic(i).topic, c.stateStream(i).stale);
    }
    status.add("action_missing", c.action.missing);
    status.add("action_stale", c.action.stale);
    status.add("conversion_errors", paired_->conversionErrors());
    status.add("tf_unavailable", paired_->withoutPose());
  }
}

}  // namespace synil
