// The recorder's disk helpers on a real temporary directory: the reserve is allocated (blocks,
// not a sparse file) and freed; an unusable directory is refused by name.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <string>
#include <vector>

#include "synil/core/disk_space.h"
#include "synil/core/errors.h"
#include "test_util.h"

namespace synil {
namespace {

bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

TEST(DiskSpace, ReserveAllocatesItsBytesAndFreesThem) {
  synil_test::TempDir dir("synil_disk_space");
  const double bytes = 3.0 * 1024 * 1024 + 5;
  DiskReserve reserve(dir.path(), bytes);
  EXPECT_FALSE(reserve.held());
  ASSERT_TRUE(reserve.hold());
  struct stat st;
  ASSERT_EQ(::stat(reserve.path().c_str(), &st), 0);
  EXPECT_EQ(static_cast<double>(st.st_size), bytes);
  EXPECT_GE(static_cast<double>(st.st_blocks) * 512.0, bytes);  // allocated, not sparse
  EXPECT_TRUE(reserve.hold());                                  // held already: nothing new
  reserve.release();
  EXPECT_FALSE(reserve.held());
  EXPECT_FALSE(exists(reserve.path()));
  reserve.release();  // harmless twice
}

TEST(DiskSpace, ReserveLargerThanTheDiskIsRefusedAndLeavesNothing) {
  synil_test::TempDir dir("synil_disk_space");
  const double free = freeBytes(dir.path());
  ASSERT_GT(free, 0.0);
  DiskReserve reserve(dir.path(), free * 4.0 + 1e15);
  EXPECT_FALSE(reserve.hold());
  EXPECT_FALSE(exists(reserve.path()));
}

TEST(DiskSpace, WritableDirectoryPassesAndLeavesNothing) {
  synil_test::TempDir dir("synil_disk_space");
  EXPECT_NO_THROW(checkWritableDirectory(dir.path()));
  struct stat st;
  ASSERT_EQ(::stat(dir.path().c_str(), &st), 0);
  EXPECT_EQ(st.st_nlink, 2u);  // . and .. only: the probe file is gone
}

TEST(DiskSpace, UnusableDirectoriesAreNamed) {
  synil_test::TempDir dir("synil_disk_space");
  const std::string file = dir.path() + "/plain_file";
  std::ofstream(file) << "x";
  for (const std::string& bad : std::vector<std::string>{dir.path() + "/missing", file}) {
    try {
      checkWritableDirectory(bad);
      ADD_FAILURE() << bad << " passed";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(bad + ": cannot write in this directory"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_LT(freeBytes(dir.path() + "/missing"), 0.0);
}

}  // namespace
}  // namespace synil
