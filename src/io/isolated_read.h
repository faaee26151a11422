// Runs a read that a damaged file can turn into a crash inside the library doing it in a forked
// child process, so the caller gets an error instead. Used for every HDF5 read of a file synil
// did not just write: Debian's libhdf5 1.10 trusts a damaged file's object headers and heap
// references (it follows a global-heap reference without checking its index, H5HG_read; it
// copies an attribute message past its buffer, H5O__msg_iterate_real), and its public API offers
// no way to check them first.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace synil {
namespace detail {

// How long a child may take before it is killed: a damaged file can also send the library into a
// loop, and a reader that never returns loses the user's whole run just as a crash would.
constexpr double kIsolatedReadTimeLimitSeconds = 30.0;

// Caps every isolated read's time limit at `seconds` from now on (process-wide). For the fuzz
// target, whose own per-input timeout is shorter than a real read's limit.
void capIsolatedReadTime(double seconds);

// How a child's work ended.
struct IsolatedResult {
  enum Outcome { kOk, kInputError, kFailed } outcome = kFailed;
  std::string bytes;  // kOk: what the work returned; kInputError: the error's message
  std::string why;    // kFailed: how the child ended (a signal, an exception, the time limit)
};

// `work` computed in a child process and its result passed back through a pipe. An InputError
// thrown by `work` comes back as kInputError with its message; a crash, any other exception or
// no answer within `timeLimitSeconds` (the child is then killed) as kFailed. Calls nest: a child
// may isolate a part of its work again, so that its error names that part.
IsolatedResult runIsolated(const std::function<std::string()>& work, double timeLimitSeconds);

// A list of strings as bytes and back (false: not a whole answer, *out untouched).
std::string stringsToBytes(const std::vector<std::string>& strings);
bool stringsFromBytes(const std::string& bytes, std::vector<std::string>* out);

// The strings `read` returns, computed in a child process. Returns false when the child did not
// finish normally (a crash, an exception inside `read`, or no answer within `timeLimitSeconds`,
// after which it is killed); `*why` then says how it ended.
bool readStringsIsolated(const std::function<std::vector<std::string>()>& read,
                         std::vector<std::string>* out, std::string* why,
                         double timeLimitSeconds = kIsolatedReadTimeLimitSeconds);

}  // namespace detail
}  // namespace synil
