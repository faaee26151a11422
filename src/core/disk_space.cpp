#include "synil/core/disk_space.h"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "synil/core/errors.h"

namespace synil {

double freeBytes(const std::string& dir) {
  struct statvfs s;
  if (::statvfs(dir.c_str(), &s) != 0) return -1.0;
  return static_cast<double>(s.f_bavail) * static_cast<double>(s.f_frsize);
}

void checkWritableDirectory(const std::string& dir) {
  const std::string probe = dir + "/.synil_write_check_" + std::to_string(::getpid());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0) throw InputError(dir + ": cannot write in this directory: " + std::strerror(errno));
  const char byte = 0;
  const bool wrote = ::write(fd, &byte, 1) == 1;
  const int writeErrno = errno;
  ::close(fd);
  ::unlink(probe.c_str());
  if (!wrote)
    throw InputError(dir + ": cannot write in this directory: " + std::strerror(writeErrno));
}

DiskReserve::DiskReserve(std::string dir, double bytes)
    : path_(std::move(dir) + "/.synil_reserve"), bytes_(bytes) {}

bool DiskReserve::hold() {
  if (held_) return true;
  if (bytes_ <= 0.0) return true;
  const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT, 0600);
  if (fd < 0) return false;
  // posix_fallocate allocates the blocks (a sparse file would reserve nothing).
  const bool ok = ::posix_fallocate(fd, 0, static_cast<off_t>(bytes_)) == 0;
  ::close(fd);
  if (!ok) {
    ::unlink(path_.c_str());
    return false;
  }
  held_ = true;
  return true;
}

void DiskReserve::release() {
  if (!held_) return;
  ::unlink(path_.c_str());
  held_ = false;
}

}  // namespace synil
