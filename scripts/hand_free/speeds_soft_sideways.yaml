# speeds.yaml with its 0.8 and 1.3 m/s gaits' sideways foot placement softer and a term for
# a push (docs/hand_free.md, "The hand against the walker's own sideways balance"): their
# lateral_cd and lateral_cv 0.6 times speeds.yaml's, the 0.8 m/s gait's step_width 0.015 rad
# outward (0 in speeds.yaml), and lateral_cv_push 0.3 rad·s/m on the centre of mass's
# sideways velocity beyond simbicon.yaml's band, ±0.4 m/s. With the shipped HAT gains
# (scripts/hand_scale_table.py --hand shipped --hand-pitch walker) the hand's sideways force
# is 1.64, 1.61 and 1.86 % BW RMS at 0.9, 1.1 and 1.3 m/s, within goal 3's 2 % (speeds.yaml:
# 2.05, 2.36 and 2.88; as in every walk with the hand on from 0.7 m/s up, the hand still
# pushes it forward on average); with no hand its 100 s walks there pass every check of
# `biped-drake check`, as speeds.yaml's do. Its 0.5 and 0.7 m/s gaits are speeds.yaml's, but
# the push's term acts at every speed: with the hand on there the sideways force is 9.82 and
# 8.82 % (speeds.yaml: 9.64 and 8.79). Without the 0.8 gait's step width the legs pressed
# more than 5 mm into each other with the hand on at 0.9 and 1.1 m/s; without the push's
# term it fell to left pushes of 45 and 60 N·s that speeds.yaml survives. With no hand it
# survives 36 and 33 of the shipped suite's 45 trials at 0.9 and 1.3 m/s, and 36 and 32 of
# the held-out suite's 43 (speeds.yaml: 35, 33, 34 and 29), as a body (the legs apart, the
# feet within 20°) 26, 23, 27 and 26 (25, 25, 21 and 22).
# `--set controller.params.speed_target=0.9` walks 0.9 m/s.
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
    lateral_cv_push: 0.3
    gaits:
    - speed: 0.5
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
      params: {swing_hip_early: 0.478914518, swing_hip_late: -0.0532807065, cd: 0.753035897, cv: 0.3, lateral_cd: 0.261595773,
        lateral_cv: 0.1903273536, step_width: 0.015, torso_lean: 0.066314886, stance_knee: 0.12431279, stance_ankle: -0.0571859307,
        swing_ankle: 0.200699583, early_time: 0.223332244, step_time_min: 0.2747182, swing_knee_early: 1.11765902,
        hip_kp: 530.040482, ankle_kp: 219.332293, hip_rotation_kp: 101.331159, hip_rotation_kd: 8.18332453, torso_kp: 746.16398,
        torso_kd: 105.760009, speed_ki: 0.3}
    - speed: 1.3
      params: {swing_hip_early: 0.521751607, swing_hip_late: -0.112598982, cd: 0.663807146, cv: 0.224987502,
        lateral_cd: 0.226243698, lateral_cv: 0.2325056868, step_width: 0.0, torso_lean: 0.0821068069,
        stance_knee: 0.157735331, stance_ankle: -0.0314879917, swing_ankle: 0.184692368, early_time:
        0.303480137, step_time_min: 0.266769594, swing_knee_early: 1.17858272, hip_kp: 327.502095, ankle_kp:
        188.646396, hip_rotation_kp: 133.481445, hip_rotation_kd: 9.2887634, torso_kp: 629.617534, torso_kd:
        112.074495, line_gain: 0.110250393, speed_ki: 0.3, step_time_max: 0.7}
