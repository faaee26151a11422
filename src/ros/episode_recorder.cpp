#include "synil/ros/episode_recorder.h"

#include <rosbag/bag.h>

#include <algorithm>
#include <boost/filesystem.hpp>
#include <ctime>

#include "synil/core/errors.h"
#include "synil/core/file_name.h"
#include "synil/core/operator_tier.h"
#include "synil/core/version.h"

namespace synil {
namespace {

double mib(double bytes) { return bytes / (1024.0 * 1024.0); }

}  // namespace

EpisodeRecorder::EpisodeRecorder(ros::NodeHandle& nh, const RecorderParams& params)
    : params_(params),
      sampleCheck_(params.stateDim, params.actionDim),
      stalls_(params.stallSeconds),
      reserve_(params.directory, params.reserveBytes) {
  // A directory the recorder cannot write is found now, not at the first episode.
  boost::system::error_code error;
  boost::filesystem::create_directories(params_.directory, error);
  if (error)
    throw InputError("~directory " + params_.directory + ": cannot create it: " + error.message());
  checkWritableDirectory(params_.directory);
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
  advertiseServices(serviceNh);
  // On the service thread: a restarted master gets the services again between two calls.
  masterWatch_ = std::make_unique<MasterWatch>(
      serviceNh, "recorder",
      MasterWatch::Handlers{[this] {
                              std::lock_guard<std::mutex> lock(mutex_);
                              if (!recording_) return;
                              ++outagesInEpisode_;
                              ROS_WARN(
                                  "recorder: episode %u goes on recording to %s over the "
                                  "connection already made",
                                  episodeId_, writer_.activePath().c_str());
                            },
                            [this, serviceNh](double) mutable {
                              advertiseServices(serviceNh);
                              std::lock_guard<std::mutex> lock(mutex_);
                              if (recording_)
                                ROS_WARN(
                                    "recorder: services advertised again; episode %u "
                                    "continues in the same bag (%ld steps so far)",
                                    episodeId_, steps_);
                            }});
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

void EpisodeRecorder::advertiseServices(ros::NodeHandle& serviceNh) {
  startService_.shutdown();
  stopService_.shutdown();
  startService_ =
      serviceNh.advertiseService("recorder/start_episode", &EpisodeRecorder::onStart, this);
  stopService_ =
      serviceNh.advertiseService("recorder/stop_episode", &EpisodeRecorder::onStop, this);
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
  if (!reserve_.hold()) {
    res.message = "refusing to start: no room on " + params_.directory + " for the " +
                  std::to_string(mib(params_.reserveBytes)) +
                  " MiB reserve that lets a bag be closed when the disk fills";
    lastProblem_ = res.message;
    ROS_ERROR("recorder: %s", res.message.c_str());
    return true;
  }
  haveEarly_ = false;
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
  stalls_ = StreamGapDetector(params_.stallSeconds);
  rejectedInEpisode_ = 0;
  outagesInEpisode_ = 0;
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
  if (!acceptSample(msg)) return;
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
  const double stall = stalls_.observe(ros::WallTime::now().toSec());
  if (stall > 0.0) {
    ++stallsTotal_;
    stalledSecondsTotal_ += stall;
    ROS_WARN(
        "recorder: episode %u: nothing arrived on %s for %.2f s before step %u (a stall: "
        "counted; steps are missing only if their numbers are)",
        episodeId_, topic.c_str(), stall, msg.step);
  }
  const double free = freeBytes(params_.directory);
  if (free >= 0.0 && free < params_.stopFreeBytes) {
    char text[256];
    std::snprintf(text, sizeof(text),
                  "the disk is nearly full (%.2f MiB free on %s, below "
                  "~stop_free_bytes %.2f MiB)",
                  mib(free), params_.directory.c_str(), mib(params_.stopFreeBytes));
    closeEarly(text, false);
    return;
  }
  try {
    writer_.write(msg, received.isZero() ? ros::Time::now() : received);
    ++steps_;
    ++messagesPerTopic_[topic];
  } catch (const std::exception& e) {
    closeEarly(std::string("writing the bag failed: ") + e.what(), true);
  }
}

void EpisodeRecorder::closeEarly(const std::string& reason, bool bagDamaged) {
  reserve_.release();  // room for the index and the metadata
  const uint32_t episode = episodeId_;
  std::string closeError;
  if (!bagDamaged) {
    try {
      earlyBag_ = finish(false, "incomplete: " + reason);
      earlyKept_ = true;
      ROS_ERROR(
          "recorder: episode %u closed early: %s; %s holds its %ld steps and is marked "
          "incomplete; the recorder refuses new episodes until there is room again",
          episode, reason.c_str(), earlyBag_.c_str(), steps_);
    } catch (const std::exception& e) {
      closeError = std::string(", and closing the bag failed too: ") + e.what();
      bagDamaged = true;
    }
  }
  if (bagDamaged) {
    // A failed write leaves rosbag's chunk half written: closing it would index records that
    // are not there. What reached the disk is recovered by a reindex, as after a crash.
    recording_ = false;
    earlyKept_ = false;
    earlyBag_ = writer_.abandon();
    ROS_ERROR(
        "recorder: episode %u: %s%s; what was written stays in %s, unindexed: recover it "
        "with synil_convert --reindex %s",
        episode, reason.c_str(), closeError.c_str(), earlyBag_.c_str(), earlyBag_.c_str());
  }
  haveEarly_ = true;
  earlyReason_ = reason;
  lastProblem_ = "episode " + std::to_string(episode) + " closed early: " + reason;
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

std::string EpisodeRecorder::finish(bool taskSuccess, const std::string& mark) {
  const long dropped = droppedSoFar();
  if (paired_) totalDropped_ += dropped;
  metadata_.task_success = taskSuccess;
  metadata_.steps = static_cast<uint32_t>(steps_);
  metadata_.dropped = static_cast<uint32_t>(dropped);
  metadata_.stop_time = ros::Time::now();
  metadata_.final_state = finalState_;
  if (!mark.empty()) metadata_.task += metadata_.task.empty() ? mark : " (" + mark + ")";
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
  if (!recording_ && haveEarly_) {
    haveEarly_ = false;
    res.kept = earlyKept_;
    res.bag_path = earlyBag_;
    res.steps = static_cast<uint32_t>(steps_);
    res.dropped = static_cast<uint32_t>(droppedSoFar());
    res.message = "episode " + std::to_string(episodeId_) + " was closed early (" + earlyReason_ +
                  "): " + std::to_string(steps_) + " steps in " + earlyBag_ +
                  (earlyKept_ ? "" : ", unindexed: recover it with synil_convert --reindex");
    return true;
  }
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
      res.bag_path = finish(req.task_success, "");
      res.kept = true;
      res.message = "episode " + std::to_string(episodeId_) + ": " + std::to_string(steps_) +
                    " steps, " + std::to_string(dropped) + " dropped, " +
                    std::to_string(stalls_.stalls().count) + " stall(s), " +
                    std::to_string(rejectedInEpisode_) + " malformed message(s) refused, " +
                    std::to_string(outagesInEpisode_) + " master outage(s), " + res.bag_path;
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
    const std::string path = finish(false, "interrupted");
    ROS_WARN("recorder: shutdown during episode %u: closed %s (%ld steps)", episodeId_,
             path.c_str(), steps_);
  } catch (const std::exception& e) {
    ROS_ERROR("recorder: could not close the bag on shutdown: %s", e.what());
  }
}

}  // namespace synil
