# The SSRR reward model for the real human datasets (docs/real_human.md), fixed before any
# validation number was seen: the paper's synergy parameters and a small network, since
# door-human has 327 windows and Push-T about 1200. Labels never enter training.
synergy:
  horizon: 20
  stride: 20
  eta: 0.05

reward:
  hidden: 128
  epochs: 500           # the cap; early stopping ends it sooner
  batch_windows: 32
  lr: 1.0e-3
  weight_decay: 0.0
  threads: 1
  target_scaling: standardize
  validation_fraction: 0.1
  patience: 20

# Not used here (synil_train_reward reads the reward: section); the config loader wants it.
policy:
  steps: 10000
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
  eval_every: 2000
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

