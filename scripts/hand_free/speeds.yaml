# The SIMBICON walker with no hand, at a speed: `controller.params.speed_target` (m/s)
# from 0.5 to 1.3 (docs/hand_free.md, "A person's speed"). As simbicon.yaml (every HAT gain
# 0, a 75 kg man's strength, hydroelastic feet), with the speed loop on and three gaits:
# 0.9 m/s is simbicon.yaml's params with cv 0.3 (its walk held to a speed), 0.5 and 1.3
# m/s from two `optimize` searches from there (scripts/hand_free/speed_search/; which of
# their candidates: docs/hand_free.md), interpolated between. `--set controller.params.speed_target=0.7` walks 0.7 m/s.
plant:
  contact_model: hydroelastic_with_fallback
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
    hip_kd: 50.0
    ankle_kd: 10.0
    speed_target: 1.3
    speed_ramp: 0.1
    gaits:
    - speed: 0.5
      params: {swing_hip_early: 0.527468394, swing_hip_late: -0.115659608, cd: 0.847238027, cv: 0.259294664, lateral_cd: 0.380562599,
        lateral_cv: 0.383774439, step_width: 0.00282596487, torso_lean: 0.0342811721, stance_knee: 0.167160986,
        stance_ankle: -0.0329202923, swing_ankle: 0.191273784, early_time: 0.361816338, step_time_min: 0.379047384,
        swing_knee_early: 1.24561043, hip_kp: 469.317593, ankle_kp: 264.507935, hip_rotation_kp: 98.8297029, hip_rotation_kd: 4.93239655,
        torso_kp: 489.118725, torso_kd: 136.1354, speed_ki: 0.1, step_time_max: 1.0}
    - speed: 0.9
      params: {swing_hip_early: 0.478914518, swing_hip_late: -0.0532807065, cd: 0.753035897, cv: 0.3, lateral_cd: 0.435992955,
        lateral_cv: 0.317212256, step_width: -0.0192238881, torso_lean: 0.066314886, stance_knee: 0.12431279, stance_ankle: -0.0571859307,
        swing_ankle: 0.200699583, early_time: 0.223332244, step_time_min: 0.2747182, swing_knee_early: 1.11765902,
        hip_kp: 530.040482, ankle_kp: 219.332293, hip_rotation_kp: 101.331159, hip_rotation_kd: 8.18332453, torso_kp: 746.16398,
        torso_kd: 105.760009, speed_ki: 0.3}
    - speed: 1.3
      params: {swing_hip_early: 0.580742859, swing_hip_late: -0.105306523, cd: 0.544297521, cv: 0.317077581, lateral_cd: 0.381408395,
        lateral_cv: 0.341750152, step_width: -0.0187221833, torso_lean: 0.0858641594, stance_knee: 0.15617905, stance_ankle: -0.0292896972,
        swing_ankle: 0.189624092, early_time: 0.315872859, step_time_min: 0.283701283, swing_knee_early: 1.1819448,
        hip_kp: 286.33011, ankle_kp: 170.977245, hip_rotation_kp: 133.325536, hip_rotation_kd: 8.87849108, torso_kp: 692.80808,
        torso_kd: 136.601017, speed_ki: 0.3, step_time_max: 0.7}
