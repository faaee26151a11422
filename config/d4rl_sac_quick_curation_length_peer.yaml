# config/d4rl_sac_quick_curation.yaml with other curation rankings, and nothing else changed:
# BC on the episodes kept by duration_longer_first (the natural length baseline where falls end
# the episodes) and by sparc (the best cheap peer scorer on the arm, docs/peer_scorers.md; the
# curate stage passes each robot's control rate), with duration and the return oracle kept so
# that the run's own gap tables have the shorter-first and oracle rows. Every other stage (the
# data, BC-all, the duration and oracle rows) is planned as d4rl_sac_quick_curation's.
# docs/results/2026-12-25_curation_length_peer_d4rl/run.sh runs it on medium-replay.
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
  methods: [bc]
  seeds: [0, 1, 2]
  eval_episodes: 10
  jobs: 2
  curation:
    fractions: [0.333, 0.667]
    rankings: [duration_longer_first, sparc, duration, "label:return"]

d4rl:
  robots: [half_cheetah, hopper, walker2d]   # the paper's table order
  datasets: [medium-replay, medium-expert]
  transitions: 100000
  behaviour: sac_bundle
  bundle_dir: data/d4rl_sac
