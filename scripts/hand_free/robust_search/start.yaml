# The start of the 0.9 m/s robustness search (docs/hand_free.md, "A robust walker"): speeds.yaml's
# params interpolated at 0.9 m/s as one gait (no gaits), on 4 cm meshes.
plant: {contact_model: hydroelastic_with_fallback}
contact: {legs_collide: true, hydroelastic_resolution_hint: 0.04}
hat_controller: {rotation_kp: 0.0, rotation_kd: 0.0, lateral_kp: 0.0, lateral_kd: 0.0, forward_kv: 0.0}
actuation: {strength: adult_75kg}
controller:
  factory: simbicon
  params: {first_stance: left, stance_hip_yaw: vertical, hip_kd: 50.0, ankle_kd: 10.0, speed_target: 0.9, speed_ramp: 0.1,
    ankle_kp: 213.1951136, cd: 0.735190147, cv: 0.2849975, early_time: 0.239361823, hip_kp: 489.5328046, hip_rotation_kd: 8.404412304,
    hip_rotation_kp: 107.7612162, lateral_cd: 0.42420893, lateral_cv: 0.3312717, line_gain: 0.062050079, speed_ki: 0.3,
    stance_ankle: -0.052046343, stance_knee: 0.130997298, step_time_max: 0.7, step_time_min: 0.273128479, step_width: 0.0,
    swing_ankle: 0.19749814, swing_hip_early: 0.487481936, swing_hip_late: -0.065144362, swing_knee_early: 1.12984376,
    torso_kd: 107.0229062, torso_kp: 722.8546908, torso_lean: 0.06947327}
