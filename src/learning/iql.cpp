#include "synil/learning/iql.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <stdexcept>
#include <thread>

#include "data_parallel.h"
#include "progress.h"
#include "synil/core/errors.h"
#include "synil/learning/compute_threads.h"
#include "torch_util.h"
#include "worker_thread.h"

namespace synil {
namespace {

constexpr double kPi = 3.14159265358979323846;
const double kHalfLogTwoPi = 0.5 * std::log(2.0 * kPi);

// mean |tau - 1[u < 0]| u^2 (docs/method.md §6: V regresses the tau-expectile of Q_target).
torch::Tensor expectile(const torch::Tensor& u, double tau) {
  const torch::Tensor weight = torch::abs(tau - (u < 0).to(u.scalar_type()));
  return (weight * u.pow(2)).mean();
}

torch::Tensor weightsFrom(const torch::Tensor& advantage, double beta, double clip) {
  return torch::exp(beta * advantage).clamp_max(clip);
}

// log N(a; mean, exp(logStd)) summed over action dims, per row.
torch::Tensor gaussianLogProb(const torch::Tensor& mean, const torch::Tensor& logStd,
                              const torch::Tensor& action) {
  const torch::Tensor z = (action - mean) * torch::exp(-logStd);
  return (-0.5 * z.pow(2) - logStd - kHalfLogTwoPi).sum(-1);
}

torch::Tensor toTensor(const std::vector<double>& v) { return torch::tensor(v, torch::kFloat64); }

std::vector<double> toVector(const torch::Tensor& t) {
  torch::Tensor c = t.to(torch::kCPU, torch::kFloat64).contiguous();
  return std::vector<double>(c.data_ptr<double>(), c.data_ptr<double>() + c.numel());
}

}  // namespace

bool iqlUseParallelUpdates() {
  const unsigned cores = std::thread::hardware_concurrency();
  double load[1] = {0.0};
  if (cores < 2 || getloadavg(load, 1) != 1) return false;
  return cores - load[0] >= 1.5;
}

double expectileLoss(const std::vector<double>& u, double tau) {
  return expectile(toTensor(u), tau).item<double>();
}

std::vector<double> advantageWeights(const std::vector<double>& advantage, double beta,
                                     double clip) {
  return toVector(weightsFrom(toTensor(advantage), beta, clip));
}

struct IqlLearner::Impl {
  IqlConfig config;
  PolicyInfo info;
  NormalizationStats stats;
  bool critics = true;  // false for BC
  long steps = 0;
  std::mt19937_64 sampler;
  torch::Device device{torch::kCPU};
  DataParallelGroup* group = nullptr;
  long sliceFirst = 0, sliceCount = 0;  // this rank's rows of each sampled batch

  // The dataset as float32 tensors; states normalised with the stored statistics.
  torch::Tensor states, actions, rewards, nextStates, dones;
  torch::Tensor stateMean, stateScale;  // float32, what the Policy applies too
  torch::Tensor diagnosticIndex;        // evenly spaced rows of the data
  bool hasDiagnostics = false;
  AwrDiagnostics lastDiagnostics;

  torch::nn::Sequential actor{nullptr}, value{nullptr}, q1{nullptr}, q2{nullptr};
  torch::nn::Sequential q1Target{nullptr}, q2Target{nullptr};
  torch::Tensor logStd;
  // Each optimiser steps one flat buffer that its networks' parameters are views of.
  torch::Tensor actorFlat, valueFlat, qFlat, qTargetFlat;
  std::unique_ptr<torch::optim::Adam> actorOpt, valueOpt, qOpt;

  // Parallel mode: the Q update of every step runs on this one thread, beside V and the actor,
  // and leaves its loss here. Last member: it is joined before the networks it uses go.
  double parallelQLoss = 0.0;
  std::unique_ptr<detail::WorkerThread> qWorker;

  // The global batch (the same on every rank: same seed), of which this rank keeps its slice.
  torch::Tensor sampleIndex() {
    torch::Tensor index = torch::empty({config.batch}, torch::kInt64);
    int64_t* p = index.data_ptr<int64_t>();
    const uint64_t m = static_cast<uint64_t>(states.size(0));
    for (int i = 0; i < config.batch; ++i) p[i] = static_cast<int64_t>(sampler() % m);
    if (group) index = index.narrow(0, sliceFirst, sliceCount);
    return index.to(device);
  }

  std::vector<torch::Tensor> actorParameters() const {
    std::vector<torch::Tensor> all = actor->parameters();
    all.push_back(logStd);
    return all;
  }
  std::vector<torch::Tensor> qParameters() const {
    std::vector<torch::Tensor> all = q1->parameters();
    for (const auto& p : q2->parameters()) all.push_back(p);
    return all;
  }
  // Every trained parameter, in the order of the gradient all-reduce.
  std::vector<torch::Tensor> trainedParameters() const {
    std::vector<torch::Tensor> all = actorParameters();
    if (critics) {
      for (const auto& p : value->parameters()) all.push_back(p);
      for (const auto& p : qParameters()) all.push_back(p);
    }
    return all;
  }

  torch::Tensor clippedLogStd() const { return logStd.clamp(config.logStdMin, config.logStdMax); }

  // Cosine decay of the actor's learning rate over the run (CosineAnnealingLR, T_max = steps).
  void setActorLr() {
    const double progress = std::min(1.0, static_cast<double>(steps) / config.steps);
    const double lr = config.lr * 0.5 * (1.0 + std::cos(kPi * progress));
    for (auto& group : actorOpt->param_groups())
      static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
  }

  // Q: MSE of both heads towards r + gamma (1 - done) V(s'); with `apply` its gradient, and
  // the Adam step too unless the gradient is still to be all-reduced.
  double qUpdate(const torch::Tensor& sa, const torch::Tensor& target, bool apply) {
    torch::Tensor qLoss = 0.5 * (torch::mse_loss(q1->forward(sa).reshape({-1}), target) +
                                 torch::mse_loss(q2->forward(sa).reshape({-1}), target));
    if (apply) {
      qOpt->zero_grad();
      qLoss.backward();
      if (!group) qOpt->step();
    }
    return qLoss.item<double>();
  }

  // Data-parallel: the mean gradient and mean losses over the ranks, then every Adam step.
  void reduceAndStep(IqlLosses& losses) {
    std::vector<double> values{losses.value, losses.q, losses.actor};
    const double share = 1.0 / group->worldSize();
    for (double& v : values) v *= share;
    detail::allreduceGradients(*group, trainedParameters(), share, values);
    losses = IqlLosses{values[0], values[1], values[2]};
    if (critics) {
      valueOpt->step();
      qOpt->step();
    }
    actorOpt->step();
  }

  CriticValues criticValuesOf(const torch::Tensor& s, const torch::Tensor& a) {
    if (!critics) throw std::logic_error("IqlLearner: BC has no critics");
    torch::NoGradGuard noGrad;
    const torch::Tensor sa = torch::cat({s, a}, 1);
    CriticValues out;
    out.q = toVector(torch::min(q1Target->forward(sa), q2Target->forward(sa)).reshape({-1}));
    out.v = toVector(value->forward(s).reshape({-1}));
    return out;
  }

  // The Q target r + gamma (1 - done) V(s'), with V before this step's update.
  torch::Tensor qTarget(const torch::Tensor& index) {
    torch::NoGradGuard noGrad;
    const torch::Tensor nextV = value->forward(nextStates.index_select(0, index)).reshape({-1});
    return rewards.index_select(0, index) +
           config.gamma * (1.0 - dones.index_select(0, index)) * nextV;
  }

  IqlLosses update(const torch::Tensor& index, bool apply) {
    const torch::Tensor s = states.index_select(0, index), a = actions.index_select(0, index);
    const torch::Tensor sa = torch::cat({s, a}, 1);
    IqlLosses out;
    torch::Tensor advantage;
    const bool qRunning = apply && qWorker && critics;
    // V's Adam step waits while another thread may still read V (the Q target) or while the
    // gradients are still to be all-reduced.
    const bool deferValueStep = qRunning || group;
    if (critics) {
      // Q reads V(s') and its own parameters only, so the Q target and update may run beside
      // the V and actor updates (disjoint parameters; bit-identical to the serial order). The
      // worker's share (V(s') and the Q update) and this thread's (target Qs, V, actor) are
      // about equal in FLOPs.
      if (qRunning) {
        // Tensors by value: they outlive this block.
        qWorker->start([this, sa, index] { parallelQLoss = qUpdate(sa, qTarget(index), true); });
      } else {
        out.q = qUpdate(sa, qTarget(index), apply);
      }
      torch::Tensor targetQ;
      {
        torch::NoGradGuard noGrad;
        targetQ = torch::min(q1Target->forward(sa), q2Target->forward(sa)).reshape({-1});
      }
      // V: expectile regression towards min of the target Qs.
      const torch::Tensor v = value->forward(s).reshape({-1});
      advantage = (targetQ - v).detach();
      torch::Tensor valueLoss = expectile(targetQ - v, config.expectile);
      if (apply) {
        valueOpt->zero_grad();
        valueLoss.backward();
        if (!deferValueStep) valueOpt->step();
      }
      out.value = valueLoss.item<double>();
    }
    // Actor: advantage-weighted log-likelihood of the dataset actions (weights 1 for BC, where
    // the product is left out: 1 x is x exactly, forward and backward).
    const torch::Tensor mean = torch::tanh(actor->forward(s));
    const torch::Tensor logLikelihood = gaussianLogProb(mean, clippedLogStd(), a);
    torch::Tensor actorLoss =
        critics ? -(weightsFrom(advantage, config.beta, config.weightClip) * logLikelihood).mean()
                : -logLikelihood.mean();
    out.actor = actorLoss.item<double>();
    if (apply) {
      setActorLr();
      actorOpt->zero_grad();
      actorLoss.backward();
      if (!group) actorOpt->step();
      if (qRunning) {
        qWorker->wait();
        out.q = parallelQLoss;
      }
      if (group)
        reduceAndStep(out);
      else if (deferValueStep)
        valueOpt->step();
      if (critics) {
        // Both targets at once: their flat buffer is laid out as the Qs' (q1's, then q2's).
        torch::NoGradGuard noGrad;
        qTargetFlat.mul_(1.0 - config.polyak).add_(qFlat, config.polyak);
      }
      ++steps;
    }
    return out;
  }
};

IqlLearner::IqlLearner(const Transitions& data, const NormalizationStats& stats,
                       const IqlConfig& config, const PolicyInfo& info, uint64_t seed,
                       const TrainingRuntime& runtime)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.config = config;
  if (config.parallelUpdatesAuto) {
    m.config.parallelUpdates = iqlUseParallelUpdates();
    m.config.parallelUpdatesAuto = false;
  }
  checkDevice(runtime.device);
  m.device = detail::deviceOf(runtime);
  m.group = runtime.group;
  if (m.group) {
    if (config.batch % m.group->worldSize() != 0)
      throw InputError("IQL: policy.batch " + std::to_string(config.batch) +
                       " is not a multiple of the world size " +
                       std::to_string(m.group->worldSize()));
    m.group->sliceOf(config.batch, m.sliceFirst, m.sliceCount);
  }
  m.info = info;
  m.info.config = m.config;
  m.info.seed = seed;
  m.stats = stats;
  m.critics = info.algo != "bc";
  if (!m.critics) m.config.beta = m.info.config.beta = 0.0;
  m.sampler.seed(seed);
  const int ds = stats.stateDim, da = stats.actionDim;
  if (data.states.cols() != ds || data.actions.cols() != da)
    throw InputError("IQL: transitions have state dim " + std::to_string(data.states.cols()) +
                     " and action dim " + std::to_string(data.actions.cols()) +
                     ", statistics are for state dim " + std::to_string(ds) + " and action dim " +
                     std::to_string(da));
  if (data.size() == 0) throw InputError("IQL: no transitions to learn from");
  // Parallel updates use one thread each (2 in all); nesting intra-op threads would oversubscribe.
  // Set here, once, for the process; the worker only copies that setting into its own OpenMP
  // state (at::init_num_threads), as torch's own worker threads do.
  applyComputeThreads(m.config.parallelUpdates ? 1 : config.threads);
  if (m.config.parallelUpdates && m.critics)
    m.qWorker = std::make_unique<detail::WorkerThread>([] { at::init_num_threads(); });
  torch::manual_seed(seed);

  // The Policy prepares its input with the same float32 mean and scale (policyInputScale).
  const Eigen::VectorXf meanF = policyInputMean(stats, config.inputNormalization).cast<float>();
  const Eigen::VectorXf scaleF = policyInputScale(stats, config.inputNormalization).cast<float>();
  m.stateMean = torch::from_blob(const_cast<float*>(meanF.data()), {ds}, torch::kFloat32).clone();
  m.stateScale = torch::from_blob(const_cast<float*>(scaleF.data()), {ds}, torch::kFloat32).clone();
  m.states = (detail::toFloatTensor(data.states) - m.stateMean) / m.stateScale;
  m.nextStates = (detail::toFloatTensor(data.nextStates) - m.stateMean) / m.stateScale;
  const long rows = data.size(), diagnostic = std::min(rows, kDiagnosticBatch);
  m.diagnosticIndex = torch::empty({diagnostic}, torch::kInt64);
  int64_t* row = m.diagnosticIndex.data_ptr<int64_t>();
  for (long i = 0; i < diagnostic; ++i) row[i] = i * rows / diagnostic;
  m.actions = detail::toFloatTensor(data.actions);
  m.rewards =
      torch::from_blob(const_cast<double*>(data.rewards.data()), {data.size()}, torch::kFloat64)
          .to(torch::kFloat32);
  m.dones = torch::from_blob(const_cast<double*>(data.dones.data()), {data.size()}, torch::kFloat64)
                .to(torch::kFloat32);
  for (torch::Tensor* t : {&m.states, &m.nextStates, &m.actions, &m.rewards, &m.dones, &m.stateMean,
                           &m.stateScale, &m.diagnosticIndex})
    *t = t->to(m.device);

  const int h = config.hidden;
  m.actor = detail::makeMlp(ds, h, da);
  m.actor->to(m.device);
  m.logStd = torch::zeros({da}, torch::TensorOptions().device(m.device).requires_grad(true));
  m.actorFlat = detail::flattenParameters(m.actorParameters());
  m.actorOpt = std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{m.actorFlat},
                                                    torch::optim::AdamOptions(config.lr));
  if (m.critics) {
    m.value = detail::makeMlp(ds, h, 1);
    m.q1 = detail::makeMlp(ds + da, h, 1);
    m.q2 = detail::makeMlp(ds + da, h, 1);
    for (auto* net : {&m.value, &m.q1, &m.q2}) (*net)->to(m.device);
    m.q1Target = detail::cloneNet(m.q1);
    m.q2Target = detail::cloneNet(m.q2);
    for (auto& p : m.q1Target->parameters()) p.set_requires_grad(false);
    for (auto& p : m.q2Target->parameters()) p.set_requires_grad(false);
    m.valueFlat = detail::flattenParameters(m.value->parameters());
    m.qFlat = detail::flattenParameters(m.qParameters());
    m.qTargetFlat = detail::flattenTargets(m.q1Target, m.q2Target);
    m.valueOpt = std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{m.valueFlat},
                                                      torch::optim::AdamOptions(config.lr));
    m.qOpt = std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{m.qFlat},
                                                  torch::optim::AdamOptions(config.lr));
  }
  if (m.group) {
    // Same data, configuration and seed on every rank, else the "global batch" differs.
    char fingerprint[256];
    std::snprintf(fingerprint, sizeof fingerprint,
                  "%ld transitions (reward sum %.17g), state dim %d, action dim %d, algo %s, "
                  "seed %llu, steps %ld, batch %d, hidden %d, lr %.17g, beta %.17g",
                  data.size(), data.rewards.sum(), ds, da, info.algo.c_str(),
                  static_cast<unsigned long long>(seed), config.steps, config.batch, config.hidden,
                  config.lr, config.beta);
    m.group->requireSameOnAllRanks("IQL input", fingerprint);
    std::vector<torch::Tensor> weights = m.trainedParameters();
    if (m.critics)
      for (const auto* net : {&m.q1Target, &m.q2Target})
        for (const auto& p : (*net)->parameters()) weights.push_back(p);
    detail::broadcastFromLeader(*m.group, weights);
  }
}

IqlLearner::~IqlLearner() = default;

IqlLosses IqlLearner::step() { return impl_->update(impl_->sampleIndex(), true); }

IqlLosses IqlLearner::evaluateLosses(long first, long count) {
  if (first < 0 || count <= 0 || first + count > impl_->states.size(0))
    throw std::invalid_argument("evaluateLosses: range outside the transitions");
  torch::NoGradGuard noGrad;
  return impl_->update(torch::arange(first, first + count,
                                     torch::TensorOptions(torch::kInt64).device(impl_->device)),
                       false);
}

long IqlLearner::stepsDone() const { return impl_->steps; }

CriticValues IqlLearner::criticValues(const RowMatrix& states, const RowMatrix& actions) const {
  Impl& m = *impl_;  // forward() is non-const in LibTorch; nothing is changed
  if (states.cols() != m.info.stateDim || actions.cols() != m.info.actionDim ||
      states.rows() != actions.rows())
    throw std::invalid_argument("criticValues: states/actions do not match the learner's dims");
  const torch::Tensor s = (detail::toFloatTensor(states).to(m.device) - m.stateMean) / m.stateScale;
  return m.criticValuesOf(s, detail::toFloatTensor(actions).to(m.device));
}

CriticValues IqlLearner::diagnosticCriticValues() const {
  Impl& m = *impl_;
  return m.criticValuesOf(m.states.index_select(0, m.diagnosticIndex),
                          m.actions.index_select(0, m.diagnosticIndex));
}

AwrDiagnostics IqlLearner::diagnostics() const {
  const CriticValues c = diagnosticCriticValues();
  return awrDiagnostics(c.q, c.v, impl_->config.beta, impl_->config.weightClip);
}

Policy IqlLearner::policy() const {
  const Impl& m = *impl_;
  torch::NoGradGuard noGrad;
  ActorWeights weights;
  for (const auto& child : m.actor->children()) {
    const auto* linear = child->as<torch::nn::Linear>();
    if (linear == nullptr) continue;
    const torch::Tensor w = linear->weight.to(torch::kCPU).contiguous(),
                        b = linear->bias.to(torch::kCPU).contiguous();
    weights.weights.push_back(
        Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            w.data_ptr<float>(), w.size(0), w.size(1)));
    weights.biases.push_back(Eigen::Map<const FloatVector>(b.data_ptr<float>(), b.numel()));
  }
  const torch::Tensor logStd = m.clippedLogStd().to(torch::kCPU).contiguous();
  weights.logStd = Eigen::Map<const FloatVector>(logStd.data_ptr<float>(), logStd.numel());
  PolicyInfo info = m.info;
  info.stepsTrained = m.steps;
  info.hasDiagnostics = m.hasDiagnostics;
  info.diagnostics = m.lastDiagnostics;
  return Policy(m.stats, info, weights);
}

std::vector<float> IqlLearner::allWeights() const {
  const Impl& m = *impl_;
  std::vector<torch::Tensor> all = m.actor->parameters();
  all.push_back(m.logStd);
  if (m.critics)
    for (const auto* net : {&m.value, &m.q1, &m.q2, &m.q1Target, &m.q2Target})
      for (const auto& p : (*net)->parameters()) all.push_back(p);
  std::vector<float> out;
  for (const torch::Tensor& t : all) {
    const torch::Tensor c = t.detach().to(torch::kCPU).contiguous();
    out.insert(out.end(), c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
  }
  return out;
}

std::vector<IqlLosses> IqlLearner::train(const IqlTrainOptions& options) {
  const IqlConfig& config = impl_->config;
  detail::Progress progress(impl_->critics ? "iql" : "bc", config.steps, options.progress);
  std::vector<IqlLosses> history;
  IqlLosses sum;
  long inSum = 0;
  std::string evalText;
  while (impl_->steps < config.steps) {
    const IqlLosses l = step();
    sum.value += l.value, sum.q += l.q, sum.actor += l.actor, ++inSum;
    const long done = impl_->steps;
    if (inSum == kHistoryEvery || done == config.steps) {
      history.push_back({sum.value / inSum, sum.q / inSum, sum.actor / inSum});
      sum = IqlLosses{};
      inSum = 0;
    }
    const bool evalPoint = config.evalEvery > 0 && done % config.evalEvery == 0;
    if (impl_->critics && (evalPoint || done == config.steps)) {
      impl_->lastDiagnostics = diagnostics();
      impl_->hasDiagnostics = true;
    }
    if (config.checkpointEvery > 0 && done % config.checkpointEvery == 0 &&
        !options.checkpointPath.empty())
      policy().save(options.checkpointPath);
    if (evalPoint && (options.evaluate || impl_->critics)) {
      const AwrDiagnostics* d = impl_->critics ? &impl_->lastDiagnostics : nullptr;
      evalText = "  eval@" + std::to_string(done) + ":";
      if (options.evaluate) {
        Policy current = policy();
        evalText += " " + options.evaluate(done, current, d);
      }
      if (d) evalText += " " + describeAwrDiagnostics(*d);
      progress.message(evalText.substr(2));
    }
    if (progress.due() || done == config.steps) {
      char detail[120];
      const double elapsed = progress.elapsedSeconds();
      std::snprintf(detail, sizeof detail, "V %.4g Q %.4g actor %.4g  %.0f steps/s", l.value, l.q,
                    l.actor, elapsed > 0 ? done / elapsed : 0.0);
      if (done == config.steps)
        progress.finish(detail + evalText);
      else
        progress.update(done, detail + evalText);
    }
  }
  return history;
}

}  // namespace synil
