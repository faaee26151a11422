// The two draws of NumPy's legacy `np.random.RandomState(seed)` that Push-T's reset uses
// (`randint(low, high)` and `randn()`), so that a seed gives the scene PushTEnv gives. NumPy
// seeds its MT19937 with the reference `init_genrand`, which is what std::mt19937(seed) does;
// the mappings to integers and normals are NumPy's legacy ones, written here from its
// description (numpy/random/src/distributions: masked rejection for bounded integers,
// legacy-distributions: the polar method with the second value cached).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace synil {

class NumpyRandomState {
 public:
  explicit NumpyRandomState(uint32_t seed) : mt_(seed) {}

  // RandomState.randint(low, high): an integer in [low, high). The range high - 1 - low is
  // masked to the smallest 2^k - 1 covering it and 32-bit draws are rejected until one fits.
  int64_t randint(int64_t low, int64_t high) {
    const uint64_t range = static_cast<uint64_t>(high - 1 - low);
    if (range == 0) return low;
    uint64_t mask = range;
    for (int shift = 1; shift < 64; shift *= 2) mask |= mask >> shift;
    uint64_t value;
    do {
      value = static_cast<uint64_t>(mt_()) & mask;
    } while (value > range);
    return low + static_cast<int64_t>(value);
  }

  // RandomState.randn(): a standard normal by the polar method; each accepted pair returns one
  // value and keeps the other for the next call.
  double randn() {
    if (has_gauss_) {
      has_gauss_ = false;
      return gauss_;
    }
    double x1, x2, r2;
    do {
      x1 = 2.0 * nextDouble() - 1.0;
      x2 = 2.0 * nextDouble() - 1.0;
      r2 = x1 * x1 + x2 * x2;
    } while (r2 >= 1.0 || r2 == 0.0);
    const double f = std::sqrt(-2.0 * std::log(r2) / r2);
    gauss_ = f * x1;
    has_gauss_ = true;
    return f * x2;
  }

 private:
  // A double in [0, 1) with 53 random bits from two 32-bit draws (27 + 26 bits).
  double nextDouble() {
    const uint32_t a = mt_() >> 5, b = mt_() >> 6;
    return (a * 67108864.0 + b) / 9007199254740992.0;
  }

  std::mt19937 mt_;
  bool has_gauss_ = false;
  double gauss_ = 0.0;
};

}  // namespace synil
