# The budget question of issue 30 (README) on D4RL: hopper-medium-replay and
# hopper-medium-expert, the paper's rows (BC, SynIL with the D4RL default offset shift_nonnegative,
# IQL with the true reward), at 100 000 policy steps instead of 5 000, with a learning curve on
# the robot every 10 000 steps; everything else is config/d4rl_quick.yaml's. 1 h 46 min on 2 shared
# cores (2026-12-23, docs/results/2026-12-23_d4rl_quick_100k/table.md); one dataset at a time (about
# 1 h each) with --datasets; control rows into their own run directory with --methods:
#   make demo ARGS="--profile config/d4rl_quick_100k.yaml"
#   make demo ARGS="--profile config/d4rl_quick_100k.yaml --datasets medium-replay"
#   make demo ARGS="--profile config/d4rl_quick_100k.yaml --datasets medium-replay
#                   --methods iql_survival,synil_shuffled --run-id d4rl_quick_100k_controls"
#   make demo ARGS="--profile config/d4rl_quick_100k.yaml --datasets medium-expert
#                   --methods iql_survival,synil_shuffled --run-id d4rl_quick_100k_controls_me"
synergy:
  horizon: 200
  stride: 100
  eta: 0.05

reward:
  hidden: 256
  epochs: 300           # the cap; early stopping ends it sooner
  batch_windows: 64
  lr: 1.0e-3
  weight_decay: 1.0e-2
  threads: 1
  target_scaling: standardize
  validation_fraction: 0.1
  patience: 10

policy:
  steps: 100000
  batch: 256
  hidden: 256
  lr: 3.0e-4
  gamma: 0.99
  expectile: 0.7
  beta: 3.0
  weight_clip: 100.0
  polyak: 0.005
  log_std_min: -5.0
  log_std_max: 2.0
  eval_every: 10000    # a learning-curve point (pipeline.curve_episodes episodes on the robot)
  checkpoint_every: 0
  threads: 1           # one core per stage; the pipeline runs two stages side by side
  parallel_updates: false
  reward_normalization: return_range   # the IQL reference's D4RL locomotion setting
  # Falls end the episodes here: a negative learned reward would teach falling, so the SSRR
  # reward is shifted to >= 0 (docs/reward_scale.md "Offset"; chosen 2026-12-21 before any run).
  reward_offset: shift_nonnegative

pipeline:
  methods: [synil, bc, iql_true]
  benchmark: d4rl
  seeds: [0, 1, 2]
  eval_episodes: 10
  curve_episodes: 10   # episodes per learning-curve point (evaluation group 900)
  jobs: 2

d4rl:
  robots: [hopper]
  datasets: [medium-replay, medium-expert]
  transitions: 100000
  replay_transitions: 100000
  ars_iterations: {half_cheetah: 100, hopper: 300, walker2d: 300}
  ars_eval_every: 10
