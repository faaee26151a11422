// Replays what the fuzz targets found, and damaged copies of their seeds, through the same
// readers: each must answer with a result or a named InputError, never a crash or another
// exception. Runs in the ordinary build (no sanitizers), so it guards the fixes in `make test`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "../../src/io/isolated_read.h"
#include "../fuzz/fuzz_common.h"
#include "../fuzz/fuzz_readers.h"

namespace {

namespace fs = std::filesystem;

std::vector<uint8_t> bytesOf(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<fs::path> filesIn(const fs::path& dir) {
  std::vector<fs::path> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

bool readBytes(const synil_fuzz::FuzzedReader& reader, const std::vector<uint8_t>& bytes) {
  return synil_fuzz::runOnFile(bytes.data(), bytes.size(), reader.extension, reader.read);
}

const fs::path kFuzzDir = SYNIL_FUZZ_DIR;

}  // namespace

// The seeds are valid files of their kind: a reader that rejects one is broken, and a fuzzer
// that starts from rejected seeds explores nothing.
TEST(FuzzRegressions, EverySeedIsAccepted) {
  for (const synil_fuzz::FuzzedReader& reader : synil_fuzz::fuzzedReaders()) {
    const std::vector<fs::path> seeds = filesIn(kFuzzDir / "seeds" / reader.target);
    ASSERT_FALSE(seeds.empty()) << "no seeds for fuzz_" << reader.target;
    for (const fs::path& seed : seeds)
      EXPECT_TRUE(readBytes(reader, bytesOf(seed))) << reader.target << ": " << seed;
  }
}

TEST(FuzzRegressions, KeptCrashInputsGetANamedAnswer) {
  // regressions/hdf5/vlen_read_loops.hdf5 keeps libhdf5 busy for minutes: the reader's
  // 30 s limit is what ends it for users; here a shorter one ends it sooner, the same way.
  synil::detail::capIsolatedReadTime(5.0);
  for (const synil_fuzz::FuzzedReader& reader : synil_fuzz::fuzzedReaders())
    for (const fs::path& input : filesIn(kFuzzDir / "regressions" / reader.target))
      EXPECT_NO_THROW(readBytes(reader, bytesOf(input))) << reader.target << ": " << input;
}

// Truncations (a recording cut short) and flipped bytes (a damaged disk) of every seed.
TEST(FuzzRegressions, DamagedSeedsGetANamedAnswer) {
  constexpr int kCuts = 24;
  constexpr int kFlips = 24;
  for (const synil_fuzz::FuzzedReader& reader : synil_fuzz::fuzzedReaders())
    for (const fs::path& seed : filesIn(kFuzzDir / "seeds" / reader.target)) {
      const std::vector<uint8_t> bytes = bytesOf(seed);
      for (int k = 0; k < kCuts; ++k) {
        const std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + bytes.size() * k / kCuts);
        EXPECT_NO_THROW(readBytes(reader, cut)) << seed << " cut to " << cut.size() << " bytes";
      }
      for (int k = 0; k < kFlips; ++k) {
        std::vector<uint8_t> flipped = bytes;
        const std::size_t at = (bytes.size() * (2 * k + 1)) / (2 * kFlips);
        flipped[at] ^= 0xff;
        EXPECT_NO_THROW(readBytes(reader, flipped)) << seed << " with byte " << at << " flipped";
      }
    }
}
