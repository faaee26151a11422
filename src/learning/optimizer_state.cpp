#include "optimizer_state.h"

#include <memory>
#include <stdexcept>

#include "synil/core/errors.h"

namespace synil {
namespace detail {
namespace {

// The key a torch optimiser files a parameter's state under.
std::string stateKey(const torch::Tensor& parameter) {
  return c10::guts::to_string(parameter.unsafeGetTensorImpl());
}

std::string shapeText(const torch::Tensor& t) {
  if (!t.defined()) return "none";
  std::string text;
  for (const int64_t n : t.sizes()) text += (text.empty() ? "" : " x ") + std::to_string(n);
  return text.empty() ? "scalar" : text;
}

const torch::Tensor& onlyParameter(const torch::optim::Adam& flat) {
  if (flat.param_groups().size() != 1 || flat.param_groups().front().params().size() != 1)
    throw std::logic_error("flat Adam: not an optimiser over one buffer");
  return flat.param_groups().front().params().front();
}

}  // namespace

void readOptimizer(torch::serialize::InputArchive& archive, const std::string& key,
                   torch::optim::Optimizer& optimizer, const std::string& path) {
  torch::serialize::InputArchive sub;
  if (!archive.try_read(key, sub)) throw InputError(path + ": missing optimiser '" + key + "'");
  try {
    optimizer.load(sub);
  } catch (const c10::Error& e) {
    throw InputError(path + ": optimiser '" + key + "' does not fit this learner's parameters (" +
                     std::string(e.what_without_backtrace()) + ")");
  }
}

void readFlatAdam(torch::serialize::InputArchive& archive, const std::string& key,
                  torch::optim::Adam& flat, const std::string& path) {
  readOptimizer(archive, key, flat, path);
  const torch::Tensor& buffer = onlyParameter(flat);
  const auto found = flat.state().find(stateKey(buffer));
  if (found == flat.state().end()) return;  // saved before its first step
  const auto& state = static_cast<const torch::optim::AdamParamState&>(*found->second);
  for (const torch::Tensor* moment : {&state.exp_avg(), &state.exp_avg_sq()})
    if (!moment->defined() || moment->sizes() != buffer.sizes())
      throw InputError(path + ": optimiser '" + key + "' holds moments of shape " +
                       shapeText(*moment) + ", not this learner's " + shapeText(buffer));
}

void readPerParameterAdamAsFlat(torch::serialize::InputArchive& archive, const std::string& key,
                                const std::vector<torch::Tensor>& parameters,
                                torch::optim::Adam& flat, const std::string& path) {
  const torch::Tensor& buffer = onlyParameter(flat);
  int64_t total = 0;
  for (const torch::Tensor& p : parameters) total += p.numel();
  if (total != buffer.numel())
    throw std::logic_error("flat Adam: the parameters are not the buffer's");
  // An Adam over the parameters one by one reads the old layout; it never steps.
  torch::optim::Adam perParameter(parameters, torch::optim::AdamOptions());
  readOptimizer(archive, key, perParameter, path);
  std::vector<torch::Tensor> expAvg, expAvgSq;
  int64_t step = -1;
  for (size_t i = 0; i < parameters.size(); ++i) {
    const auto found = perParameter.state().find(stateKey(parameters[i]));
    if (found == perParameter.state().end()) continue;
    const auto& state = static_cast<const torch::optim::AdamParamState&>(*found->second);
    const std::string where = path + ": optimiser '" + key + "', parameter " + std::to_string(i);
    for (const torch::Tensor* moment : {&state.exp_avg(), &state.exp_avg_sq()})
      if (!moment->defined() || moment->sizes() != parameters[i].sizes())
        throw InputError(where + " holds moments of shape " + shapeText(*moment) + ", not " +
                         shapeText(parameters[i]));
    if (step >= 0 && state.step() != step)
      throw InputError(where + " was stepped " + std::to_string(state.step()) +
                       " times, the ones before it " + std::to_string(step));
    step = state.step();
    expAvg.push_back(state.exp_avg().reshape({-1}));
    expAvgSq.push_back(state.exp_avg_sq().reshape({-1}));
  }
  flat.state().clear();
  if (expAvg.empty()) return;  // saved before its first step
  if (expAvg.size() != parameters.size())
    throw InputError(path + ": optimiser '" + key + "' holds a state for " +
                     std::to_string(expAvg.size()) + " of its " +
                     std::to_string(parameters.size()) + " parameters");
  auto state = std::make_unique<torch::optim::AdamParamState>();
  state->step(step);
  state->exp_avg(torch::cat(expAvg));
  state->exp_avg_sq(torch::cat(expAvgSq));
  flat.state()[stateKey(buffer)] = std::move(state);
}

}  // namespace detail
}  // namespace synil
