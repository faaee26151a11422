// SynilBagWriter and writeSynilBags: the synil bag layout (bag_io.h) on disk.
#include <fcntl.h>
#include <rosbag/bag.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "bag_common.h"
#include "synil/core/errors.h"
#include "synil/core/file_name.h"
#include "synil/core/version.h"
#include "synil/data/bag_io.h"

namespace synil {
namespace bag_detail {

void renameNoReplace(const std::string& from, const std::string& to) {
  // link() fails with EEXIST instead of replacing, unlike rename(); both are atomic.
  if (::link(from.c_str(), to.c_str()) != 0) {
    if (errno == EEXIST) throw InputError(to + ": already exists, not overwriting it");
    // Filesystems without hard links: check, then rename (a small window, documented).
    struct stat st;
    if (::stat(to.c_str(), &st) == 0) throw InputError(to + ": already exists, not overwriting it");
    if (std::rename(from.c_str(), to.c_str()) != 0)
      throw std::runtime_error("cannot rename " + from + " to " + to + ": " + std::strerror(errno));
    return;
  }
  ::unlink(from.c_str());
}

bool endsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string stem(const std::string& path, const std::string& suffix) {
  const size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  if (endsWith(name, suffix)) name.resize(name.size() - suffix.size());
  return name;
}

}  // namespace bag_detail

namespace {

bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

std::string sanitizedName(const std::string& name) { return fileSafeName(name, "episode"); }

}  // namespace

BagCompression parseBagCompression(const std::string& text) {
  if (text == "none") return BagCompression::kNone;
  if (text == "lz4") return BagCompression::kLz4;
  throw InputError("unknown bag compression '" + text + "' (none, lz4)");
}

SynilBagWriter::SynilBagWriter() = default;

SynilBagWriter::~SynilBagWriter() {
  if (!isOpen()) return;
  try {
    bag_->close();  // indexed, but without metadata: stays NAME.bag.active
  } catch (...) {
  }
}

bool SynilBagWriter::isOpen() const { return bag_ && bag_->isOpen(); }

void SynilBagWriter::open(const std::string& dir, const std::string& baseName,
                          BagCompression compression, const std::string& topic,
                          uint32_t chunkBytes) {
  if (chunkBytes == 0) throw std::invalid_argument("SynilBagWriter::open: chunkBytes is 0");
  if (isOpen()) throw std::logic_error("SynilBagWriter::open: " + activePath_ + " is still open");
  if (baseName.empty() || baseName.find('/') != std::string::npos)
    throw InputError("bag base name '" + baseName + "' must be non-empty and without '/'");
  const std::string prefix = (dir.empty() ? std::string(".") : dir) + "/" + baseName;
  finalPath_ = prefix + ".bag";
  activePath_ = finalPath_ + kActiveSuffix;
  if (exists(finalPath_)) throw InputError(finalPath_ + ": already exists, not overwriting it");
  if (exists(activePath_))
    throw InputError(activePath_ +
                     ": already exists (an unfinished recording?), not overwriting it; recover "
                     "it with: synil_convert --reindex " +
                     activePath_);
  // O_EXCL: of two writers racing for the same name, exactly one gets it.
  const int fd = ::open(activePath_.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) {
    if (errno == EEXIST) throw InputError(activePath_ + ": already exists, not overwriting it");
    throw std::runtime_error(activePath_ + ": cannot create the bag: " + std::strerror(errno));
  }
  ::close(fd);
  auto bag = std::make_unique<rosbag::Bag>();
  try {
    bag->open(activePath_, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& e) {
    ::unlink(activePath_.c_str());
    throw std::runtime_error(activePath_ + ": cannot create the bag: " + e.what());
  }
  bag->setCompression(compression == BagCompression::kLz4 ? rosbag::compression::LZ4
                                                          : rosbag::compression::Uncompressed);
  bag->setChunkThreshold(chunkBytes);
  bag_ = std::move(bag);
  topic_ = topic;
  messages_ = 0;
}

void SynilBagWriter::write(const synil::StateAction& msg, const ros::Time& time) {
  if (!isOpen()) throw std::logic_error("SynilBagWriter::write: no bag is open");
  bag_->write(topic_, time, msg);
  ++messages_;
}

rosbag::Bag& SynilBagWriter::bag() {
  if (!isOpen()) throw std::logic_error("SynilBagWriter::bag: no bag is open");
  return *bag_;
}

std::string SynilBagWriter::close(const synil::EpisodeMetadata& metadata) {
  if (!isOpen()) throw std::logic_error("SynilBagWriter::close: no bag is open");
  synil::EpisodeMetadata m = metadata;
  if (m.state_action_topic.empty()) m.state_action_topic = topic_;
  ros::Time stamp = m.stop_time;
  if (stamp < ros::TIME_MIN) stamp = ros::TIME_MIN;
  bag_->write(kMetadataTopic, stamp, m);
  bag_->close();
  bag_.reset();
  bag_detail::renameNoReplace(activePath_, finalPath_);
  return finalPath_;
}

void SynilBagWriter::discard() {
  if (!isOpen()) throw std::logic_error("SynilBagWriter::discard: no bag is open");
  bag_->close();
  bag_.reset();
  if (std::remove(activePath_.c_str()) != 0)
    throw std::runtime_error(activePath_ + ": cannot delete: " + std::strerror(errno));
}

std::string SynilBagWriter::abandon() {
  if (bag_) {
    try {
      bag_->close();
    } catch (...) {
      // Whatever reached the disk stays there; the reindex recovers the completed chunks.
    }
    bag_.reset();
  }
  return activePath_;
}

synil::EpisodeMetadata metadataFromEpisode(const Episode& episode) {
  synil::EpisodeMetadata m;
  m.operator_id = episode.info.operatorId;
  m.tier = episode.info.tier;
  m.task = episode.info.task;
  m.seed = episode.info.seed;
  m.task_success = episode.info.success;
  m.steps = static_cast<uint32_t>(episode.steps());
  m.dropped = static_cast<uint32_t>(episode.info.dropped);
  m.synil_version = kSynilVersion;
  m.git_hash = kSynilGitHash;
  m.final_state.assign(episode.finalState.data(),
                       episode.finalState.data() + episode.finalState.size());
  return m;
}

std::vector<std::string> writeSynilBags(const std::string& dir, const Dataset& dataset,
                                        BagCompression compression) {
  if (::mkdir(dir.c_str(), 0777) != 0 && errno != EEXIST)
    throw std::runtime_error(dir + ": cannot create the directory: " + std::strerror(errno));
  std::vector<std::string> names;
  for (const Episode& e : dataset.episodes) {
    std::string name = sanitizedName(e.name);
    // Two episodes whose names sanitise alike get a numeric suffix.
    for (int k = 1; std::find(names.begin(), names.end(), name) != names.end(); ++k)
      name = sanitizedName(e.name) + "_" + std::to_string(k);
    const std::string path = dir + "/" + name + ".bag";
    if (exists(path) || exists(path + kActiveSuffix))
      throw InputError(path + ": already exists, not overwriting it (nothing was written)");
    names.push_back(name);
  }
  std::vector<std::string> written;
  constexpr double kPeriod = 0.05;  // synthetic 20 Hz record times, from t = 1 s
  for (size_t i = 0; i < dataset.episodes.size(); ++i) {
    const Episode& e = dataset.episodes[i];
    SynilBagWriter writer;
    writer.open(dir, names[i], compression);
    synil::StateAction msg;
    msg.episode_id = static_cast<uint32_t>(i);
    msg.state.resize(e.states.cols());
    msg.action.resize(e.actions.cols());
    for (long t = 0; t < e.steps(); ++t) {
      const ros::Time time(1.0 + kPeriod * static_cast<double>(t));
      msg.header.stamp = time;
      msg.header.seq = static_cast<uint32_t>(t);
      msg.step = static_cast<uint32_t>(t);
      for (long d = 0; d < e.states.cols(); ++d) msg.state[d] = e.states(t, d);
      for (long d = 0; d < e.actions.cols(); ++d) msg.action[d] = e.actions(t, d);
      writer.write(msg, time);
    }
    synil::EpisodeMetadata m = metadataFromEpisode(e);
    m.episode_id = static_cast<uint32_t>(i);
    m.start_time = ros::Time(1.0);
    m.stop_time = ros::Time(1.0 + kPeriod * static_cast<double>(e.steps()));
    written.push_back(writer.close(m));
  }
  return written;
}

}  // namespace synil
