// The SAC actor without LibTorch (sac.h): inference in float64 on the float32 weights, and the
// snapshot files the D4RL datasets are collected from.
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "synil/core/atomic_file.h"
#include "synil/core/errors.h"
#include "synil/core/portable_random.h"
#include "synil/core/version.h"
#include "synil/io/json_io.h"
#include "synil/learning/sac.h"

namespace synil {
namespace {

constexpr const char* kSnapshotFormat = "synil_sac_policy";

}  // namespace

SacPolicy::SacPolicy(std::vector<SacLayer> layers) : layers_(std::move(layers)) {
  if (layers_.empty()) throw InputError("SAC policy: no layers");
  for (size_t i = 1; i < layers_.size(); ++i)
    if (layers_[i].weight.cols() != layers_[i - 1].weight.rows())
      throw InputError("SAC policy: layer " + std::to_string(i) + " takes " +
                       std::to_string(layers_[i].weight.cols()) +
                       " inputs, the layer before gives " +
                       std::to_string(layers_[i - 1].weight.rows()));
  for (size_t i = 0; i < layers_.size(); ++i)
    if (layers_[i].bias.size() != layers_[i].weight.rows())
      throw InputError("SAC policy: layer " + std::to_string(i) + " bias size mismatch");
  if (layers_.back().weight.rows() % 2 != 0)
    throw InputError("SAC policy: the last layer must give a mean and a log std per action");
}

int SacPolicy::observationDim() const {
  return layers_.empty() ? 0 : static_cast<int>(layers_.front().weight.cols());
}
int SacPolicy::actionDim() const {
  return layers_.empty() ? 0 : static_cast<int>(layers_.back().weight.rows() / 2);
}

void SacPolicy::meanAndLogStd(const Eigen::VectorXd& observation, Eigen::VectorXd& mean,
                              Eigen::VectorXd& logStd) const {
  if (observation.size() != observationDim())
    throw std::invalid_argument("SacPolicy: observation of size " +
                                std::to_string(observation.size()) + ", expected " +
                                std::to_string(observationDim()));
  Eigen::VectorXd x = observation;
  for (size_t i = 0; i < layers_.size(); ++i) {
    x = layers_[i].weight * x + layers_[i].bias;
    if (i + 1 < layers_.size()) x = x.cwiseMax(0.0);
  }
  const int m = actionDim();
  mean = x.head(m);
  logStd = x.tail(m).cwiseMax(kSacLogStdMin).cwiseMin(kSacLogStdMax);
}

Eigen::VectorXd SacPolicy::mean(const Eigen::VectorXd& observation) const {
  Eigen::VectorXd mean, logStd;
  meanAndLogStd(observation, mean, logStd);
  return mean.array().tanh();
}

Eigen::VectorXd SacPolicy::sample(const Eigen::VectorXd& observation, std::mt19937& rng,
                                  double* logProb) const {
  Eigen::VectorXd mean, logStd;
  meanAndLogStd(observation, mean, logStd);
  const int m = actionDim();
  Eigen::VectorXd u(m);
  double lp = 0.0;
  for (int i = 0; i < m; ++i) {
    const double eps = detail::normal(rng);
    u[i] = mean[i] + std::exp(logStd[i]) * eps;
    // log N(u; mean, std) - log(1 - tanh(u)^2), the latter as 2 (log 2 - u - softplus(-2u)).
    const double softplus = std::log1p(std::exp(-2.0 * u[i]));
    lp += -0.5 * eps * eps - logStd[i] - 0.5 * std::log(2.0 * M_PI) -
          2.0 * (std::log(2.0) - u[i] - softplus);
  }
  if (logProb) *logProb = lp;
  return u.array().tanh();
}

void saveSacSnapshot(const std::string& path, const SacSnapshot& s) {
  nlohmann::json j;
  j["format"] = kSnapshotFormat;
  j["synil_version"] = kSynilVersion;
  j["synil_git"] = kSynilGitHash;
  j["robot"] = s.robot;
  j["env_steps"] = s.envSteps;
  j["eval_return"] = s.evalReturn;
  const SacConfig& c = s.config;
  j["sac"] = {{"hidden", c.hidden}, {"lr", c.lr},
              {"batch", c.batch},   {"gamma", c.gamma},
              {"polyak", c.polyak}, {"random_steps", c.randomSteps},
              {"steps", c.steps},   {"auto_temperature", c.autoTemperature},
              {"seed", c.seed},     {"env_seed", c.envSeed}};
  nlohmann::json layers = nlohmann::json::array();
  for (const SacLayer& l : s.policy.layers()) {
    nlohmann::json rows = nlohmann::json::array();
    for (long r = 0; r < l.weight.rows(); ++r)
      rows.push_back(
          std::vector<double>(l.weight.row(r).data(), l.weight.row(r).data() + l.weight.cols()));
    layers.push_back({{"weight", rows},
                      {"bias", std::vector<double>(l.bias.data(), l.bias.data() + l.bias.size())}});
  }
  j["actor_layers"] = layers;
  writeFileAtomically(path, [&](std::ostream& out) { out << j.dump() << '\n'; });
}

SacSnapshot loadSacSnapshot(const std::string& path, const std::string& expected_robot) {
  const nlohmann::json j = readJsonFile(path, "SAC policy");
  auto field = [&](const char* name) -> const nlohmann::json& { return jsonField(j, path, name); };
  SacSnapshot s;
  try {
    if (field("format").get<std::string>() != kSnapshotFormat)
      throw InputError(path + ": field 'format' is not " + kSnapshotFormat);
    s.robot = field("robot").get<std::string>();
    if (!expected_robot.empty() && s.robot != expected_robot)
      throw InputError(path + ": a policy for robot '" + s.robot + "', not '" + expected_robot +
                       "'");
    s.envSteps = field("env_steps").get<long>();
    s.evalReturn = field("eval_return").get<double>();
    const auto& c = field("sac");
    s.config.hidden = c.at("hidden").get<int>();
    s.config.lr = c.at("lr").get<double>();
    s.config.batch = c.at("batch").get<int>();
    s.config.gamma = c.at("gamma").get<double>();
    s.config.polyak = c.at("polyak").get<double>();
    s.config.randomSteps = c.at("random_steps").get<long>();
    s.config.steps = c.at("steps").get<long>();
    s.config.autoTemperature = c.at("auto_temperature").get<bool>();
    s.config.seed = c.at("seed").get<uint32_t>();
    s.config.envSeed = c.at("env_seed").get<uint32_t>();
    std::vector<SacLayer> layers;
    for (const auto& l : field("actor_layers")) {
      const auto rows = l.at("weight").get<std::vector<std::vector<double>>>();
      const auto bias = l.at("bias").get<std::vector<double>>();
      SacLayer layer;
      layer.weight.resize(static_cast<long>(rows.size()), rows.empty() ? 0 : rows[0].size());
      for (size_t r = 0; r < rows.size(); ++r) {
        if (static_cast<long>(rows[r].size()) != layer.weight.cols())
          throw InputError(path + ": actor_layers[" + std::to_string(layers.size()) + "] row " +
                           std::to_string(r) + " has " + std::to_string(rows[r].size()) +
                           " entries, expected " + std::to_string(layer.weight.cols()));
        for (long k = 0; k < layer.weight.cols(); ++k)
          layer.weight(static_cast<long>(r), k) = rows[r][k];
      }
      layer.bias = Eigen::Map<const Eigen::VectorXd>(bias.data(), static_cast<long>(bias.size()));
      layers.push_back(std::move(layer));
    }
    try {
      s.policy = SacPolicy(std::move(layers));
    } catch (const InputError& e) {
      throw InputError(path + ": " + e.what());
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": " + e.what());
  }
  return s;
}

}  // namespace synil
