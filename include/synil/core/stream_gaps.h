// Stalls of a message stream: pauses between consecutive messages longer than a threshold. A
// stall loses no message (the step numbers go on), so it is counted apart from dropped steps: a
// source that froze (SIGSTOP, a blocked disk, a busy machine) shows up here, not as a gap in
// `step`.
#pragma once

namespace synil {

struct StreamStalls {
  long count = 0;
  double totalSeconds = 0.0;    // the pauses' whole length (each pause counted once)
  double longestSeconds = 0.0;  // the longest single pause
};

class StreamGapDetector {
 public:
  // A pause longer than `thresholdSeconds` (> 0) between two messages is a stall.
  explicit StreamGapDetector(double thresholdSeconds);

  // The arrival time [s] of the next message; returns the stall it ends (its length in seconds)
  // or 0. The first message after construction or reset() ends none. A time earlier than the
  // previous one (a clock step) ends none either and restarts the measurement from there.
  double observe(double timeSeconds);

  // The next message starts a new stream: no stall is measured across the reset.
  void reset() { havePrevious_ = false; }

  const StreamStalls& stalls() const { return stalls_; }
  double thresholdSeconds() const { return threshold_; }

 private:
  double threshold_;
  bool havePrevious_ = false;
  double previous_ = 0.0;
  StreamStalls stalls_;
};

}  // namespace synil
