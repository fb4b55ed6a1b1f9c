# The robust walker searched again for forward pushes (docs/hand_free.md, "A robust walker"):
# robust.yaml searched from itself over the robustness search's space and objective, on its
# seven trials and two forward pushes of 70 N·s at 15 and 40 %
# (scripts/hand_free/forward_search/suite.yaml; 6 generations of 10, sigma 0.3, seed 61, 2
# workers). Its 23 params are that search's best (generation 3's candidate 8); everything
# else is robust.yaml's.
plant:
  contact_model: hydroelastic_with_fallback
contact:
  legs_collide: true
  hydroelastic_resolution_hint: 0.04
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
    speed_target: 0.9
    speed_ramp: 0.1
    speed_ki: 0.3
    speed_error_max: 0.3
    swing_hip_early: 0.4438726163653905
    swing_hip_late: -0.0522143635989675
    cd: 0.7153042333142015
    cv: 0.2740434455573232
    lateral_cd: 0.6595663475811846
    lateral_cv: 0.2981204849823201
    step_width: -0.005574576075863015
    torso_lean: 0.0355939597137955
    stance_knee: 0.10526456965986805
    stance_ankle: -0.12367298206360207
    swing_ankle: 0.2395938599171627
    early_time: 0.24072402018685693
    step_time_min: 0.2876598211990057
    step_time_max: 0.6757366759900576
    swing_knee_early: 1.2071941803826725
    hip_kp: 454.4320825357736
    ankle_kp: 150.07472218016014
    hip_rotation_kp: 147.6847144758078
    hip_rotation_kd: 8.542098861459655
    torso_kp: 921.3817287342803
    torso_kd: 129.14051634935728
    line_gain: 0.04055047007808086
    trunk_counter_rotation: 0.016786741812014123
