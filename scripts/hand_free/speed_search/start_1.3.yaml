# The start of the 1.3 m/s search (docs/hand_free.md, "A person's speed"): simbicon.yaml's
# walker with cv 0.3 and the speed loop on toward 1.3 m/s.
plant: {contact_model: hydroelastic_with_fallback}
hat_controller: {rotation_kp: 0.0, rotation_kd: 0.0, lateral_kp: 0.0, lateral_kd: 0.0, forward_kv: 0.0}
actuation: {strength: adult_75kg}
controller:
  factory: simbicon
  params: {first_stance: left, step_time_min: 0.2747182, early_time: 0.223332244, swing_hip_early: 0.478914518,
    swing_hip_late: -0.0532807065, cd: 0.753035897, cv: 0.3, lateral_cd: 0.435992955, lateral_cv: 0.317212256,
    step_width: -0.0192238881, swing_knee_early: 1.11765902, swing_ankle: 0.200699583, stance_knee: 0.12431279,
    stance_ankle: -0.0571859307, torso_lean: 0.066314886, torso_kp: 746.16398, torso_kd: 105.760009, hip_kp: 530.040482,
    hip_kd: 50.0, hip_rotation_kp: 101.331159, hip_rotation_kd: 8.18332453, ankle_kp: 219.332293, ankle_kd: 10.0,
    speed_target: 1.3, speed_ramp: 0.1, speed_ki: 0.3}
