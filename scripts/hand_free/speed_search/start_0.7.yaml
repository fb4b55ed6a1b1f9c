# The start of the 0.7 m/s search (docs/hand_free.md, "A person's speed"): the params at
# 0.7 m/s of speeds.yaml as it was then, its 0.5 and 0.9 m/s gaits interpolated, the speed
# loop on toward 0.7.
plant: {contact_model: hydroelastic_with_fallback}
hat_controller: {rotation_kp: 0.0, rotation_kd: 0.0, lateral_kp: 0.0, lateral_kd: 0.0, forward_kv: 0.0}
actuation: {strength: adult_75kg}
controller:
  factory: simbicon
  params: {first_stance: left, hip_kd: 50.0, ankle_kd: 10.0, speed_target: 0.7, speed_ramp: 0.1, ankle_kp:
    241.920114, cd: 0.800136962, cv: 0.279647332, early_time: 0.292574291, hip_kp: 499.679037,
    hip_rotation_kd: 6.55786054, hip_rotation_kp: 100.080431, lateral_cd: 0.408277777, lateral_cv:
    0.350493348, speed_ki: 0.2, stance_ankle: -0.0450531115, stance_knee: 0.145736888, step_time_max: 0.85,
    step_time_min: 0.326882792, step_width: -0.00819896161, swing_ankle: 0.195986683, swing_hip_early:
    0.503191456, swing_hip_late: -0.0844701573, swing_knee_early: 1.18163473, torso_kd: 120.947705, torso_kp:
    617.641353, torso_lean: 0.050298029}
