# The pusht profile with the curation rows (issue 47 item 4's last row, docs/pusht.md): every
# setting of config/pusht.yaml, its BC row only, plus BC on the demos synil_curate keeps by each
# ranking at each fraction (BC's budget, seeds and evaluation), their gaps to BC and to
# duration-curation (scripts/method_gaps.py, on the score), and the kept-label curve of every
# ranking. The 1/3 rows come first, so a run cut short has every ranking at one fraction.
# The oracle, label:max-reward, ranks by the episode's largest coverage reward toward the
# environment's goal: the Push-T label docs/peer_scorers.md fixed before it measured anything
# (toward the demos' own goal every demo reaches coverage > 0.95, so that label would be 1 for
# all 151). The fractions are the arm's (config/quick_curation.yaml), the rankings its mean xi,
# duration, random and oracle (its doctor score and SSRR sum are left out to save CPU); none was
# chosen from a score or a label.
#
# The pusht profile (docs/pusht.md): policies trained on the 151 human Push-T demonstrations
# (data/real_human/pusht_human) and run on PushTTask (Chipmunk2D, PushTEnv's constants) in
# process. Every value below was fixed on 2026-12-25 before the run that judges it, from the
# reasons given beside it; none was chosen by looking at a synergy score, a label or a policy's
# result.
#
# The state is PushTTask's 5 values (agent x, y; block x, y, angle as recorded), the action the
# agent's target mapped from (0, 512)^2 onto [-1, 1]^2 (synil_pusht_reward --unit-actions). The
# rewards use the goal the demonstrations end at, (356, 356, pi/4): PushTEnv's done holds at the
# last step of all 151 for it and of none for the environment's (256, 256, pi/4) (docs/pusht.md),
# so a policy that imitates them pushes there; the evaluation scores the same goal.

# The paper's window parameters, as config/real_human_reward.yaml fixed them for this dataset.
synergy:
  horizon: 20
  stride: 20
  eta: 0.05

# config/real_human_reward.yaml's reward model for the real human data (about 1200 windows here:
# a 128-wide network, early stopping).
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

# The quick profile's IQL (the paper's hyperparameters) with two changes:
#   steps 10000 -> 4000, fewer than the arm's quick profile: on the shared machine (load ~12 on
#     2 cores) one IQL training of 10 000 steps took about 10 minutes of wall time, so 12 of
#     them would not have finished before this run's deadline on one core; at 4000 steps the
#     profile takes well under 2 hours. The policies are less trained than the arm's.
#   input_normalization none -> standardize: the state is in pixels (0..512) beside an angle in
#     radians; raw, the network's first layer sees inputs in the hundreds (the arm's raw default
#     is for its metre-scale observations).
policy:
  steps: 4000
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
  eval_every: 1000       # 4 learning-curve points
  checkpoint_every: 0
  threads: 1
  parallel_updates: false
  # return_range as every other profile; success (coverage > 0.95) ends each demonstration, so
  # a learned reward's zero stays where the model puts it (no offset), as the arm's.
  reward_normalization: return_range
  reward_offset: none
  input_normalization: standardize

pipeline:
  benchmark: pusht
  methods: [bc]
  seeds: [0, 1, 2]
  eval_episodes: 50        # per seed, from resets 100000..100049 (Diffusion Policy's test seeds)
  curve_episodes: 10       # per learning-curve point, from resets 100000 + 9 000 000 + k
  jobs: 1                  # one core: the machine is shared
  curation:
    fractions: [0.333, 0.667]
    rankings: [mean_xi, duration, "random:0", "random:1", "random:2", "label:max-reward"]
