# SynIL on D4RL locomotion: the paper's hyperparameters.
# SSRR: docs/method.md §5, Table "Hyperparameters for SSRR", D4RL column.
# IQL/BC: docs/method.md §6 (the IQL reference implementation's values; BC = same actor, beta = 0).
synergy:
  horizon: 200       # H, steps per window
  stride: 100        # S, steps between window starts
  eta: 0.05          # weight of ln(mean std) in xi

reward:
  hidden: 512        # width of each of the 2 hidden ReLU layers
  epochs: 500
  batch_windows: 64
  lr: 1.0e-4
  weight_decay: 1.0e-2  # Adam L2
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
  parallel_updates: true   # Q update on a 2nd thread beside V + actor: same result, ~1.5x faster
  # reward IQL trains on: none | return_range (IQL reference: x 1000 / episode-return range)
  # | standardize; docs/reward_scale.md
  reward_normalization: return_range
  reward_offset: shift_nonnegative   # falls are terminals (docs/reward_scale.md "Offset")

pipeline:
  benchmark: d4rl    # the D4RL tables (d4rl: below), not the arm task's
  seeds: [0, 1, 2]
  eval_episodes: 10  # the paper: average over 10 episodes
  jobs: 2

# Behaviour data at D4RL's sizes (docs/d4rl.md). ARS iterations: long runs, the best snapshot is
# the expert (hours to days on 2 cores, walker2d the longest).
d4rl:
  robots: [half_cheetah, hopper, walker2d]
  datasets: [medium, medium-replay, medium-expert]
  transitions: 1000000       # D4RL's medium and expert datasets: 1M transitions
  replay_transitions: 400000 # D4RL's medium-replay files hold 0.2M-0.4M transitions
  ars_iterations: {half_cheetah: 1500, hopper: 1000, walker2d: 4000}
  ars_eval_every: 10
