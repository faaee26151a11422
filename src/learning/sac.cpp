#include "synil/learning/sac.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "optimizer_state.h"
#include "progress.h"
#include "sac_replay_buffer.h"
#include "synil/core/errors.h"
#include "synil/core/version.h"
#include "synil/learning/compute_threads.h"
#include "torch_util.h"

namespace synil {
namespace {

constexpr double kPi = 3.14159265358979323846;
const double kHalfLogTwoPi = 0.5 * std::log(2.0 * kPi);
const double kLogTwo = std::log(2.0);

// log N(u; mean, exp(logStd)) - sum log(1 - tanh(u)^2), per row (SpinningUp's stable form of
// the tanh correction: log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u))).
torch::Tensor tanhLogProb(const torch::Tensor& mean, const torch::Tensor& logStd,
                          const torch::Tensor& u) {
  const torch::Tensor z = (u - mean) * torch::exp(-logStd);
  const torch::Tensor gaussian = (-0.5 * z.pow(2) - logStd - kHalfLogTwoPi).sum(-1);
  const torch::Tensor correction =
      (2.0 * (kLogTwo - u - torch::nn::functional::softplus(-2.0 * u))).sum(-1);
  return gaussian - correction;
}

torch::Tensor toTensor(const RowMatrix& m) { return detail::toFloatTensor(m); }

torch::Tensor toTensor(const Eigen::VectorXd& v) {
  return torch::from_blob(const_cast<double*>(v.data()), {v.size()}, torch::kFloat64)
      .to(torch::kFloat32);
}

std::vector<double> toVector(const torch::Tensor& t) {
  torch::Tensor c = t.to(torch::kFloat64).contiguous();
  return std::vector<double>(c.data_ptr<double>(), c.data_ptr<double>() + c.numel());
}

// Format 2 saves the actor's and the critics' Adam over their flat buffers; format 1 (before
// the flat buffers) saved it per parameter and is converted on load.
constexpr const char* kCheckpointFormat = "synil_sac_checkpoint 2";
constexpr const char* kCheckpointFormatPerParameterAdam = "synil_sac_checkpoint 1";

// The hyperparameters a resumed run must share with its checkpoint (the run's length, its
// evaluation and checkpoint intervals and the thread count may change).
std::string fingerprint(const SacConfig& c, int ds, int da) {
  char text[320];
  std::snprintf(text, sizeof text,
                "observation dim %d, action dim %d, hidden %d, lr %.17g, batch %d, gamma %.17g, "
                "polyak %.17g, random steps %ld, auto temperature %d, alpha %.17g, seed %u, "
                "env seed %u",
                ds, da, c.hidden, c.lr, c.batch, c.gamma, c.polyak, c.randomSteps,
                c.autoTemperature ? 1 : 0, c.fixedAlpha, c.seed, c.envSeed);
  return text;
}

void writeOptimizer(torch::serialize::OutputArchive& archive, const std::string& key,
                    const torch::optim::Optimizer& optimizer) {
  torch::serialize::OutputArchive sub;
  optimizer.save(sub);
  archive.write(key, sub);
}

// Module::load rebinds each parameter to the storage it read (Tensor::set_), which would cut
// the parameter off its flat buffer: read into a copy, then copy the values in.
void readModuleValues(torch::serialize::InputArchive& archive, const std::string& key,
                      torch::nn::Sequential& net, const std::string& path) {
  torch::nn::Sequential copy = detail::cloneNet(net);
  detail::readModule(archive, key, *copy, path);
  torch::NoGradGuard noGrad;
  const std::vector<torch::Tensor> from = copy->parameters();
  std::vector<torch::Tensor> to = net->parameters();
  for (size_t i = 0; i < to.size(); ++i) to[i].copy_(from[i]);
}

}  // namespace

std::vector<double> tanhGaussianLogProb(const RowMatrix& mean, const RowMatrix& logStd,
                                        const RowMatrix& preTanh) {
  return toVector(tanhLogProb(toTensor(mean), toTensor(logStd), toTensor(preTanh)));
}

struct SacLearner::Impl {
  SacConfig config;
  int ds = 0, da = 0;
  double targetEntropy = 0.0;  // -dim(a)
  long updates = 0;
  std::mt19937_64 rng;  // batch indices and the random actions
  at::Generator noise;  // the actor's reparameterisation noise
  detail::SacReplayBuffer buffer;
  std::vector<SacEvaluation> evaluations;

  torch::nn::Sequential actor{nullptr}, q1{nullptr}, q2{nullptr};
  torch::nn::Sequential q1Target{nullptr}, q2Target{nullptr};
  torch::Tensor logAlpha;
  // The actor's and the critics' optimisers each step one flat buffer their parameters are
  // views of; the targets' buffer is laid out as the critics' (q1's, then q2's).
  torch::Tensor actorFlat, qFlat, qTargetFlat;
  std::unique_ptr<torch::optim::Adam> actorOpt, qOpt, alphaOpt;

  std::vector<torch::Tensor> qParameters() const {
    std::vector<torch::Tensor> all = q1->parameters();
    for (const auto& p : q2->parameters()) all.push_back(p);
    return all;
  }

  // The actor's mean and clamped log std of the pre-tanh Gaussian.
  std::pair<torch::Tensor, torch::Tensor> gaussian(const torch::Tensor& s) {
    const torch::Tensor out = actor->forward(s);
    return {out.narrow(1, 0, da), out.narrow(1, da, da).clamp(kSacLogStdMin, kSacLogStdMax)};
  }

  // a = tanh(mean + std * eps) (reparameterised: gradients reach the actor) and log pi(a|s).
  std::pair<torch::Tensor, torch::Tensor> sample(const torch::Tensor& s, const torch::Tensor& eps) {
    const auto [mean, logStd] = gaussian(s);
    const torch::Tensor u = mean + torch::exp(logStd) * eps;
    return {torch::tanh(u), tanhLogProb(mean, logStd, u)};
  }

  torch::Tensor minQ(torch::nn::Sequential& a, torch::nn::Sequential& b, const torch::Tensor& sa) {
    return torch::min(a->forward(sa), b->forward(sa)).reshape({-1});
  }

  // rlkit's SAC losses, all from the parameters before this step's updates. With `apply`, the
  // temperature, actor and critic steps follow (each zeroes its own gradients first, so the
  // actor loss's gradient that reaches the critics is dropped), then the targets' soft update.
  SacLosses step(const torch::Tensor& s, const torch::Tensor& a, const torch::Tensor& r,
                 const torch::Tensor& s2, const torch::Tensor& terminal, const torch::Tensor& eps,
                 const torch::Tensor& eps2, bool apply) {
    const auto [aNew, logPi] = sample(s, eps);
    const torch::Tensor temperatureLoss = -(logAlpha * (logPi + targetEntropy).detach()).mean();
    const torch::Tensor alpha = logAlpha.exp().detach();
    const torch::Tensor actorLoss = (alpha * logPi - minQ(q1, q2, torch::cat({s, aNew}, 1))).mean();
    torch::Tensor target;
    {
      torch::NoGradGuard noGrad;
      const auto [a2, logPi2] = sample(s2, eps2);
      const torch::Tensor softV =
          minQ(q1Target, q2Target, torch::cat({s2, a2}, 1)) - alpha * logPi2;
      // A fall ends the MDP; a time-limit cut does not, and bootstraps like any other step.
      target = r + config.gamma * (1.0 - terminal) * softV;
    }
    const torch::Tensor sa = torch::cat({s, a}, 1);
    const torch::Tensor criticLoss = torch::mse_loss(q1->forward(sa).reshape({-1}), target) +
                                     torch::mse_loss(q2->forward(sa).reshape({-1}), target);
    SacLosses out;
    out.critic = criticLoss.item<double>();
    out.actor = actorLoss.item<double>();
    out.temperature = temperatureLoss.item<double>();
    out.alpha = alpha.item<double>();
    out.entropy = -logPi.mean().item<double>();
    if (!apply) return out;
    if (config.autoTemperature) {
      alphaOpt->zero_grad();
      temperatureLoss.backward();
      alphaOpt->step();
    }
    actorOpt->zero_grad();
    actorLoss.backward();
    actorOpt->step();
    qOpt->zero_grad();
    criticLoss.backward();
    qOpt->step();
    {
      torch::NoGradGuard noGrad;
      qTargetFlat.mul_(1.0 - config.polyak).add_(qFlat, config.polyak);
    }
    ++updates;
    return out;
  }

  SacLosses stepOn(const SacBatch& b, const RowMatrix& noise, const RowMatrix& nextNoise,
                   bool apply) {
    const long n = b.states.rows();
    if (b.states.cols() != ds || b.nextStates.cols() != ds || b.actions.cols() != da ||
        b.actions.rows() != n || b.nextStates.rows() != n || b.rewards.size() != n ||
        b.terminals.size() != n || noise.rows() != n || noise.cols() != da ||
        nextNoise.rows() != n || nextNoise.cols() != da)
      throw std::invalid_argument("SAC: batch or noise does not match the learner's dimensions");
    return step(toTensor(b.states), toTensor(b.actions), toTensor(b.rewards),
                toTensor(b.nextStates), toTensor(b.terminals), toTensor(noise), toTensor(nextNoise),
                apply);
  }

  // One update on a uniformly sampled batch (with replacement) of the replay buffer.
  SacLosses sampledUpdate() {
    const detail::SacReplayBuffer::Batch b = buffer.sample(config.batch, rng);
    const torch::Tensor eps = torch::randn({config.batch, da}, noise);
    const torch::Tensor eps2 = torch::randn({config.batch, da}, noise);
    return step(b.states, b.actions, b.rewards, b.nextStates, b.terminals, eps, eps2, true);
  }

  // The behaviour's action at one observation: uniform random first, then sampled from the
  // actor (D4RL's data are sampled actions too).
  std::vector<double> act(const std::vector<double>& observation, double& logProb) {
    std::vector<double> action(da);
    if (buffer.size() < config.randomSteps) {
      for (double& x : action) x = 2.0 * (static_cast<double>(rng() >> 11) * 0x1.0p-53) - 1.0;
      logProb = -da * kLogTwo;
      return action;
    }
    torch::NoGradGuard noGrad;
    const torch::Tensor s =
        torch::from_blob(const_cast<double*>(observation.data()), {1, ds}, torch::kFloat64)
            .to(torch::kFloat32);
    const auto [a, logPi] = sample(s, torch::randn({1, da}, noise));
    const torch::Tensor a64 = a.to(torch::kFloat64).contiguous();
    std::copy(a64.data_ptr<double>(), a64.data_ptr<double>() + da, action.begin());
    logProb = logPi.item<double>();
    return action;
  }
};

SacLearner::SacLearner(int observationDim, int actionDim, const SacConfig& config)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (observationDim <= 0 || actionDim <= 0 || config.batch <= 0 || config.hidden <= 0 ||
      config.steps < 0)
    throw InputError("SAC: dimensions, batch, hidden and steps must be positive");
  m.config = config;
  m.ds = observationDim;
  m.da = actionDim;
  m.targetEntropy = -static_cast<double>(actionDim);
  m.rng.seed(config.seed);
  applyComputeThreads(config.threads);
  torch::manual_seed(config.seed);
  m.noise = at::detail::createCPUGenerator(config.seed + 1);
  m.buffer = detail::SacReplayBuffer(observationDim, actionDim);

  const int h = config.hidden;
  m.actor = detail::makeMlp(m.ds, h, 2 * m.da);
  m.q1 = detail::makeMlp(m.ds + m.da, h, 1);
  m.q2 = detail::makeMlp(m.ds + m.da, h, 1);
  m.q1Target = detail::cloneNet(m.q1);
  m.q2Target = detail::cloneNet(m.q2);
  for (auto* net : {&m.q1Target, &m.q2Target})
    for (auto& p : (*net)->parameters()) p.set_requires_grad(false);
  const double initialLogAlpha = config.autoTemperature ? 0.0 : std::log(config.fixedAlpha);
  m.logAlpha = torch::full({1}, initialLogAlpha, torch::requires_grad(config.autoTemperature));
  m.actorFlat = detail::flattenParameters(m.actor->parameters());
  m.qFlat = detail::flattenParameters(m.qParameters());
  m.qTargetFlat = detail::flattenTargets(m.q1Target, m.q2Target);
  m.actorOpt = std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{m.actorFlat},
                                                    torch::optim::AdamOptions(config.lr));
  m.qOpt = std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{m.qFlat},
                                                torch::optim::AdamOptions(config.lr));
  m.alphaOpt = std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{m.logAlpha},
                                                    torch::optim::AdamOptions(config.lr));
}

SacLearner::~SacLearner() = default;

SacLosses SacLearner::losses(const SacBatch& batch, const RowMatrix& noise,
                             const RowMatrix& nextNoise) {
  return impl_->stepOn(batch, noise, nextNoise, false);
}

SacLosses SacLearner::update(const SacBatch& batch, const RowMatrix& noise,
                             const RowMatrix& nextNoise) {
  return impl_->stepOn(batch, noise, nextNoise, true);
}

void SacLearner::run(const SacEnvironment& env, const SacRunOptions& options) {
  Impl& m = *impl_;
  if (env.observationDim != m.ds || env.actionDim != m.da)
    throw InputError("SAC: the environment's dimensions (" + std::to_string(env.observationDim) +
                     ", " + std::to_string(env.actionDim) + ") are not the learner's (" +
                     std::to_string(m.ds) + ", " + std::to_string(m.da) + ")");
  const SacConfig& c = m.config;
  const long start = m.buffer.size();
  // The ETA follows the pace since the resume, or since the updates began (random steps are
  // far faster than update steps).
  long counted = start;
  auto progress = std::make_unique<detail::Progress>("sac", c.steps, options.progress, counted);
  bool pacedFromUpdates = start >= c.randomSteps;
  std::vector<double> observation = m.buffer.resumeEpisode(env, c.envSeed);
  SacLosses last;
  double episodeReturn = 0.0, lastReturn = 0.0;
  std::string evalText;
  while (m.buffer.size() < c.steps) {
    if (observation.empty()) {
      observation = env.reset(c.envSeed + static_cast<uint32_t>(m.buffer.episodes()));
      episodeReturn = 0.0;
    }
    double logProb = 0.0;
    const std::vector<double> action = m.act(observation, logProb);
    const SacEnvironment::Step s = env.step(action);
    m.buffer.add(observation, action, s, logProb);
    episodeReturn += s.reward;
    observation = s.observation;
    if (s.terminal || s.timeout) {
      observation.clear();
      lastReturn = episodeReturn;
    }
    if (m.buffer.size() >= c.randomSteps && m.buffer.size() >= c.batch) {
      if (!pacedFromUpdates) {
        counted = m.buffer.size() - 1;
        progress = std::make_unique<detail::Progress>("sac", c.steps, options.progress, counted);
        pacedFromUpdates = true;
      }
      last = m.sampledUpdate();
    }

    const long done = m.buffer.size();
    const bool finished = done == c.steps;
    if (options.evaluate && c.evalEvery > 0 && done % c.evalEvery == 0) {
      const double value = options.evaluate(done, policy());
      m.evaluations.push_back({done, value});
      char text[96];
      std::snprintf(text, sizeof text, "eval@%ld: return %.1f", done, value);
      evalText = std::string("  ") + text;
      progress->message(text);
    }
    if (!options.checkpointPath.empty() && c.checkpointEvery > 0 &&
        (done % c.checkpointEvery == 0 || finished))
      saveCheckpoint(options.checkpointPath);
    if (progress->due() || finished) {
      char detail[160];
      const double elapsed = progress->elapsedSeconds();
      std::snprintf(detail, sizeof detail,
                    "Q %.4g actor %.4g alpha %.3g  episode return %.1f  %.0f steps/s", last.critic,
                    last.actor, last.alpha, lastReturn,
                    elapsed > 0 ? (done - counted) / elapsed : 0.0);
      if (finished)
        progress->finish(detail + evalText);
      else
        progress->update(done, detail + evalText);
    }
  }
}

void SacLearner::saveCheckpoint(const std::string& path) const {
  const Impl& m = *impl_;
  torch::serialize::OutputArchive archive;
  detail::writeString(archive, "format", kCheckpointFormat);
  detail::writeString(archive, "synil_version", kSynilVersion);
  detail::writeString(archive, "config", fingerprint(m.config, m.ds, m.da));
  detail::writeModule(archive, "actor", *m.actor);
  detail::writeModule(archive, "q1", *m.q1);
  detail::writeModule(archive, "q2", *m.q2);
  detail::writeModule(archive, "q1_target", *m.q1Target);
  detail::writeModule(archive, "q2_target", *m.q2Target);
  archive.write("log_alpha", m.logAlpha.detach().clone());
  writeOptimizer(archive, "optimiser/actor", *m.actorOpt);
  writeOptimizer(archive, "optimiser/q", *m.qOpt);
  writeOptimizer(archive, "optimiser/alpha", *m.alphaOpt);
  std::ostringstream rng;
  rng << m.rng;
  detail::writeString(archive, "rng", rng.str());
  archive.write("noise_generator", m.noise.get_state());
  archive.write("updates", torch::tensor({static_cast<int64_t>(m.updates)}));
  std::vector<double> evaluations;
  for (const SacEvaluation& e : m.evaluations) {
    evaluations.push_back(static_cast<double>(e.envSteps));
    evaluations.push_back(e.meanReturn);
  }
  archive.write("evaluations", torch::tensor(evaluations, torch::kFloat64));
  m.buffer.write(archive);
  detail::saveArchive(archive, path);
}

void SacLearner::loadCheckpoint(const std::string& path) {
  Impl& m = *impl_;
  torch::serialize::InputArchive archive;
  detail::openArchive(archive, path);
  const std::string format = detail::readString(archive, "format", path);
  const bool perParameterAdam = format == kCheckpointFormatPerParameterAdam;
  if (format != kCheckpointFormat && !perParameterAdam)
    throw InputError(path + ": format '" + format + "', not '" + kCheckpointFormat + "' (or '" +
                     kCheckpointFormatPerParameterAdam + "', which is converted)");
  const std::string saved = detail::readString(archive, "config", path);
  if (saved != fingerprint(m.config, m.ds, m.da))
    throw InputError(path + ": made with other SAC settings (" + saved + ") than this run's (" +
                     fingerprint(m.config, m.ds, m.da) + ")");
  readModuleValues(archive, "actor", m.actor, path);
  readModuleValues(archive, "q1", m.q1, path);
  readModuleValues(archive, "q2", m.q2, path);
  readModuleValues(archive, "q1_target", m.q1Target, path);
  readModuleValues(archive, "q2_target", m.q2Target, path);
  torch::Tensor logAlpha, noiseState, updates, evaluations;
  if (!archive.try_read("log_alpha", logAlpha) ||
      !archive.try_read("noise_generator", noiseState) || !archive.try_read("updates", updates) ||
      !archive.try_read("evaluations", evaluations))
    throw InputError(path + ": missing log_alpha, noise_generator, updates or evaluations");
  {
    torch::NoGradGuard noGrad;
    m.logAlpha.copy_(logAlpha);
  }
  if (perParameterAdam) {
    detail::readPerParameterAdamAsFlat(archive, "optimiser/actor", m.actor->parameters(),
                                       *m.actorOpt, path);
    detail::readPerParameterAdamAsFlat(archive, "optimiser/q", m.qParameters(), *m.qOpt, path);
  } else {
    detail::readFlatAdam(archive, "optimiser/actor", *m.actorOpt, path);
    detail::readFlatAdam(archive, "optimiser/q", *m.qOpt, path);
  }
  detail::readOptimizer(archive, "optimiser/alpha", *m.alphaOpt, path);
  std::istringstream rng(detail::readString(archive, "rng", path));
  rng >> m.rng;
  if (!rng) throw InputError(path + ": 'rng' is not a std::mt19937_64 state");
  m.noise.set_state(noiseState);
  m.updates = updates.item<int64_t>();
  m.evaluations.clear();
  const std::vector<double> e = toVector(evaluations);
  for (size_t i = 0; i + 1 < e.size(); i += 2)
    m.evaluations.push_back({static_cast<long>(e[i]), e[i + 1]});
  m.buffer.read(archive, path);
}

long SacLearner::envSteps() const { return impl_->buffer.size(); }
long SacLearner::updates() const { return impl_->updates; }
double SacLearner::alpha() const { return impl_->logAlpha.exp().item<double>(); }
const SacConfig& SacLearner::config() const { return impl_->config; }
const std::vector<SacEvaluation>& SacLearner::evaluations() const { return impl_->evaluations; }
SacReplay SacLearner::replay() const { return impl_->buffer.exported(); }

std::vector<SacLayer> SacLearner::layers(const std::string& network) const {
  const Impl& m = *impl_;
  const torch::nn::Sequential* net = network == "actor"       ? &m.actor
                                     : network == "q1"        ? &m.q1
                                     : network == "q2"        ? &m.q2
                                     : network == "q1_target" ? &m.q1Target
                                     : network == "q2_target" ? &m.q2Target
                                                              : nullptr;
  if (!net) throw std::invalid_argument("SAC: no network '" + network + "'");
  std::vector<SacLayer> out;
  for (const auto& child : (*net)->children()) {
    const auto* linear = child->as<torch::nn::Linear>();
    if (linear == nullptr) continue;
    const torch::Tensor w = linear->weight.detach().to(torch::kFloat64).contiguous();
    const torch::Tensor b = linear->bias.detach().to(torch::kFloat64).contiguous();
    SacLayer layer;
    layer.weight = Eigen::Map<const RowMatrix>(w.data_ptr<double>(), w.size(0), w.size(1));
    layer.bias = Eigen::Map<const Eigen::VectorXd>(b.data_ptr<double>(), b.numel());
    out.push_back(std::move(layer));
  }
  return out;
}

SacPolicy SacLearner::policy() const { return SacPolicy(layers("actor")); }

std::vector<double> SacLearner::q1(const RowMatrix& states, const RowMatrix& actions) const {
  torch::NoGradGuard noGrad;
  return toVector(impl_->q1->forward(torch::cat({toTensor(states), toTensor(actions)}, 1)));
}

std::vector<float> SacLearner::allWeights() const {
  const Impl& m = *impl_;
  std::vector<torch::Tensor> all;
  for (const auto* net : {&m.actor, &m.q1, &m.q2, &m.q1Target, &m.q2Target})
    for (const auto& p : (*net)->parameters()) all.push_back(p);
  all.push_back(m.logAlpha);
  std::vector<float> out;
  for (const torch::Tensor& t : all) {
    const torch::Tensor c = t.detach().contiguous();
    out.insert(out.end(), c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
  }
  return out;
}

}  // namespace synil
