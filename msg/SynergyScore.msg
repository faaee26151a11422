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
# In reference terms (the scoring node's ~reference: a synil_score CSV of a trusted dataset).
# has_reference false: no reference was given; percentile is then NaN and grade GRADE_NONE.
bool has_reference
# Mid-rank percentile of score among the reference's valid windows, 0..100 (NaN if not valid)
float64 percentile
# GRADE_LOW: below the reference's bottom ~grade_low_percent %, GRADE_HIGH: above its top
# ~grade_high_percent %, GRADE_MIDDLE between; GRADE_NONE without a reference or a valid window
int8 grade
int8 GRADE_NONE=-1
int8 GRADE_LOW=0
int8 GRADE_MIDDLE=1
int8 GRADE_HIGH=2
