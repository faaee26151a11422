// synil_doctor's loader (doctor_input.h): bag by bag, keeping what the reader noticed.
#include "synil/eval/doctor_input.h"

#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <algorithm>
#include <filesystem>
#include <map>

#include "synil/core/errors.h"
#include "synil/data/bag_io.h"
#include "synil/data/lerobot_io.h"

namespace synil {
namespace {

bool endsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string episodeName(const std::string& path) {
  std::string name = std::filesystem::path(path).filename().string();
  for (const char* suffix : {".bag.active", ".bag"})
    if (endsWith(name, suffix)) return name.substr(0, name.size() - std::string(suffix).size());
  return name;
}

// The header stamp of every StateAction step (the record time when the stamp is 0), in step
// order, the first message of a repeated step kept (as readSynilBag does).
std::vector<double> stepStamps(const std::string& path, const std::string& topic) {
  rosbag::Bag bag(path, rosbag::bagmode::Read);
  std::map<long, double> bySteps;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(topic))) {
    auto msg = m.instantiate<synil::StateAction>();
    if (!msg) continue;
    const ros::Time t = msg->header.stamp.isZero() ? m.getTime() : msg->header.stamp;
    bySteps.emplace(static_cast<long>(msg->step), t.toSec());
  }
  std::vector<double> stamps;
  for (const auto& [step, t] : bySteps) stamps.push_back(t);
  return stamps;
}

void readBag(const std::string& path, DoctorInput& in) {
  BagReadReport report;
  Episode e;
  std::vector<double> stamps;
  try {
    e = readSynilBag(path, &report);
    stamps = stepStamps(path, report.stateActionTopic);
  } catch (const std::exception& error) {  // InputError, or rosbag's on a damaged chunk
    in.unreadable.push_back({path, episodeName(path), error.what()});
    return;
  }
  Dataset& d = in.data;
  if (d.episodes.empty() && in.evidence.empty()) {
    d.stateDim = static_cast<int>(e.states.cols());
    d.actionDim = static_cast<int>(e.actions.cols());
  } else if (e.states.cols() != d.stateDim || e.actions.cols() != d.actionDim) {
    in.unreadable.push_back(
        {path, e.name,
         std::to_string(e.states.cols()) + " state and " + std::to_string(e.actions.cols()) +
             " action dimensions, the dataset's first bag has " + std::to_string(d.stateDim) +
             " and " + std::to_string(d.actionDim)});
    return;
  }
  EpisodeEvidence ev;
  ev.source = path;
  ev.synilBag = true;
  ev.hasMetadata = report.hasMetadata;
  ev.metadataSteps = report.metadataSteps;
  ev.stepGaps = report.stepGaps;
  ev.duplicateSteps = report.duplicateSteps;
  ev.firstStep = report.firstStep;
  if (static_cast<long>(stamps.size()) == e.steps()) ev.stamps = std::move(stamps);
  in.warnings.insert(in.warnings.end(), report.warnings.begin(), report.warnings.end());
  d.episodes.push_back(std::move(e));
  in.evidence.push_back(std::move(ev));
}

}  // namespace

DoctorInput loadDoctorInput(const std::string& path, const DatasetLoadOptions& options) {
  namespace fs = std::filesystem;
  const bool directory = fs::is_directory(path);
  const bool bagFile = endsWith(path, ".bag") || endsWith(path, ".bag.active");
  const bool synilBags =
      options.format == DatasetFormat::kSynilBags ||
      (options.format == DatasetFormat::kAuto && options.topicsConfig.empty() &&
       (directory || bagFile)) ||
      (options.format == DatasetFormat::kStateActionBag && options.topicsConfig.empty());
  DoctorInput in;
  if (options.format == DatasetFormat::kLerobot ||
      (options.format == DatasetFormat::kAuto && isLerobotDataset(path))) {
    // LeRobot's time stamps feed the timing checks and its frame_index the step-number checks
    // (as a bag's step numbers: a jump is missing frames, a repeat a duplicate, a start above 0 a
    // late start); each episode's source is its data file.
    LerobotDataset lerobot = readLerobotDataset(path, LerobotReadOptions{options.obsKeys});
    in.data = std::move(lerobot.data);
    for (size_t i = 0; i < in.data.episodes.size(); ++i) {
      EpisodeEvidence ev;
      ev.source = (fs::path(path) / lerobot.files[i]).string();
      ev.stamps = std::move(lerobot.timestamps[i]);
      const std::vector<long>& frames = lerobot.frameIndices[i];
      if (!frames.empty()) ev.firstStep = frames.front();
      for (size_t t = 1; t < frames.size(); ++t) {
        const long step = frames[t] - frames[t - 1];
        if (step == 0) ++ev.duplicateSteps;
        if (step > 1) ev.stepGaps += step - 1;
      }
      in.evidence.push_back(std::move(ev));
    }
    return in;
  }
  if (!synilBags) {
    in.data = loadDataset(path, options);
    for (size_t i = 0; i < in.data.episodes.size(); ++i) in.evidence.push_back({});
    for (EpisodeEvidence& ev : in.evidence) ev.source = path;
    return in;
  }
  std::vector<std::string> bags;
  if (directory) {
    for (const fs::directory_entry& entry : fs::directory_iterator(path)) {
      const std::string name = entry.path().string();
      if (endsWith(name, ".bag") || endsWith(name, std::string(".bag") + kActiveSuffix))
        bags.push_back(name);
    }
    std::sort(bags.begin(), bags.end(), bagNameLess);
    if (bags.empty()) throw InputError(path + ": no *.bag files in the directory");
  } else {
    if (!fs::exists(path)) throw InputError(path + ": cannot open (no such file)");
    bags.push_back(path);
  }
  for (const std::string& bag : bags) {
    if (endsWith(bag, kActiveSuffix))
      in.unreadable.push_back({bag, episodeName(bag),
                               "an unfinished recording (not closed: a crash or a running "
                               "recorder); recover it with: synil_convert --reindex " +
                                   bag});
    else
      readBag(bag, in);
  }
  for (int i = 0; i < in.data.stateDim; ++i) in.data.stateNames.push_back("s_" + std::to_string(i));
  for (int i = 0; i < in.data.actionDim; ++i)
    in.data.actionNames.push_back("a_" + std::to_string(i));
  return in;
}

}  // namespace synil
