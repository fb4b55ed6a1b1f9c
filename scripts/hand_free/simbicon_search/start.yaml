# The start of the search that found ../simbicon.yaml (docs/hand_free.md, "SIMBICON with no
# hand"): the best of a first search from simbicon.yaml's defaults, which walked 53 s with
# the caps on the activation alone and walks 28 s with the joint moments cut too.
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
    step_time_min: 0.285137959
    early_time: 0.230578088
    swing_hip_early: 0.498433842
    swing_hip_late: -0.0109844689
    cd: 0.705252196
    cv: 0.146051464
    lateral_cd: 0.441679052
    lateral_cv: 0.278146677
    step_width: -0.0265533793
    swing_knee_early: 1.10192935
    swing_ankle: 0.216123017
    stance_knee: 0.100207296
    stance_ankle: -0.0642770008
    torso_lean: 0.0590709592
    hip_kp: 623.068695
    hip_kd: 50.0
    ankle_kp: 288.721369
    ankle_kd: 10.0
