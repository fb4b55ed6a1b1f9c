# speeds_soft_sideways.yaml with its 0.5 and 0.7 m/s gaits replaced by one at 0.5 m/s, the
# 0.8 m/s gait's quick steps (docs/hand_free.md, "A person's speed", "Quick steps at 0.5 and
# 0.7 m/s"): its sideways gains 0.8 times speeds.yaml's 0.8 m/s gait's (the soft walker's
# 0.6 at 0.8 m/s) and its line's gain 0.3 rad/m (0.05 at 0.8 m/s), interpolated between; and
# its speed loop's goal ramping at 0.12 m/s² (the soft walker's 0.1: with it the 1.3 m/s
# walk with no hand strode with a CV of 10.42 %, over the check's 10 %). With the shipped
# HAT gains (scripts/hand_scale_table.py --hand shipped --hand-pitch walker) the hand's
# sideways force is 1.84, 1.66, 1.54, 1.54 and 1.79 % BW RMS at 0.5, 0.7, 0.9, 1.1 and 1.3
# m/s, within goal 3's 2 % at every speed. With no hand its walks at 0.9, 1.1 and 1.3 m/s
# pass every check; at 0.5 and 0.7 m/s it shuffles, 174 and 177 steps/min of 0.344 and 0.477
# m strides (the check asks 0.6 m; speeds.yaml's gaits step 124 and 121 times a minute
# there). With no hand it survives 36 and 32 of the shipped suite's 45 trials at 0.9 and 1.3
# m/s and 35 and 31 of the held-out suite's 43 (the soft walker: 36, 33, 36 and 32), as a
# body (the legs apart, the feet within 20°) 31, 20, 32 and 21 (26, 23, 27 and 26). Over 600
# s at 0.5 and 0.7 m/s with no hand it does not fall and passes every check but the
# stride's.
# `--set controller.params.speed_target=0.5` walks 0.5 m/s.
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
    speed_ramp: 0.12
    line_gain: 0.05
    lateral_cv_push: 0.3
    gaits:
    - speed: 0.5
      params: {swing_hip_early: 0.478914518, swing_hip_late: -0.0532807065, cd: 0.753035897, cv: 0.3, lateral_cd: 0.348794364,
        lateral_cv: 0.2537698048, step_width: 0.015, torso_lean: 0.066314886, stance_knee: 0.12431279, stance_ankle: -0.0571859307,
        swing_ankle: 0.200699583, early_time: 0.223332244, step_time_min: 0.2747182, swing_knee_early: 1.11765902,
        hip_kp: 530.040482, ankle_kp: 219.332293, hip_rotation_kp: 101.331159, hip_rotation_kd: 8.18332453, torso_kp: 746.16398,
        torso_kd: 105.760009, speed_ki: 0.3, line_gain: 0.3}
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
