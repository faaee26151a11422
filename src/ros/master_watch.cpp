#include "synil/ros/master_watch.h"

#include <ros/master.h>
#include <ros/network.h>
#include <ros/xmlrpc_manager.h>

#include <set>
#include <stdexcept>
#include <utility>

namespace synil {
namespace {

// A call of this process's own slave API (getPublications, publisherUpdate, ...): roscpp keeps
// the topic lists and the subscription updates private, its XML-RPC server serves both.
XmlRpc::XmlRpcValue callSelf(const std::string& method, XmlRpc::XmlRpcValue& args) {
  std::string host;
  uint32_t port = 0;
  const std::string& uri = ros::XMLRPCManager::instance()->getServerURI();
  if (!ros::network::splitURI(uri, host, port))
    throw std::runtime_error("cannot parse this node's XML-RPC URI '" + uri + "'");
  XmlRpc::XmlRpcClient* client =
      ros::XMLRPCManager::instance()->getXMLRPCClient(host, static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue result;
  const bool ok = client->execute(method.c_str(), args, result);
  ros::XMLRPCManager::instance()->releaseXMLRPCClient(client);
  if (!ok || result.getType() != XmlRpc::XmlRpcValue::TypeArray || result.size() != 3 ||
      int(result[0]) != 1)
    throw std::runtime_error(method + " on this node's own XML-RPC server " + uri + " failed");
  return result[2];
}

void callMaster(const std::string& method, XmlRpc::XmlRpcValue& args,
                XmlRpc::XmlRpcValue* payload) {
  XmlRpc::XmlRpcValue result;
  if (!ros::master::execute(method, args, result, *payload, false))
    throw std::runtime_error(method + " " + std::string(args[1]) + " at the master " +
                             ros::master::getURI() + " failed");
}

}  // namespace

int registerTopicsWithMaster() {
  const std::string me = ros::this_node::getName();
  const std::string api = ros::XMLRPCManager::instance()->getServerURI();
  XmlRpc::XmlRpcValue query;
  query[0] = me;
  int topics = 0;
  XmlRpc::XmlRpcValue publications = callSelf("getPublications", query);
  for (int i = 0; i < publications.size(); ++i) {
    XmlRpc::XmlRpcValue args, payload;
    args[0] = me;
    args[1] = publications[i][0];
    args[2] = publications[i][1];
    args[3] = api;
    callMaster("registerPublisher", args, &payload);
    ++topics;
  }
  XmlRpc::XmlRpcValue subscriptions = callSelf("getSubscriptions", query);
  XmlRpc::XmlRpcValue bus = callSelf("getBusInfo", query);
  for (int i = 0; i < subscriptions.size(); ++i) {
    const std::string topic = subscriptions[i][0];
    XmlRpc::XmlRpcValue args, known;
    args[0] = me;
    args[1] = topic;
    args[2] = subscriptions[i][1];
    args[3] = api;
    callMaster("registerSubscriber", args, &known);
    // roscpp drops every publisher missing from an update: the ones this node is connected to
    // stay in it, beside the ones the master knows (later ones reach us through the master).
    std::set<std::string> publishers;
    for (int k = 0; k < known.size(); ++k) publishers.insert(std::string(known[k]));
    for (int k = 0; k < bus.size(); ++k)  // [id, publisher URI, direction, transport, topic, ..]
      if (bus[k].size() >= 5 && std::string(bus[k][2]) == "i" && std::string(bus[k][4]) == topic)
        publishers.insert(std::string(bus[k][1]));
    XmlRpc::XmlRpcValue update, list;
    list.setSize(0);
    int n = 0;
    for (const std::string& uri : publishers) list[n++] = uri;
    update[0] = std::string("/master");
    update[1] = topic;
    update[2] = list;
    callSelf("publisherUpdate", update);
    ++topics;
  }
  return topics;
}

MasterWatch::MasterWatch(ros::NodeHandle& nh, std::string who, Handlers handlers,
                         double periodSeconds)
    : who_(std::move(who)), handlers_(std::move(handlers)) {
  timer_ = nh.createSteadyTimer(ros::WallDuration(periodSeconds),
                                [this](const ros::SteadyTimerEvent&) { check(); });
}

void MasterWatch::check() {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  const bool answered = ros::master::execute("getPid", args, result, payload, false) &&
                        payload.getType() == XmlRpc::XmlRpcValue::TypeInt;
  if (!answered) {
    if (reachable_) {
      reachable_ = false;
      ++outages_;
      lostAt_ = ros::WallTime::now();
      ROS_WARN(
          "%s: the master %s does not answer; the connections already made carry on, but "
          "no new node can find this one until a master is back",
          who_.c_str(), ros::master::getURI().c_str());
      if (handlers_.onLost) handlers_.onLost();
    }
    return;
  }
  const int pid = int(payload);
  const bool restartedUnseen = reachable_ && havePid_ && pid != masterPid_;
  const bool back = !reachable_ || restartedUnseen;
  havePid_ = true;
  masterPid_ = pid;
  if (!back) return;
  if (restartedUnseen) {
    ++outages_;
    lostAt_ = ros::WallTime::now();
  }
  const double seconds = (ros::WallTime::now() - lostAt_).toSec();
  try {
    const int topics = registerTopicsWithMaster();
    ROS_WARN(
        "%s: a master answers again at %s (pid %d) after %.1f s; %d topic(s) registered "
        "with it again",
        who_.c_str(), ros::master::getURI().c_str(), pid, seconds, topics);
  } catch (const std::exception& e) {
    // Tried again at the next check.
    reachable_ = false;
    ROS_ERROR("%s: a master answers again, but registering the topics failed: %s", who_.c_str(),
              e.what());
    return;
  }
  reachable_ = true;
  if (handlers_.onBack) handlers_.onBack(seconds);
}

}  // namespace synil
