# SAC behaviour data (docs/d4rl.md "SAC behaviour data", issue 31): what
# scripts/make_d4rl_sac.sh ROBOT runs, per robot, with synil_make_d4rl --behaviour sac. Not a
# pipeline profile (synil_pipeline reads only the pipeline profiles). The SAC hyperparameters
# themselves are rlkit's and fixed in include/synil/learning/sac.h (2 x 256 ReLU, Adam 3e-4,
# batch 256, gamma 0.99, tau 0.005, target entropy -dim(a), one update per env step).
sac:
  # Environment steps per robot: fewer than D4RL's SAC runs (about 1M each), what fits about
  # 2.5 h per robot on one core of a loaded 2-core machine (docs/d4rl.md has the measured pace).
  env_steps: {half_cheetah: 300000, hopper: 300000, walker2d: 300000}
  random_steps: 10000       # uniform random actions before the actor acts
  eval_every_steps: 10000   # an evaluated snapshot every this many steps
  eval_episodes: 5          # episodes per evaluation (mean action)
  checkpoint_every: 10000   # a killed run loses at most this many steps
  threads: 1
  seed: 0

d4rl:
  transitions: 100000         # medium / expert / random (medium-expert twice this)
  replay_transitions: 100000  # medium-replay thinned evenly to about this many
