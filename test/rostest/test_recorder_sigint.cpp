// rostest client: SIGINT to the recorder in the middle of an episode leaves a readable, indexed
// bag with everything recorded so far, within 2 s.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <signal.h>

#include <boost/filesystem.hpp>

#include "synil/data/bag_io.h"
#include "synil/ros/ros_node_pid.h"
#include "test_common.h"

using synil_test::sample;
using synil_test::spinUntil;

TEST(RecorderSigint, ClosesAReadableBagWithin2Seconds) {
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<synil::StateAction>("arm/state_action", 1000);
  std::string active;
  ASSERT_TRUE(synil_test::startRecorderEpisode(nh, pub, "better_operator_1", 2, &active));
  const std::string final = active.substr(0, active.size() - std::string(".active").size());
  const int n = 120;
  for (int t = 0; t < n; ++t) pub.publish(sample(3, t));
  ros::WallDuration(0.5).sleep();  // let them arrive: we test closing, not delivery

  const int pid = synil::pidOfNode("/recorder");
  ASSERT_GT(pid, 0) << "could not find the recorder's pid";
  const ros::WallTime sent = ros::WallTime::now();
  ASSERT_EQ(kill(pid, SIGINT), 0);
  while (!boost::filesystem::exists(final) && (ros::WallTime::now() - sent).toSec() < 5.0)
    ros::WallDuration(0.01).sleep();
  const double took = (ros::WallTime::now() - sent).toSec();
  ASSERT_TRUE(boost::filesystem::exists(final)) << final;
  EXPECT_LT(took, 2.0) << "the bag was closed " << took << " s after SIGINT";
  EXPECT_FALSE(boost::filesystem::exists(active));
  synil::BagReadReport report;
  const synil::Episode e = synil::readSynilBag(final, &report);
  EXPECT_EQ(e.steps(), n);
  EXPECT_TRUE(report.hasMetadata);
  EXPECT_FALSE(e.info.success);
  EXPECT_NE(e.info.task.find("interrupted"), std::string::npos) << e.info.task;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_recorder_sigint");
  return synil_test::runTestsThenRemoveDirectories({"/recorder/directory"});
}
