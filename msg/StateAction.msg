# One demonstration sample: the state the action was applied to, and the action.
Header header
uint32 episode_id
uint32 step
float64[] state
float64[] action
