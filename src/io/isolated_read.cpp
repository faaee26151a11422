#include "isolated_read.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>

namespace synil {
namespace detail {
namespace {

bool writeAll(int fd, const void* data, size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

// The child: no report of its own crash reaches the terminal (the parent reports it, naming the
// file), and no handler inherited from the parent (a sanitizer's or a fuzzer's) takes the crash
// for the parent's.
[[noreturn]] void runChild(const std::function<std::vector<std::string>()>& read, int fd) {
  const int devnull = ::open("/dev/null", O_WRONLY);
  if (devnull >= 0) ::dup2(devnull, STDERR_FILENO);
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::signal(sig, SIG_DFL);
  const rlimit noCore{0, 0};  // a crash here is expected of a damaged file: no core dump
  ::setrlimit(RLIMIT_CORE, &noCore);
  int status = 1;
  try {
    const std::vector<std::string> strings = read();
    const uint64_t count = strings.size();
    bool ok = writeAll(fd, &count, sizeof count);
    for (const std::string& s : strings) {
      const uint64_t size = s.size();
      ok = ok && writeAll(fd, &size, sizeof size) && writeAll(fd, s.data(), s.size());
    }
    status = ok ? 0 : 1;
  } catch (...) {
    status = 1;
  }
  ::_exit(status);  // no atexit handlers: the parent owns the library's state and files
}

}  // namespace

bool readStringsIsolated(const std::function<std::vector<std::string>()>& read,
                         std::vector<std::string>* out, std::string* why, double timeLimitSeconds) {
  int fds[2];
  if (::pipe(fds) != 0) {
    *why = std::string("cannot create a pipe: ") + std::strerror(errno);
    return false;
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    *why = std::string("cannot fork: ") + std::strerror(errno);
    return false;
  }
  if (pid == 0) {
    ::close(fds[0]);
    runChild(read, fds[1]);
  }
  ::close(fds[1]);
  using Clock = std::chrono::steady_clock;
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(std::max(timeLimitSeconds, 0.0)));
  std::string bytes;
  char buffer[4096];
  bool timedOut = false;
  for (;;) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) {
      timedOut = true;
      break;
    }
    pollfd ready{fds[0], POLLIN, 0};
    const int polled = ::poll(&ready, 1, static_cast<int>(std::min<long long>(left, 1000)));
    if (polled < 0 && errno == EINTR) continue;
    if (polled == 0) continue;  // the deadline is checked at the top
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    bytes.append(buffer, static_cast<size_t>(n));
  }
  ::close(fds[0]);
  if (timedOut) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timedOut) {
    char text[96];
    std::snprintf(text, sizeof text, "the read did not finish within %.3g s and was stopped",
                  timeLimitSeconds);
    *why = text;
    return false;
  }
  if (WIFSIGNALED(status)) {
    *why = std::string("the read crashed (") + ::strsignal(WTERMSIG(status)) + ")";
    return false;
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    *why = "the read failed";
    return false;
  }
  // Decode what the child wrote: a count, then (size, bytes) per string.
  size_t at = 0;
  auto take = [&](void* dst, size_t size) {
    if (bytes.size() - at < size) return false;
    std::memcpy(dst, bytes.data() + at, size);
    at += size;
    return true;
  };
  uint64_t count = 0;
  if (!take(&count, sizeof count)) {
    *why = "the read returned nothing";
    return false;
  }
  out->clear();
  for (uint64_t i = 0; i < count; ++i) {
    uint64_t size = 0;
    if (!take(&size, sizeof size) || bytes.size() - at < size) {
      *why = "the read returned a truncated answer";
      return false;
    }
    out->emplace_back(bytes.data() + at, size);
    at += size;
  }
  return true;
}

}  // namespace detail
}  // namespace synil
