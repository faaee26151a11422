// One entry point for every dataset file synil reads: the tools call loadDataset and never care
// which format a path holds.
#pragma once

#include <string>
#include <vector>

#include "synil/core/dataset.h"

namespace synil {

enum class DatasetFormat {
  kAuto,
  kCsv,
  kSynilBags,
  kStateActionBag,
  kRobomimicHdf5,
  kD4rlHdf5,
  kLerobot
};

struct DatasetLoadOptions {
  DatasetFormat format = DatasetFormat::kAuto;  // kAuto: by content (magic bytes, directory)
  // robomimic: obs/<key> concatenated in this order; lerobot: the state features (default
  // observation.state)
  std::vector<std::string> obsKeys;
  std::string filterKey;     // robomimic: only demos listed in mask/<key>
  std::string topicsConfig;  // generic bags: config/topics.yaml pairing
};

// Parses "auto|csv|bags|bag|robomimic|d4rl|lerobot"; throws InputError otherwise.
DatasetFormat parseDatasetFormat(const std::string& text);
std::string datasetFormatName(DatasetFormat format);

// Throws InputError naming the file (and dataset/line/topic) on bad input.
Dataset loadDataset(const std::string& path, const DatasetLoadOptions& options = {});

}  // namespace synil
