# A tiny learning profile for tests: a few seconds on 2 cores (not for results).
synergy:
  horizon: 20
  stride: 20
  eta: 0.05

reward:
  hidden: 64
  epochs: 3
  batch_windows: 64
  lr: 1.0e-3
  weight_decay: 0.0
  threads: 1

policy:
  steps: 200
  batch: 256
  hidden: 64
  lr: 3.0e-4
  gamma: 0.99
  expectile: 0.7
  beta: 3.0
  weight_clip: 100.0
  polyak: 0.005
  log_std_min: -5.0
  log_std_max: 2.0
  eval_every: 0
  checkpoint_every: 0
  threads: 1         # torch intra-op threads (and OpenBLAS's); 1 is fastest on 2 shared cores
  parallel_updates: true   # Q update on a 2nd thread beside V + actor: same result, ~1.5x faster
