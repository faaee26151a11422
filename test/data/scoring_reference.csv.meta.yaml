# A hand-made reference for the scoring node's ~reference tests: nine valid windows (one tie,
# -0.1) spanning the live scores of scoring_demo.csv with scoring_stats.yaml, H = 10, eta = 0.05.
synil_version: 0.1.0
git_hash: hand-made
input: hand-made
horizon: 10
stride: 1
eta: 0.05
degenerate_mean_variance: 1e-12
episodes_scored: 2
episodes_rejected: 0
stats:
  synil_stats_format: 1
  state_dim: 4
  action_dim: 2
  count: 140
  names: [s_0, s_1, s_2, s_3, a_0, a_1]
  mean: [3.0997830525702854, 2.9135072385991996, 2.9894188573852141, 2.9878039429501428, 2.944470729469657, 3.1035642482485719]
  std: [0.89375402232909318, 1.3601865444179828, 0.45508616646526423, 1.0705730787537173, 1.233266493634275, 0.86382738542139059]
  scale: [0.89375402232909318, 1.3601865444179828, 0.45508616646526423, 1.0705730787537173, 1.233266493634275, 0.86382738542139059]
  constant_dimensions: []
  constant_std_threshold: 1e-08
