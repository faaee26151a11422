# The reference profile: every key a pipeline profile may hold, each set to its default, with one
# line on what it does. It loads as a profile (the paper's arm run: synil_pipeline --profile
# config/reference.yaml) but is meant to be read and copied from; config/quick.yaml and
# config/d4rl_quick.yaml are the profiles that are run.
#
# "required": the loader has no default and the key must be given; the value shown is the
# paper's. A key that is not listed here is an error naming the file, the key and the nearest
# known key (test_reference_profile fails when the loaders and this file disagree).
# The same file serves synil_train_reward / synil_train_policy --config (synergy:, reward:,
# policy: only). docs/pipeline.md describes the profiles; docs/method.md the methods.

# ---- synergy: the scored windows (docs/method.md §2-4) -----------------------------------
synergy:
  horizon: 20             # required: window length H in steps (>= 2); auto: synil_tune chooses it
  stride: 20              # required unless horizon is auto: steps between window starts (>= 1)
  eta: 0.05               # required: the score's weight on the mean std (xi = zeta + eta sigma); auto: tuned
  mean_std: per_variable  # sigma-bar: per_variable (the std of each variable, averaged) | per_step

# ---- reward: the SSRR reward regression (docs/method.md §5) ------------------------------
reward:
  hidden: 1024             # required: width of each of the 2 hidden layers
  epochs: 10000            # required: passes over all windows (the cap when patience > 0)
  batch_windows: 64        # required: windows per gradient step
  lr: 1.0e-3               # required: Adam learning rate
  weight_decay: 0.0        # required: Adam's L2 term
  threads: 1               # required: torch intra-op threads
  target_scaling: standardize  # window targets xi fitted standardised (undone in the model) | none
  validation_fraction: 0.1 # share of episodes held out (seeded) for early stopping and the fit
  test_fraction: 0.0       # share of episodes held out from training and stopping, for the reported fit
  patience: 0              # epochs without a better held-out loss before stopping (0: every epoch)

# ---- policy: IQL, and BC as its beta = 0 actor (docs/method.md §6) -----------------------
policy:
  steps: 1000000           # required: gradient steps
  batch: 256               # required: transitions per step
  hidden: 256              # required: width of the 2 hidden layers of every network
  lr: 3.0e-4               # required: Adam, all networks (the actor's decays by cosine)
  gamma: 0.99              # required: discount, in (0, 1)
  expectile: 0.7           # required: tau of the V expectile regression, in (0, 1)
  beta: 3.0                # required: inverse temperature of the advantage weights (0: BC)
  weight_clip: 100.0       # required: upper clip of exp(beta * advantage)
  polyak: 0.005            # required: target-network rate, in (0, 1], after every step
  log_std_min: -5.0        # required: lower clip of the actor's log-std
  log_std_max: 2.0         # required: upper clip of the actor's log-std
  eval_every: 5000         # required: steps between learning-curve points (> 0 on the arm)
  checkpoint_every: 50000  # required: steps between checkpoints (0: only the final policy)
  threads: 1               # required: torch intra-op threads
  parallel_updates: auto   # the Q update on a second thread (same bits): true | false | auto (by load)
  reward_normalization: return_range  # reward rescaling: return_range | standardize | none (docs/reward_scale.md)
  reward_offset: none      # learned rewards only: none | shift_nonnegative (where a fall ends episodes)
  input_normalization: standardize  # state input: standardize ((s - mean) / (std + 1e-3)) | none (raw)

# ---- pipeline: what synil_pipeline runs (docs/pipeline.md) -------------------------------
pipeline:
  benchmark: arm           # arm: the Robomimic-style table | d4rl: the d4rl: section | pusht: human Push-T
  task: can                # the arm's task: can | square
  collect: recorder        # arm demos: recorder (collect_mh.launch, the recorder node) | in_process
  demos_per_operator: 50   # kept (successful) demos per scripted operator (6 operators)
  seeds: [0, 1, 2]         # training seeds of every method
  # Table rows by method id; left out: every row of the benchmark's table (these are the arm's;
  # D4RL's: synil, bc, iql_true, synil_offset_none, synil_shuffled, iql_time, iql_survival;
  # Push-T's: synil, iql_true, iql_sparse, bc).
  methods: [synil, synil_none, synil_standardize, iql_sparse, bc, bc_better, bc_worse, synil_shift, synil_shuffled, iql_time, iql_survival]
  eval_episodes: 50        # final rollouts per trained policy
  curve_episodes: 10       # rollouts per learning-curve point
  jobs: 2                  # stages run side by side (one core each)
  # Curation rows (arm, D4RL, Push-T; docs/curation.md): ~ is none; a map adds BC on the kept
  # fraction by each synil_curate ranking (config/quick_curation.yaml). Its keys, with the
  # optional ones at their defaults:
  #   curation:
  #     fractions: [0.667, 0.333]  # required: each in (0, 1)
  #     rankings: [mean_xi, duration, random:0]  # required: any synil_curate ranking. sparc is
  #                   # passed the benchmark's own rate; mutual_information, compatibility,
  #                   # bc_loss, action_std get one synil_peer_scores stage per dataset;
  #                   # "file:PATH" (PATH relative to this profile's directory) keys on the bytes
  #     peer_seed: 0            # synil_peer_scores --seed of those stages (synil_curate --peer-seed)
  #     peer_folds: 5           # compatibility, bc_loss, action_std: synil_peer_scores --folds
  #     peer_bc_steps: 1000     # compatibility, bc_loss, action_std: synil_peer_scores --bc-steps
  curation: ~

# ---- d4rl: the locomotion data and tables (benchmark: d4rl only; docs/d4rl.md) -----------
d4rl:
  robots: [hopper, half_cheetah, walker2d]  # required: the robots, in table order
  datasets: [random, medium, medium-replay, expert, medium-expert]  # required: the datasets per robot
  transitions: 100000      # per random / medium / expert dataset
  replay_transitions: 0    # medium-replay thinned to about this many (0: all of the replay buffer)
  behaviour: ars           # who makes the data: ars (trained here) | sac_bundle (rebuilt from bundle_dir)
  bundle_dir: data/d4rl_sac  # the SAC snapshot bundle, per robot (relative to the source tree)
  ars_iterations: {hopper: 1000, half_cheetah: 1500, walker2d: 4000}  # required for ars: per robot
  ars_eval_every: 10       # ARS iterations between evaluations (the medium/expert snapshots)
