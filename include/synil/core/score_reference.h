// Scores in reference terms: where a window's synergy score ξ falls among the valid windows of a
// dataset the lab trusts (a synil_score output), as a percentile and a three-level grade. Pure
// math, no ROS and no files (synil/io/score_reference_io.h reads a reference from disk).
#pragma once

#include <string>
#include <vector>

namespace synil {

enum class Grade { kNone = -1, kLow = 0, kMiddle = 1, kHigh = 2 };

// "low", "middle", "high", or "-" for kNone.
const char* gradeName(Grade grade);

// Grade thresholds as shares of the reference: the bottom `lowPercent` % of its windows are low,
// the top `highPercent` % high, the rest middle (default 10 / 10).
struct GradeThresholds {
  double lowPercent = 10.0;
  double highPercent = 10.0;
};

// "" when both are finite, in [0, 100] and lowPercent + highPercent <= 100; else the problem.
std::string gradeThresholdsProblem(const GradeThresholds& t);

class ScoreReference {
 public:
  ScoreReference() = default;
  // The scores of the reference's valid windows (any order; non-finite entries are not allowed:
  // the caller keeps only valid windows).
  explicit ScoreReference(std::vector<double> validScores);

  bool empty() const { return sorted_.empty(); }
  long size() const { return static_cast<long>(sorted_.size()); }
  double min() const;  // NaN when empty
  double max() const;  // NaN when empty

  // Mid-rank percentile in [0, 100]: 100 * (#below + #equal / 2) / n. Below the reference's
  // minimum it is 0, above its maximum 100; NaN for an empty reference or a non-finite score.
  double percentile(double score) const;

  // The score at percentile p in [0, 100] (linear between order statistics, type 7): the grade
  // boundaries in ξ, for the legend. NaN when empty or p is outside [0, 100].
  double scoreAt(double percent) const;

 private:
  std::vector<double> sorted_;
};

// The grade of a percentile: low below t.lowPercent, high above 100 - t.highPercent, middle
// otherwise (a percentile exactly on a boundary is middle); kNone for NaN.
Grade gradeOf(double percentile, const GradeThresholds& t);

}  // namespace synil
