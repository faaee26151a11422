// The recorder node's object: one bag per episode (SynilBagWriter), started and stopped by
// services, with dropped messages detected (gaps in `step`) and counted per topic.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <topic_tools/shape_shifter.h>

#include <map>
#include <memory>
#include <mutex>

#include "synil/ArmObservation.h"
#include "synil/StartEpisode.h"
#include "synil/StateAction.h"
#include "synil/StopEpisode.h"
#include "synil/data/bag_io.h"
#include "synil/ros/paired_source.h"

namespace synil {

struct RecorderParams {
  std::string directory;
  BagCompression compression = BagCompression::kNone;
  std::string stateActionTopic = "arm/state_action";
  std::string topicsConfig;  // non-empty: real-robot input paired from config/topics.yaml
  std::vector<std::string> extraTopics;
  std::string finalStateTopic = "arm/observation";  // synil/ArmObservation; empty: none
  double minFreeBytes = 1024.0 * 1024.0 * 1024.0;   // refuse to start below this
  double drainSeconds = 0.05;   // on stop: wait until the stream has been quiet this long
  double endStepTimeout = 2.0;  // on stop with end_step: wait this long for the last steps
  int queueSize = 5000;
  // rosbag chunk threshold [KiB]: what a crash (kill -9) can lose is at most the chunk in progress.
  int chunkKb = 768;
};

// Reads the recorder's private parameters once; throws InputError naming the first bad one.
RecorderParams readRecorderParams(const ros::NodeHandle& pnh);

class EpisodeRecorder {
 public:
  EpisodeRecorder(ros::NodeHandle& nh, const RecorderParams& params);
  // Closes an episode in progress (SIGINT/SIGTERM): the bag is kept, indexed and marked unfinished.
  void closeOnShutdown();

 private:
  bool onStart(synil::StartEpisode::Request& req, synil::StartEpisode::Response& res);
  bool onStop(synil::StopEpisode::Request& req, synil::StopEpisode::Response& res);
  void onStateAction(const synil::StateAction& msg, const ros::Time& received);
  void onExtra(const std::string& topic, const topic_tools::ShapeShifter::ConstPtr& msg);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);
  std::string finish(bool taskSuccess, bool interrupted);  // closes with metadata; caller locks
  // Dropped messages of the episode so far; with paired input, the ticks skipped for a stale or
  // missing input since the episode started (per input topic).
  long droppedSoFar();
  void waitForQuietStream();
  // Waits until the step before `endStep` has arrived (or the timeout); counts the rest dropped.
  void waitForEndStep(long endStep);

  RecorderParams params_;
  std::mutex mutex_;
  SynilBagWriter writer_;
  std::unique_ptr<PairedStateActionSource> paired_;
  ros::Publisher pairedPub_;  // real-robot input: the paired stream, for the scoring node
  ros::Subscriber stateActionSub_, finalStateSub_;
  std::vector<ros::Subscriber> extraSubs_;
  diagnostic_updater::Updater updater_;
  ros::SteadyTimer diagnosticsTimer_;
  // The services run on a queue and a thread of their own: StopEpisode waits for the last steps
  // to arrive, and a wait on a thread that also delivers messages would hold up the very steps
  // it waits for (a nodelet manager hands each worker thread its own share of the callbacks).
  // Declared in this order so that the thread stops first, then the services, then the queue.
  ros::CallbackQueue serviceQueue_;
  ros::ServiceServer startService_, stopService_;
  std::unique_ptr<ros::AsyncSpinner> serviceSpinner_;

  // The episode being recorded.
  bool recording_ = false;
  uint32_t episodeId_ = 0;
  synil::EpisodeMetadata metadata_;
  bool sourceLocked_ = false;
  uint32_t sourceEpisode_ = 0;  // the arm bridge's episode_id of this recording
  long firstStep_ = 0;          // StartEpisode.first_step: the step the episode begins at; -1 join
  // The source episode streaming when the episode was started (first_step >= 0: its messages
  // belong to the episode before the reset, not to this one).
  bool haveEpisodeAtStart_ = false;
  uint32_t episodeAtStart_ = 0;
  long nextStep_ = 0;
  long steps_ = 0;
  std::map<std::string, long> droppedPerTopic_, messagesPerTopic_;
  std::vector<double> finalState_;
  PairingCounts pairingAtStart_;
  long withoutPoseAtStart_ = 0;  // the source's withoutPose() when the episode started
  ros::WallTime lastMessage_;
  // Totals over the node's life.
  long episodesKept_ = 0, episodesDiscarded_ = 0, outsideEpisode_ = 0, totalDropped_ = 0;
  bool haveLastStopped_ = false;
  uint32_t lastStoppedSource_ = 0;
  bool haveLastSeen_ =
      false;  // the latest source episode seen on the stream, in or out of episodes
  uint32_t lastSeenSource_ = 0;
  std::string lastBag_, lastProblem_;
};

}  // namespace synil
