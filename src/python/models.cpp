// synil.doctor (synil_doctor's analysis as a dict) and synil.RewardModel (SSRR's learned reward).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

#include "array_input.h"
#include "bindings.h"
#include "synil/core/errors.h"
#include "synil/data/dataset_io.h"
#include "synil/eval/doctor.h"
#include "synil/eval/doctor_input.h"
#include "synil/eval/doctor_report.h"
#include "synil/io/stats_io.h"
#include "synil/learning/reward_model.h"

namespace synil::python {

namespace {

py::object doctor(const std::string& path, const std::string& format,
                  const std::vector<std::string>& obsKeys, const std::string& filterKey,
                  const std::string& topics, const py::object& statsArg, int horizon,
                  const py::object& stride, double eta, double controlHz) {
  DoctorParams params;
  params.synergy.horizon = horizon;
  params.synergy.stride = stride.is_none() ? horizon : stride.cast<int>();
  params.synergy.eta = eta;
  params.checks.controlHz = controlHz;
  if (const std::string problem = synergyParamsProblem(params.synergy); !problem.empty())
    throw InputError("synil.doctor: " + problem);
  if (!(controlHz > 0.0))
    throw InputError("synil.doctor: control_hz must be > 0, got " + std::to_string(controlHz));
  DatasetLoadOptions options;
  options.format = parseDatasetFormat(format);
  options.obsKeys = obsKeys;
  options.filterKey = filterKey;
  options.topicsConfig = topics;
  // stats: None (the data's own), a path to a statistics YAML, or a NormalizationStats.
  NormalizationStats stats;
  std::string statsName;
  const bool statsGiven = !statsArg.is_none();
  if (py::isinstance<py::str>(statsArg)) {
    statsName = statsArg.cast<std::string>();
    stats = loadStats(statsName);
  } else if (statsGiven) {
    if (!py::isinstance<NormalizationStats>(statsArg))
      throw InputError("synil.doctor: stats must be a path, a synil.NormalizationStats or None");
    stats = statsArg.cast<NormalizationStats>();
    statsName = "NormalizationStats given to synil.doctor";
  }
  std::string json;
  {
    py::gil_scoped_release release;
    DoctorInput in = loadDoctorInput(path, options);
    if (in.data.episodes.empty() && in.unreadable.empty()) throw InputError(path + ": no episodes");
    const DoctorReport report = runDoctor(in.data, in.evidence, in.unreadable,
                                          statsGiven ? &stats : nullptr, statsName, params, path);
    json = doctorJson(report);
  }
  // The same document synil_doctor --json writes (docs/doctor.md), parsed into a dict.
  return py::module_::import("json").attr("loads")(json);
}

py::array_t<double> predict(const RewardModel& model, const py::object& statesArg,
                            const py::object& actionsArg) {
  const std::string what = "synil.RewardModel.predict";
  const DoubleArray s = asDoubleArray(statesArg, what + ": states", 2, 2);
  const DoubleArray a = asDoubleArray(actionsArg, what + ": actions", 2, 2);
  if (s.shape(0) != a.shape(0))
    throw InputError(what + ": " + std::to_string(s.shape(0)) + " states but " +
                     std::to_string(a.shape(0)) + " actions");
  if (s.shape(1) != model.stateDim() || a.shape(1) != model.actionDim())
    throw InputError(what + ": states (T, " + std::to_string(s.shape(1)) + ") and actions (T, " +
                     std::to_string(a.shape(1)) + "), the model takes (T, " +
                     std::to_string(model.stateDim()) + ") and (T, " +
                     std::to_string(model.actionDim()) + ")");
  Eigen::VectorXd rewards;
  {
    py::gil_scoped_release release;
    requireFinite(s.data(), s.shape(0), s.shape(1), what + ": states");
    requireFinite(a.data(), a.shape(0), a.shape(1), what + ": actions");
    rewards = model.predict(Eigen::Map<const RowMatrix>(s.data(), s.shape(0), s.shape(1)),
                            Eigen::Map<const RowMatrix>(a.data(), a.shape(0), a.shape(1)));
  }
  return vectorArray(rewards.data(), rewards.size());
}

py::dict modelInfo(const RewardModel& model) {
  const RewardModelInfo& info = model.info();
  py::dict d;
  d["state_dim"] = info.stateDim;
  d["action_dim"] = info.actionDim;
  d["horizon"] = info.synergy.horizon;
  d["stride"] = info.synergy.stride;
  d["eta"] = info.synergy.eta;
  d["output_scale"] = info.outputScale;
  d["output_offset"] = info.outputOffset;
  d["seed"] = info.seed;
  d["trained_on"] = info.trainedOn;
  d["synil_version"] = info.synilVersion;
  d["validation_r2"] = info.fit.validation.r2;
  d["test_r2"] = reportedTestR2(info.fit);  // NaN below kMinTestWindows test windows
  d["test_windows"] = info.fit.test.windows;
  d["train_r2"] = info.fit.train.r2;
  return d;
}

}  // namespace

void bindModels(py::module_& m) {
  m.def("doctor", &doctor, py::arg("path"), py::arg("format") = "auto",
        py::arg("obs_keys") = std::vector<std::string>{}, py::arg("filter_key") = "",
        py::arg("topics") = "", py::arg("stats") = py::none(), py::arg("horizon") = 20,
        py::arg("stride") = py::none(), py::arg("eta") = kPaperEta, py::arg("control_hz") = 20.0,
        R"(synil_doctor's report (docs/doctor.md) of a dataset file, as the dict of its JSON.

stats: None (the data's own statistics), a statistics YAML path, or a NormalizationStats.)");

  py::class_<RewardModel, std::unique_ptr<RewardModel>>(
      m, "RewardModel", "SSRR's learned reward r(s, a) (a synil_train_reward output).")
      .def_static(
          "load",
          [](const std::string& path) {
            py::gil_scoped_release release;
            return std::make_unique<RewardModel>(RewardModel::load(path));
          },
          py::arg("path"))
      .def("predict", &predict, py::arg("states"), py::arg("actions"),
           "Rewards (T,) of raw states (T, dim s) and actions (T, dim a).")
      .def_property_readonly("state_dim", &RewardModel::stateDim)
      .def_property_readonly("action_dim", &RewardModel::actionDim)
      .def_property_readonly("stats", &RewardModel::stats, py::return_value_policy::copy)
      .def_property_readonly("info", &modelInfo);
}

}  // namespace synil::python
