// Data-parallel training (torch c10d, Gloo) on loopback: two processes at one global batch take
// the step one process takes on the whole batch, so their trained networks agree with the
// 1-process networks to float rounding, far closer than a second seed does; only rank 0 writes.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <thread>

#include "synil/data/dataset_io.h"
#include "synil/learning/policy.h"
#include "synil/learning/reward_model.h"
#include "test_util.h"

namespace {

using synil_test::exists;
using synil_test::runCapture;
using synil_test::RunResult;
using synil_test::TempDir;

// A port the kernel just handed out (free, unless another program takes it in between).
int freePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  socklen_t length = sizeof address;
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0)
    throw std::runtime_error("no free loopback port");
  const int port = ntohs(address.sin_port);
  ::close(fd);
  return port;
}

const char* kConfig = R"(synergy: {horizon: 20, stride: 10, eta: 0.05}
reward: {hidden: 32, epochs: 4, batch_windows: 7, lr: 1.0e-3, weight_decay: 0.0, threads: 1}
policy:
  steps: 60
  batch: 64
  hidden: 32
  lr: 1.0e-3
  gamma: 0.99
  expectile: 0.7
  beta: 3.0
  weight_clip: 100.0
  polyak: 0.005
  log_std_min: -5.0
  log_std_max: 2.0
  eval_every: 0
  checkpoint_every: 30
  threads: 1
  parallel_updates: PARALLEL
)";

class DataParallelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    writeConfig("serial.yaml", "false");
    writeConfig("parallel.yaml", "true");
  }
  void writeConfig(const std::string& name, const std::string& parallel) {
    std::string text = kConfig;
    text.replace(text.find("PARALLEL"), 8, parallel);
    synil_test::writeFile(dir.file(name), text);
  }
  // Runs `commands` at once (one per rank), each with its own output files; 2 minutes at most.
  std::vector<RunResult> runAll(const std::vector<std::string>& commands) {
    std::vector<RunResult> results(commands.size());
    std::vector<std::thread> threads;
    for (size_t i = 0; i < commands.size(); ++i) {
      const std::string runDir = dir.file("run" + std::to_string(runs++));
      std::filesystem::create_directory(runDir);
      threads.emplace_back(
          [&, i, runDir] { results[i] = runCapture("timeout 120 " + commands[i], runDir); });
    }
    for (std::thread& t : threads) t.join();
    return results;
  }
  std::string policyCommand(const std::string& config, int seed, const std::string& out,
                            const std::string& extra = "") {
    return std::string(SYNIL_TRAIN_POLICY_BIN) + " --input " + SYNIL_TEST_DEMOS +
           " --algo iql --reward sparse --quiet --config " + dir.file(config) + " --seed " +
           std::to_string(seed) + " --out " + dir.file(out) + " " + extra;
  }
  std::string rewardCommand(int seed, const std::string& out, const std::string& env = "") {
    return (env.empty() ? "" : "env " + env) + " " + SYNIL_TRAIN_REWARD_BIN + " --input " +
           SYNIL_TEST_DEMOS + " --quiet --config " + dir.file("serial.yaml") + " --seed " +
           std::to_string(seed) + " --out " + dir.file(out);
  }
  static std::string master(int port) { return "127.0.0.1:" + std::to_string(port); }

  TempDir dir{"synil_dp"};
  int runs = 0;
};

// Largest |difference| of two policies' mean actions over every demonstration state.
double actionDifference(const std::string& a, const std::string& b) {
  synil::Policy pa = synil::Policy::load(a), pb = synil::Policy::load(b);
  const synil::Dataset data = synil::loadDataset(SYNIL_TEST_DEMOS);
  std::vector<double> actionA(pa.actionDim()), actionB(pb.actionDim());
  double worst = 0.0;
  for (const synil::Episode& e : data.episodes)
    for (long t = 0; t < e.steps(); ++t) {
      pa.act(e.states.row(t).data(), actionA.data());
      pb.act(e.states.row(t).data(), actionB.data());
      for (size_t k = 0; k < actionA.size(); ++k)
        worst = std::max(worst, std::abs(actionA[k] - actionB[k]));
    }
  return worst;
}

// The largest per-step difference of two reward models, relative to the first one's spread of
// per-step rewards (with standardised targets the rewards are xi / H-sized, docs/method.md §5).
double rewardDifference(const std::string& a, const std::string& b) {
  const synil::RewardModel ma = synil::RewardModel::load(a), mb = synil::RewardModel::load(b);
  const synil::Dataset data = synil::loadDataset(SYNIL_TEST_DEMOS);
  double worst = 0.0, sum = 0.0, squares = 0.0;
  long n = 0;
  for (const synil::Episode& e : data.episodes) {
    const Eigen::VectorXd ra = ma.predictEpisode(e);
    worst = std::max(worst, (ra - mb.predictEpisode(e)).cwiseAbs().maxCoeff());
    sum += ra.sum();
    squares += ra.squaredNorm();
    n += ra.size();
  }
  const double spread = std::sqrt(std::max(squares / n - (sum / n) * (sum / n), 0.0));
  return worst / spread;
}

TEST_F(DataParallelTest, TwoRanksTakeTheOneProcessStepOnTheGlobalBatch) {
  const int port = freePort();
  // Rank 1 also runs the Q update on its worker thread: the path changes, the step does not.
  const std::vector<RunResult> r = runAll(
      {policyCommand("serial.yaml", 3, "one.pt"), policyCommand("serial.yaml", 4, "seed4.pt"),
       policyCommand("serial.yaml", 3, "rank0.pt",
                     "--world-size 2 --rank 0 --master " + master(port)),
       policyCommand("parallel.yaml", 3, "rank1.pt",
                     "--world-size 2 --rank 1 --master " + master(port))});
  for (const RunResult& run : r) ASSERT_EQ(run.exitCode, 0) << run.out << run.err;
  EXPECT_TRUE(exists(dir.file("rank0.pt")));
  EXPECT_TRUE(exists(dir.file("rank0.pt.ckpt")));
  EXPECT_FALSE(exists(dir.file("rank1.pt")));
  EXPECT_FALSE(exists(dir.file("rank1.pt.ckpt")));
  EXPECT_NE(r[3].out.find("rank 1 of 2: 60 steps done"), std::string::npos) << r[3].out;

  const double dataParallel = actionDifference(dir.file("one.pt"), dir.file("rank0.pt"));
  const double otherSeed = actionDifference(dir.file("one.pt"), dir.file("seed4.pt"));
  std::printf("largest action difference: world size 2 vs 1 %.3g, seed 4 vs 3 %.3g\n", dataParallel,
              otherSeed);
  EXPECT_LT(dataParallel, 1e-4) << "world size 2 vs 1 at the same global batch";
  EXPECT_GT(otherSeed, 1e-2) << "a second seed must train visibly different networks";
  EXPECT_LT(dataParallel * 100, otherSeed);
}

TEST_F(DataParallelTest, RewardRanksFromTorchrunEnvironmentMatchOneProcess) {
  const int port = freePort();
  const std::string env =
      "MASTER_ADDR=127.0.0.1 MASTER_PORT=" + std::to_string(port) + " WORLD_SIZE=2 RANK=";
  // batch_windows 7 over 2 ranks: slices of 3 and 4, and a last, shorter batch.
  const std::vector<RunResult> r =
      runAll({rewardCommand(3, "one.pt"), rewardCommand(4, "seed4.pt"),
              rewardCommand(3, "rank0.pt", env + "0"), rewardCommand(3, "rank1.pt", env + "1")});
  for (const RunResult& run : r) ASSERT_EQ(run.exitCode, 0) << run.out << run.err;
  EXPECT_FALSE(exists(dir.file("rank1.pt")));
  const double dataParallel = rewardDifference(dir.file("one.pt"), dir.file("rank0.pt"));
  const double otherSeed = rewardDifference(dir.file("one.pt"), dir.file("seed4.pt"));
  std::printf("largest reward difference / reward std: world size 2 vs 1 %.3g, seed 4 vs 3 %.3g\n",
              dataParallel, otherSeed);
  EXPECT_LT(dataParallel, 1e-4);
  EXPECT_GT(otherSeed, 1e-2);
  EXPECT_LT(dataParallel * 100, otherSeed);
}

TEST_F(DataParallelTest, RanksWithDifferentSeedsAreAnInputError) {
  const int port = freePort();
  const std::vector<RunResult> r =
      runAll({policyCommand("serial.yaml", 3, "a.pt",
                            "--world-size 2 --rank 0 --dist-timeout 60 --master " + master(port)),
              policyCommand("serial.yaml", 4, "b.pt",
                            "--world-size 2 --rank 1 --dist-timeout 60 --master " + master(port))});
  for (const RunResult& run : r) {
    EXPECT_EQ(run.exitCode, 2) << run.err;
    EXPECT_NE(run.err.find("rank(s) 1 differ(s) from rank 0's"), std::string::npos) << run.err;
  }
}

TEST_F(DataParallelTest, BadRuntimeOptionsAreInputErrors) {
  const std::vector<RunResult> r =
      runAll({policyCommand("serial.yaml", 3, "a.pt", "--world-size 2 --rank 2"),
              policyCommand("serial.yaml", 3, "a.pt", "--device cuda:99"),
              policyCommand("serial.yaml", 3, "a.pt", "--device toaster"),
              policyCommand("serial.yaml", 3, "a.pt", "--master nohost"),
              rewardCommand(3, "a.pt", "WORLD_SIZE=two")});
  const char* expected[] = {"rank 2 is outside 0..1", "--device cuda:99: ", "is not a torch device",
                            "is not HOST:PORT", "WORLD_SIZE: 'two'"};
  for (size_t i = 0; i < r.size(); ++i) {
    EXPECT_EQ(r[i].exitCode, 2) << i << r[i].err;
    EXPECT_NE(r[i].err.find(expected[i]), std::string::npos) << r[i].err;
  }
  EXPECT_FALSE(exists(dir.file("a.pt")));
}

}  // namespace
