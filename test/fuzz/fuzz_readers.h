// The readers under fuzzing, by target name: the libFuzzer targets and the regression test
// (test_fuzz_regressions) run the same functions, so a crash input kept in
// test/fuzz/regressions/<target>/ is replayed against exactly what was fuzzed.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "synil/data/bag_io.h"
#include "synil/data/dataset_io.h"
#include "synil/data/ros_conversions.h"
#include "synil/io/csv_io.h"
#include "synil/pipeline/pipeline_profile.h"
#ifdef SYNIL_FUZZ_TARGET
#include "../../src/io/hdf5_direct.h"
#include "../../src/io/isolated_read.h"
#endif

namespace synil_fuzz {

// The public HDF5 readers run libhdf5 in a child process whose coverage the fuzzer cannot see;
// the fuzz target also runs them in its own process so that it sees them (libhdf5's own reads
// of a damaged file are suppressed in test/fuzz/asan.supp: they are what the child is for). The
// regression test replays only the public path, as users run it.
inline void readHdf5InProcess(const std::string& path) {
#ifdef SYNIL_FUZZ_TARGET
  // A damaged heap can keep libhdf5 busy for minutes (regressions/hdf5/vlen_read_loops.hdf5):
  // users get the reader's limit (an error after 30 s), the fuzzer, whose per-input timeout is
  // 10 s, a shorter one.
  static const bool capped = (synil::detail::capIsolatedReadTime(2.0), true);
  (void)capped;
  try {
    if (!synil::hasHdf5Signature(path)) return;
    switch (synil::detail::detectHdf5LayoutDirect(path)) {
      case synil::Hdf5Layout::kRobomimic:
        synil::detail::robomimicObsKeysDirect(path);
        synil::detail::readRobomimicHdf5Direct(path, {});
        break;
      case synil::Hdf5Layout::kD4rl:
        synil::detail::readD4rlHdf5Direct(path);
        break;
      default:
        break;
    }
  } catch (const synil::InputError&) {
  }
#else
  (void)path;
#endif
}

struct FuzzedReader {
  std::string target;     // fuzz_<target>, and the folder name of its seeds and regressions
  std::string extension;  // of the file the input is written to
  std::function<void(const std::string& path)> read;
};

inline const std::vector<FuzzedReader>& fuzzedReaders() {
  static const std::vector<FuzzedReader> readers = {
      {"csv", ".csv",
       // A demonstration table, else a window-scores table: both CSV readers see every input.
       [](const std::string& path) {
         try {
           synil::readDemonstrationCsv(path);
         } catch (const synil::InputError&) {
           synil::readWindowScoresCsv(path);
         }
       }},
      {"bag", ".bag", [](const std::string& path) { synil::readSynilBag(path); }},
      // By content, as every tool loads data: HDF5 (robomimic, D4RL) and whatever else it is.
      {"hdf5", ".hdf5",
       [](const std::string& path) {
         readHdf5InProcess(path);
         synil::loadDataset(path);
       }},
      {"profile", ".yaml", [](const std::string& path) { synil::loadPipelineProfile(path); }},
      {"topics", ".yaml", [](const std::string& path) { synil::loadTopicsConfig(path); }},
  };
  return readers;
}

inline const FuzzedReader& fuzzedReader(const std::string& target) {
  for (const FuzzedReader& reader : fuzzedReaders())
    if (reader.target == target) return reader;
  throw std::invalid_argument("no fuzzed reader '" + target + "'");
}

}  // namespace synil_fuzz
