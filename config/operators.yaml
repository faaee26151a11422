# Scripted operators of the built-in arm task (src/sim/demonstrator.cpp), named as Robomimic's MH
# filter keys. Each is a person (motor skill and habits) x an input device. The tier is metadata
# for evaluation only. Units: m, m/s; counts in 50 ms control steps (20 Hz).
#
# Every value is chosen from published statistics of human teleoperation, not from SynIL's
# scores. What each parameter reproduces (figures are approximate, several are third-party
# analyses of the Robomimic MH data):
#   peak_speed             primary submovement peak speed (minimum jerk: peak = 1.875 x mean).
#                          MH worse operators take ~2x as long as better ones while their paths
#                          are only ~25 % longer; peak speed itself carries almost no signal, so
#                          the tiers differ in it only a little.
#   endpoint_sd_per_speed  optimised-submovement model (Meyer et al. 1988): the primary's endpoint
#                          std grows linearly with its mean speed; [m per m/s] = [s].
#   correction_tolerance   error accepted before a corrective submovement; impaired / less skilled
#   correction_speed       cursor users need up to 5x more submovements (Hwang & Keates) and
#   max_corrections        corrections are slower than the primary.
#   reaction_*             look-then-correct pause before a correction (submovement studies:
#                          less skilled users pause more and longer).
#   dwell_*                verification dwell at the target before closing / opening the gripper
#                          (Hwang & Keates "verification time"; Jeannerod: grip closure starts in
#                          the low-velocity phase, i.e. after a hesitation).
#   idle_*                 chance per movement of an idle bout and its length: real SpaceMouse
#                          demos show ~5 pauses >= 10 steps in Lift, the longest 47 steps; idle
#                          fraction (speed < 0.02 m/s) is one of the features that separate MH
#                          operators.
#   tremor_*, rot_tremor   physiological tremor, kept small: it must not separate the tiers
#                          (action jerk carries almost no signal in MH).
#   curvature              sideways bow of transport paths (path straightness; part of the ~25 %
#                          longer paths of worse operators).
#   aim_error              std of the grasp / drop aim point.
#   regrasp_prob           chance per demo of a failed first grasp and a regrasp; real demos have
#   max_regrasps           1 gripper toggle pair in Lift but up to 6-8 in harder tasks (regrasps).
#   grip_close_steps, release_steps  gripper actuation time held by the person.
#   p_down_first, p_high_grasp, p_high_carry, p_offset_place  per-demo strategy preferences:
#                          operators choose incompatible strategies (across-then-down vs
#                          down-then-across, Gandhi et al. 2022), grasp/carry heights and drop
#                          spots; each person has own preferences, none is deterministic.
#   device                 pose: phone/VR pose following (RoboTurk, used to collect MH; completion
#                          times similar to VR); spacemouse: robosuite's driver is rate control
#                          with a deadband and per-axis scaling; keyboard: fixed 0.05 steps per key
#                          press (real keyboard demos: ~95 % of steps with zero translation) --
#                          no operator uses it, MH was not collected with keyboards.
#   latency_steps          pose device: the arm follows the hand this late; the person waits as
#                          long after each submovement (move-and-wait, Ferrell 1965; 0-300 ms of
#                          latency is typical of teleoperation).
#   deadband, rot_deadband spacemouse: deflections below this (action units) read zero; rotation
#                          is scaled down against translation (x50 vs x125), so small orientation
#                          holds vanish and translation and rotation are commanded together on a
#                          minority of steps (6-31 % in real SpaceMouse demos).
#   keyboard_step          keyboard impulse size (action units).
operators:
  better_operator_1:
    tier: better
    seed_offset: 1001
    peak_speed: 0.45             # PH-like pace: Square PH ~151 steps (7.5 s) per demo
    endpoint_sd_per_speed: 0.02  # ~5 mm endpoint std at 0.24 m/s mean speed: mostly 0-1 correction
    correction_tolerance: 0.008
    correction_speed: 0.6
    max_corrections: 2
    reaction_min: 1              # short look-then-correct pause (skilled: few, short pauses)
    reaction_max: 3
    dwell_min: 1                 # brief verification dwell
    dwell_max: 3
    idle_prob: 0.03              # rare idle bouts
    idle_min: 10
    idle_max: 15
    tremor_amplitude: 0.00015     # ~0.15 mm: the same small tremor for everyone, its speed stays below the 0.02 m/s idle threshold
    tremor_freq_hz: 5.0
    tremor_bandwidth_hz: 2.0
    rot_tremor: 0.002
    curvature: 0.03              # nearly straight paths
    aim_error: 0.002
    regrasp_prob: 0.04           # rare regrasp
    max_regrasps: 1
    grip_close_steps: 6
    release_steps: 4
    p_down_first: 0.3            # prefers across-then-down, not always
    p_high_grasp: 0.3
    p_high_carry: 0.4
    p_offset_place: 0.2
    device: pose                 # RoboTurk phone
    latency_steps: 2             # 100 ms
    deadband: 0.0
    rot_deadband: 0.0
    keyboard_step: 0.2
  better_operator_2:
    tier: better
    seed_offset: 1002
    peak_speed: 0.42
    endpoint_sd_per_speed: 0.025
    correction_tolerance: 0.008
    correction_speed: 0.6
    max_corrections: 2
    reaction_min: 1
    reaction_max: 3
    dwell_min: 2
    dwell_max: 4
    idle_prob: 0.05
    idle_min: 10
    idle_max: 18
    tremor_amplitude: 0.00015
    tremor_freq_hz: 5.5
    tremor_bandwidth_hz: 2.0
    rot_tremor: 0.002
    curvature: 0.04
    aim_error: 0.003
    regrasp_prob: 0.05
    max_regrasps: 1
    grip_close_steps: 6
    release_steps: 4
    p_down_first: 0.7            # prefers down-then-across: incompatible with better_operator_1
    p_high_grasp: 0.6
    p_high_carry: 0.3
    p_offset_place: 0.3
    device: pose
    latency_steps: 2
    deadband: 0.0
    rot_deadband: 0.0
    keyboard_step: 0.2
  okay_operator_1:
    tier: okay
    seed_offset: 2001
    peak_speed: 0.40
    endpoint_sd_per_speed: 0.035  # more endpoint scatter: more corrective submovements
    correction_tolerance: 0.006
    correction_speed: 0.5
    max_corrections: 3
    reaction_min: 2
    reaction_max: 5
    dwell_min: 3
    dwell_max: 7
    idle_prob: 0.12
    idle_min: 10
    idle_max: 25
    tremor_amplitude: 0.00015
    tremor_freq_hz: 4.5
    tremor_bandwidth_hz: 2.0
    rot_tremor: 0.002
    curvature: 0.10
    aim_error: 0.004
    regrasp_prob: 0.12
    max_regrasps: 1
    grip_close_steps: 7
    release_steps: 5
    p_down_first: 0.5
    p_high_grasp: 0.5
    p_high_carry: 0.5
    p_offset_place: 0.3
    device: pose
    latency_steps: 3             # 150 ms
    deadband: 0.0
    rot_deadband: 0.0
    keyboard_step: 0.2
  okay_operator_2:
    tier: okay
    seed_offset: 2002
    peak_speed: 0.38
    endpoint_sd_per_speed: 0.035
    correction_tolerance: 0.006
    correction_speed: 0.5
    max_corrections: 3
    reaction_min: 2
    reaction_max: 5
    dwell_min: 3
    dwell_max: 7
    idle_prob: 0.15
    idle_min: 10
    idle_max: 25
    tremor_amplitude: 0.00015
    tremor_freq_hz: 5.0
    tremor_bandwidth_hz: 2.5
    rot_tremor: 0.002
    curvature: 0.10
    aim_error: 0.004
    regrasp_prob: 0.12
    max_regrasps: 1
    grip_close_steps: 7
    release_steps: 5
    p_down_first: 0.4
    p_high_grasp: 0.4
    p_high_carry: 0.6
    p_offset_place: 0.4
    device: spacemouse           # rate control: deflections below the deadband read zero
    latency_steps: 0
    deadband: 0.06               # ~3 mm/step: raw/350 clipping leaves a dead zone near rest
    rot_deadband: 0.15           # rotation scaled x50 vs x125 for translation
    keyboard_step: 0.2
  worse_operator_1:
    tier: worse
    seed_offset: 3001
    peak_speed: 0.36             # only a little slower at peak: peak speed carries little signal
    endpoint_sd_per_speed: 0.05  # large endpoint scatter: several corrections (up to 5x more)
    correction_tolerance: 0.005
    correction_speed: 0.4
    max_corrections: 4
    reaction_min: 3              # longer look-then-correct pauses
    reaction_max: 8
    dwell_min: 6                 # long verification before acting
    dwell_max: 14
    idle_prob: 0.3               # frequent idle bouts of 10-32 steps (real: the longest 47)
    idle_min: 10
    idle_max: 32
    tremor_amplitude: 0.00015
    tremor_freq_hz: 5.0
    tremor_bandwidth_hz: 2.5
    rot_tremor: 0.002
    curvature: 0.18              # less straight paths: MH worse paths ~25 % longer
    aim_error: 0.006
    regrasp_prob: 0.3            # frequent regrasps
    max_regrasps: 1
    grip_close_steps: 8
    release_steps: 6
    p_down_first: 0.5            # no settled strategy
    p_high_grasp: 0.5
    p_high_carry: 0.5
    p_offset_place: 0.5
    device: spacemouse
    latency_steps: 0
    deadband: 0.08
    rot_deadband: 0.2
    keyboard_step: 0.2
  worse_operator_2:
    tier: worse
    seed_offset: 3002
    peak_speed: 0.34
    endpoint_sd_per_speed: 0.05
    correction_tolerance: 0.005
    correction_speed: 0.4
    max_corrections: 4
    reaction_min: 3
    reaction_max: 8
    dwell_min: 6
    dwell_max: 14
    idle_prob: 0.3
    idle_min: 10
    idle_max: 28
    tremor_amplitude: 0.00015
    tremor_freq_hz: 4.0
    tremor_bandwidth_hz: 2.0
    rot_tremor: 0.002
    curvature: 0.18
    aim_error: 0.006
    regrasp_prob: 0.25
    max_regrasps: 1
    grip_close_steps: 8
    release_steps: 6
    p_down_first: 0.5
    p_high_grasp: 0.5
    p_high_carry: 0.5
    p_offset_place: 0.5
    device: pose
    latency_steps: 4             # 200 ms: move-and-wait after every submovement
    deadband: 0.0
    rot_deadband: 0.0
    keyboard_step: 0.2
