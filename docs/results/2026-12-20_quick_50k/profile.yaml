# The 2026-12-20 longer-training check (README, "Better-only vs worse-only BC"): the quick
# profile with policy.steps 10000 -> 50000 and eval_every 2000 -> 10000, nothing else changed.
#   synil_pipeline --profile docs/results/2026-12-20_quick_50k/profile.yaml \
#     --methods bc,bc_better,bc_worse,synil,iql_sparse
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
  steps: 50000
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

pipeline:
  demos_per_operator: 50   # 6 operators x 50 kept demos = 300, as Robomimic MH
  collect: recorder        # recorder: collect_mh.launch with the recorder node | in_process
  seeds: [0, 1, 2]
  eval_episodes: 50        # rollouts per seed, as the paper
  curve_episodes: 10       # rollouts per learning-curve point
  jobs: 2                  # stages side by side: one per core
