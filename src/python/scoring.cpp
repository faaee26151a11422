// synil.score and synil.StreamingScorer: the C++ batch and streaming scorers on NumPy arrays.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <tuple>
#include <vector>

#include "array_input.h"
#include "bindings.h"
#include "synil/core/batch_scoring.h"
#include "synil/core/errors.h"
#include "synil/core/normalizer.h"
#include "synil/core/streaming_scorer.h"
#include "synil/core/synergy.h"

namespace synil::python {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// One BatchSynergyScorer kept between calls: building one starts a thread pool, which would
// dominate a call that scores a single window. Calls with other parameters replace it; the mutex
// serialises concurrent callers (each call already uses every scoring thread).
struct ScorerCache {
  std::mutex mutex;
  std::unique_ptr<BatchSynergyScorer> scorer;
  std::tuple<int, int, double, int> key{-1, -1, 0.0, -1};

  BatchSynergyScorer& get(int dims, int horizon, double eta, int threads) {
    const auto wanted = std::make_tuple(dims, horizon, eta, threads);
    if (!scorer || key != wanted) {
      scorer.reset();
      scorer = std::make_unique<BatchSynergyScorer>(dims, horizon, eta, threads);
      key = wanted;
    }
    return *scorer;
  }
};

ScorerCache& scorerCache() {
  static ScorerCache* cache = new ScorerCache;  // never destroyed: no pool teardown at exit
  return *cache;
}

py::dict resultDict(const std::vector<WindowScore>& scores) {
  const py::ssize_t count = static_cast<py::ssize_t>(scores.size());
  py::array_t<long> starts(count);
  py::array_t<bool> valid(count);
  py::array_t<double> zeta(count), sigma(count), xi(count);
  auto s = starts.mutable_unchecked<1>();
  auto v = valid.mutable_unchecked<1>();
  auto z = zeta.mutable_unchecked<1>(), m = sigma.mutable_unchecked<1>(),
       x = xi.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < count; ++i) {
    const WindowScore& w = scores[static_cast<size_t>(i)];
    s(i) = w.windowStart;
    v(i) = w.valid;
    // An invalid window ("no movement") has no ζ, σ̄ or ξ: NaN, where synil_score leaves the
    // CSV fields empty.
    z(i) = w.valid ? w.synergyLevel : kNan;
    m(i) = w.valid ? w.meanStd : kNan;
    x(i) = w.valid ? w.score : kNan;
  }
  py::dict out;
  out["window_start"] = starts;
  out["valid"] = valid;
  out["synergy_level"] = zeta;
  out["mean_std"] = sigma;
  out["score"] = xi;
  return out;
}

SynergyParams checkedParams(int horizon, const py::object& stride, double eta,
                            const std::string& what) {
  SynergyParams params;
  params.horizon = horizon;
  params.stride = stride.is_none() ? horizon : stride.cast<int>();
  params.eta = eta;
  if (const std::string problem = synergyParamsProblem(params); !problem.empty())
    throw InputError(what + ": " + problem);
  return params;
}

py::dict score(const py::object& data, const py::object& horizonArg, const py::object& strideArg,
               double eta, const py::object& statsArg, int threads) {
  const std::string what = "synil.score: data";
  bool copied = false;
  DoubleArray array = asDoubleArray(data, what, 2, 3, &copied);
  const bool windowsGiven = array.ndim() == 3;
  const long dims = static_cast<long>(array.shape(array.ndim() - 1));
  const long rows = windowsGiven ? static_cast<long>(array.shape(0) * array.shape(1))
                                 : static_cast<long>(array.shape(0));
  int horizon = horizonArg.is_none() ? 20 : horizonArg.cast<int>();
  if (windowsGiven) {
    const int shapeHorizon = static_cast<int>(array.shape(1));
    if (!horizonArg.is_none() && horizon != shapeHorizon)
      throw InputError(what + ": windows of " + std::to_string(shapeHorizon) +
                       " steps (shape[1]) but horizon=" + std::to_string(horizon));
    horizon = shapeHorizon;
    if (!strideArg.is_none())
      throw InputError(what + ": stride applies to an episode (T, N), not to windows (W, H, N)");
  }
  const SynergyParams params = checkedParams(horizon, strideArg, eta, "synil.score");
  if (dims < 1) throw InputError(what + ": no columns");
  if (threads < 0)
    throw InputError("synil.score: threads must be >= 0, got " + std::to_string(threads));
  if (!statsArg.is_none() && !py::isinstance<NormalizationStats>(statsArg))
    throw InputError("synil.score: stats must be a synil.NormalizationStats or None, got " +
                     py::str(statsArg.get_type().attr("__name__")).cast<std::string>());
  const NormalizationStats* stats =
      statsArg.is_none() ? nullptr : statsArg.cast<const NormalizationStats*>();
  if (stats && stats->dims() != dims)
    throw InputError(what + ": " + std::to_string(dims) + " columns, the statistics have " +
                     std::to_string(stats->dims()) + " (state " + std::to_string(stats->stateDim) +
                     " + action " + std::to_string(stats->actionDim) + ")");

  std::vector<WindowScore> scores;
  {
    py::gil_scoped_release release;
    const double* values = array.data();
    requireFinite(values, rows, dims, what, windowsGiven ? horizon : 0);
    RowMatrix normalized;  // only with statistics: the caller's array is never written
    if (stats) {
      normalized = Eigen::Map<const RowMatrix>(values, rows, dims);
      stats->normalizeRows(normalized);
      values = normalized.data();
    }
    // Windows are blocks of consecutive rows, so both inputs are scored in place.
    std::vector<const double*> windows;
    const long count = windowsGiven ? static_cast<long>(array.shape(0))
                                    : windowCount(rows, horizon, params.stride);
    const long step = windowsGiven ? horizon : params.stride;
    windows.reserve(static_cast<size_t>(count));
    for (long w = 0; w < count; ++w) windows.push_back(values + w * step * dims);
    ScorerCache& cache = scorerCache();
    std::lock_guard<std::mutex> lock(cache.mutex);
    cache.get(static_cast<int>(dims), horizon, eta, threads).score(windows, scores);
    for (long w = 0; w < count; ++w)
      scores[static_cast<size_t>(w)].windowStart = windowsGiven ? w : w * params.stride;
  }
  py::dict out = resultDict(scores);
  out["input_copied"] = copied;
  return out;
}

std::unique_ptr<StreamingScorer> makeStreamingScorer(const NormalizationStats& stats, int horizon,
                                                     const py::object& stride, double eta) {
  return std::make_unique<StreamingScorer>(
      stats, checkedParams(horizon, stride, eta, "synil.StreamingScorer"));
}

// The streaming scorer's own errors (non-finite samples) are std::invalid_argument naming the
// dimension; the binding raises them as InputError with the same message.
template <typename Push>
py::object pushAndScore(Push push) {
  WindowScore score;
  bool completed = false;
  {
    py::gil_scoped_release release;
    try {
      completed = push(&score);
    } catch (const std::invalid_argument& e) {
      throw InputError(e.what());
    }
  }
  if (!completed) return py::none();
  py::dict row;
  row["window_start"] = score.windowStart;
  row["valid"] = score.valid;
  row["synergy_level"] = score.valid ? score.synergyLevel : kNan;
  row["mean_std"] = score.valid ? score.meanStd : kNan;
  row["score"] = score.valid ? score.score : kNan;
  return row;
}

DoubleArray sampleArray(const py::object& value, long size, const std::string& what) {
  DoubleArray a = asDoubleArray(value, what, 1, 1);
  if (a.shape(0) != size)
    throw InputError(what + ": " + std::to_string(a.shape(0)) + " values, expected " +
                     std::to_string(size));
  return a;
}

}  // namespace

void bindScoring(py::module_& m) {
  m.def("score", &score, py::arg("data"), py::arg("horizon") = py::none(),
        py::arg("stride") = py::none(), py::arg("eta") = kPaperEta, py::arg("stats") = py::none(),
        py::arg("threads") = 0,
        R"(Synergy scores of an episode (T, N) or of a stack of windows (W, H, N).

Returns a dict of NumPy arrays: window_start, valid, synergy_level (zeta), mean_std (sigma),
score (xi) -- NaN where a window is invalid -- and input_copied (False when the array was used
in place). Without `stats` the rows are taken as already normalised; with a NormalizationStats
they are raw [s; a] rows, normalised like synil_score does.)");

  py::class_<StreamingScorer>(m, "StreamingScorer",
                              "Live scoring: one (state, action) sample at a time.")
      .def(py::init(&makeStreamingScorer), py::arg("stats"), py::arg("horizon") = 20,
           py::arg("stride") = py::none(), py::arg("eta") = kPaperEta)
      .def(
          "push",
          [](StreamingScorer& s, const py::object& state, const py::object& action) {
            const DoubleArray st =
                sampleArray(state, s.stats().stateDim, "synil.StreamingScorer.push: state");
            const DoubleArray ac =
                sampleArray(action, s.stats().actionDim, "synil.StreamingScorer.push: action");
            return pushAndScore([&](WindowScore* w) { return s.push(st.data(), ac.data(), w); });
          },
          py::arg("state"), py::arg("action"),
          "Pushes a raw sample; returns the window's score dict when it completed one, else None.")
      .def(
          "push_normalized",
          [](StreamingScorer& s, const py::object& sample) {
            const DoubleArray x = sampleArray(sample, s.stats().dims(),
                                              "synil.StreamingScorer.push_normalized: sample");
            return pushAndScore([&](WindowScore* w) { return s.pushNormalized(x.data(), w); });
          },
          py::arg("sample"))
      .def("reset", &StreamingScorer::reset, "Starts a new episode.")
      .def_property_readonly("samples_since_reset", &StreamingScorer::samplesSinceReset)
      .def_property_readonly("horizon", [](const StreamingScorer& s) { return s.params().horizon; })
      .def_property_readonly("stride", [](const StreamingScorer& s) { return s.params().stride; })
      .def_property_readonly("eta", [](const StreamingScorer& s) { return s.params().eta; });
}

}  // namespace synil::python
