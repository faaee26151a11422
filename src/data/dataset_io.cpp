#include "synil/dataset_io.h"

#include "synil/csv_io.h"
#include "synil/errors.h"

namespace synil {

DatasetFormat parseDatasetFormat(const std::string& text) {
  if (text == "auto") return DatasetFormat::kAuto;
  if (text == "csv") return DatasetFormat::kCsv;
  if (text == "bags") return DatasetFormat::kSynilBags;
  if (text == "bag") return DatasetFormat::kStateActionBag;
  if (text == "robomimic") return DatasetFormat::kRobomimicHdf5;
  if (text == "d4rl") return DatasetFormat::kD4rlHdf5;
  throw InputError("unknown dataset format '" + text + "' (auto, csv, bags, bag, robomimic, d4rl)");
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
  }
  return "?";
}

Dataset loadDataset(const std::string& path, const DatasetLoadOptions& options) {
  DatasetFormat format = options.format;
  if (format == DatasetFormat::kAuto) format = DatasetFormat::kCsv;  // bags/HDF5: recorder issue
  if (format != DatasetFormat::kCsv)
    throw InputError(path + ": format '" + datasetFormatName(format) +
                     "' is not supported by this build");
  return readDemonstrationCsv(path);
}

}  // namespace synil
