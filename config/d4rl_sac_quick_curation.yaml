# The D4RL SAC quick profile with the curation rows (docs/curation.md, issue 45): everything of
# config/d4rl_sac_quick.yaml (its synergy, reward and policy sections, seeds and evaluation),
# on its medium-replay and medium-expert datasets, with the BC row and BC on the episodes
# synil_curate keeps of each dataset by each ranking at each fraction, their gaps to BC and to
# duration-curation, and the kept-return curve of every ranking. The oracle, label:return, ranks
# by the episode return. The SSRR reward model is trained as for SynIL (the ssrr_reward_sum
# ranking and synil_validate read it); no IQL row runs.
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
    rankings: [mean_xi, doctor_score, ssrr_reward_sum, duration, "random:0", "random:1",
               "random:2", "label:return"]

d4rl:
  robots: [half_cheetah, hopper, walker2d]   # the paper's table order
  datasets: [medium-replay, medium-expert]
  transitions: 100000
  behaviour: sac_bundle
  bundle_dir: data/d4rl_sac
