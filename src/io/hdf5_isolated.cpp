// hdf5_io.h's readers: each runs libhdf5 on the file in a forked child (isolated_read.h), so a
// damaged file that makes libhdf5 crash, read freed memory or loop is a named InputError and not
// the end of the tool. The child's own InputErrors (a missing key, mismatched lengths) come back
// as they are; the dataset comes back through a pipe, bit for bit (dataset_bytes.h).
#include <functional>

#include "dataset_bytes.h"
#include "hdf5_direct.h"
#include "isolated_read.h"
#include "synil/core/errors.h"
#include "synil/io/hdf5_io.h"

namespace synil {
namespace {

// A whole file's read: far longer than any string read, still an end to a read that loops.
constexpr double kFileReadTimeLimitSeconds = 600.0;

std::string isolatedRead(const std::string& path, const std::function<std::string()>& work) {
  const detail::IsolatedResult r = detail::runIsolated(work, kFileReadTimeLimitSeconds);
  if (r.outcome == detail::IsolatedResult::kInputError) throw InputError(r.bytes);
  if (r.outcome != detail::IsolatedResult::kOk)
    throw InputError(path + ": libhdf5 could not read this file (" + r.why +
                     "); it is damaged or not an HDF5 file synil can read");
  return r.bytes;
}

}  // namespace

Dataset readRobomimicHdf5(const std::string& path, const RobomimicReadOptions& options) {
  return detail::datasetFromBytes(isolatedRead(path, [&] {
    return detail::datasetToBytes(detail::readRobomimicHdf5Direct(path, options));
  }));
}

std::vector<std::string> robomimicObsKeys(const std::string& path) {
  std::vector<std::string> keys;
  if (!detail::stringsFromBytes(
          isolatedRead(
              path, [&] { return detail::stringsToBytes(detail::robomimicObsKeysDirect(path)); }),
          &keys))
    throw InputError(path + ": the obs-key listing came back truncated");
  return keys;
}

Dataset readD4rlHdf5(const std::string& path) {
  return detail::datasetFromBytes(
      isolatedRead(path, [&] { return detail::datasetToBytes(detail::readD4rlHdf5Direct(path)); }));
}

Hdf5Layout detectHdf5Layout(const std::string& path) {
  if (!hasHdf5Signature(path)) return Hdf5Layout::kNotHdf5;
  const std::string layout = isolatedRead(path, [&] {
    return std::string(1, static_cast<char>(detail::detectHdf5LayoutDirect(path)));
  });
  if (layout.size() != 1) throw InputError(path + ": libhdf5 returned no layout");
  return static_cast<Hdf5Layout>(layout[0]);
}

}  // namespace synil
