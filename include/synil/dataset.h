// Episodes of (state, action) samples in memory: the one representation every file format reads
// into and every algorithm reads from.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace synil {

// Row-major so that one step (one row) is contiguous: windows are blocks of consecutive rows.
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Episode {
  std::string name;    // episode id as given by the source (CSV value, bag name, demo_N)
  RowMatrix states;    // T x dim(s), row t = s_t
  RowMatrix actions;   // T x dim(a), row t = a_t
  long firstLine = 0;  // where the episode starts in its source file (CSV line), 0 if unknown

  long steps() const { return static_cast<long>(states.rows()); }
};

struct Dataset {
  int stateDim = 0;
  int actionDim = 0;
  std::vector<Episode> episodes;
  // Names of the state and action columns (s_0.., a_0.. for CSV); used in messages and artefacts.
  std::vector<std::string> stateNames;
  std::vector<std::string> actionNames;

  int dims() const { return stateDim + actionDim; }
  long totalSteps() const;
  std::string dimensionName(int d) const;  // "s_3" / "a_1" style, for error messages
};

// The first non-finite value of an episode, if any (SPEC §4: such an episode is rejected with an
// error naming episode, step and dimension).
struct NonFiniteValue {
  bool found = false;
  long step = 0;
  int dimension = 0;  // index into [s; a]
  double value = 0.0;
};
NonFiniteValue findNonFinite(const Episode& episode);

// [s_t; a_t] rows of one episode, T x (dim(s) + dim(a)).
RowMatrix stateActionRows(const Episode& episode);

}  // namespace synil
