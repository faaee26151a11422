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
#include "synil/core/disk_space.h"
#include "synil/core/sample_check.h"
#include "synil/core/stream_gaps.h"
#include "synil/data/bag_io.h"
#include "synil/ros/master_watch.h"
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
  // A pause of the stream longer than this [s] during an episode is counted as a stall (no step
  // is missing: the source froze, e.g. SIGSTOP or a busy machine).
  double stallSeconds = 0.5;
  // During an episode: below this many free bytes the bag is closed early, whole and marked
  // incomplete, before the disk is full.
  double stopFreeBytes = 64.0 * 1024.0 * 1024.0;
  // Held as a file in the directory while an episode records and deleted before an early close,
  // so that a disk filled by someone else still has room for the bag's index and metadata.
  double reserveBytes = 4.0 * 1024.0 * 1024.0;
  // Values per state and action; -1: taken from the first message. Messages of another size
  // (or with NaN/Inf) are dropped and counted, never written.
  int stateDim = -1, actionDim = -1;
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
  // Closes with metadata; `mark` (e.g. "interrupted") is appended to the task. Caller locks.
  std::string finish(bool taskSuccess, const std::string& mark);
  // The episode ends before StopEpisode: the disk is nearly full (the bag is closed whole) or a
  // write failed (`bagDamaged`: the bag is left unindexed for a reindex). Caller locks.
  void closeEarly(const std::string& reason, bool bagDamaged);
  // False for a message of the wrong size or with a non-finite value (counted and logged).
  bool acceptSample(const synil::StateAction& msg);
  void advertiseServices(ros::NodeHandle& serviceNh);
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
  std::unique_ptr<MasterWatch> masterWatch_;  // on serviceQueue_: after the spinner stops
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
  // Checks of the stream and the disk.
  SampleCheck sampleCheck_;
  long rejectedInEpisode_ = 0;
  StreamGapDetector stalls_;  // of the episode being recorded
  long stallsTotal_ = 0;
  double stalledSecondsTotal_ = 0.0;
  long outagesInEpisode_ = 0;
  DiskReserve reserve_;
  // An episode closed early, until its StopEpisode (or the next StartEpisode) reports it.
  bool haveEarly_ = false, earlyKept_ = false;
  std::string earlyBag_, earlyReason_;
};

}  // namespace synil
