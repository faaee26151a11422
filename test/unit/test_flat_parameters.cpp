// detail::flattenParameters (the learners' flat Adam): two copies of the IQL actor (obs 23,
// 2 x 256, act 7, plus a 7-wide log std), one with its parameters moved into a flat buffer and
// stepped by one torch Adam over that buffer, the other stepped per parameter as before, train
// on the same regression for 20 steps: every parameter must stay bit-identical, each must be a
// view of the buffer, and the buffer's gradient must hold the per-parameter gradients. The soft
// update over two flat buffers must equal the per-parameter one. SAC's order of steps (the
// actor's loss back through the critics into their gradient views, which the critics' zero_grad
// then drops) on its shapes, flat against per parameter, bit for bit. The saved Adam state:
// per-parameter state converted to the flat layout equals the flat Adam's own, and a state of
// other parameters is an InputError naming the file and the optimiser.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "../../src/learning/optimizer_state.h"
#include "../../src/learning/torch_util.h"
#include "test_util.h"

namespace synil {
namespace {

using synil_test::inputErrorOf;
using synil_test::TempDir;

// The soft update as the learners did it before the flat buffers: parameter by parameter.
void polyakPerParameter(torch::nn::Module& target, const torch::nn::Module& source, double rate) {
  torch::NoGradGuard noGrad;
  const auto from = source.parameters();
  auto to = target.parameters();
  for (size_t i = 0; i < to.size(); ++i) to[i].mul_(1.0 - rate).add_(from[i], rate);
}

constexpr int kIn = 23, kHidden = 256, kOut = 7, kBatch = 64;

std::vector<torch::Tensor> withLogStd(torch::nn::Sequential& net, torch::Tensor& logStd) {
  std::vector<torch::Tensor> all = net->parameters();
  all.push_back(logStd);
  return all;
}

torch::Tensor loss(torch::nn::Sequential& net, const torch::Tensor& logStd, const torch::Tensor& x,
                   const torch::Tensor& y) {
  return ((net->forward(x) - y) * torch::exp(-logStd)).pow(2).mean() + logStd.sum();
}

TEST(FlatParameters, AdamOverTheFlatBufferEqualsAdamPerParameterBitForBit) {
  torch::manual_seed(7);
  torch::nn::Sequential perParameter = detail::makeMlp(kIn, kHidden, kOut);
  torch::nn::Sequential flattened = detail::cloneNet(perParameter);
  torch::Tensor logStdA = torch::full({kOut}, 0.1, torch::requires_grad());
  torch::Tensor logStdB = torch::full({kOut}, 0.1, torch::requires_grad());
  const std::vector<torch::Tensor> a = withLogStd(perParameter, logStdA);
  const std::vector<torch::Tensor> b = withLogStd(flattened, logStdB);
  const torch::Tensor initial = a.front().detach().clone();
  const torch::Tensor flat = detail::flattenParameters(b);
  torch::optim::Adam optA(a, torch::optim::AdamOptions(3e-3));
  torch::optim::Adam optB(std::vector<torch::Tensor>{flat}, torch::optim::AdamOptions(3e-3));

  int64_t offset = 0;
  for (const torch::Tensor& p : b) {
    EXPECT_EQ(p.data_ptr<float>(), flat.data_ptr<float>() + offset) << "not a view of the buffer";
    offset += p.numel();
  }
  EXPECT_EQ(offset, flat.numel());

  for (int step = 0; step < 20; ++step) {
    const torch::Tensor x = torch::randn({kBatch, kIn}), y = torch::randn({kBatch, kOut});
    optA.zero_grad();
    optB.zero_grad();
    loss(perParameter, logStdA, x, y).backward();
    loss(flattened, logStdB, x, y).backward();
    int64_t at = 0;
    for (size_t i = 0; i < a.size(); ++i) {
      const torch::Tensor fromBuffer = flat.grad().narrow(0, at, a[i].numel()).view(a[i].sizes());
      ASSERT_TRUE(torch::equal(fromBuffer, a[i].grad())) << "gradient " << i << ", step " << step;
      at += a[i].numel();
    }
    optA.step();
    optB.step();
  }
  for (size_t i = 0; i < a.size(); ++i)
    EXPECT_TRUE(torch::equal(a[i], b[i])) << "parameter " << i << " differs after 20 steps";
  // Not trivially equal: the weights did move.
  EXPECT_FALSE(torch::equal(a.front(), initial));
}

TEST(FlatParameters, SoftUpdateOverFlatBuffersEqualsTheUpdatePerParameter) {
  torch::manual_seed(3);
  torch::nn::Sequential source = detail::makeMlp(kIn + kOut, kHidden, 1);
  torch::nn::Sequential targetA = detail::makeMlp(kIn + kOut, kHidden, 1);
  torch::nn::Sequential targetB = detail::cloneNet(targetA);
  torch::nn::Sequential sourceFlat = detail::cloneNet(source);
  const torch::Tensor from = detail::flattenParameters(sourceFlat->parameters());
  const torch::Tensor to = detail::flattenParameters(targetB->parameters());
  constexpr double kRate = 0.005;
  for (int step = 0; step < 10; ++step) {
    polyakPerParameter(*targetA, *source, kRate);
    torch::NoGradGuard noGrad;
    to.mul_(1.0 - kRate).add_(from, kRate);
  }
  const auto pa = targetA->parameters(), pb = targetB->parameters();
  for (size_t i = 0; i < pa.size(); ++i)
    EXPECT_TRUE(torch::equal(pa[i], pb[i])) << "target parameter " << i;
}

// SAC's networks (hopper: obs 11, act 3; 2 x 256) and its order of steps, once per parameter as
// before the flat buffers and once over them.
struct SacNets {
  static constexpr int kObs = 11, kAct = 3;
  torch::nn::Sequential actor, q1, q2, q1Target, q2Target;
  std::unique_ptr<torch::optim::Adam> actorOpt, qOpt;
  torch::Tensor actorFlat, qFlat, qTargetFlat;  // undefined per parameter

  std::vector<torch::Tensor> qParameters() const {
    std::vector<torch::Tensor> all = q1->parameters();
    for (const auto& p : q2->parameters()) all.push_back(p);
    return all;
  }
  std::vector<torch::Tensor> all() const {
    std::vector<torch::Tensor> out = actor->parameters();
    for (const auto* net : {&q1, &q2, &q1Target, &q2Target})
      for (const auto& p : (*net)->parameters()) out.push_back(p);
    return out;
  }

  static SacNets copyOf(const SacNets& from, bool flat) {
    SacNets n;
    for (auto [to, source] : {std::pair{&n.actor, &from.actor},
                              {&n.q1, &from.q1},
                              {&n.q2, &from.q2},
                              {&n.q1Target, &from.q1Target},
                              {&n.q2Target, &from.q2Target}})
      *to = detail::cloneNet(*source);
    for (auto* net : {&n.q1Target, &n.q2Target})
      for (auto& p : (*net)->parameters()) p.set_requires_grad(false);
    const torch::optim::AdamOptions options(3e-4);
    if (!flat) {
      n.actorOpt = std::make_unique<torch::optim::Adam>(n.actor->parameters(), options);
      n.qOpt = std::make_unique<torch::optim::Adam>(n.qParameters(), options);
      return n;
    }
    n.actorFlat = detail::flattenParameters(n.actor->parameters());
    n.qFlat = detail::flattenParameters(n.qParameters());
    std::vector<torch::Tensor> targets = n.q1Target->parameters();
    for (const auto& p : n.q2Target->parameters()) targets.push_back(p);
    n.qTargetFlat = detail::flattenParameters(targets);
    n.actorOpt =
        std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{n.actorFlat}, options);
    n.qOpt = std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{n.qFlat}, options);
    return n;
  }

  static SacNets fresh() {
    SacNets n;
    n.actor = detail::makeMlp(kObs, kHidden, 2 * kAct);
    n.q1 = detail::makeMlp(kObs + kAct, kHidden, 1);
    n.q2 = detail::makeMlp(kObs + kAct, kHidden, 1);
    n.q1Target = detail::cloneNet(n.q1);
    n.q2Target = detail::cloneNet(n.q2);
    return n;
  }

  // The actor's loss reaches the critics' parameters; their zero_grad must drop it.
  void step(const torch::Tensor& s, const torch::Tensor& a, const torch::Tensor& y) {
    const torch::Tensor aNew = torch::tanh(actor->forward(s).narrow(1, 0, kAct));
    const torch::Tensor sNew = torch::cat({s, aNew}, 1);
    const torch::Tensor actorLoss = -torch::min(q1->forward(sNew), q2->forward(sNew)).mean();
    const torch::Tensor sa = torch::cat({s, a}, 1);
    const torch::Tensor criticLoss =
        torch::mse_loss(q1->forward(sa), y) + torch::mse_loss(q2->forward(sa), y);
    actorOpt->zero_grad();
    actorLoss.backward();
    actorOpt->step();
    qOpt->zero_grad();
    criticLoss.backward();
    qOpt->step();
    constexpr double kRate = 0.005;
    if (qFlat.defined()) {
      torch::NoGradGuard noGrad;
      qTargetFlat.mul_(1.0 - kRate).add_(qFlat, kRate);
    } else {
      polyakPerParameter(*q1Target, *q1, kRate);
      polyakPerParameter(*q2Target, *q2, kRate);
    }
  }
};

TEST(FlatParameters, SacsStepsOverFlatBuffersEqualThemPerParameterBitForBit) {
  torch::manual_seed(11);
  const SacNets start = SacNets::fresh();
  SacNets perParameter = SacNets::copyOf(start, false), flat = SacNets::copyOf(start, true);
  for (int step = 0; step < 10; ++step) {
    const torch::Tensor s = torch::randn({kBatch, SacNets::kObs});
    const torch::Tensor a = torch::tanh(torch::randn({kBatch, SacNets::kAct}));
    const torch::Tensor y = torch::randn({kBatch, 1});
    perParameter.step(s, a, y);
    flat.step(s, a, y);
  }
  const auto a = perParameter.all(), b = flat.all(), initial = start.all();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(torch::equal(a[i], b[i])) << "parameter " << i << " differs after 10 steps";
    EXPECT_FALSE(torch::equal(a[i], initial[i])) << "parameter " << i << " never moved";
  }
}

// An Adam over the IQL actor's parameters one by one and one over their flat buffer, stepped
// alike: the state the first saves, converted, must be the second's exactly.
struct TwoAdams {
  torch::nn::Sequential perParameterNet, flatNet;
  torch::Tensor flat;
  std::unique_ptr<torch::optim::Adam> perParameter, overFlat;

  explicit TwoAdams(int hidden) {
    perParameterNet = detail::makeMlp(kIn, hidden, kOut);
    flatNet = detail::cloneNet(perParameterNet);
    flat = detail::flattenParameters(flatNet->parameters());
    perParameter = std::make_unique<torch::optim::Adam>(perParameterNet->parameters(),
                                                        torch::optim::AdamOptions(1e-3));
    overFlat = std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{flat},
                                                    torch::optim::AdamOptions(1e-3));
  }
  void step(int steps) {
    for (int i = 0; i < steps; ++i) {
      const torch::Tensor x = torch::randn({kBatch, kIn});
      for (auto [net, opt] : {std::pair{&perParameterNet, &perParameter}, {&flatNet, &overFlat}}) {
        (*opt)->zero_grad();
        (*net)->forward(x).pow(2).mean().backward();
        (*opt)->step();
      }
    }
  }
};

void save(const torch::optim::Optimizer& optimizer, const std::string& file) {
  torch::serialize::OutputArchive archive, sub;
  optimizer.save(sub);
  archive.write("optimiser/actor", sub);
  archive.save_to(file);
}

const torch::optim::AdamParamState& onlyState(const torch::optim::Adam& flat) {
  return static_cast<const torch::optim::AdamParamState&>(*flat.state().begin()->second);
}

TEST(FlatAdamState, PerParameterStateConvertsToTheFlatAdamsStateExactly) {
  torch::manual_seed(5);
  TempDir dir("synil_flat_adam");
  TwoAdams adams(32);
  adams.step(6);
  save(*adams.perParameter, dir.file("per_parameter.pt"));

  TwoAdams restored(32);  // other weights and no state: all must come from the file
  torch::serialize::InputArchive archive;
  archive.load_from(dir.file("per_parameter.pt"));
  detail::readPerParameterAdamAsFlat(archive, "optimiser/actor", restored.flatNet->parameters(),
                                     *restored.overFlat, dir.file("per_parameter.pt"));
  ASSERT_EQ(restored.overFlat->state().size(), 1u);
  const auto &got = onlyState(*restored.overFlat), &want = onlyState(*adams.overFlat);
  EXPECT_EQ(got.step(), 6);
  EXPECT_EQ(got.step(), want.step());
  EXPECT_TRUE(torch::equal(got.exp_avg(), want.exp_avg()));
  EXPECT_TRUE(torch::equal(got.exp_avg_sq(), want.exp_avg_sq()));
  // And it is the flat buffer's state, the one its next step uses.
  EXPECT_EQ(
      restored.overFlat->state().count(c10::guts::to_string(restored.flat.unsafeGetTensorImpl())),
      1u);

  // The flat Adam's own file reads back the same.
  save(*adams.overFlat, dir.file("flat.pt"));
  TwoAdams again(32);
  torch::serialize::InputArchive flatArchive;
  flatArchive.load_from(dir.file("flat.pt"));
  detail::readFlatAdam(flatArchive, "optimiser/actor", *again.overFlat, dir.file("flat.pt"));
  EXPECT_TRUE(torch::equal(onlyState(*again.overFlat).exp_avg_sq(), want.exp_avg_sq()));
}

TEST(FlatAdamState, AStateOfOtherParametersIsANamedError) {
  torch::manual_seed(6);
  TempDir dir("synil_flat_adam");
  TwoAdams small(16);
  small.step(2);
  save(*small.perParameter, dir.file("per_parameter.pt"));
  save(*small.overFlat, dir.file("flat16.pt"));
  TwoAdams wider(32);
  auto errorOf = [&](const std::string& name, bool flat) {
    torch::serialize::InputArchive archive;
    archive.load_from(dir.file(name));
    return inputErrorOf([&] {
      if (flat)
        detail::readFlatAdam(archive, "optimiser/actor", *wider.overFlat, dir.file(name));
      else
        detail::readPerParameterAdamAsFlat(archive, "optimiser/actor", wider.flatNet->parameters(),
                                           *wider.overFlat, dir.file(name));
    });
  };
  // Per-parameter state read as a flat one: six parameters for one.
  const std::string asFlat = errorOf("per_parameter.pt", true);
  EXPECT_NE(asFlat.find("per_parameter.pt: optimiser 'optimiser/actor'"), std::string::npos)
      << asFlat;
  // A flat state of a narrower network.
  const std::string narrower = errorOf("flat16.pt", true);
  EXPECT_NE(narrower.find("flat16.pt: optimiser 'optimiser/actor' holds moments of shape"),
            std::string::npos)
      << narrower;
  // Per-parameter state of a narrower network: the same count, other shapes.
  const std::string shapes = errorOf("per_parameter.pt", false);
  EXPECT_NE(shapes.find("per_parameter.pt: optimiser 'optimiser/actor', parameter 0 holds "
                        "moments of shape 16 x 23, not 32 x 23"),
            std::string::npos)
      << shapes;
  const std::string missing = inputErrorOf([&] {
    torch::serialize::InputArchive archive;
    archive.load_from(dir.file("flat16.pt"));
    detail::readFlatAdam(archive, "optimiser/q", *wider.overFlat, dir.file("flat16.pt"));
  });
  EXPECT_NE(missing.find("flat16.pt: missing optimiser 'optimiser/q'"), std::string::npos)
      << missing;
}

}  // namespace
}  // namespace synil
