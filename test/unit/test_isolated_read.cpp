// The forked-child read that keeps a library crash on a damaged file from taking the tool down
// (src/io/isolated_read.h), and the damaged robomimic file fuzz_hdf5 found, which crashed
// libhdf5 inside H5Aread before synil read variable-length strings that way.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "../../src/io/isolated_read.h"
#include "synil/core/errors.h"
#include "synil/io/hdf5_io.h"
#include "test_util.h"

namespace {

using synil::detail::readStringsIsolated;

TEST(IsolatedRead, ReturnsWhatTheChildRead) {
  // Empty strings, embedded NULs and a string larger than the pipe's buffer all come back whole.
  const std::vector<std::string> sent{"", std::string("a\0b", 3), std::string(200000, 'x'), "end"};
  std::vector<std::string> got;
  std::string why;
  ASSERT_TRUE(readStringsIsolated([&] { return sent; }, &got, &why)) << why;
  EXPECT_EQ(got, sent);
}

TEST(IsolatedRead, ACrashInTheChildIsAFailureNamingTheSignal) {
  std::vector<std::string> got{"untouched"};
  std::string why;
  EXPECT_FALSE(readStringsIsolated(
      []() -> std::vector<std::string> {
        ::raise(SIGSEGV);
        return {"never"};
      },
      &got, &why));
  EXPECT_NE(why.find("crashed"), std::string::npos) << why;
  EXPECT_EQ(got, std::vector<std::string>{"untouched"});  // nothing half-read is handed back
}

TEST(IsolatedRead, AnExceptionInTheChildIsAFailure) {
  std::vector<std::string> got;
  std::string why;
  EXPECT_FALSE(readStringsIsolated(
      []() -> std::vector<std::string> { throw std::runtime_error("no"); }, &got, &why));
  EXPECT_FALSE(why.empty());
}

TEST(IsolatedRead, AChildThatNeverAnswersIsStoppedAtTheTimeLimit) {
  // The child writes part of an answer, then hangs (as a library looping on a damaged file
  // would): the parent kills it at the limit and hands back nothing.
  std::vector<std::string> got{"untouched"};
  std::string why;
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(readStringsIsolated(
      []() -> std::vector<std::string> {
        for (;;) ::pause();
      },
      &got, &why, 0.2));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_NE(why.find("did not finish within 0.2 s"), std::string::npos) << why;
  EXPECT_EQ(got, std::vector<std::string>{"untouched"});
  // It waited for the limit (not a speed assertion); the limit's own timer may round it to the
  // millisecond below.
  EXPECT_GE(seconds, 0.2 - 2e-3);
}

TEST(IsolatedRead, AnInputErrorInTheChildComesBackWithItsMessage) {
  const synil::detail::IsolatedResult r = synil::detail::runIsolated(
      []() -> std::string { throw synil::InputError("file.h5: dataset 'x' is missing"); }, 5.0);
  EXPECT_EQ(r.outcome, synil::detail::IsolatedResult::kInputError);
  EXPECT_EQ(r.bytes, "file.h5: dataset 'x' is missing");
  const synil::detail::IsolatedResult ok =
      synil::detail::runIsolated([] { return std::string("a\0b", 3); }, 5.0);
  EXPECT_EQ(ok.outcome, synil::detail::IsolatedResult::kOk);
  EXPECT_EQ(ok.bytes, std::string("a\0b", 3));
}

TEST(IsolatedRead, AChildThatCrashesIsAFailedOutcome) {
  const synil::detail::IsolatedResult crashed = synil::detail::runIsolated(
      []() -> std::string {
        ::raise(SIGSEGV);
        return "never";
      },
      5.0);
  EXPECT_EQ(crashed.outcome, synil::detail::IsolatedResult::kFailed);
  EXPECT_NE(crashed.why.find("crashed"), std::string::npos) << crashed.why;
}

// A child stopped at its limit takes its own isolated read (a grandchild) with it: nothing is left
// running, orphaned, after the call returns.
TEST(IsolatedRead, AStoppedChildLeavesNoGrandchildRunning) {
  const synil_test::TempDir dir("isolated_nested");
  const std::string pidFile = dir.file("grandchild.pid");
  const synil::detail::IsolatedResult r = synil::detail::runIsolated(
      [&] {
        return synil::detail::runIsolated(
                   [&]() -> std::string {
                     synil_test::writeFile(pidFile, std::to_string(::getpid()));
                     for (;;) ::pause();
                   },
                   100.0)
            .bytes;
      },
      1.0);
  EXPECT_EQ(r.outcome, synil::detail::IsolatedResult::kFailed);
  const std::string text = synil_test::readAll(pidFile);
  ASSERT_FALSE(text.empty()) << "the grandchild never ran";
  const pid_t grandchild = std::stoi(text);
  // Gone, or a zombie waiting for whoever adopted it: either way no longer running.
  auto running = [&] {
    std::ifstream stat("/proc/" + std::to_string(grandchild) + "/stat");
    std::string pid, name, state;
    return stat >> pid >> name >> state && state != "Z" && state != "X";
  };
  for (int i = 0; i < 200 && running(); ++i) ::usleep(10000);
  EXPECT_FALSE(running()) << "grandchild " << grandchild << " still runs";
}

TEST(IsolatedRead, TheDamagedGlobalHeapFileIsANamedInputError) {
  const std::string path =
      std::string(SYNIL_SOURCE_DIR) + "/test/fuzz/regressions/hdf5/vlen_attribute_global_heap.hdf5";
  try {
    synil::readRobomimicHdf5(path, {});
    FAIL() << "a damaged file was read without complaint";
  } catch (const synil::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("attribute"), std::string::npos) << what;
  }
}

}  // namespace
