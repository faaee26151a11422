// The recorder's disk: free space, a writable directory, and a reserve file that keeps room for
// closing a bag when something fills the disk. A bag that runs out of space mid-write is damaged
// (a half-written record, no index); a bag closed while the reserve still holds a few MiB is
// whole. Plain POSIX, no ROS.
#pragma once

#include <string>

namespace synil {

// Bytes an unprivileged process may still write on the file system holding `dir`; -1 when it
// cannot be asked (no such directory).
double freeBytes(const std::string& dir);

// Throws InputError naming `dir` and the reason when a file cannot be created and written in it
// (read-only file system, no permission, not a directory). Leaves nothing behind.
void checkWritableDirectory(const std::string& dir);

// A file of `bytes` allocated in a directory, deleted when the space is needed.
class DiskReserve {
 public:
  DiskReserve(std::string dir, double bytes);
  ~DiskReserve() { release(); }
  DiskReserve(const DiskReserve&) = delete;
  DiskReserve& operator=(const DiskReserve&) = delete;

  // Allocates the file if it is not there; false (and nothing left behind) when the file system
  // has no room for it.
  bool hold();
  // Deletes the file: its bytes are free again. Harmless when not held.
  void release();
  bool held() const { return held_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  double bytes_;
  bool held_ = false;
};

}  // namespace synil
