// Robomimic HDF5 (hdf5_io.h) and the HDF5 layout detection.
#include "synil/io/hdf5_io.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "hdf5_direct.h"
#include "hdf5_file.h"
#include "synil/core/errors.h"
#include "synil/core/operator_tier.h"
#include "synil/sim/arm_task.h"

namespace synil {
namespace {

struct ObsKey {
  std::string name;
  int offset;
  int size;
};

std::vector<ObsKey> obsLayout(int stateDim) {
  if (stateDim == kObservationDim)
    return {{"robot0_eef_pos", obs::kEefPos, 3},
            {"robot0_eef_quat", obs::kEefQuat, 4},
            {"robot0_gripper_qpos", obs::kFingers, 2},
            {"object", obs::kCanPos, 14}};
  return {{"state", 0, stateDim}};
}

std::string joined(const std::vector<std::string>& items, const char* sep = ", ") {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : sep) + item;
  return out;
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = text.find(',', start);
    const std::string part = text.substr(start, comma == std::string::npos ? comma : comma - start);
    if (!part.empty()) out.push_back(part);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

// demo_2 before demo_10; names without a number after the numbered ones, by name.
bool demoLess(const std::string& a, const std::string& b) {
  auto number = [](const std::string& s) -> long {
    const size_t u = s.find_last_of('_');
    if (u == std::string::npos || u + 1 >= s.size()) return -1;
    char* end = nullptr;
    const long v = std::strtol(s.c_str() + u + 1, &end, 10);
    return *end == '\0' ? v : -1;
  };
  const long na = number(a), nb = number(b);
  if ((na < 0) != (nb < 0)) return na >= 0;
  if (na != nb) return na < nb;
  return a < b;
}

std::string lengths(const std::string& a, hsize_t na, const std::string& b, hsize_t nb) {
  return "'" + a + "' has " + std::to_string(static_cast<unsigned long long>(na)) + " rows but '" +
         b + "' has " + std::to_string(static_cast<unsigned long long>(nb));
}

}  // namespace

std::vector<FilterKey> robomimicFilterKeys(const Dataset& dataset) {
  std::map<std::string, std::vector<std::string>> keys;
  std::map<std::string, std::vector<size_t>> byOperator;
  for (size_t i = 0; i < dataset.episodes.size(); ++i) {
    const EpisodeInfo& info = dataset.episodes[i].info;
    const std::string demo = "demo_" + std::to_string(i);
    if (!info.tier.empty()) keys[info.tier].push_back(demo);
    if (!info.operatorId.empty()) keys[info.operatorId].push_back(demo);
    byOperator[info.operatorId].push_back(i);
  }
  std::vector<bool> valid(dataset.episodes.size(), false);
  long validCount = 0;
  for (const auto& [op, indices] : byOperator)
    for (size_t p = 9; p < indices.size(); p += 10) valid[indices[p]] = true, ++validCount;
  if (validCount == 0 && dataset.episodes.size() >= 2) valid.back() = true;
  for (size_t i = 0; i < dataset.episodes.size(); ++i)
    keys[valid[i] ? "valid" : "train"].push_back("demo_" + std::to_string(i));
  std::vector<FilterKey> out;
  for (auto& [name, demos] : keys) out.push_back({name, std::move(demos)});
  return out;
}

void writeRobomimicHdf5(const std::string& path, const Dataset& dataset,
                        const RobomimicWriteOptions& options) {
  const std::vector<ObsKey> layout = obsLayout(dataset.stateDim);
  h5::PartialFile partial(path);
  const hid_t file = partial.file().id.get();
  h5::Id data = h5::createGroup(file, "data");
  long total = 0;
  for (size_t i = 0; i < dataset.episodes.size(); ++i) {
    const Episode& e = dataset.episodes[i];
    const long T = e.steps();
    if (e.states.cols() != dataset.stateDim || e.actions.cols() != dataset.actionDim)
      throw std::invalid_argument("writeRobomimicHdf5: episode '" + e.name +
                                  "' has other dimensions than the dataset");
    total += T;
    h5::Id demo = h5::createGroup(data.get(), "demo_" + std::to_string(i));
    RowMatrix next(T, dataset.stateDim);
    for (long t = 0; t < T; ++t) next.row(t) = e.nextState(t);
    for (const char* group : {"obs", "next_obs"}) {
      h5::Id g = h5::createGroup(demo.get(), group);
      const RowMatrix& source = std::strcmp(group, "obs") == 0 ? e.states : next;
      for (const ObsKey& key : layout) {
        const RowMatrix block = source.middleCols(key.offset, key.size);
        h5::writeDoubles(g.get(), key.name, block.data(), T, key.size);
      }
    }
    h5::writeDoubles(demo.get(), "actions", e.actions.data(), T, dataset.actionDim);
    h5::writeDoubles(demo.get(), "states", e.states.data(), T, dataset.stateDim);
    std::vector<double> rewards(T, 0.0);
    std::vector<int64_t> dones(T, 0);
    const bool hasRewards = e.rewards.size() == T;
    for (long t = 0; t < T; ++t) rewards[t] = hasRewards ? e.rewards(t) : 0.0;
    if (T > 0 && e.info.success) {
      dones[T - 1] = 1;
      if (!hasRewards) rewards[T - 1] = 1.0;
    }
    h5::writeDoubles(demo.get(), "rewards", rewards.data(), T, 0);
    h5::writeInt64(demo.get(), "dones", dones);
    h5::writeAttr(demo.get(), "num_samples", static_cast<int64_t>(T));
    h5::writeAttr(demo.get(), "synil_name", e.name);
    h5::writeAttr(demo.get(), "synil_operator_id", e.info.operatorId);
    h5::writeAttr(demo.get(), "synil_tier", e.info.tier);
    h5::writeAttr(demo.get(), "synil_task", e.info.task);
    h5::writeAttr(demo.get(), "synil_seed", static_cast<int64_t>(e.info.seed));
    h5::writeAttr(demo.get(), "synil_success", static_cast<int64_t>(e.info.success));
    h5::writeAttr(demo.get(), "synil_dropped", static_cast<int64_t>(e.info.dropped));
    h5::writeAttr(demo.get(), "synil_has_final_state",
                  static_cast<int64_t>(e.finalState.size() == dataset.stateDim));
    h5::writeAttr(demo.get(), "synil_has_rewards", static_cast<int64_t>(hasRewards));
    if (!e.modelXml.empty()) h5::writeAttr(demo.get(), "model_file", e.modelXml);
  }
  std::string envName = options.envName;
  if (envName.empty())
    envName = !dataset.episodes.empty() && !dataset.episodes[0].info.task.empty()
                  ? dataset.episodes[0].info.task
                  : "synil";
  h5::writeAttr(data.get(), "total", static_cast<int64_t>(total));
  const nlohmann::json envArgs = {{"env_name", envName},
                                  {"type", 1},
                                  {"env_kwargs", {{"control_freq", 20}}},
                                  {"writer", "synil"}};
  // Invalid UTF-8 in a name is replaced (U+FFFD) rather than failing the export.
  h5::writeAttr(data.get(), "env_args",
                envArgs.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  std::vector<std::string> keyNames;
  for (const ObsKey& k : layout) keyNames.push_back(k.name);
  h5::writeAttr(data.get(), "synil_obs_keys", joined(keyNames, ","));
  h5::Id mask = h5::createGroup(file, "mask");
  for (const FilterKey& key : robomimicFilterKeys(dataset))
    h5::writeStrings(mask.get(), key.name, key.demos);
  data.reset();
  mask.reset();
  partial.commit();
}

namespace detail {

bool demoNameLess(const std::string& a, const std::string& b) { return demoLess(a, b); }

std::vector<std::string> robomimicObsKeysDirect(const std::string& path) {
  h5::File f = h5::openRead(path);
  h5::Id data = h5::openGroup(f, "data");
  std::vector<std::string> demos = h5::children(data.get());
  if (demos.empty()) return {};
  std::sort(demos.begin(), demos.end(), demoLess);
  std::vector<std::string> out;
  const std::string obsPath = "data/" + demos.front() + "/obs";
  h5::Id obsGroup = h5::openGroup(f, obsPath);
  for (const std::string& key : h5::children(obsGroup.get())) {
    const auto dims = h5::shape(f, obsPath + "/" + key);
    out.push_back(key + " (" + std::to_string(dims.size() > 1 ? dims[1] : 1) + ")");
  }
  return out;
}

Dataset readRobomimicHdf5Direct(const std::string& path, const RobomimicReadOptions& options) {
  h5::File f = h5::openRead(path);
  h5::Id data = h5::openGroup(f, "data");
  std::vector<std::string> demos;
  for (const std::string& name : h5::children(data.get()))
    if (h5::isGroup(data.get(), name)) demos.push_back(name);
  std::sort(demos.begin(), demos.end(), demoLess);
  if (demos.empty()) throw InputError(path + ": group 'data' holds no demos");

  // Masks: the filter, and tier/operator labels for files not written by synil.
  std::vector<std::string> maskKeys;
  if (h5::isGroup(f.id.get(), "mask")) {
    h5::Id mask = h5::openGroup(f, "mask");
    maskKeys = h5::children(mask.get());
  }
  std::map<std::string, std::string> tierOf, operatorOf;
  for (const std::string& key : maskKeys) {
    const bool tier = isOperatorTier(key);
    const bool op = key.find("_operator_") != std::string::npos;
    if (!tier && !op) continue;
    for (const std::string& demo : h5::readStrings(f, "mask/" + key))
      (tier ? tierOf : operatorOf)[demo] = key;
  }
  if (!options.filterKey.empty()) {
    if (std::find(maskKeys.begin(), maskKeys.end(), options.filterKey) == maskKeys.end())
      throw InputError(path + ": no filter key '" + options.filterKey + "' (mask/" +
                       options.filterKey + "); the file has: " +
                       (maskKeys.empty() ? std::string("no mask group") : joined(maskKeys)));
    const std::vector<std::string> listed = h5::readStrings(f, "mask/" + options.filterKey);
    const std::set<std::string> keep(listed.begin(), listed.end());
    for (const std::string& demo : keep)
      if (std::find(demos.begin(), demos.end(), demo) == demos.end())
        throw InputError(path + ": mask/" + options.filterKey + " lists '" + demo +
                         "', which is not in data/");
    demos.erase(std::remove_if(demos.begin(), demos.end(),
                               [&](const std::string& d) { return !keep.count(d); }),
                demos.end());
    if (demos.empty()) throw InputError(path + ": mask/" + options.filterKey + " is empty");
  }

  // robosuite's own collection files (the raw input of robomimic's converter) hold the simulator
  // state per step in data/demo_N/states and no obs group: that flattened state is the state.
  const bool robosuiteRaw = !h5::isGroup(f.id.get(), "data/" + demos.front() + "/obs") &&
                            h5::exists(f.id.get(), "data/" + demos.front() + "/states");
  if (robosuiteRaw && !options.obsKeys.empty())
    throw InputError(path +
                     ": --obs-keys does not apply to a robosuite collection file (its "
                     "demos have 'states', no 'obs' group)");
  auto statePath = [robosuiteRaw](const std::string& base, const std::string& key) {
    return robosuiteRaw ? base + "/" + key : base + "/obs/" + key;
  };
  std::vector<std::string> keys = options.obsKeys;
  if (robosuiteRaw) keys = {"states"};
  if (keys.empty() && h5::hasAttr(data.get(), "synil_obs_keys"))
    keys = split(h5::readAttrString(f, data.get(), "data", "synil_obs_keys"));
  if (keys.empty()) {
    const std::string obsPath = "data/" + demos.front() + "/obs";
    h5::Id obsGroup = h5::openGroup(f, obsPath);
    keys = h5::children(obsGroup.get());
    std::sort(keys.begin(), keys.end());
  }
  if (keys.empty()) throw InputError(path + ": data/" + demos.front() + "/obs has no keys");

  Dataset dataset;
  std::vector<int> keySizes;
  for (const std::string& demo : demos) {
    const std::string base = "data/" + demo;
    h5::Id group = h5::openGroup(f, base);
    std::vector<hsize_t> adims;
    const std::vector<double> actions = h5::readDoubles(f, base + "/actions", &adims);
    const hsize_t T = adims.empty() ? 0 : adims[0];
    const int actionDim = adims.size() > 1 ? static_cast<int>(adims[1]) : 1;
    if (h5::hasAttr(group.get(), "num_samples")) {
      const int64_t n = h5::readAttrInt(f, group.get(), base, "num_samples");
      if (n != static_cast<int64_t>(T))
        throw InputError(path + ": " + base + " attribute num_samples = " + std::to_string(n) +
                         " but '" + base + "/actions' has " + std::to_string(T) + " rows");
    }
    Episode e;
    e.name = demo;
    const bool synil = h5::hasAttr(group.get(), "synil_name");
    // State: the obs keys side by side (and the same from next_obs for the final state).
    std::vector<std::vector<double>> blocks, nextBlocks;
    std::vector<int> sizes;
    bool haveNext = !robosuiteRaw && h5::isGroup(f.id.get(), base + "/next_obs");
    // The model each robosuite demo was recorded with (MJCF text), kept with the episode.
    if (h5::hasAttr(group.get(), "model_file"))
      e.modelXml = h5::readAttrString(f, group.get(), base, "model_file");
    for (const std::string& key : keys) {
      const std::string p = statePath(base, key);
      if (!h5::exists(f.id.get(), p)) {
        std::vector<std::string> have;
        if (h5::isGroup(f.id.get(), base + "/obs")) {
          h5::Id og = h5::openGroup(f, base + "/obs");
          have = h5::children(og.get());
        }
        throw InputError(path + ": missing dataset '" + p + "' (obs keys there: " + joined(have) +
                         ")");
      }
      std::vector<hsize_t> dims;
      blocks.push_back(h5::readDoubles(f, p, &dims));
      if (dims.empty() || dims[0] != T)
        throw InputError(path + ": " +
                         lengths(base + "/actions", T, p, dims.empty() ? 0 : dims[0]));
      sizes.push_back(dims.size() > 1 ? static_cast<int>(dims[1]) : 1);
      const std::string np = base + "/next_obs/" + key;
      if (haveNext && h5::exists(f.id.get(), np)) {
        std::vector<hsize_t> ndims;
        nextBlocks.push_back(h5::readDoubles(f, np, &ndims));
        if (ndims != dims)
          throw InputError(path + ": " + lengths(p, dims[0], np, ndims.empty() ? 0 : ndims[0]));
      } else {
        haveNext = false;
      }
    }
    if (keySizes.empty()) {
      keySizes = sizes;
      dataset.actionDim = actionDim;
      for (int s : sizes) dataset.stateDim += s;
    } else if (sizes != keySizes || actionDim != dataset.actionDim) {
      throw InputError(path + ": " + base + " has other obs/action sizes than data/" +
                       demos.front());
    }
    e.states.resize(static_cast<long>(T), dataset.stateDim);
    e.actions = Eigen::Map<const RowMatrix>(actions.data(), static_cast<long>(T), actionDim);
    Eigen::RowVectorXd last(dataset.stateDim);
    int offset = 0;
    for (size_t k = 0; k < keys.size(); ++k) {
      e.states.middleCols(offset, sizes[k]) =
          Eigen::Map<const RowMatrix>(blocks[k].data(), static_cast<long>(T), sizes[k]);
      if (haveNext && T > 0)
        last.segment(offset, sizes[k]) = Eigen::Map<const Eigen::RowVectorXd>(
            nextBlocks[k].data() + (T - 1) * sizes[k], sizes[k]);
      offset += sizes[k];
    }
    auto optionalSeries = [&](const std::string& name, std::vector<double>& out) {
      const std::string p = base + "/" + name;
      if (!h5::exists(f.id.get(), p)) return false;
      std::vector<hsize_t> dims;
      out = h5::readDoubles(f, p, &dims);
      if (out.size() != T)
        throw InputError(path + ": " + lengths(base + "/actions", T, p, out.size()));
      return true;
    };
    std::vector<double> rewards, dones;
    const bool hasRewards = optionalSeries("rewards", rewards);
    const bool hasDones = optionalSeries("dones", dones);
    if (synil) {
      auto str = [&](const char* n) { return h5::readAttrString(f, group.get(), base, n); };
      auto num = [&](const char* n) { return h5::readAttrInt(f, group.get(), base, n); };
      e.name = str("synil_name");
      e.info.operatorId = str("synil_operator_id");
      e.info.tier = str("synil_tier");
      e.info.task = str("synil_task");
      e.info.seed = static_cast<uint32_t>(num("synil_seed"));
      e.info.success = num("synil_success") != 0;
      e.info.dropped = num("synil_dropped");
      if (haveNext && T > 0 && num("synil_has_final_state") != 0) e.finalState = last;
      if (hasRewards && num("synil_has_rewards") != 0)
        e.rewards = Eigen::Map<const Eigen::VectorXd>(rewards.data(), static_cast<long>(T));
    } else {
      e.info.tier = tierOf.count(demo) ? tierOf[demo] : "";
      e.info.operatorId = operatorOf.count(demo) ? operatorOf[demo] : "";
      e.info.success = hasDones && T > 0 && dones[T - 1] != 0.0;
      if (haveNext && T > 0) e.finalState = last;
      if (hasRewards)
        e.rewards = Eigen::Map<const Eigen::VectorXd>(rewards.data(), static_cast<long>(T));
    }
    dataset.episodes.push_back(std::move(e));
  }
  for (size_t k = 0; k < keys.size(); ++k)
    for (int i = 0; i < keySizes[k]; ++i)
      dataset.stateNames.push_back(keys[k] + (keySizes[k] > 1 ? "_" + std::to_string(i) : ""));
  for (int i = 0; i < dataset.actionDim; ++i)
    dataset.actionNames.push_back("a_" + std::to_string(i));
  return dataset;
}

}  // namespace detail

bool hasHdf5Signature(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  static const char kMagic[8] = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  for (std::streamoff offset : {0, 512, 1024, 2048}) {
    char buffer[8] = {};
    in.clear();
    in.seekg(offset);
    if (!in.read(buffer, 8)) return false;
    if (std::memcmp(buffer, kMagic, 8) == 0) return true;
  }
  return false;
}

Hdf5Layout detail::detectHdf5LayoutDirect(const std::string& path) {
  h5::File f = h5::openRead(path);
  if (h5::isGroup(f.id.get(), "data")) return Hdf5Layout::kRobomimic;
  if (h5::exists(f.id.get(), "observations")) return Hdf5Layout::kD4rl;
  return Hdf5Layout::kUnknown;
}

}  // namespace synil
