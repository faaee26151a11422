#include "synil/learning/policy.h"

#include <torch/script.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>

#include "model_metadata.h"
#include "synil/core/errors.h"
#include "synil/learning/reward_model.h"
#include "torch_util.h"

namespace synil {
namespace {

constexpr const char* kKind = "synil_policy";
// 2: input scale std + kPolicyInputStdEpsilon (format 1 divided by the raw std), reward
// normalisation and weight diagnostics in the metadata. 3: policy.input_normalization (a
// format-2 reader would standardise a raw-input policy's observations). 4: the reward offset
// (policy.reward_offset, reward_scaling.offset_mode). Older files are refused, not misread.
constexpr int kFormatVersion = 4;

std::string metaYaml(const PolicyInfo& info) {
  YAML::Node n;
  n["kind"] = kKind;
  n["format"] = kFormatVersion;
  n["state_dim"] = info.stateDim;
  n["action_dim"] = info.actionDim;
  n["algo"] = info.algo;
  n["reward_source"] = info.rewardSource;
  const IqlConfig& c = info.config;
  YAML::Node p = n["policy"];
  p["steps"] = c.steps;
  p["batch"] = c.batch;
  p["hidden"] = c.hidden;
  p["lr"] = c.lr;
  p["gamma"] = c.gamma;
  p["expectile"] = c.expectile;
  p["beta"] = c.beta;
  p["weight_clip"] = c.weightClip;
  p["polyak"] = c.polyak;
  p["log_std_min"] = c.logStdMin;
  p["log_std_max"] = c.logStdMax;
  p["eval_every"] = c.evalEvery;
  p["checkpoint_every"] = c.checkpointEvery;
  p["threads"] = c.threads;
  p["parallel_updates"] = c.parallelUpdates;
  p["reward_normalization"] = rewardNormalizationName(c.rewardNormalization);
  p["reward_offset"] = rewardOffsetName(c.rewardOffset);
  p["input_normalization"] = inputNormalizationName(c.inputNormalization);
  n["input_std_epsilon"] = kPolicyInputStdEpsilon;
  YAML::Node r = n["reward_scaling"];
  r["method"] = rewardNormalizationName(info.rewardScaling.method);
  r["scale"] = info.rewardScaling.scale;
  r["offset"] = info.rewardScaling.offset;
  r["offset_mode"] = rewardOffsetName(info.rewardScaling.offsetMode);
  r["degenerate"] = info.rewardScaling.degenerate;
  if (info.hasDiagnostics) {
    const AwrDiagnostics& d = info.diagnostics;
    YAML::Node w = n["weight_diagnostics"];
    w["count"] = d.count;
    w["advantage_mean"] = d.advantageMean;
    w["advantage_std"] = d.advantageStd;
    w["share_within_0.9_1.1"] = d.shareNearOne;
    w["share_clipped"] = d.shareClipped;
    w["effective_sample_size_fraction"] = d.effectiveSampleSize;
    w["q_mean_abs"] = d.qMeanAbs;
    w["v_mean_abs"] = d.vMeanAbs;
  }
  n["seed"] = info.seed;
  n["steps_trained"] = info.stepsTrained;
  n["trained_on"] = info.trainedOn;
  n["synil_version"] = info.synilVersion;
  return detail::emitMetadata(n);
}

PolicyInfo parseMeta(const std::string& text, const std::string& path) {
  const detail::ModelMetadata meta(text, path, "policy");
  const YAML::Node& n = meta.root();
  meta.requireKindAndFormat(
      kKind, kFormatVersion,
      " (format 1 standardised inputs without the std epsilon, format 2 "
      "did not record the input normalisation, format 3 the reward offset): retrain it");
  if (meta.field<double>(n["input_std_epsilon"], "input_std_epsilon") != kPolicyInputStdEpsilon)
    throw InputError(path + ": policy trained with input std epsilon " +
                     n["input_std_epsilon"].as<std::string>() + ", this synil applies " +
                     std::to_string(kPolicyInputStdEpsilon));
  PolicyInfo info;
  info.stateDim = meta.field<int>(n["state_dim"], "state_dim");
  info.actionDim = meta.field<int>(n["action_dim"], "action_dim");
  info.algo = meta.field<std::string>(n["algo"], "algo");
  info.rewardSource = meta.field<std::string>(n["reward_source"], "reward_source");
  const YAML::Node p = meta.section("policy");
  IqlConfig& c = info.config;
  c.steps = meta.field<long>(p["steps"], "policy.steps");
  c.batch = meta.field<int>(p["batch"], "policy.batch");
  c.hidden = meta.field<int>(p["hidden"], "policy.hidden");
  c.lr = meta.field<double>(p["lr"], "policy.lr");
  c.gamma = meta.field<double>(p["gamma"], "policy.gamma");
  c.expectile = meta.field<double>(p["expectile"], "policy.expectile");
  c.beta = meta.field<double>(p["beta"], "policy.beta");
  c.weightClip = meta.field<double>(p["weight_clip"], "policy.weight_clip");
  c.polyak = meta.field<double>(p["polyak"], "policy.polyak");
  c.logStdMin = meta.field<double>(p["log_std_min"], "policy.log_std_min");
  c.logStdMax = meta.field<double>(p["log_std_max"], "policy.log_std_max");
  c.evalEvery = meta.field<long>(p["eval_every"], "policy.eval_every");
  c.checkpointEvery = meta.field<long>(p["checkpoint_every"], "policy.checkpoint_every");
  c.threads = meta.field<int>(p["threads"], "policy.threads");
  c.parallelUpdates = p["parallel_updates"] && p["parallel_updates"].as<bool>();
  c.rewardNormalization = parseRewardNormalization(
      meta.field<std::string>(p["reward_normalization"], "policy.reward_normalization"),
      path + ": policy.reward_normalization");
  c.rewardOffset =
      parseRewardOffset(meta.field<std::string>(p["reward_offset"], "policy.reward_offset"),
                        path + ": policy.reward_offset");
  c.inputNormalization = parseInputNormalization(
      meta.field<std::string>(p["input_normalization"], "policy.input_normalization"),
      path + ": policy.input_normalization");
  const YAML::Node r = meta.section("reward_scaling");
  info.rewardScaling.method =
      parseRewardNormalization(meta.field<std::string>(r["method"], "reward_scaling.method"),
                               path + ": reward_scaling.method");
  info.rewardScaling.scale = meta.field<double>(r["scale"], "reward_scaling.scale");
  info.rewardScaling.offset = meta.field<double>(r["offset"], "reward_scaling.offset");
  info.rewardScaling.offsetMode =
      parseRewardOffset(meta.field<std::string>(r["offset_mode"], "reward_scaling.offset_mode"),
                        path + ": reward_scaling.offset_mode");
  info.rewardScaling.degenerate = meta.field<bool>(r["degenerate"], "reward_scaling.degenerate");
  if (const YAML::Node w = n["weight_diagnostics"]) {
    info.hasDiagnostics = true;
    AwrDiagnostics& d = info.diagnostics;
    d.count = meta.field<long>(w["count"], "weight_diagnostics.count");
    d.advantageMean = meta.field<double>(w["advantage_mean"], "weight_diagnostics.advantage_mean");
    d.advantageStd = meta.field<double>(w["advantage_std"], "weight_diagnostics.advantage_std");
    d.shareNearOne =
        meta.field<double>(w["share_within_0.9_1.1"], "weight_diagnostics.share_within_0.9_1.1");
    d.shareClipped = meta.field<double>(w["share_clipped"], "weight_diagnostics.share_clipped");
    d.effectiveSampleSize = meta.field<double>(w["effective_sample_size_fraction"],
                                               "weight_diagnostics.effective_sample_size_fraction");
    d.qMeanAbs = meta.field<double>(w["q_mean_abs"], "weight_diagnostics.q_mean_abs");
    d.vMeanAbs = meta.field<double>(w["v_mean_abs"], "weight_diagnostics.v_mean_abs");
  }
  info.seed = meta.field<uint64_t>(n["seed"], "seed");
  info.stepsTrained = meta.field<long>(n["steps_trained"], "steps_trained");
  info.trainedOn = meta.field<std::string>(n["trained_on"], "trained_on");
  info.synilVersion = meta.field<std::string>(n["synil_version"], "synil_version");
  return info;
}

torch::Tensor toTensor(const FloatMatrix& m) {
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = m;
  return torch::from_blob(rows.data(), {rows.rows(), rows.cols()}, torch::kFloat32).clone();
}

torch::Tensor toTensor(const FloatVector& v) {
  return torch::from_blob(const_cast<float*>(v.data()), {v.size()}, torch::kFloat32).clone();
}

FloatMatrix matrixFrom(const torch::Tensor& t) {
  torch::Tensor c = t.to(torch::kFloat32).contiguous();
  return Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      c.data_ptr<float>(), c.size(0), c.size(1));
}

FloatVector vectorFrom(const torch::Tensor& t) {
  torch::Tensor c = t.to(torch::kFloat32).contiguous();
  return Eigen::Map<const FloatVector>(c.data_ptr<float>(), c.numel());
}

torch::Tensor readTensor(torch::serialize::InputArchive& archive, const std::string& key,
                         const std::string& path) {
  torch::Tensor t;
  if (!archive.try_read(key, t)) throw InputError(path + ": missing '" + key + "'");
  return t;
}

}  // namespace

void Policy::save(const std::string& path) const {
  torch::serialize::OutputArchive archive;
  detail::writeString(archive, "meta", metaYaml(info_));
  detail::writeStats(archive, stats_);
  archive.write("actor/layers", torch::tensor({static_cast<int64_t>(actor_.weights.size())}));
  for (size_t l = 0; l < actor_.weights.size(); ++l) {
    archive.write("actor/w" + std::to_string(l), toTensor(actor_.weights[l]));
    archive.write("actor/b" + std::to_string(l), toTensor(actor_.biases[l]));
  }
  archive.write("actor/log_std", toTensor(actor_.logStd));
  detail::saveArchive(archive, path);
}

Policy Policy::load(const std::string& path) {
  torch::serialize::InputArchive archive;
  detail::openArchive(archive, path);
  const PolicyInfo info = parseMeta(detail::readString(archive, "meta", path), path);
  const NormalizationStats stats = detail::readStats(archive, path);
  ActorWeights actor;
  const long layers = readTensor(archive, "actor/layers", path).item<int64_t>();
  for (long l = 0; l < layers; ++l) {
    actor.weights.push_back(matrixFrom(readTensor(archive, "actor/w" + std::to_string(l), path)));
    actor.biases.push_back(vectorFrom(readTensor(archive, "actor/b" + std::to_string(l), path)));
  }
  actor.logStd = vectorFrom(readTensor(archive, "actor/log_std", path));
  try {
    return Policy(stats, info, actor);
  } catch (const std::invalid_argument& e) {
    throw InputError(path + ": inconsistent policy file: " + e.what());
  }
}

void Policy::exportTorchScript(const std::string& path) const {
  // Written as TorchScript source compiled by Module::define, with the weights registered as
  // buffers: no tracing, and the module needs nothing from synil to run.
  torch::jit::Module module("SynilActor");
  module.register_buffer("state_mean", toTensor(stateMean_));
  module.register_buffer("state_scale", toTensor(stateScale_));
  std::ostringstream body;
  body << "def forward(self, obs: Tensor) -> Tensor:\n"
       << "    x = (obs.float() - self.state_mean) / self.state_scale\n";
  const size_t layers = actor_.weights.size();
  for (size_t l = 0; l < layers; ++l) {
    const std::string w = "w" + std::to_string(l), b = "b" + std::to_string(l);
    module.register_buffer(w, toTensor(actor_.weights[l]));
    module.register_buffer(b, toTensor(actor_.biases[l]));
    body << "    x = torch.matmul(x, self." << w << ".t()) + self." << b << "\n";
    if (l + 1 < layers) body << "    x = torch.relu(x)\n";
  }
  body << "    return torch.tanh(x)\n\n"
       << "def dims(self) -> Tuple[int, int]:\n"
       << "    return (" << info_.stateDim << ", " << info_.actionDim << ")\n";
  try {
    module.define(body.str());
    module.save(path);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": TorchScript export failed: " + e.what());
  }
}

}  // namespace synil
