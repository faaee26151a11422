# Synergy score of one completed window (docs/method.md §4).
Header header
uint32 episode_id
uint32 window_start
uint32 horizon
# false for a degenerate window (no movement): the three values below are then 0 and meaningless
bool valid
float64 synergy_level
float64 mean_std
float64 score
# R2(n) for n = 1..N, N = dim(state) + dim(action)
float64[] r2
