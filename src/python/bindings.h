// The parts of the `synil` Python module (src/python/module.cpp puts them together).
#pragma once

#include <pybind11/pybind11.h>

#include "synil/core/dataset.h"

namespace synil::python {

namespace py = pybind11;

void bindScoring(py::module_& m);      // score, StreamingScorer
void bindData(py::module_& m);         // NormalizationStats, load_dataset
void bindModels(py::module_& m);       // doctor, RewardModel
void bindPeerScorers(py::module_& m);  // sparc, ksg_*, deminf_episode_scores

// A Dataset from what load_dataset returns (a dict with "episodes") or from a list of episode
// dicts / (states, actions) pairs; InputError naming the episode and field otherwise.
Dataset datasetFromPython(const py::handle& object, const std::string& what);
// The dict load_dataset returns.
py::dict datasetToPython(const Dataset& data);

}  // namespace synil::python
