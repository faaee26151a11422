// The input options every tool that reads a dataset shares: --format, --obs-keys, --filter-key,
// --topics (their meaning: include/synil/data/dataset_io.h).
#pragma once

#include <string>

#include "synil/cli/command_line.h"
#include "synil/data/dataset_io.h"

namespace synil {

// True when `args` is at one of these options (and takes it into `load`). Repeated --obs-keys
// add up, so a long key list can be split over several flags.
inline bool parseDatasetLoadOption(CommandLine& args, DatasetLoadOptions& load) {
  if (args.is("--format"))
    load.format = parseDatasetFormat(args.value());
  else if (args.is("--filter-key"))
    load.filterKey = args.value();
  else if (args.is("--topics"))
    load.topicsConfig = args.value();
  else if (args.is("--obs-keys")) {
    for (const std::string& key : commaList(args.value())) load.obsKeys.push_back(key);
  } else
    return false;
  return true;
}

}  // namespace synil
