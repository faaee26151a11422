// The recorder's check of each incoming state-action sample: the sizes of the stream (fixed in
// advance, or taken from the first sample) and finite values. A sample that fails is dropped
// and counted, never written.
#pragma once

#include <vector>

namespace synil {

class SampleCheck {
 public:
  enum class Verdict { kOk, kWrongSize, kNonFinite };

  // -1: the size comes from the first sample with a non-empty state.
  SampleCheck(int stateDim = -1, int actionDim = -1) : stateDim_(stateDim), actionDim_(actionDim) {}

  Verdict check(const std::vector<double>& state, const std::vector<double>& action);

  bool sizesKnown() const { return stateDim_ >= 0 && actionDim_ >= 0; }
  // True once, right after the sizes were taken from a sample (to say so in the log).
  bool sizesJustLearned() {
    const bool learned = learned_;
    learned_ = false;
    return learned;
  }
  int stateDim() const { return stateDim_; }
  int actionDim() const { return actionDim_; }
  long wrongSize() const { return wrongSize_; }
  long nonFinite() const { return nonFinite_; }

 private:
  int stateDim_, actionDim_;
  bool learned_ = false;
  long wrongSize_ = 0, nonFinite_ = 0;
};

}  // namespace synil
