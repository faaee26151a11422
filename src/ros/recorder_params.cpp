#include <cstdlib>

#include "synil/core/errors.h"
#include "synil/ros/episode_recorder.h"
#include "synil/ros/ros_params.h"

namespace synil {

RecorderParams readRecorderParams(const ros::NodeHandle& pnh) {
  RecorderParams params;
  RecorderParams* p = &params;
  const char* home = std::getenv("HOME");
  std::string problem, compression = "none";
  p->directory = std::string(home ? home : ".") + "/synil_demos";
  readParam(pnh, "directory", p->directory, &problem);
  readParam(pnh, "compression", compression, &problem);
  readParam(pnh, "state_action_topic", p->stateActionTopic, &problem);
  readParam(pnh, "topics_config", p->topicsConfig, &problem);
  readParam(pnh, "extra_topics", p->extraTopics, &problem);
  readParam(pnh, "final_state_topic", p->finalStateTopic, &problem);
  readParam(pnh, "min_free_bytes", p->minFreeBytes, &problem);
  readParam(pnh, "drain_seconds", p->drainSeconds, &problem);
  readParam(pnh, "end_step_timeout", p->endStepTimeout, &problem);
  readParam(pnh, "queue_size", p->queueSize, &problem);
  readParam(pnh, "chunk_kb", p->chunkKb, &problem);
  readParam(pnh, "stall_seconds", p->stallSeconds, &problem);
  readParam(pnh, "stop_free_bytes", p->stopFreeBytes, &problem);
  readParam(pnh, "reserve_bytes", p->reserveBytes, &problem);
  readParam(pnh, "state_dim", p->stateDim, &problem);
  readParam(pnh, "action_dim", p->actionDim, &problem);
  try {
    p->compression = parseBagCompression(compression);
  } catch (const InputError&) {
    if (problem.empty()) problem = "~compression is '" + compression + "'; use none or lz4";
  }
  if (!problem.empty()) {
    // already named
  } else if (p->directory.empty())
    problem = "~directory is empty";
  else if (!(p->minFreeBytes >= 0.0))
    problem = "~min_free_bytes must be >= 0";
  else if (!(p->drainSeconds >= 0.0) || p->drainSeconds > 1.0)
    problem = "~drain_seconds must be in [0, 1]";
  else if (!(p->endStepTimeout > 0.0) || p->endStepTimeout > 60.0)
    problem = "~end_step_timeout must be in (0, 60] s";
  else if (p->queueSize < 1)
    problem = "~queue_size must be >= 1";
  else if (p->chunkKb < 1 || p->chunkKb > 1024 * 1024)
    problem = "~chunk_kb must be in [1, 1048576] (KiB)";
  else if (!(p->stallSeconds > 0.0))
    problem = "~stall_seconds must be > 0";
  else if (!(p->stopFreeBytes >= 0.0))
    problem = "~stop_free_bytes must be >= 0";
  else if (!(p->reserveBytes >= 0.0))
    problem = "~reserve_bytes must be >= 0";
  else if (p->stateDim < -1 || p->stateDim == 0 || p->actionDim < -1)
    problem = "~state_dim must be -1 (from the first message) or >= 1, ~action_dim -1 or >= 0";
  if (!problem.empty()) throw InputError(problem);
  return params;
}

}  // namespace synil
