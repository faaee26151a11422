# A tiny D4RL profile for the D4RL pipeline test: one robot (half_cheetah: its episodes never
# end early, so 50-step windows always exist), one dataset, a few seconds per stage.
synergy:
  horizon: 50
  stride: 25
  eta: 0.05

reward:
  hidden: 32
  epochs: 3
  batch_windows: 16
  lr: 1.0e-3
  weight_decay: 0.0
  threads: 1

policy:
  steps: 50
  batch: 64
  hidden: 32
  lr: 3.0e-4
  gamma: 0.99
  expectile: 0.7
  beta: 3.0
  weight_clip: 100.0
  polyak: 0.005
  log_std_min: -5.0
  log_std_max: 2.0
  eval_every: 25       # two learning-curve points per run, one episode each
  checkpoint_every: 0
  threads: 1
  parallel_updates: false

pipeline:
  benchmark: d4rl
  seeds: [0, 1]
  eval_episodes: 2
  curve_episodes: 1
  jobs: 2

d4rl:
  robots: [half_cheetah]
  datasets: [medium-expert, medium-replay]
  transitions: 2000
  replay_transitions: 3000
  ars_iterations: {half_cheetah: 2}
  ars_eval_every: 1
