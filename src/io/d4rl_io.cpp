// D4RL HDF5 (hdf5_io.h): one flat table of transitions, split into episodes at terminals|timeouts.
#include <string>

#include "hdf5_direct.h"
#include "hdf5_file.h"
#include "synil/core/errors.h"
#include "synil/io/hdf5_io.h"

namespace synil {
namespace {

std::string rows(const std::vector<hsize_t>& dims) {
  return std::to_string(static_cast<unsigned long long>(dims.empty() ? 0 : dims[0]));
}

const char* const kActionLogProbs = "infos/action_log_probs";

}  // namespace

Dataset detail::readD4rlHdf5Direct(const std::string& path) {
  h5::File f = h5::openRead(path);
  for (const char* key : {"observations", "actions", "rewards", "terminals", "timeouts"})
    if (!h5::exists(f.id.get(), key))
      throw InputError(path + ": missing dataset '" + key +
                       "' (D4RL needs observations, actions, rewards, terminals, timeouts)");
  std::vector<hsize_t> odims, adims, rdims;
  const std::vector<double> observations = h5::readDoubles(f, "observations", &odims);
  const std::vector<double> actions = h5::readDoubles(f, "actions", &adims);
  const std::vector<double> rewards = h5::readDoubles(f, "rewards", &rdims);
  const std::vector<uint8_t> terminals = h5::readFlags(f, "terminals");
  const std::vector<uint8_t> timeouts = h5::readFlags(f, "timeouts");
  const hsize_t N = odims.empty() ? 0 : odims[0];
  auto mismatch = [&](const std::string& name, const std::string& count) {
    return InputError(path + ": dataset '" + name + "' has " + count +
                      " rows but 'observations' has " + rows(odims));
  };
  if (adims.empty() || adims[0] != N) throw mismatch("actions", rows(adims));
  if (rewards.size() != N) throw mismatch("rewards", std::to_string(rewards.size()));
  if (terminals.size() != N) throw mismatch("terminals", std::to_string(terminals.size()));
  if (timeouts.size() != N) throw mismatch("timeouts", std::to_string(timeouts.size()));
  if (N == 0) throw InputError(path + ": 'observations' has no rows");
  const long k = odims.size() > 1 ? static_cast<long>(odims[1]) : 1;
  const long m = adims.size() > 1 ? static_cast<long>(adims[1]) : 1;
  std::vector<double> next;
  if (h5::exists(f.id.get(), "next_observations")) {
    std::vector<hsize_t> ndims;
    next = h5::readDoubles(f, "next_observations", &ndims);
    if (ndims != odims)
      throw mismatch("next_observations",
                     rows(ndims) + (ndims.size() > 1 && odims.size() > 1 && ndims[1] != odims[1]
                                        ? " (and other columns)"
                                        : ""));
  }

  // D4RL's stochastic behaviours store the log density of each action; absent in most files.
  std::vector<double> logProbs;
  if (h5::exists(f.id.get(), kActionLogProbs)) {
    std::vector<hsize_t> ldims;
    logProbs = h5::readDoubles(f, kActionLogProbs, &ldims);
    if (logProbs.size() != N) throw mismatch(kActionLogProbs, std::to_string(logProbs.size()));
  }

  Dataset dataset;
  dataset.stateDim = static_cast<int>(k);
  dataset.actionDim = static_cast<int>(m);
  long start = 0;
  for (long i = 0; i < static_cast<long>(N); ++i) {
    const bool end = terminals[i] || timeouts[i] || i + 1 == static_cast<long>(N);
    if (!end) continue;
    const long T = i - start + 1;
    Episode e;
    e.name = "episode_" + std::to_string(dataset.episodes.size());
    e.firstLine = 0;
    e.states = Eigen::Map<const RowMatrix>(observations.data() + start * k, T, k);
    e.actions = Eigen::Map<const RowMatrix>(actions.data() + start * m, T, m);
    e.rewards = Eigen::Map<const Eigen::VectorXd>(rewards.data() + start, T);
    e.info.success = terminals[i] != 0;
    if (!logProbs.empty())
      e.actionLogProbs = Eigen::Map<const Eigen::VectorXd>(logProbs.data() + start, T);
    if (!next.empty()) e.finalState = Eigen::Map<const Eigen::RowVectorXd>(next.data() + i * k, k);
    dataset.episodes.push_back(std::move(e));
    start = i + 1;
  }
  for (int i = 0; i < dataset.stateDim; ++i) dataset.stateNames.push_back("s_" + std::to_string(i));
  for (int i = 0; i < dataset.actionDim; ++i)
    dataset.actionNames.push_back("a_" + std::to_string(i));
  return dataset;
}

void writeD4rlHdf5(const std::string& path, const Dataset& dataset) {
  const long N = dataset.totalSteps();
  const int k = dataset.stateDim, m = dataset.actionDim;
  RowMatrix observations(N, k), next(N, k), actions(N, m);
  std::vector<double> rewards(N, 0.0);
  std::vector<uint8_t> terminals(N, 0), timeouts(N, 0);
  // Written only when every episode has them (a partial column would mean nothing).
  bool haveLogProbs = N > 0;
  for (const Episode& e : dataset.episodes)
    if (e.steps() > 0 && e.actionLogProbs.size() != e.steps()) haveLogProbs = false;
  std::vector<double> logProbs(haveLogProbs ? N : 0, 0.0);
  long row = 0;
  for (const Episode& e : dataset.episodes) {
    const long T = e.steps();
    if (T == 0) continue;
    observations.middleRows(row, T) = e.states;
    actions.middleRows(row, T) = e.actions;
    for (long t = 0; t < T; ++t) {
      next.row(row + t) = e.nextState(t);
      rewards[row + t] = e.rewards.size() == T ? e.rewards(t) : 0.0;
    }
    if (haveLogProbs)
      for (long t = 0; t < T; ++t) logProbs[row + t] = e.actionLogProbs(t);
    if (e.rewards.size() != T && e.info.success) rewards[row + T - 1] = 1.0;
    (e.info.success ? terminals : timeouts)[row + T - 1] = 1;
    row += T;
  }
  h5::PartialFile partial(path);
  const hid_t file = partial.file().id.get();
  h5::writeDoubles(file, "observations", observations.data(), N, k);
  h5::writeDoubles(file, "next_observations", next.data(), N, k);
  h5::writeDoubles(file, "actions", actions.data(), N, m);
  h5::writeDoubles(file, "rewards", rewards.data(), N, 0);
  h5::writeUint8(file, "terminals", terminals);
  h5::writeUint8(file, "timeouts", timeouts);
  if (haveLogProbs) {
    h5::createGroup(file, "infos");
    h5::writeDoubles(file, kActionLogProbs, logProbs.data(), N, 0);
  }
  partial.commit();
}

}  // namespace synil
