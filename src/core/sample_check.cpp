#include "synil/core/sample_check.h"

#include <algorithm>
#include <cmath>

namespace synil {
namespace {

bool allFinite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

}  // namespace

SampleCheck::Verdict SampleCheck::check(const std::vector<double>& state,
                                        const std::vector<double>& action) {
  if (!sizesKnown() && !state.empty()) {
    if (stateDim_ < 0) stateDim_ = static_cast<int>(state.size());
    if (actionDim_ < 0) actionDim_ = static_cast<int>(action.size());
    learned_ = true;
  }
  if (!sizesKnown() || static_cast<int>(state.size()) != stateDim_ ||
      static_cast<int>(action.size()) != actionDim_) {
    ++wrongSize_;
    return Verdict::kWrongSize;
  }
  if (!allFinite(state) || !allFinite(action)) {
    ++nonFinite_;
    return Verdict::kNonFinite;
  }
  return Verdict::kOk;
}

}  // namespace synil
