#include "synil/core/score_reference.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace synil {

const char* gradeName(Grade grade) {
  switch (grade) {
    case Grade::kLow:
      return "low";
    case Grade::kMiddle:
      return "middle";
    case Grade::kHigh:
      return "high";
    case Grade::kNone:
      break;
  }
  return "-";
}

std::string gradeThresholdsProblem(const GradeThresholds& t) {
  const auto inRange = [](double p) { return std::isfinite(p) && p >= 0.0 && p <= 100.0; };
  if (!inRange(t.lowPercent)) return "grade_low_percent must be in [0, 100]";
  if (!inRange(t.highPercent)) return "grade_high_percent must be in [0, 100]";
  if (t.lowPercent + t.highPercent > 100.0)
    return "grade_low_percent + grade_high_percent must be <= 100";
  return "";
}

ScoreReference::ScoreReference(std::vector<double> validScores) : sorted_(std::move(validScores)) {
  for (double s : sorted_)
    if (!std::isfinite(s)) throw std::invalid_argument("ScoreReference: a non-finite score");
  std::sort(sorted_.begin(), sorted_.end());
}

double ScoreReference::min() const {
  return empty() ? std::numeric_limits<double>::quiet_NaN() : sorted_.front();
}

double ScoreReference::max() const {
  return empty() ? std::numeric_limits<double>::quiet_NaN() : sorted_.back();
}

double ScoreReference::percentile(double score) const {
  if (empty() || !std::isfinite(score)) return std::numeric_limits<double>::quiet_NaN();
  const auto lo = std::lower_bound(sorted_.begin(), sorted_.end(), score);
  const auto hi = std::upper_bound(lo, sorted_.end(), score);
  const double below = static_cast<double>(lo - sorted_.begin());
  const double equal = static_cast<double>(hi - lo);
  return 100.0 * (below + 0.5 * equal) / static_cast<double>(sorted_.size());
}

double ScoreReference::scoreAt(double percent) const {
  if (empty() || !(percent >= 0.0 && percent <= 100.0))
    return std::numeric_limits<double>::quiet_NaN();
  const double h = (static_cast<double>(sorted_.size()) - 1.0) * percent / 100.0;
  const size_t i = static_cast<size_t>(std::floor(h));
  if (i + 1 >= sorted_.size()) return sorted_.back();
  return sorted_[i] + (h - static_cast<double>(i)) * (sorted_[i + 1] - sorted_[i]);
}

Grade gradeOf(double percentile, const GradeThresholds& t) {
  if (std::isnan(percentile)) return Grade::kNone;
  if (percentile < t.lowPercent) return Grade::kLow;
  if (percentile > 100.0 - t.highPercent) return Grade::kHigh;
  return Grade::kMiddle;
}

}  // namespace synil
