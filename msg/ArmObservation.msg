# What the arm bridge publishes after each control step (and after a reset, with step = 0).
Header header
uint32 episode_id
# control steps since the last reset
uint32 step
# 23 values, Robomimic low-dim layout (see include/synil/arm_task.h)
float64[] observation
bool success
# 1 on the step that first reached success, else 0 (the IQL-sparse baseline's reward)
float64 sparse_reward
# MuJoCo warnings since the last reset (penetration, instability, ...): an attempt with any is
# not kept as a demonstration, on the ROS path as in-process
uint32 sim_warnings
