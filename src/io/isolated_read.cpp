#include "isolated_read.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "synil/core/errors.h"

namespace synil {
namespace detail {
namespace {

double timeCap = -1.0;  // capIsolatedReadTime; negative: none

// The child's answer on the pipe: one status byte, then the bytes of the result or the message.
constexpr char kStatusOk = 'O', kStatusInputError = 'E';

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
[[noreturn]] void runChild(const std::function<std::string()>& work, int fd, pid_t parent) {
  // Killed with its parent: a child stopped at its time limit must not leave a grandchild (a
  // nested isolated read) running on, orphaned.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(1);  // the parent ended before the line above
  const int devnull = ::open("/dev/null", O_WRONLY);
  if (devnull >= 0) ::dup2(devnull, STDERR_FILENO);
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::signal(sig, SIG_DFL);
  const rlimit noCore{0, 0};  // a crash here is expected of a damaged file: no core dump
  ::setrlimit(RLIMIT_CORE, &noCore);
  int status = 1;
  try {
    const std::string bytes = work();
    status = writeAll(fd, &kStatusOk, 1) && writeAll(fd, bytes.data(), bytes.size()) ? 0 : 1;
  } catch (const InputError& e) {
    const std::string what = e.what();
    status = writeAll(fd, &kStatusInputError, 1) && writeAll(fd, what.data(), what.size()) ? 0 : 1;
  } catch (...) {
    status = 1;
  }
  ::_exit(status);  // no atexit handlers: the parent owns the library's state and files
}

}  // namespace

void capIsolatedReadTime(double seconds) { timeCap = seconds; }

IsolatedResult runIsolated(const std::function<std::string()>& work, double timeLimitSeconds) {
  if (timeCap >= 0.0) timeLimitSeconds = std::min(timeLimitSeconds, timeCap);
  IsolatedResult result;
  int fds[2];
  if (::pipe(fds) != 0) {
    result.why = std::string("cannot create a pipe: ") + std::strerror(errno);
    return result;
  }
  const pid_t self = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    result.why = std::string("cannot fork: ") + std::strerror(errno);
    return result;
  }
  if (pid == 0) {
    ::close(fds[0]);
    runChild(work, fds[1], self);
  }
  ::close(fds[1]);
  using Clock = std::chrono::steady_clock;
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(std::max(timeLimitSeconds, 0.0)));
  std::string bytes;
  char buffer[65536];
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
    result.why = text;
  } else if (WIFSIGNALED(status)) {
    result.why = std::string("the read crashed (") + ::strsignal(WTERMSIG(status)) + ")";
  } else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    result.why = "the read failed";
  } else if (bytes.empty() || (bytes[0] != kStatusOk && bytes[0] != kStatusInputError)) {
    result.why = "the read returned nothing";
  } else {
    result.outcome = bytes[0] == kStatusOk ? IsolatedResult::kOk : IsolatedResult::kInputError;
    result.bytes = bytes.substr(1);
  }
  return result;
}

std::string stringsToBytes(const std::vector<std::string>& strings) {
  // A count, then (size, bytes) per string.
  std::string bytes;
  const uint64_t count = strings.size();
  bytes.append(reinterpret_cast<const char*>(&count), sizeof count);
  for (const std::string& s : strings) {
    const uint64_t size = s.size();
    bytes.append(reinterpret_cast<const char*>(&size), sizeof size);
    bytes.append(s);
  }
  return bytes;
}

bool stringsFromBytes(const std::string& bytes, std::vector<std::string>* out) {
  size_t at = 0;
  auto take = [&](void* dst, size_t size) {
    if (bytes.size() - at < size) return false;
    std::memcpy(dst, bytes.data() + at, size);
    at += size;
    return true;
  };
  uint64_t count = 0;
  if (!take(&count, sizeof count)) return false;
  std::vector<std::string> strings;
  for (uint64_t i = 0; i < count; ++i) {
    uint64_t size = 0;
    if (!take(&size, sizeof size) || bytes.size() - at < size) return false;
    strings.emplace_back(bytes.data() + at, size);
    at += size;
  }
  if (at != bytes.size()) return false;
  *out = std::move(strings);
  return true;
}

bool readStringsIsolated(const std::function<std::vector<std::string>()>& read,
                         std::vector<std::string>* out, std::string* why, double timeLimitSeconds) {
  const IsolatedResult r = runIsolated([&] { return stringsToBytes(read()); }, timeLimitSeconds);
  if (r.outcome != IsolatedResult::kOk) {
    *why = r.outcome == IsolatedResult::kInputError ? "the read failed" : r.why;
    return false;
  }
  if (!stringsFromBytes(r.bytes, out)) {
    *why = "the read returned a truncated answer";
    return false;
  }
  return true;
}

}  // namespace detail
}  // namespace synil
