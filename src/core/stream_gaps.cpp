#include "synil/core/stream_gaps.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace synil {

StreamGapDetector::StreamGapDetector(double thresholdSeconds) : threshold_(thresholdSeconds) {
  if (!(thresholdSeconds > 0.0))
    throw std::invalid_argument("StreamGapDetector: the threshold must be > 0 s, not " +
                                std::to_string(thresholdSeconds));
}

double StreamGapDetector::observe(double timeSeconds) {
  const bool measured = havePrevious_;
  const double pause = timeSeconds - previous_;
  havePrevious_ = true;
  previous_ = timeSeconds;
  if (!measured || !(pause > threshold_)) return 0.0;
  ++stalls_.count;
  stalls_.totalSeconds += pause;
  stalls_.longestSeconds = std::max(stalls_.longestSeconds, pause);
  return pause;
}

}  // namespace synil
