// Portable random draws from std::mt19937 (the std:: distributions are implementation-defined,
// so the same seed would give other scenes and other demonstrations on another standard library).
#pragma once

#include <cmath>
#include <random>

namespace synil {
namespace detail {

// [0, 1) from one 32-bit draw.
inline double uniform01(std::mt19937& g) { return static_cast<double>(g()) / 4294967296.0; }
// [lo, hi) from one 32-bit draw.
inline double uniform(std::mt19937& g, double lo, double hi) {
  return lo + (hi - lo) * uniform01(g);
}
// An integer in [lo, hi] (lo if hi <= lo).
inline int uniformInt(std::mt19937& g, int lo, int hi) {
  return hi <= lo ? lo : lo + static_cast<int>(uniform01(g) * (hi - lo + 1));
}
// Standard normal (Box-Muller, two draws).
inline double normal(std::mt19937& g) {
  const double u1 = 1.0 - uniform01(g), u2 = uniform01(g);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

}  // namespace detail
}  // namespace synil
