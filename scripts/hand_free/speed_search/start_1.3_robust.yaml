# The start of the 1.3 m/s robustness search (docs/hand_free.md, "A person's speed"): the
# first 1.3 m/s search's gait, holding its line (line_gain 0.1), with sensor noise (SD
# 0.002 rad and 0.02 rad/s; seed 11, none of the seeds 1-5 it is judged on).
plant: {contact_model: hydroelastic_with_fallback}
hat_controller: {rotation_kp: 0.0, rotation_kd: 0.0, lateral_kp: 0.0, lateral_kd: 0.0, forward_kv: 0.0}
actuation: {strength: adult_75kg}
controller:
  factory: simbicon
  sensor_noise: {position: 0.002, velocity: 0.02, seed: 11}
  params: {first_stance: left, hip_kd: 50.0, ankle_kd: 10.0, speed_target: 1.3, speed_ramp: 0.1,
    swing_hip_early: 0.580742859, swing_hip_late: -0.105306523, cd: 0.544297521, cv: 0.317077581, lateral_cd:
    0.381408395, lateral_cv: 0.341750152, step_width: -0.0187221833, torso_lean: 0.0858641594, stance_knee:
    0.15617905, stance_ankle: -0.0292896972, swing_ankle: 0.189624092, early_time: 0.315872859, step_time_min:
    0.283701283, swing_knee_early: 1.1819448, hip_kp: 286.33011, ankle_kp: 170.977245, hip_rotation_kp:
    133.325536, hip_rotation_kd: 8.87849108, torso_kp: 692.80808, torso_kd: 136.601017, speed_ki: 0.3,
    step_time_max: 0.7, line_gain: 0.1}
