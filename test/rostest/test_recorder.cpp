// rostest client of the recorder: N StateAction messages give a bag with exactly those N (content
// equal) and self-describing metadata; a gap in `step` is counted as dropped; discard leaves no
// file; a second recorder with an impossible free-disk threshold refuses to start.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <boost/filesystem.hpp>
#include <thread>

#include "synil/StartEpisode.h"
#include "synil/StopEpisode.h"
#include "synil/data/bag_io.h"
#include "test_common.h"

using synil_test::sample;
using synil_test::spinUntil;

namespace {

struct Recorder {
  explicit Recorder(const std::string& ns) : nh(ns) {
    start = nh.serviceClient<synil::StartEpisode>("recorder/start_episode");
    stop = nh.serviceClient<synil::StopEpisode>("recorder/stop_episode");
    pub = nh.advertise<synil::StateAction>("arm/state_action", 1000);
  }
  // The services exist, the subscription is connected, and a probe step has gone the whole way
  // into a (discarded) episode: a connected subscriber in a busy nodelet manager can still be
  // behind, and a burst published before it delivers is the test's race, not the recorder's.
  bool ready() {
    if (!start.waitForExistence(ros::Duration(20.0)) ||
        !spinUntil([&] { return pub.getNumSubscribers() > 0; }, 10.0))
      return false;
    static bool probed = false;
    for (uint32_t probe = 0; !probed && probe < 20 && ros::ok(); ++probe) {
      // A new source episode each time: the recorder ignores late steps of one it has stopped.
      if (!begin("probe", 0, -1).success) return false;
      pub.publish(sample(kProbeEpisode + probe, 0));
      probed = end(false, true, 1).steps == 1;
    }
    return probed;
  }
  static constexpr uint32_t kProbeEpisode = 900;  // above every episode the tests use
  synil::StartEpisode::Response begin(const std::string& op, uint32_t seed, int firstStep = 0) {
    synil::StartEpisode srv;
    srv.request.operator_id = op;
    srv.request.task = "arm_can";
    srv.request.seed = seed;
    srv.request.first_step = firstStep;
    EXPECT_TRUE(start.call(srv));
    return srv.response;
  }
  synil::StopEpisode::Response end(bool success, bool discard, uint32_t endStep = 0,
                                   bool discardIfDropped = false) {
    synil::StopEpisode srv;
    srv.request.task_success = success;
    srv.request.discard = discard;
    srv.request.end_step = endStep;
    srv.request.discard_if_dropped = discardIfDropped;
    EXPECT_TRUE(stop.call(srv));
    return srv.response;
  }
  // Steps [first, last] of source episode `episode`.
  void publish(uint32_t episode, uint32_t first, uint32_t last) {
    for (uint32_t t = first; t <= last; ++t) pub.publish(sample(episode, t));
  }
  ros::NodeHandle nh;
  ros::ServiceClient start, stop;
  ros::Publisher pub;
};

}  // namespace

TEST(Recorder, BagHoldsExactlyTheMessagesSentWithMetadata) {
  Recorder rec("");
  ASSERT_TRUE(rec.ready());
  const auto started = rec.begin("okay_operator_2", 17);
  ASSERT_TRUE(started.success) << started.message;
  const int n = 250;
  std::vector<synil::StateAction> sent;
  for (int t = 0; t < n; ++t) {
    sent.push_back(sample(7, t));
    rec.pub.publish(sent.back());
    if (t % 50 == 0) ros::WallDuration(0.001).sleep();
  }
  // end_step: the recorder waits for the last step instead of for a quiet stream, which a
  // loaded machine can fake mid-burst.
  const auto stopped = rec.end(true, false, n);
  ASSERT_TRUE(stopped.success) << stopped.message;
  EXPECT_EQ(stopped.steps, static_cast<uint32_t>(n));
  EXPECT_EQ(stopped.dropped, 0u);
  ASSERT_TRUE(boost::filesystem::exists(stopped.bag_path)) << stopped.bag_path;
  EXPECT_EQ(stopped.bag_path.find(".active"), std::string::npos);
  synil::BagReadReport report;
  const synil::Episode e = synil::readSynilBag(stopped.bag_path, &report);
  ASSERT_EQ(e.steps(), n);
  for (int t = 0; t < n; ++t) {
    for (size_t i = 0; i < sent[t].state.size(); ++i) EXPECT_EQ(e.states(t, i), sent[t].state[i]);
    for (size_t i = 0; i < sent[t].action.size(); ++i)
      EXPECT_EQ(e.actions(t, i), sent[t].action[i]);
  }
  EXPECT_TRUE(report.hasMetadata);
  EXPECT_EQ(e.info.operatorId, "okay_operator_2");
  EXPECT_EQ(e.info.tier, "okay");
  EXPECT_EQ(e.info.task, "arm_can");
  EXPECT_EQ(e.info.seed, 17u);
  EXPECT_TRUE(e.info.success);
}

TEST(Recorder, AGapInStepIsCountedAsDropped) {
  Recorder rec("");
  ASSERT_TRUE(rec.ready());
  ASSERT_TRUE(rec.begin("worse_operator_1", 3).success);
  for (uint32_t step : {0u, 1u, 2u, 5u, 6u, 9u}) rec.pub.publish(sample(8, step));
  const auto stopped = rec.end(false, false, 10);  // waits for step 9 (0 would close at once)
  ASSERT_TRUE(stopped.success) << stopped.message;
  EXPECT_EQ(stopped.steps, 6u);
  EXPECT_EQ(stopped.dropped, 4u);  // steps 3, 4, 7, 8
  const synil::Episode e = synil::readSynilBag(stopped.bag_path);
  EXPECT_EQ(e.info.dropped, 4);
}

// The start race: the first steps of an episode begun by a reset never reached the recorder.
TEST(Recorder, StepsLostAtTheStartAreCountedAsDropped) {
  Recorder rec("");
  ASSERT_TRUE(rec.ready());
  ASSERT_TRUE(rec.begin("better_operator_1", 20).success);
  rec.publish(20, 5, 9);
  const auto stopped = rec.end(true, false, 10);
  ASSERT_TRUE(stopped.success) << stopped.message;
  EXPECT_TRUE(stopped.kept);
  EXPECT_EQ(stopped.steps, 5u);
  EXPECT_EQ(stopped.dropped, 5u);  // steps 0..4
  EXPECT_EQ(synil::readSynilBag(stopped.bag_path).info.dropped, 5);
}

TEST(Recorder, StopCountsTheStepsThatNeverCameBeforeTheEndStep) {
  Recorder rec("");
  ASSERT_TRUE(rec.ready());
  ASSERT_TRUE(rec.begin("okay_operator_1", 21).success);
  rec.publish(21, 0, 5);
  const auto stopped = rec.end(true, false, 10);  // steps 6..9 never published
  ASSERT_TRUE(stopped.success) << stopped.message;
  EXPECT_EQ(stopped.steps, 6u);
  EXPECT_EQ(stopped.dropped, 4u);
}

TEST(Recorder, StopWaitsForStepsStillOnTheWay) {
  Recorder rec("");
  ASSERT_TRUE(rec.ready());
  ASSERT_TRUE(rec.begin("okay_operator_1", 22).success);
  rec.publish(22, 0, 5);
  std::thread late([&] {
    ros::WallDuration(0.3).sleep();  // longer than ~drain_seconds: a quiet-stream wait would stop
    rec.publish(22, 6, 9);
  });
  const auto stopped = rec.end(true, false, 10);
  late.join();
  ASSERT_TRUE(stopped.success) << stopped.message;
  EXPECT_EQ(stopped.steps, 10u);
  EXPECT_EQ(stopped.dropped, 0u);
}

TEST(Recorder, AnIncompleteEpisodeIsDiscardedWhenAsked) {
  Recorder rec("");
  ASSERT_TRUE(rec.ready());
  const auto started = rec.begin("worse_operator_2", 23);
  ASSERT_TRUE(started.success);
  rec.publish(23, 1, 4);  // step 0 lost
  const auto stopped = rec.end(true, false, 5, true);
  ASSERT_TRUE(stopped.success) << stopped.message;
  EXPECT_FALSE(stopped.kept);
  EXPECT_EQ(stopped.dropped, 1u);
  EXPECT_TRUE(stopped.bag_path.empty());
  EXPECT_FALSE(boost::filesystem::exists(started.bag_path)) << started.bag_path;
  // A complete one is kept with the same request.
  ASSERT_TRUE(rec.begin("worse_operator_2", 24).success);
  rec.publish(24, 0, 4);
  const auto whole = rec.end(true, false, 5, true);
  EXPECT_TRUE(whole.kept) << whole.message;
  EXPECT_EQ(whole.dropped, 0u);
}

// StartEpisode comes before the reset: the stream still running then belongs to the episode
// before, so its late messages neither start this one nor hide the loss of its first steps.
TEST(Recorder, TheStreamRunningAtStartIsNotTheEpisode) {
  Recorder rec("");
  ASSERT_TRUE(rec.ready());
  rec.publish(30, 100, 105);       // a realtime bridge streaming episode 30 outside any recording
  ros::WallDuration(0.2).sleep();  // the recorder sees the old stream before StartEpisode
  ASSERT_TRUE(rec.begin("better_operator_2", 31).success);
  rec.publish(30, 106, 107);  // still the old episode, before the reset
  rec.publish(31, 0, 4);      // the reset: episode 31 from step 0
  const auto stopped = rec.end(true, false, 5);
  ASSERT_TRUE(stopped.success) << stopped.message;
  EXPECT_EQ(stopped.steps, 5u);
  EXPECT_EQ(stopped.dropped, 0u);
  const synil::Episode e = synil::readSynilBag(stopped.bag_path);
  ASSERT_EQ(e.steps(), 5);
  EXPECT_EQ(e.states(0, 0), sample(31, 0).state[0]);
}

TEST(Recorder, JoiningARunningStreamStartsWhereItIs) {
  Recorder rec("");
  ASSERT_TRUE(rec.ready());
  ASSERT_TRUE(rec.begin("keyboard", 40, -1).success);
  rec.publish(40, 50, 59);
  // end_step says where the stream ends, so the stop waits for the last step (with 0 it closes
  // at once, before a busy recorder has taken the burst in).
  const auto stopped = rec.end(true, false, 60);
  ASSERT_TRUE(stopped.success) << stopped.message;
  EXPECT_EQ(stopped.steps, 10u);
  EXPECT_EQ(stopped.dropped, 0u);
  EXPECT_FALSE(rec.begin("keyboard", 41, -2).success);  // named refusal of a bad first_step
}

TEST(Recorder, DiscardLeavesNoFile) {
  Recorder rec("");
  ASSERT_TRUE(rec.ready());
  const auto started = rec.begin("better_operator_1", 4);
  ASSERT_TRUE(started.success);
  for (uint32_t t = 0; t < 20; ++t) rec.pub.publish(sample(9, t));
  const auto stopped = rec.end(false, true);
  ASSERT_TRUE(stopped.success) << stopped.message;
  EXPECT_TRUE(stopped.bag_path.empty());
  EXPECT_FALSE(boost::filesystem::exists(started.bag_path)) << started.bag_path;
  const std::string final = started.bag_path.substr(0, started.bag_path.size() - 7);  // ".active"
  EXPECT_FALSE(boost::filesystem::exists(final)) << final;
}

TEST(Recorder, StartingTwiceAndStoppingIdleAreRefused) {
  Recorder rec("");
  ASSERT_TRUE(rec.ready());
  ASSERT_TRUE(rec.begin("better_operator_2", 5).success);
  const auto again = rec.begin("better_operator_2", 6);
  EXPECT_FALSE(again.success);
  EXPECT_NE(again.message.find("still recording"), std::string::npos) << again.message;
  ASSERT_TRUE(rec.end(true, true).success);
  const auto idle = rec.end(true, false);
  EXPECT_FALSE(idle.success);
}

TEST(Recorder, LowDiskGuardRefusesToStart) {
  Recorder rec("low_disk");  // a recorder whose ~min_free_bytes no disk has
  ASSERT_TRUE(rec.start.waitForExistence(ros::Duration(20.0)));
  const auto started = rec.begin("better_operator_1", 1);
  EXPECT_FALSE(started.success);
  EXPECT_NE(started.message.find("refusing to start"), std::string::npos) << started.message;
  EXPECT_NE(started.message.find("GiB"), std::string::npos) << started.message;
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_recorder");
  return synil_test::runTestsThenRemoveDirectories(
      {"/recorder/directory", "/low_disk/recorder/directory"});
}
