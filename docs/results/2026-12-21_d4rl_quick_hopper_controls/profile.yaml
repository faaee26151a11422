# The D4RL quick profile (config/d4rl_quick.yaml, 2026-12-21) on the hopper only: its three
# datasets with every row, including issue 30's offset ablation and controls. Nothing else differs.
# The D4RL quick profile (`make demo ARGS="--profile d4rl-quick"`): both D4RL tables of the
# paper -- nine datasets, BC / SynIL / IQL-with-the-true-reward x 3 seeds, 10 evaluation
# episodes each -- in about 35 minutes on a 2-core machine (docs/d4rl.md). What it scales down
# from config/d4rl_paper.yaml, and nothing else:
#   d4rl.transitions    1M -> 100k per medium / expert dataset (medium-expert 200k)
#   d4rl.replay_transitions 400k -> 100k (medium-replay thinned evenly over the learner's run)
#   d4rl.ars_iterations: minutes of ARS per robot instead of hours (weaker experts, README)
#   reward.hidden 512 -> 256, reward.lr 1e-4 -> 1e-3 (the arm quick profile's rate),
#   reward.epochs 500 -> at most 300 with early stopping after 10 epochs without a better
#                 held-out loss (docs/method.md §5; chosen 2026-12-21 before the run that judges it)
#   policy.steps  1e6 -> 5000   (200x fewer; IQL converges far less)
# The synergy windows (H 200, S 100, eta 0.05), seeds, evaluation episodes and every IQL
# hyperparameter are the paper's.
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
  steps: 5000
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
  eval_every: 0        # no learning curves on the robots (synil_train_policy's are the arm's)
  checkpoint_every: 0
  threads: 1           # one core per stage; the pipeline runs two stages side by side
  parallel_updates: false
  reward_normalization: return_range   # the IQL reference's D4RL locomotion setting
  # Falls end the episodes here: a negative learned reward would teach falling, so the SSRR
  # reward is shifted to >= 0 (docs/reward_scale.md "Offset"; chosen 2026-12-21 before any run).
  reward_offset: shift_nonnegative

pipeline:
  benchmark: d4rl
  seeds: [0, 1, 2]
  eval_episodes: 10
  jobs: 2

d4rl:
  robots: [hopper]
  datasets: [medium, medium-replay, medium-expert]
  transitions: 100000
  replay_transitions: 100000
  ars_iterations: {half_cheetah: 100, hopper: 300, walker2d: 300}
  ars_eval_every: 10
