#include "synil/ros/episode_recorder.h"

#include <rosbag/bag.h>
#include <sys/statvfs.h>

#include <algorithm>
#include <boost/filesystem.hpp>
#include <ctime>

#include "synil/core/errors.h"
#include "synil/core/file_name.h"
#include "synil/core/operator_tier.h"
#include "synil/core/version.h"

namespace synil {
namespace {

double freeBytes(const std::string& dir) {
  struct statvfs s;
  if (statvfs(dir.c_str(), &s) != 0) return -1.0;
  return static_cast<double>(s.f_bavail) * static_cast<double>(s.f_frsize);
}

}  // namespace

EpisodeRecorder::EpisodeRecorder(ros::NodeHandle& nh, const RecorderParams& params)
    : params_(params) {
  boost::filesystem::create_directories(params_.directory);
  if (params_.topicsConfig.empty()) {
    stateActionSub_ = nh.subscribe<synil::StateAction>(
        params_.stateActionTopic, params_.queueSize,
        [this](const synil::StateAction::ConstPtr& m) { onStateAction(*m, ros::Time::now()); },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  } else {
    pairedPub_ = nh.advertise<synil::StateAction>(params_.stateActionTopic, 1000);
    paired_ = std::make_unique<PairedStateActionSource>(nh, loadTopicsConfig(params_.topicsConfig),
                                                        [this](const synil::StateAction& m) {
                                                          pairedPub_.publish(m);
                                                          onStateAction(m, m.header.stamp);
                                                        });
  }
  if (!params_.finalStateTopic.empty())
    finalStateSub_ = nh.subscribe<synil::ArmObservation>(
        params_.finalStateTopic, 10, [this](const synil::ArmObservation::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          if (recording_ && sourceLocked_ && m->episode_id == sourceEpisode_)
            finalState_ = m->observation;
        });
  for (const std::string& topic : params_.extraTopics)
    extraSubs_.push_back(nh.subscribe<topic_tools::ShapeShifter>(
        topic, params_.queueSize,
        [this, topic](const topic_tools::ShapeShifter::ConstPtr& m) { onExtra(topic, m); }));
  ros::NodeHandle serviceNh(nh);
  serviceNh.setCallbackQueue(&serviceQueue_);
  startService_ =
      serviceNh.advertiseService("recorder/start_episode", &EpisodeRecorder::onStart, this);
  stopService_ =
      serviceNh.advertiseService("recorder/stop_episode", &EpisodeRecorder::onStop, this);
  serviceSpinner_ = std::make_unique<ros::AsyncSpinner>(1, &serviceQueue_);
  serviceSpinner_->start();
  updater_.setHardwareID("synil_recorder");
  updater_.add("recorder", this, &EpisodeRecorder::diagnose);
  diagnosticsTimer_ = nh.createSteadyTimer(
      ros::WallDuration(1.0), [this](const ros::SteadyTimerEvent&) { updater_.force_update(); });
  ROS_INFO("recorder: bags in %s (%s), input %s", params_.directory.c_str(),
           params_.compression == BagCompression::kLz4 ? "lz4" : "uncompressed",
           params_.topicsConfig.empty() ? params_.stateActionTopic.c_str()
                                        : ("paired topics from " + params_.topicsConfig).c_str());
}

bool EpisodeRecorder::onStart(synil::StartEpisode::Request& req,
                              synil::StartEpisode::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  res.success = false;
  if (recording_) {
    res.message = "episode " + std::to_string(episodeId_) + " is still recording; stop it first";
    return true;
  }
  if (req.first_step < -1) {
    res.message = "first_step is " + std::to_string(req.first_step) +
                  "; use 0 (an episode begun by a reset) or -1 (join the running stream)";
    return true;
  }
  const double free = freeBytes(params_.directory);
  if (free < params_.minFreeBytes) {
    char text[256];
    std::snprintf(text, sizeof(text),
                  "refusing to start: %.2f GiB free on %s, the recorder needs at least %.2f GiB",
                  free / 1073741824.0, params_.directory.c_str(),
                  params_.minFreeBytes / 1073741824.0);
    res.message = text;
    lastProblem_ = text;
    ROS_ERROR("recorder: %s", text);
    return true;
  }
  const uint32_t id = episodeId_ + 1;
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(stamp, sizeof(stamp), "%Y%m%d_%H%M%S", std::localtime(&now));
  std::string base = std::string(stamp) + "_" + fileSafeName(req.operator_id, "unknown") + "_" +
                     std::to_string(id);
  try {
    for (int n = 1; boost::filesystem::exists(params_.directory + "/" + base + ".bag") ||
                    boost::filesystem::exists(params_.directory + "/" + base + ".bag.active");
         ++n)
      base = std::string(stamp) + "_" + fileSafeName(req.operator_id, "unknown") + "_" +
             std::to_string(id) + "-" + std::to_string(n);
    writer_.open(params_.directory, base, params_.compression, params_.stateActionTopic,
                 static_cast<uint32_t>(params_.chunkKb) * 1024u);
  } catch (const std::exception& e) {
    res.message = std::string("cannot open a bag: ") + e.what();
    lastProblem_ = res.message;
    return true;
  }
  episodeId_ = id;
  recording_ = true;
  metadata_ = synil::EpisodeMetadata();
  metadata_.episode_id = id;
  metadata_.operator_id = req.operator_id;
  metadata_.tier = tierOfOperatorId(req.operator_id);
  metadata_.task = req.task;
  metadata_.seed = req.seed;
  metadata_.start_time = ros::Time::now();
  metadata_.synil_version = kSynilVersion;
  metadata_.git_hash = kSynilGitHash;
  sourceLocked_ = false;
  firstStep_ = paired_ ? -1 : req.first_step;  // paired input: ticks are counted at the source
  haveEpisodeAtStart_ = firstStep_ >= 0 && haveLastSeen_;
  episodeAtStart_ = lastSeenSource_;
  nextStep_ = std::max(firstStep_, 0L);
  steps_ = 0;
  droppedPerTopic_.clear();
  messagesPerTopic_.clear();
  finalState_.clear();
  if (paired_) {
    paired_->restart(id);
    pairingAtStart_ = paired_->counts();
    withoutPoseAtStart_ = paired_->withoutPose();
  }
  res.success = true;
  res.episode_id = id;
  res.bag_path = writer_.activePath();
  res.message = "recording episode " + std::to_string(id) + " to " + writer_.activePath();
  return true;
}

void EpisodeRecorder::onStateAction(const synil::StateAction& msg, const ros::Time& received) {
  std::lock_guard<std::mutex> lock(mutex_);
  lastMessage_ = ros::WallTime::now();
  haveLastSeen_ = true;
  lastSeenSource_ = msg.episode_id;
  if (!recording_) {
    ++outsideEpisode_;
    return;
  }
  if (!sourceLocked_) {
    // A late message of the episode just stopped, or of the one streaming when this one was
    // started (before its reset), is not the start of this one.
    const bool earlier = (haveLastStopped_ && msg.episode_id == lastStoppedSource_) ||
                         (haveEpisodeAtStart_ && msg.episode_id == episodeAtStart_);
    if (earlier && !paired_) {
      ++outsideEpisode_;
      return;
    }
    sourceLocked_ = true;
    sourceEpisode_ = msg.episode_id;
    // Joining a stream starts where it is; an episode begun by a reset starts at firstStep_, and
    // every step before the first one received is missing (the gap check below counts it).
    if (firstStep_ < 0) nextStep_ = msg.step;
  } else if (msg.episode_id != sourceEpisode_) {
    ++outsideEpisode_;  // another source episode (the arm was reset without a new recording)
    return;
  }
  const std::string& topic = params_.stateActionTopic;
  if (msg.step > nextStep_ && !paired_) {  // paired input: skipped ticks are counted at the source
    const long gap = static_cast<long>(msg.step) - nextStep_;
    droppedPerTopic_[topic] += gap;
    totalDropped_ += gap;
    ROS_WARN_THROTTLE(1.0, "recorder: %ld message(s) missing before step %u on %s", gap, msg.step,
                      topic.c_str());
  }
  nextStep_ = static_cast<long>(msg.step) + 1;
  try {
    writer_.write(msg, received.isZero() ? ros::Time::now() : received);
    ++steps_;
    ++messagesPerTopic_[topic];
  } catch (const std::exception& e) {
    ++droppedPerTopic_[topic];
    ++totalDropped_;
    lastProblem_ = e.what();
  }
}

void EpisodeRecorder::onExtra(const std::string& topic,
                              const topic_tools::ShapeShifter::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!recording_) return;
  try {
    writer_.bag().write(topic, ros::Time::now(), *msg);
    ++messagesPerTopic_[topic];
  } catch (const std::exception& e) {
    ++droppedPerTopic_[topic];
    lastProblem_ = e.what();
  }
}

void EpisodeRecorder::waitForQuietStream() {
  // Messages already on the wire when StopEpisode arrives still belong to the episode.
  const ros::WallTime deadline =
      ros::WallTime::now() + ros::WallDuration(10 * params_.drainSeconds);
  while (ros::WallTime::now() < deadline) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if ((ros::WallTime::now() - lastMessage_).toSec() >= params_.drainSeconds) return;
    }
    ros::WallDuration(0.005).sleep();
  }
}

void EpisodeRecorder::waitForEndStep(long endStep) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(params_.endStepTimeout);
  while (ros::WallTime::now() < deadline) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!recording_ || paired_ || nextStep_ >= endStep) return;
    }
    ros::WallDuration(0.002).sleep();
  }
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

std::string EpisodeRecorder::finish(bool taskSuccess, bool interrupted) {
  const long dropped = droppedSoFar();
  if (paired_) totalDropped_ += dropped;
  metadata_.task_success = taskSuccess;
  metadata_.steps = static_cast<uint32_t>(steps_);
  metadata_.dropped = static_cast<uint32_t>(dropped);
  metadata_.stop_time = ros::Time::now();
  metadata_.final_state = finalState_;
  if (interrupted) metadata_.task += metadata_.task.empty() ? "interrupted" : " (interrupted)";
  recording_ = false;
  haveLastStopped_ = sourceLocked_;
  lastStoppedSource_ = sourceEpisode_;
  lastBag_ = writer_.close(metadata_);
  ++episodesKept_;
  return lastBag_;
}

bool EpisodeRecorder::onStop(synil::StopEpisode::Request& req, synil::StopEpisode::Response& res) {
  if (req.end_step > 0)
    waitForEndStep(req.end_step);
  else
    waitForQuietStream();
  std::lock_guard<std::mutex> lock(mutex_);
  res.success = false;
  res.kept = false;
  if (!recording_) {
    res.message = "no episode is recording";
    return true;
  }
  if (req.end_step > 0 && !paired_ && nextStep_ < static_cast<long>(req.end_step)) {
    // The last steps never came: they are missing like any other.
    const long missing = static_cast<long>(req.end_step) - nextStep_;
    droppedPerTopic_[params_.stateActionTopic] += missing;
    totalDropped_ += missing;
    nextStep_ = req.end_step;
    ROS_WARN("recorder: episode %u: %ld step(s) before end step %u never arrived on %s", episodeId_,
             missing, req.end_step, params_.stateActionTopic.c_str());
  }
  const long dropped = droppedSoFar();
  res.steps = static_cast<uint32_t>(steps_);
  res.dropped = static_cast<uint32_t>(dropped);
  try {
    if (req.discard || (req.discard_if_dropped && dropped > 0)) {
      writer_.discard();
      recording_ = false;
      haveLastStopped_ = sourceLocked_;
      lastStoppedSource_ = sourceEpisode_;
      ++episodesDiscarded_;
      res.message = "episode " + std::to_string(episodeId_) + " discarded" +
                    (req.discard ? "" : ": " + std::to_string(dropped) + " step(s) dropped");
    } else {
      res.bag_path = finish(req.task_success, false);
      res.kept = true;
      res.message = "episode " + std::to_string(episodeId_) + ": " + std::to_string(steps_) +
                    " steps, " + std::to_string(dropped) + " dropped, " + res.bag_path;
    }
    res.success = true;
  } catch (const std::exception& e) {
    res.message = std::string("closing the bag failed: ") + e.what();
    lastProblem_ = res.message;
  }
  return true;
}

void EpisodeRecorder::closeOnShutdown() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!recording_) return;
  try {
    const std::string path = finish(false, true);
    ROS_WARN("recorder: shutdown during episode %u: closed %s (%ld steps)", episodeId_,
             path.c_str(), steps_);
  } catch (const std::exception& e) {
    ROS_ERROR("recorder: could not close the bag on shutdown: %s", e.what());
  }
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
