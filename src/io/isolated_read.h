// Runs a read that a damaged file can turn into a crash inside the library doing it in a forked
// child process, so the caller gets an error instead. Used for HDF5 variable-length data: Debian's
// libhdf5 1.10 follows a global-heap reference without checking its index against the heap
// (H5HG_read), and a damaged file segfaults there; the public API offers no way to check the
// reference first.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace synil {
namespace detail {

// How long a child may take before it is killed: a damaged file can also send the library into a
// loop, and a reader that never returns loses the user's whole run just as a crash would.
constexpr double kIsolatedReadTimeLimitSeconds = 30.0;

// The strings `read` returns, computed in a child process. Returns false when the child did not
// finish normally (a crash, an exception inside `read`, or no answer within `timeLimitSeconds`,
// after which it is killed); `*why` then says how it ended.
bool readStringsIsolated(const std::function<std::vector<std::string>()>& read,
                         std::vector<std::string>* out, std::string* why,
                         double timeLimitSeconds = kIsolatedReadTimeLimitSeconds);

}  // namespace detail
}  // namespace synil
