// Private: a throttled one-line progress display on stderr: redrawn in place at most twice a
// second on a terminal, one line every 10 s otherwise (logs stay short).
#pragma once

#include <chrono>
#include <string>

namespace synil {
namespace detail {

class Progress {
 public:
  // `first`: where this run started counting (a resumed run, or the start of a slower phase):
  // the ETA extrapolates the pace since then.
  Progress(std::string label, long total, bool enabled, long first = 0);
  // Redraws if enough time has passed (or `force`); `detail` is appended after the bar.
  void update(long done, const std::string& detail, bool force = false);
  void finish(const std::string& detail);
  // A line of its own (e.g. an evaluation result) that the bar does not overwrite.
  void message(const std::string& text);
  double elapsedSeconds() const;
  // Whether update() would draw now (lets callers skip building an expensive detail string).
  bool due() const;

 private:
  std::string label_;
  long total_;
  long first_;
  bool enabled_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace detail
}  // namespace synil
