// recorder: one bag per demonstration episode, started and stopped by the services
// recorder/start_episode and recorder/stop_episode (synil/StartEpisode, synil/StopEpisode).
// Records arm/state_action (or, with ~topics_config, a state topic and an action topic of a real
// robot paired at a fixed rate) plus ~extra_topics; the episode's metadata goes into the bag.
// On SIGINT/SIGTERM in the middle of an episode the bag is closed, indexed and kept.
#include <ros/ros.h>

#include <atomic>
#include <csignal>
#include <memory>

#include "synil/ros/episode_recorder.h"

namespace {

std::atomic<bool> stopRequested{false};
void onSignal(int) { stopRequested = true; }

}  // namespace

int main(int argc, char** argv) {
  // Our own signal handling: the bag must be closed before the node goes down.
  ros::init(argc, argv, "recorder", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  ros::NodeHandle nh, pnh("~");
  std::unique_ptr<synil::EpisodeRecorder> recorder;
  try {
    recorder = std::make_unique<synil::EpisodeRecorder>(nh, synil::readRecorderParams(pnh));
  } catch (const std::exception& e) {
    ROS_FATAL("recorder: %s", e.what());
    return 1;
  }
  // The messages of several topics side by side (the services have a thread of their own).
  ros::AsyncSpinner spinner(3);
  spinner.start();
  while (!stopRequested && ros::ok()) ros::WallDuration(0.01).sleep();
  spinner.stop();
  recorder->closeOnShutdown();
  ros::shutdown();
  return 0;
}
