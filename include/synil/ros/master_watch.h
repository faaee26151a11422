// What a node does about the ROS master going away. roscpp registers a node's topics and services
// with the master once, at start. When the master is killed, the connections already made between
// nodes carry on (TCPROS is peer to peer), but a restarted master knows nobody: no new node finds
// this one's topics, and nobody can look up its services. MasterWatch asks the master for its pid
// every period on the node handle's callback queue; when it stops answering it says so once, and
// when a master answers again (or a different one, with a new pid, after an outage too short to
// see) it registers the node's publications and subscriptions with it and calls onBack, where the
// node advertises its services again.
#pragma once

#include <ros/ros.h>

#include <atomic>
#include <functional>
#include <string>

namespace synil {

class MasterWatch {
 public:
  struct Handlers {
    std::function<void()> onLost;                // the master stopped answering
    std::function<void(double seconds)> onBack;  // a master answers again after `seconds`
  };

  // `who` names the node in the log lines.
  MasterWatch(ros::NodeHandle& nh, std::string who, Handlers handlers, double periodSeconds = 1.0);

  long outages() const { return outages_; }
  bool reachable() const { return reachable_; }

 private:
  void check();

  std::string who_;
  Handlers handlers_;
  ros::SteadyTimer timer_;
  std::atomic<bool> reachable_{true};
  std::atomic<long> outages_{0};
  bool havePid_ = false;
  int masterPid_ = 0;
  ros::WallTime lostAt_;
};

// Registers this process's publications and subscriptions with the master it is configured for,
// and hands each subscription the publishers the master already knows. Returns how many topics;
// throws std::runtime_error naming the first call that failed.
int registerTopicsWithMaster();

}  // namespace synil
