// rostest client: kill -9 to the recorder in the middle of an episode, then
// `synil_convert --reindex` on the .active bag: the recovered steps are a prefix of what was sent
// and hold at least everything before the chunk that was still being written.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <signal.h>
#include <sys/wait.h>

#include <boost/filesystem.hpp>
#include <cstdio>
#include <cstdlib>

#include "synil/core/errors.h"
#include "synil/data/bag_io.h"
#include "synil/ros/ros_node_pid.h"
#include "test_common.h"

using synil_test::sample;
using synil_test::spinUntil;

namespace {

long fileSize(const std::string& path) {
  boost::system::error_code ec;
  const auto size = boost::filesystem::file_size(path, ec);
  return ec ? -1 : static_cast<long>(size);
}

}  // namespace

TEST(RecorderKill, ReindexRecoversEveryCompletedChunk) {
  ros::NodeHandle nh;
  int chunkKb = 0;
  ASSERT_TRUE(ros::param::get("/recorder/chunk_kb", chunkKb));
  const long chunkBytes = 1024L * chunkKb;
  ros::Publisher pub = nh.advertise<synil::StateAction>("arm/state_action", 1000);
  std::string active;
  ASSERT_TRUE(synil_test::startRecorderEpisode(nh, pub, "better_operator_1", 5, &active));

  const int n = 300;
  std::vector<synil::StateAction> sent;
  for (int t = 0; t < n; ++t) {
    sent.push_back(sample(4, t));
    pub.publish(sent.back());
    ros::WallDuration(0.001).sleep();
  }
  // Once every message is in, the file stops growing (the chunk in progress stays in memory).
  long size = -1;
  ros::WallTime stableSince = ros::WallTime::now();
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20.0);
  while (ros::WallTime::now() < deadline) {
    const long now = fileSize(active);
    if (now != size) {
      size = now;
      stableSince = ros::WallTime::now();
    } else if ((ros::WallTime::now() - stableSince).toSec() > 1.0) {
      break;
    }
    ros::WallDuration(0.05).sleep();
  }
  // A message's record is at least its serialised size, so a chunk holds at most this many.
  const long messageBytes = static_cast<long>(ros::serialization::serializationLength(sent[0]));
  const long perChunk = chunkBytes / messageBytes + 1;
  ASSERT_GT(size, 10 * chunkBytes) << active << " did not grow past 10 chunks";

  const int pid = synil::pidOfNode("/recorder");
  ASSERT_GT(pid, 0) << "could not find the recorder's pid";
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  ros::WallDuration(0.5).sleep();
  ASSERT_TRUE(boost::filesystem::exists(active));
  EXPECT_THROW(synil::readSynilBag(active), synil::InputError) << "an unindexed bag must not read";

  const std::string recovered = boost::filesystem::path(active).replace_extension("").string();
  ASSERT_FALSE(boost::filesystem::exists(recovered));
  const std::string command = std::string(SYNIL_CONVERT_BIN) + " --reindex '" + active + "'";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << command << ": status " << status;
  ASSERT_TRUE(boost::filesystem::exists(recovered)) << recovered;
  EXPECT_TRUE(boost::filesystem::exists(active)) << "the input of --reindex must stay";

  synil::BagReadReport report;
  const synil::Episode e = synil::readSynilBag(recovered, &report);
  EXPECT_FALSE(report.hasMetadata);
  EXPECT_EQ(report.firstStep, 0);
  EXPECT_EQ(report.stepGaps, 0);
  EXPECT_EQ(report.duplicateSteps, 0);
  // Everything before the chunk in progress, and nothing that was not sent.
  EXPECT_GE(e.steps(), n - perChunk)
      << "chunks of " << chunkBytes << " B, messages of " << messageBytes << " B";
  EXPECT_LE(e.steps(), n);
  std::printf(
      "recorder_kill: %ld of %d steps recovered from %ld bytes (chunks of %ld B, messages of %ld "
      "B)\n",
      static_cast<long>(e.steps()), n, size, chunkBytes, messageBytes);
  RecordProperty("recovered_steps", static_cast<int>(e.steps()));
  for (long t = 0; t < e.steps() && t < n; ++t) {
    for (size_t d = 0; d < sent[t].state.size(); ++d)
      ASSERT_EQ(e.states(t, static_cast<long>(d)), sent[t].state[d]) << "step " << t;
    for (size_t d = 0; d < sent[t].action.size(); ++d)
      ASSERT_EQ(e.actions(t, static_cast<long>(d)), sent[t].action[d]) << "step " << t;
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_recorder_kill");
  return synil_test::runTestsThenRemoveDirectories({"/recorder/directory"});
}
