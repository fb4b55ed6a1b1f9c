# The start of the second 0.5 m/s search (docs/hand_free.md, "A person's speed"): the
# first one's gait (speeds.yaml's at 0.5 m/s as it was then), which walks strides of 0.52 m.
plant: {contact_model: hydroelastic_with_fallback}
hat_controller: {rotation_kp: 0.0, rotation_kd: 0.0, lateral_kp: 0.0, lateral_kd: 0.0, forward_kv: 0.0}
actuation: {strength: adult_75kg}
controller:
  factory: simbicon
  params: {first_stance: left, hip_kd: 50.0, ankle_kd: 10.0, speed_target: 0.5, swing_hip_early: 0.527468394,
    swing_hip_late: -0.115659608, cd: 0.847238027, cv: 0.259294664, lateral_cd: 0.380562599, lateral_cv:
    0.383774439, step_width: 0.00282596487, torso_lean: 0.0342811721, stance_knee: 0.167160986, stance_ankle:
    -0.0329202923, swing_ankle: 0.191273784, early_time: 0.361816338, step_time_min: 0.379047384,
    swing_knee_early: 1.24561043, hip_kp: 469.317593, ankle_kp: 264.507935, hip_rotation_kp: 98.8297029,
    hip_rotation_kd: 4.93239655, torso_kp: 489.118725, torso_kd: 136.1354, speed_ki: 0.1, step_time_max: 1.0}
