// Episodes in rosbag files (rosbag C++ API; no node handle, no master).
//
// Synil bag layout (one bag per episode, what the recorder writes):
//   - synil/StateAction messages on one topic (default /arm/state_action), `step` = 0, 1, 2, …;
//   - ONE synil/EpisodeMetadata message on kMetadataTopic, written at close, so the bag is
//     self-describing (operator, tier, task, seed, success, steps, dropped, final state, …).
// A bag being written is NAME.bag.active; it becomes NAME.bag only when closed with its metadata.
#pragma once

#include <ros/time.h>

#include <memory>
#include <string>
#include <vector>

#include "synil/EpisodeMetadata.h"
#include "synil/StateAction.h"
#include "synil/core/dataset.h"
#include "synil/core/topic_pairing.h"
#include "synil/data/ros_conversions.h"

namespace rosbag {
class Bag;
}

namespace synil {

constexpr const char* kMetadataTopic = "/synil/episode_metadata";
constexpr const char* kDefaultStateActionTopic = "/arm/state_action";
constexpr const char* kActiveSuffix = ".active";  // NAME.bag.active while recording

enum class BagCompression { kNone, kLz4 };
BagCompression parseBagCompression(const std::string& text);  // "none" | "lz4"; else InputError

// Writes one synil bag. Not thread-safe (the caller serialises calls); no ROS node needed.
// rosbag's own default chunk threshold (768 KiB).
constexpr uint32_t kDefaultChunkBytes = 768 * 1024;

class SynilBagWriter {
 public:
  SynilBagWriter();
  // An open writer is closed without metadata and LEFT as NAME.bag.active (data is never thrown
  // away implicitly; synil_convert --reindex / rename recovers it).
  ~SynilBagWriter();
  SynilBagWriter(const SynilBagWriter&) = delete;
  SynilBagWriter& operator=(const SynilBagWriter&) = delete;

  // Creates DIR/BASE.bag.active. Throws InputError naming the file if DIR/BASE.bag or
  // DIR/BASE.bag.active already exists (never overwrites), std::runtime_error if it cannot be
  // created. `topic` is the StateAction topic (recorded in the metadata's state_action_topic).
  // `chunkBytes` is rosbag's chunk threshold: a chunk is completed (and reaches the file) once it
  // holds more than this; after a crash, reindexing recovers the completed chunks.
  void open(const std::string& dir, const std::string& baseName,
            BagCompression compression = BagCompression::kNone,
            const std::string& topic = kDefaultStateActionTopic,
            uint32_t chunkBytes = kDefaultChunkBytes);
  bool isOpen() const;
  const std::string& activePath() const { return activePath_; }
  const std::string& finalPath() const { return finalPath_; }
  const std::string& topic() const { return topic_; }
  long messages() const { return messages_; }

  // `time` is the record time (must be >= ros::TIME_MIN, i.e. not 0).
  void write(const synil::StateAction& msg, const ros::Time& time);
  // The underlying bag, for extra topics (e.g. bag().write(topic, time, shapeShifter)).
  rosbag::Bag& bag();

  // Writes `metadata` on kMetadataTopic (state_action_topic is filled in if empty), closes (the bag
  // is indexed), renames BASE.bag.active → BASE.bag without overwriting; returns the final path.
  std::string close(const synil::EpisodeMetadata& metadata);
  // Closes and deletes BASE.bag.active.
  void discard();
  // Gives up a bag that could not be closed (e.g. a full disk): closes what it can, ignoring
  // errors, and leaves BASE.bag.active for synil_convert --reindex. Returns that path.
  std::string abandon();

 private:
  std::unique_ptr<rosbag::Bag> bag_;
  std::string activePath_, finalPath_, topic_;
  long messages_ = 0;
};

// What a reader noticed besides the data.
struct BagReadReport {
  std::string stateActionTopic;
  bool hasMetadata = false;
  long metadataSteps = -1;  // EpisodeMetadata.steps; -1 without metadata
  long firstStep = 0;
  long stepGaps = 0;        // steps missing between consecutive messages (also in info.dropped)
  long duplicateSteps = 0;  // messages with a step already seen (the first one is kept)
  std::vector<std::string> warnings;  // one line each, naming the file
};

// One synil bag → one episode (rows sorted by step). Name = file name without ".bag". The
// metadata, if present, gives info and finalState; without it, info is empty (not an error).
// info.dropped = max(metadata dropped, step gaps). Throws InputError naming the file for an
// unindexed/truncated bag (with the hint `synil_convert --reindex FILE`), a bag without a
// StateAction topic (listing the topics and types found), or inconsistent vector sizes.
Episode readSynilBag(const std::string& path, BagReadReport* report = nullptr);

// The given synil bags as a dataset (dims must agree between episodes).
Dataset readSynilBags(const std::vector<std::string>& paths,
                      std::vector<std::string>* warnings = nullptr);

// Name order with digit runs compared as numbers ("..._9.bag" before "..._10.bag"). For the
// recorder's names (start time, operator, seed) that is the order of recording, whichever bags
// happen to share a second, so a re-collected dataset trains in the same order (same result).
bool bagNameLess(const std::string& a, const std::string& b);

// All DIR/*.bag in bagNameLess order. DIR/*.bag.active files are skipped and reported in
// `warnings` as crash leftovers with the fix `synil_convert --reindex FILE`. InputError if there
// is no *.bag.
Dataset readSynilBagDirectory(const std::string& dir, std::vector<std::string>* warnings = nullptr);

// A generic bag with a state topic and an action topic (config/topics.yaml): one episode paired
// at the configured rate, or one step per state message (rate_hz 0), with the action from its
// topic or derived from the states (topic_pairing.h, ros_conversions.h). info.dropped = skipped
// ticks; the counts per input go to `counts`; a warning names times that cannot drive a
// fixed-rate pairing (zero or backward stamps). InputError listing the topics and types found
// if a topic is absent or has another type.
Dataset readStateActionBag(const std::string& path, const TopicsConfig& config,
                           PairingCounts* counts = nullptr,
                           std::vector<std::string>* warnings = nullptr);
Dataset readStateActionBag(const std::string& path, const std::string& topicsConfigPath,
                           PairingCounts* counts = nullptr,
                           std::vector<std::string>* warnings = nullptr);

// One bag per episode, DIR/<episode name>.bag (characters other than [A-Za-z0-9_.-] become
// '_'), metadata included, steps 0..T-1 at 20 Hz synthetic record times. Existing bags are never
// overwritten (InputError naming the first one, checked before anything is written).
std::vector<std::string> writeSynilBags(const std::string& dir, const Dataset& dataset,
                                        BagCompression compression = BagCompression::kNone);

// Episode ↔ metadata (the fields EpisodeInfo has, plus steps and final state).
synil::EpisodeMetadata metadataFromEpisode(const Episode& episode);

// ---- recovery ----
// NAME.bag.active → NAME.bag; any other NAME.bag → NAME.reindexed.bag.
std::string defaultReindexOutput(const std::string& input);

struct ReindexResult {
  std::string output;
  long messages = 0;      // messages in the recovered bag
  long stateActions = 0;  // of which synil/StateAction
  bool hasMetadata = false;
};

// Recovers what can be recovered from an unindexed or truncated bag into `output` (never
// overwritten; written to a temporary directory beside it and renamed). Uses Debian's
// `/usr/bin/rosbag reindex` (python3-rosbag): the rosbag C++ API cannot reindex. The input is
// not modified. InputError if nothing readable could be recovered.
ReindexResult reindexBag(const std::string& input, const std::string& output);

}  // namespace synil
