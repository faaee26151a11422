# The budget question of issue 30 (README): the quick profile's paper rows -- SynIL (offset none,
# the arm's default), IQL-sparse and BC -- at 100 000 policy steps instead of 10 000, learning-curve
# points every 10 000 steps; everything else is config/quick.yaml's. About 1 h on 2 cores (each
# IQL run ~15 min on one core); results: docs/results/2026-12-23_quick_100k/table.md.
#   make demo ARGS="--profile config/quick_100k.yaml"
synergy:
  horizon: 20
  stride: 20
  eta: 0.05

reward:
  hidden: 256
  epochs: 1000          # the cap; early stopping ends it sooner
  batch_windows: 64
  lr: 1.0e-3
  weight_decay: 0.0
  threads: 1
  target_scaling: standardize
  validation_fraction: 0.1
  patience: 20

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
  eval_every: 10000
  checkpoint_every: 0
  threads: 1         # torch intra-op threads (and OpenBLAS's); 1 is fastest on 2 shared cores
  # Q update on a 2nd thread beside V + actor: the same result, ~1.5x faster when a run has
  # the machine alone; the pipeline runs two stages side by side instead.
  parallel_updates: false
  # reward IQL trains on: none | return_range (IQL reference: x 1000 / episode-return range)
  # | standardize; docs/reward_scale.md
  reward_normalization: return_range
  reward_offset: none   # success ends the episodes: the cost of every step rewards finishing
  # state input of actor and critics: none = raw observations, robomimic's default for these
  # tasks (the teleoperated gripper orientation barely varies; standardised, a small drift of it
  # becomes a huge input) | standardize = CORL's (s - mean) / (std + 1e-3); docs/method.md §6
  input_normalization: none

pipeline:
  methods: [synil, iql_sparse, bc]
  demos_per_operator: 50   # 6 operators x 50 kept demos = 300, as Robomimic MH
  collect: recorder        # recorder: collect_mh.launch with the recorder node | in_process
  seeds: [0, 1, 2]
  eval_episodes: 50        # rollouts per seed, as the paper
  curve_episodes: 10       # rollouts per learning-curve point
  jobs: 2                  # stages side by side: one per core
