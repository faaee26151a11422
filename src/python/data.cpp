// synil.NormalizationStats and synil.load_dataset: the statistics YAML and the dataset readers
// the tools use.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "array_input.h"
#include "bindings.h"
#include "synil/core/errors.h"
#include "synil/core/normalizer.h"
#include "synil/data/dataset_io.h"
#include "synil/io/stats_io.h"

namespace synil::python {

namespace {

RowMatrix rowsOf(const py::handle& value, const std::string& what) {
  const DoubleArray a = asDoubleArray(value, what, 2, 2);
  return Eigen::Map<const RowMatrix>(a.data(), a.shape(0), a.shape(1));
}

Episode episodeFromPython(const py::handle& item, size_t index) {
  Episode e;
  e.name = "episode_" + std::to_string(index);
  const std::string where = "episode " + std::to_string(index);
  if (py::isinstance<py::dict>(item)) {
    const py::dict d = py::reinterpret_borrow<py::dict>(item);
    if (d.contains("name")) e.name = py::str(d["name"]).cast<std::string>();
    if (!d.contains("states") || !d.contains("actions"))
      throw InputError(where + " ('" + e.name + "'): needs 'states' and 'actions'");
    e.states = rowsOf(d["states"], where + " ('" + e.name + "'): states");
    e.actions = rowsOf(d["actions"], where + " ('" + e.name + "'): actions");
  } else if (py::isinstance<py::tuple>(item) && py::len(item) == 2) {
    const py::tuple t = py::reinterpret_borrow<py::tuple>(item);
    e.states = rowsOf(t[0], where + ": states");
    e.actions = rowsOf(t[1], where + ": actions");
  } else {
    throw InputError(where + ": expected a dict with 'states' and 'actions' or a pair");
  }
  if (e.states.rows() != e.actions.rows())
    throw InputError(where + " ('" + e.name + "'): " + std::to_string(e.states.rows()) +
                     " state rows but " + std::to_string(e.actions.rows()) + " action rows");
  return e;
}

py::dict episodeToPython(const Episode& e) {
  py::dict d;
  d["name"] = e.name;
  d["states"] = matrixArray(e.states.data(), e.states.rows(), e.states.cols());
  d["actions"] = matrixArray(e.actions.data(), e.actions.rows(), e.actions.cols());
  d["rewards"] = vectorArray(e.rewards.data(), e.rewards.size());
  d["final_state"] = vectorArray(e.finalState.data(), e.finalState.size());
  d["first_line"] = e.firstLine;
  d["operator"] = e.info.operatorId;
  d["tier"] = e.info.tier;
  d["task"] = e.info.task;
  d["seed"] = e.info.seed;
  d["success"] = e.info.success;
  d["dropped"] = e.info.dropped;
  return d;
}

NormalizationStats fitStats(const py::handle& data) {
  const Dataset dataset = datasetFromPython(data, "synil.NormalizationStats.fit");
  // As synil_score: statistics of finite data only; a NaN would poison every dimension's mean.
  for (const Episode& e : dataset.episodes) {
    const NonFiniteValue bad = findNonFinite(e);
    if (bad.found)
      throw InputError("synil.NormalizationStats.fit: episode '" + e.name + "': non-finite value " +
                       std::to_string(bad.value) + " at step " + std::to_string(bad.step) +
                       ", column " + dataset.dimensionName(bad.dimension));
  }
  py::gil_scoped_release release;
  return computeStats(dataset);
}

py::array_t<double> normalize(const NormalizationStats& stats, const py::object& rows) {
  RowMatrix m = rowsOf(rows, "synil.NormalizationStats.normalize: rows");
  if (m.cols() != stats.dims())
    throw InputError("synil.NormalizationStats.normalize: rows: " + std::to_string(m.cols()) +
                     " columns, the statistics have " + std::to_string(stats.dims()));
  stats.normalizeRows(m);
  return matrixArray(m.data(), m.rows(), m.cols());
}

}  // namespace

Dataset datasetFromPython(const py::handle& object, const std::string& what) {
  py::handle episodes = object;
  if (py::isinstance<py::dict>(object)) {
    const py::dict d = py::reinterpret_borrow<py::dict>(object);
    if (!d.contains("episodes")) throw InputError(what + ": a dict without 'episodes'");
    episodes = d["episodes"];
  }
  if (!py::isinstance<py::sequence>(episodes))
    throw InputError(what + ": expected load_dataset's dict or a list of episodes");
  Dataset data;
  size_t index = 0;
  for (const py::handle item : episodes) {
    Episode e = episodeFromPython(item, index);
    if (index == 0) {
      data.stateDim = static_cast<int>(e.states.cols());
      data.actionDim = static_cast<int>(e.actions.cols());
    } else if (e.states.cols() != data.stateDim || e.actions.cols() != data.actionDim) {
      throw InputError(what + ": episode " + std::to_string(index) + " ('" + e.name + "') has " +
                       std::to_string(e.states.cols()) + " + " + std::to_string(e.actions.cols()) +
                       " columns, episode 0 has " + std::to_string(data.stateDim) + " + " +
                       std::to_string(data.actionDim));
    }
    data.episodes.push_back(std::move(e));
    ++index;
  }
  if (data.episodes.empty()) throw InputError(what + ": no episodes");
  for (int i = 0; i < data.stateDim; ++i) data.stateNames.push_back("s_" + std::to_string(i));
  for (int i = 0; i < data.actionDim; ++i) data.actionNames.push_back("a_" + std::to_string(i));
  return data;
}

py::dict datasetToPython(const Dataset& data) {
  py::dict out;
  out["state_dim"] = data.stateDim;
  out["action_dim"] = data.actionDim;
  out["state_names"] = data.stateNames;
  out["action_names"] = data.actionNames;
  py::list episodes;
  for (const Episode& e : data.episodes) episodes.append(episodeToPython(e));
  out["episodes"] = episodes;
  return out;
}

void bindData(py::module_& m) {
  py::class_<NormalizationStats>(m, "NormalizationStats",
                                 "Per-dimension mean and std of [s; a] (docs/method.md §2).")
      .def_static("fit", &fitStats, py::arg("data"),
                  "From load_dataset's dict, or a list of {'states', 'actions'} dicts or pairs.")
      .def_static(
          "load",
          [](const std::string& path) {
            py::gil_scoped_release release;
            return loadStats(path);
          },
          py::arg("path"), "The YAML synil_score --stats-out writes.")
      .def(
          "save",
          [](const NormalizationStats& s, const std::string& path) {
            py::gil_scoped_release release;
            saveStats(path, s);
          },
          py::arg("path"))
      .def("normalize", &normalize, py::arg("rows"), "(x - mean) / scale of raw [s; a] rows.")
      .def_readonly("state_dim", &NormalizationStats::stateDim)
      .def_readonly("action_dim", &NormalizationStats::actionDim)
      .def_readonly("count", &NormalizationStats::count)
      .def_readonly("names", &NormalizationStats::names)
      .def_readonly("constant_dimensions", &NormalizationStats::constantDimensions)
      .def_property_readonly("dims", &NormalizationStats::dims)
      .def_property_readonly(
          "mean", [](const NormalizationStats& s) { return vectorArray(s.mean.data(), s.dims()); })
      .def_property_readonly(
          "std", [](const NormalizationStats& s) { return vectorArray(s.std.data(), s.dims()); })
      .def_property_readonly("scale", [](const NormalizationStats& s) {
        return vectorArray(s.scale.data(), s.dims());
      });

  m.def(
      "load_dataset",
      [](const std::string& path, const std::string& format,
         const std::vector<std::string>& obsKeys, const std::string& filterKey,
         const std::string& topics) {
        DatasetLoadOptions options;
        options.format = parseDatasetFormat(format);
        options.obsKeys = obsKeys;
        options.filterKey = filterKey;
        options.topicsConfig = topics;
        Dataset data;
        {
          py::gil_scoped_release release;
          data = loadDataset(path, options);
        }
        return datasetToPython(data);
      },
      py::arg("path"), py::arg("format") = "auto", py::arg("obs_keys") = std::vector<std::string>{},
      py::arg("filter_key") = "", py::arg("topics") = "",
      R"(The tools' readers (CSV, synil bags, a state/action bag, robomimic or D4RL HDF5).

Returns {'state_dim', 'action_dim', 'state_names', 'action_names', 'episodes': [...]}, each
episode a dict of name, states (T, dim s), actions (T, dim a), rewards, final_state and its
labels (operator, tier, task, seed, success, dropped, first_line).)");
}

}  // namespace synil::python
