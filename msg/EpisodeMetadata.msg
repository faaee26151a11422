# Written once per bag on the reserved topic /synil/episode_metadata, so a bag is self-describing.
uint32 episode_id
string operator_id
string tier
string task
uint32 seed
bool task_success
uint32 steps
uint32 dropped
time start_time
time stop_time
string synil_version
string git_hash
# the state after the last action (empty if unknown): next_state of the last transition
float64[] final_state
# topic the StateAction stream was recorded from
string state_action_topic
