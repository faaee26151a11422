# SynIL on Robomimic (and the built-in arm task that stands in for Robomimic Can MH): the paper's
# hyperparameters. SSRR: docs/method.md §5, Table "Hyperparameters for SSRR", Robomimic column.
# IQL/BC: docs/method.md §6 (the IQL reference implementation's values; BC = same actor, beta = 0).
synergy:
  horizon: 20        # H, steps per window
  stride: 20         # S, steps between window starts
  eta: 0.05          # weight of ln(mean std) in xi

reward:
  hidden: 1024       # width of each of the 2 hidden ReLU layers
  epochs: 10000
  batch_windows: 64
  lr: 1.0e-3
  weight_decay: 0.0  # Adam L2
  threads: 1         # torch intra-op threads (1 measured fastest for these sizes on 2 cores)
  # Not in the paper (docs/method.md §5): targets standardised and the scaling undone in the
  # saved model; 10 % of the episodes held out for the fit diagnostics; no early stopping, so
  # the paper's fixed epoch budget stands.
  target_scaling: standardize
  validation_fraction: 0.1
  patience: 0

policy:
  steps: 1000000
  batch: 256
  hidden: 256        # every network: 2 x 256 ReLU
  lr: 3.0e-4         # Adam, all networks; the actor's decays by cosine over the run
  gamma: 0.99
  expectile: 0.7     # tau
  beta: 3.0          # inverse temperature (bc: 0)
  weight_clip: 100.0
  polyak: 0.005      # target Q rate, every step
  log_std_min: -5.0
  log_std_max: 2.0
  eval_every: 5000
  checkpoint_every: 50000
  threads: 1         # torch intra-op threads (and OpenBLAS's); 1 is fastest on 2 shared cores
  parallel_updates: false  # true: Q update on a 2nd thread (same result); the pipeline runs 2 stages instead
  # reward IQL trains on: none | return_range (IQL reference: x 1000 / episode-return range)
  # | standardize; docs/reward_scale.md
  reward_normalization: return_range
  reward_offset: none   # success ends the episodes: the cost of every step rewards finishing
  # state input of actor and critics: none = raw observations, robomimic's default for these
  # tasks (the teleoperated gripper orientation barely varies; standardised, a small drift of it
  # becomes a huge input) | standardize = CORL's (s - mean) / (std + 1e-3); docs/method.md §6
  input_normalization: none

pipeline:
  demos_per_operator: 50   # Robomimic MH: 300 demos, 6 operators
  collect: recorder
  seeds: [0, 1, 2]         # the paper: 3 seeds x 50 rollouts
  eval_episodes: 50
  curve_episodes: 50       # every eval_every steps, as the paper's learning curves
  jobs: 2
