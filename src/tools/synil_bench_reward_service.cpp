// synil_bench_reward_service: a benchmark client for the reward service (not a test). For
// ~transitions transitions of the model's dimensions it times, median of ~repeats runs: the
// model's own prediction in this process (the compute floor), serialising + deserialising the
// request and the response in this process (the message cost), and the round trip of
// annotate_transitions (one Transition message each, float64) and of annotate_transitions_batch
// (flat float32 arrays). Checks that both services answer with the in-process rewards.
#include <ros/ros.h>
#include <ros/serialization.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "synil/AnnotateTransitions.h"
#include "synil/AnnotateTransitionsBatch.h"
#include "synil/learning/reward_model.h"

namespace {

double medianMs(int repeats, const std::function<void()>& run) {
  std::vector<double> ms;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    run();
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

// Serialises `m` and reads it back into a fresh message, as the two ends of a call do.
template <typename M>
void roundTrip(const M& m) {
  namespace ser = ros::serialization;
  const uint32_t size = ser::serializationLength(m);
  std::vector<uint8_t> buffer(size);
  ser::OStream out(buffer.data(), size);
  ser::serialize(out, m);
  M back;
  ser::IStream in(buffer.data(), size);
  ser::deserialize(in, back);
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "synil_bench_reward_service");
  ros::NodeHandle nh, pnh("~");
  std::string path;
  int n = 10000, repeats = 11;
  pnh.param("transitions", n, n);
  pnh.param("repeats", repeats, repeats);
  int threads = 1;  // as the service's default ~threads
  pnh.param("threads", threads, threads);
  synil::setRewardInferenceThreads(std::max(threads, 1));
  if (!pnh.getParam("reward_model", path) || n < 1 || repeats < 1) {
    ROS_FATAL("synil_bench_reward_service: ~reward_model is required; ~transitions, ~repeats >= 1");
    return 1;
  }
  const synil::RewardModel model = synil::RewardModel::load(path);
  const int s = model.stats().stateDim, a = model.stats().actionDim;
  synil::RowMatrix states(n, s), actions(n, a);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < s; ++k) states(i, k) = std::sin(0.1 * i + k);
    for (int k = 0; k < a; ++k) actions(i, k) = 0.5 * std::cos(0.2 * i + k);
  }
  synil::AnnotateTransitions perTransition;
  synil::AnnotateTransitionsBatch batch;
  batch.request.state_dim = s;
  batch.request.action_dim = a;
  for (int i = 0; i < n; ++i) {
    synil::Transition t;
    t.state.assign(states.row(i).data(), states.row(i).data() + s);
    t.action.assign(actions.row(i).data(), actions.row(i).data() + a);
    t.next_state = t.state;  // as a client sends it
    perTransition.request.transitions.push_back(t);
    for (int k = 0; k < s; ++k) batch.request.states.push_back(static_cast<float>(states(i, k)));
    for (int k = 0; k < a; ++k) batch.request.actions.push_back(static_cast<float>(actions(i, k)));
  }
  // Timed once the service is up: a node still loading LibTorch and its model beside the
  // in-process prediction would take a core from it.
  auto client = nh.serviceClient<synil::AnnotateTransitions>("annotate_transitions", true);
  auto batchClient =
      nh.serviceClient<synil::AnnotateTransitionsBatch>("annotate_transitions_batch", true);
  if (!client.waitForExistence(ros::Duration(20.0)) ||
      !batchClient.waitForExistence(ros::Duration(20.0))) {
    ROS_FATAL("synil_bench_reward_service: no reward_service");
    return 1;
  }
  Eigen::VectorXd expected;
  const double predictMs = medianMs(repeats, [&] { expected = model.predict(states, actions); });
  perTransition.response.rewards.assign(expected.data(), expected.data() + n);
  batch.response.rewards.assign(expected.data(), expected.data() + n);
  const double serPerTransition = medianMs(repeats, [&] {
    roundTrip(perTransition.request);
    roundTrip(perTransition.response);
  });
  const double serBatch = medianMs(repeats, [&] {
    roundTrip(batch.request);
    roundTrip(batch.response);
  });

  bool ok = true;
  const double callMs = medianMs(repeats, [&] { ok = client.call(perTransition) && ok; });
  const double batchMs = medianMs(repeats, [&] { ok = batchClient.call(batch) && ok; });
  if (!ok || !perTransition.response.success || !batch.response.success) {
    ROS_FATAL("synil_bench_reward_service: a call failed: %s / %s",
              perTransition.response.message.c_str(), batch.response.message.c_str());
    return 1;
  }
  double worst = 0.0, worstBatch = 0.0;
  for (int i = 0; i < n; ++i) {
    const double scale = std::max(1.0, std::abs(expected[i]));
    worst = std::max(worst, std::abs(perTransition.response.rewards[i] - expected[i]) / scale);
    // float32 inputs and output: within float32 rounding of the float64-input prediction.
    worstBatch = std::max(worstBatch, std::abs(batch.response.rewards[i] - expected[i]) / scale);
  }
  std::printf(
      "reward service, %d transitions (%d + %d dims), median of %d, %d torch thread(s):\n"
      "  in-process predict                     %8.2f ms\n"
      "  (de)serialise request + response:  per-transition %8.2f ms, batch %8.2f ms\n"
      "  round trip annotate_transitions        %8.2f ms\n"
      "  round trip annotate_transitions_batch  %8.2f ms\n"
      "  largest relative reward difference to in-process: %.2g (per-transition), %.2g (batch)\n",
      n, s, a, repeats, threads, predictMs, serPerTransition, serBatch, callMs, batchMs, worst,
      worstBatch);
  return worst < 1e-5 && worstBatch < 1e-4 ? 0 : 1;
}
