# The budget question of issue 30 on the SAC behaviour data: config/d4rl_quick_100k.yaml (100 000
# policy steps, a learning-curve point every 10 000, the paper's rows BC / SynIL (shift) /
# IQL-true) with the behaviour of config/d4rl_sac_quick.yaml (hopper's five datasets rebuilt
# from the committed SAC snapshot bundle data/d4rl_sac/hopper). Fixed 2026-12-23, before any
# 100 000-step run on these data, by copying both profiles; nothing else differs. About 1 h per
# dataset on 2 cores (medium-replay: 53 min, 2026-12-23,
# docs/results/2026-12-23_d4rl_sac_quick_100k_medium-replay/table.md); one at a time with --datasets,
# control rows into their own run directory with --methods:
#   make demo ARGS="--profile config/d4rl_sac_quick_100k.yaml --datasets medium-replay"
#   make demo ARGS="--profile config/d4rl_sac_quick_100k.yaml --datasets medium-replay
#                   --methods iql_survival,synil_shuffled --run-id d4rl_sac_quick_100k_controls"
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
  behaviour: sac_bundle
  bundle_dir: data/d4rl_sac
