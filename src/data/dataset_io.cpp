#include "synil/data/dataset_io.h"

#include <sys/stat.h>

#include <cstring>
#include <fstream>
#include <iostream>

#include "synil/core/errors.h"
#include "synil/data/bag_io.h"
#include "synil/data/lerobot_io.h"
#include "synil/io/csv_io.h"
#include "synil/io/hdf5_io.h"

namespace synil {
namespace {

bool isDirectory(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool hasRosbagSignature(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[12] = {};
  return in.read(magic, 12) && std::memcmp(magic, "#ROSBAG V2.0", 12) == 0;
}

// By content: a directory with meta/info.json → LeRobot; another directory → synil bags; rosbag
// signature → one bag (synil if it has a StateAction topic or no topics config is given, else
// real-robot topics); HDF5 signature → robomimic if it has a `data` group, D4RL if it has
// `observations`; anything else → CSV.
DatasetFormat detectFormat(const std::string& path, const DatasetLoadOptions& options) {
  if (isLerobotDataset(path)) return DatasetFormat::kLerobot;
  if (isDirectory(path)) return DatasetFormat::kSynilBags;
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) throw InputError(path + ": cannot open (no such file)");
  if (hasRosbagSignature(path)) {
    if (!options.topicsConfig.empty()) return DatasetFormat::kStateActionBag;
    return DatasetFormat::kSynilBags;
  }
  switch (detectHdf5Layout(path)) {
    case Hdf5Layout::kRobomimic:
      return DatasetFormat::kRobomimicHdf5;
    case Hdf5Layout::kD4rl:
      return DatasetFormat::kD4rlHdf5;
    case Hdf5Layout::kUnknown:
      throw InputError(path +
                       ": an HDF5 file with neither a 'data' group (robomimic) nor an "
                       "'observations' dataset (D4RL)");
    case Hdf5Layout::kNotHdf5:
      break;
  }
  return DatasetFormat::kCsv;
}

void printWarnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) std::cerr << "warning: " << w << "\n";
}

}  // namespace

DatasetFormat parseDatasetFormat(const std::string& text) {
  if (text == "auto") return DatasetFormat::kAuto;
  if (text == "csv") return DatasetFormat::kCsv;
  if (text == "bags") return DatasetFormat::kSynilBags;
  if (text == "bag") return DatasetFormat::kStateActionBag;
  if (text == "robomimic") return DatasetFormat::kRobomimicHdf5;
  if (text == "d4rl") return DatasetFormat::kD4rlHdf5;
  if (text == "lerobot") return DatasetFormat::kLerobot;
  throw InputError("unknown dataset format '" + text +
                   "' (auto, csv, bags, bag, robomimic, d4rl, lerobot)");
}

std::string datasetFormatName(DatasetFormat format) {
  switch (format) {
    case DatasetFormat::kAuto:
      return "auto";
    case DatasetFormat::kCsv:
      return "csv";
    case DatasetFormat::kSynilBags:
      return "bags";
    case DatasetFormat::kStateActionBag:
      return "bag";
    case DatasetFormat::kRobomimicHdf5:
      return "robomimic";
    case DatasetFormat::kD4rlHdf5:
      return "d4rl";
    case DatasetFormat::kLerobot:
      return "lerobot";
  }
  return "?";
}

Dataset loadDataset(const std::string& path, const DatasetLoadOptions& options) {
  const DatasetFormat format =
      options.format == DatasetFormat::kAuto ? detectFormat(path, options) : options.format;
  const bool robomimic = format == DatasetFormat::kRobomimicHdf5;
  const bool lerobot = format == DatasetFormat::kLerobot;
  if (!robomimic && !options.filterKey.empty())
    throw InputError(path + ": --filter-key applies to robomimic HDF5 only (this is " +
                     datasetFormatName(format) + ")");
  if (!robomimic && !lerobot && !options.obsKeys.empty())
    throw InputError(path + ": --obs-keys applies to robomimic HDF5 and LeRobot only (this is " +
                     datasetFormatName(format) + ")");
  std::vector<std::string> warnings;
  Dataset dataset;
  switch (format) {
    case DatasetFormat::kCsv:
      return readDemonstrationCsv(path);
    case DatasetFormat::kSynilBags:
      dataset = isDirectory(path) ? readSynilBagDirectory(path, &warnings)
                                  : readSynilBags({path}, &warnings);
      break;
    case DatasetFormat::kStateActionBag:
      // "bag": one bag file; real-robot topics if a topics config is given, else a synil bag.
      if (options.topicsConfig.empty())
        dataset = readSynilBags({path}, &warnings);
      else
        dataset = readStateActionBag(path, options.topicsConfig, nullptr, &warnings);
      break;
    case DatasetFormat::kRobomimicHdf5:
      dataset = readRobomimicHdf5(path, RobomimicReadOptions{options.obsKeys, options.filterKey});
      break;
    case DatasetFormat::kD4rlHdf5:
      dataset = readD4rlHdf5(path);
      break;
    case DatasetFormat::kLerobot:
      dataset = readLerobotDataset(path, LerobotReadOptions{options.obsKeys}).data;
      break;
    case DatasetFormat::kAuto:
      break;
  }
  printWarnings(warnings);
  return dataset;
}

}  // namespace synil
