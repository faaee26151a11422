# The D4RL quick profile on SAC behaviour data (`synil_pipeline --profile d4rl-sac-quick`): as
# config/d4rl_quick.yaml in every setting but the behaviour: each robot's five datasets are
# rebuilt from its committed SAC snapshot bundle data/d4rl_sac/ROBOT/ (docs/formats.md "SAC
# snapshot bundle"; synil_make_d4rl --from-bundle: no training, D4RL's own behaviour learner and
# sampled actions). A missing bundle stops the plan with an error naming it. The bundle fixes
# transitions and medium-replay; d4rl.transitions only sizes the time estimate.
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
  eval_every: 0        # no learning curves at 5 000 steps (config/d4rl_quick_100k.yaml has them)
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
  robots: [half_cheetah, hopper, walker2d]   # the paper's table order
  datasets: [medium, medium-replay, medium-expert]
  transitions: 100000
  behaviour: sac_bundle
  bundle_dir: data/d4rl_sac
