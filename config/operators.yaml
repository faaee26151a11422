# Scripted operators of the built-in arm task (src/sim/demonstrator.cpp), named as Robomimic's MH
# filter keys. Skill is motor behaviour, not a label: the tier is metadata for evaluation only.
# Units: m, m/s, Hz; counts in 50 ms control steps.
#   peak_speed        peak speed of each minimum-jerk movement
#   submovements      pieces a movement is cut into (stop-and-go), with pause_min..pause_max steps
#   hesitation_*      chance per movement of a pause before it, and its length
#   tremor_*          band-limited positional tremor (resonator-filtered noise): std, band centre, width
#   rot_tremor        std of orientation tremor [rad]
#   overshoot         lateral overshoot (fraction of the move) then a corrective sub-movement; on
#                     descents the same fraction makes the operator stop short and correct
#   curvature         sideways/upward bow of paths as a fraction of their length (indirectness)
#   aim_error         std of the grasp / drop aim point in x and y
#   grasp_fail_prob   chance an attempt closes too high and misses (then reopens and retries)
operators:
  better_operator_1:
    {tier: better, seed_offset: 1001, peak_speed: 0.45, submovements: 1, pause_min: 0, pause_max: 0,
     hesitation_prob: 0.0, hesitation_min: 0, hesitation_max: 0,
     tremor_amplitude: 0.0, tremor_freq_hz: 5.0, tremor_bandwidth_hz: 2.0, rot_tremor: 0.0,
     overshoot: 0.0, curvature: 0.0, aim_error: 0.002, grasp_fail_prob: 0.0, max_failed_grasps: 0,
     grip_close_steps: 6, release_steps: 4}
  better_operator_2:
    {tier: better, seed_offset: 1002, peak_speed: 0.40, submovements: 1, pause_min: 0, pause_max: 0,
     hesitation_prob: 0.05, hesitation_min: 1, hesitation_max: 2,
     tremor_amplitude: 0.0004, tremor_freq_hz: 5.5, tremor_bandwidth_hz: 2.0, rot_tremor: 0.002,
     overshoot: 0.0, curvature: 0.05, aim_error: 0.003, grasp_fail_prob: 0.0, max_failed_grasps: 0,
     grip_close_steps: 6, release_steps: 4}
  okay_operator_1:
    {tier: okay, seed_offset: 2001, peak_speed: 0.38, submovements: 2, pause_min: 1, pause_max: 3,
     hesitation_prob: 0.2, hesitation_min: 2, hesitation_max: 6,
     tremor_amplitude: 0.0015, tremor_freq_hz: 4.5, tremor_bandwidth_hz: 2.0, rot_tremor: 0.01,
     overshoot: 0.06, curvature: 0.12, aim_error: 0.004, grasp_fail_prob: 0.08, max_failed_grasps: 1,
     grip_close_steps: 8, release_steps: 5}
  okay_operator_2:
    {tier: okay, seed_offset: 2002, peak_speed: 0.36, submovements: 3, pause_min: 1, pause_max: 3,
     hesitation_prob: 0.25, hesitation_min: 2, hesitation_max: 5,
     tremor_amplitude: 0.002, tremor_freq_hz: 5.0, tremor_bandwidth_hz: 2.5, rot_tremor: 0.01,
     overshoot: 0.08, curvature: 0.10, aim_error: 0.005, grasp_fail_prob: 0.1, max_failed_grasps: 1,
     grip_close_steps: 8, release_steps: 5}
  worse_operator_1:
    {tier: worse, seed_offset: 3001, peak_speed: 0.36, submovements: 3, pause_min: 2, pause_max: 5,
     hesitation_prob: 0.4, hesitation_min: 3, hesitation_max: 10,
     tremor_amplitude: 0.0035, tremor_freq_hz: 5.0, tremor_bandwidth_hz: 2.5, rot_tremor: 0.03,
     overshoot: 0.18, curvature: 0.22, aim_error: 0.007, grasp_fail_prob: 0.35, max_failed_grasps: 2,
     grip_close_steps: 10, release_steps: 6}
  worse_operator_2:
    {tier: worse, seed_offset: 3002, peak_speed: 0.34, submovements: 3, pause_min: 2, pause_max: 4,
     hesitation_prob: 0.4, hesitation_min: 3, hesitation_max: 8,
     tremor_amplitude: 0.004, tremor_freq_hz: 4.0, tremor_bandwidth_hz: 2.0, rot_tremor: 0.03,
     overshoot: 0.2, curvature: 0.2, aim_error: 0.007, grasp_fail_prob: 0.25, max_failed_grasps: 1,
     grip_close_steps: 10, release_steps: 6}
