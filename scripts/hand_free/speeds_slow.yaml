# speeds.yaml with a gait of long, slow steps at 0.5 m/s (docs/hand_free.md, "A person's
# speed"), speeds.yaml's own 0.5 m/s gait moved to 0.6: its 100 s walks at 0.5, 0.7, 0.9,
# 1.1 and 1.3 m/s pass every check of `biped-drake check`, where speeds.yaml strides 0.485 m
# at 0.5 m/s (the check asks 0.6). The 0.5 m/s gait is the best of
# scripts/hand_free/slow_search/'s second stage (generation 3's candidate 0): its stance
# hip's hold of the thigh's twist stiffer (hip_rotation_kp 549 for 98.8, hip_rotation_kd
# 38.8 for 10) and its shortest step 0.59 s for 0.38, it walks 101 steps/min of 0.60 m
# strides where speeds.yaml's takes 124 of 0.485. Every walk's start passes from 0.5 m/s
# toward its target; with the slow gait at 0.5 and the next at 0.7, the 0.9 m/s walk's first
# two cycles (1.05 and 0.95 s of its 0.69) held its cycle's CV over the check's 5 %. It
# survives 35 of the shipped suite's 45 trials at 0.9 m/s and 31 at 1.3, and 32 and 29 of
# the held-out suite's 43 (speeds.yaml: 35, 33, 34 and 29); over 600 s at 0.5 m/s it strides
# 0.597 m, 3 mm under the check. With the shipped HAT gains (scripts/hand_scale_table.py
# --hand shipped --hand-pitch walker) its 0.5 m/s walk falls at 4.09 s, at 3.67 s with half
# the hand; from 0.9 m/s up its sideways forces with the hand are speeds.yaml's to 0.02 %
# BW.
# `--set controller.params.speed_target=0.7` walks 0.7 m/s.
plant:
  contact_model: hydroelastic_with_fallback
contact:
  legs_collide: true
hat_controller:
  rotation_kp: 0.0
  rotation_kd: 0.0
  lateral_kp: 0.0
  lateral_kd: 0.0
  forward_kv: 0.0
actuation:
  strength: adult_75kg
controller:
  factory: simbicon
  params:
    first_stance: left
    stance_hip_yaw: vertical
    hip_kd: 50.0
    ankle_kd: 10.0
    speed_target: 1.3
    speed_ramp: 0.1
    line_gain: 0.05
    gaits:
    - speed: 0.5
      params: {swing_hip_early: 0.513505227, swing_hip_late: -0.0704519893, cd: 0.862987852, cv: 0.247334154,
        lateral_cd: 0.345125125, lateral_cv: 0.385230464, step_width: 0.00632554299, torso_lean: 0.0324672364,
        stance_knee: 0.170298651, stance_ankle: -0.0327509447, swing_ankle: 0.206381273, early_time: 0.376516467,
        step_time_min: 0.593234476, swing_knee_early: 1.23097414, hip_kp: 452.965987, ankle_kp: 242.849426,
        hip_rotation_kp: 549.16471, hip_rotation_kd: 38.8412773, torso_kp: 468.061134, torso_kd: 157.500402,
        speed_ki: 0.2, step_time_max: 1.0, line_gain: 0.0500909573}
    - speed: 0.6
      params: {swing_hip_early: 0.527468394, swing_hip_late: -0.115659608, cd: 0.847238027, cv: 0.259294664, lateral_cd: 0.380562599,
        lateral_cv: 0.383774439, step_width: 0.0, torso_lean: 0.0342811721, stance_knee: 0.167160986,
        stance_ankle: -0.0329202923, swing_ankle: 0.191273784, early_time: 0.361816338, step_time_min: 0.379047384,
        swing_knee_early: 1.24561043, hip_kp: 469.317593, ankle_kp: 264.507935, hip_rotation_kp: 98.8297029, hip_rotation_kd: 10.0,
        torso_kp: 489.118725, torso_kd: 136.1354, speed_ki: 0.2, step_time_max: 1.0}
    - speed: 0.7
      params: {swing_hip_early: 0.583141217, swing_hip_late: 0.00161694168, cd: 0.901541007, cv: 0.387485832,
        lateral_cd: 0.309767932, lateral_cv: 0.372164631, step_width: 0.0, torso_lean: 0.0372579984,
        stance_knee: 0.166678227, stance_ankle: -0.0970235, swing_ankle: 0.270797359, early_time: 0.376107576,
        step_time_min: 0.301968067, swing_knee_early: 1.26318317, hip_kp: 427.177647, ankle_kp: 249.242785,
        hip_rotation_kp: 92.7781845, hip_rotation_kd: 6.7072799, torso_kp: 611.210195, torso_kd: 127.288358,
        speed_ki: 0.2, step_time_max: 0.85}
    - speed: 0.8
      params: {swing_hip_early: 0.478914518, swing_hip_late: -0.0532807065, cd: 0.753035897, cv: 0.3, lateral_cd: 0.435992955,
        lateral_cv: 0.317212256, step_width: 0.0, torso_lean: 0.066314886, stance_knee: 0.12431279, stance_ankle: -0.0571859307,
        swing_ankle: 0.200699583, early_time: 0.223332244, step_time_min: 0.2747182, swing_knee_early: 1.11765902,
        hip_kp: 530.040482, ankle_kp: 219.332293, hip_rotation_kp: 101.331159, hip_rotation_kd: 8.18332453, torso_kp: 746.16398,
        torso_kd: 105.760009, speed_ki: 0.3}
    - speed: 1.3
      params: {swing_hip_early: 0.521751607, swing_hip_late: -0.112598982, cd: 0.663807146, cv: 0.224987502,
        lateral_cd: 0.37707283, lateral_cv: 0.387509478, step_width: 0.0, torso_lean: 0.0821068069,
        stance_knee: 0.157735331, stance_ankle: -0.0314879917, swing_ankle: 0.184692368, early_time:
        0.303480137, step_time_min: 0.266769594, swing_knee_early: 1.17858272, hip_kp: 327.502095, ankle_kp:
        188.646396, hip_rotation_kp: 133.481445, hip_rotation_kd: 9.2887634, torso_kp: 629.617534, torso_kd:
        112.074495, line_gain: 0.110250393, speed_ki: 0.3, step_time_max: 0.7}
