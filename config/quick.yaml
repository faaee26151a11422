# A quick CPU profile: the whole SynIL pipeline (SSRR + IQL or BC) on this 2-core machine in a
# few minutes. What it scales down from config/paper_robomimic.yaml, and nothing else:
#   reward.hidden  1024 -> 256      (16x fewer multiply-adds per transition)
#   reward.epochs 10000 -> 300
#   policy.steps    1e6 -> 25000    (IQL converges far less; fine for smoke runs and trends)
#   policy.eval_every / checkpoint_every scaled with the steps.
# The synergy windows and every IQL hyperparameter are the paper's.
synergy:
  horizon: 20
  stride: 20
  eta: 0.05

reward:
  hidden: 256
  epochs: 300
  batch_windows: 64
  lr: 1.0e-3
  weight_decay: 0.0
  threads: 1

policy:
  steps: 25000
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
  eval_every: 5000
  checkpoint_every: 5000
  threads: 1         # torch intra-op threads (and OpenBLAS's); 1 is fastest on 2 shared cores
  parallel_updates: true   # Q update on a 2nd thread beside V + actor: same result, ~1.5x faster
