# The SSRR reward model for the real human datasets (docs/real_human.md), fixed before any
# validation number was seen: the paper's synergy parameters and a small network, since
# door-human has 327 windows and Push-T about 1200. Labels never enter training.
synergy:
  horizon: 20
  stride: 20
  eta: 0.05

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
