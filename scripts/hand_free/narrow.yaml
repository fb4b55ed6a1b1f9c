# The robust walker with narrower steps (docs/hand_free.md, "A robust walker"): robust.yaml
# searched again from itself with its steps' width held toward a person's 0.12 m
# (scripts/hand_free/narrow_search/objective.yaml: the robustness search's objective and
# 100 per m from 0.12 m; the robustness search's space and seven trials; 6 generations of
# 10, sigma 0.3, seed 51, 2 workers). Its 23 params are that search's best (generation 4's
# candidate 8); everything else is robust.yaml's.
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
    swing_hip_early: 0.44409357537445115
    swing_hip_late: -0.14117591777310817
    cd: 0.7008630636904033
    cv: 0.3170665790735789
    lateral_cd: 0.6051657144213043
    lateral_cv: 0.1944941769624694
    step_width: -0.0035135919007321086
    torso_lean: 0.028627132253486984
    stance_knee: 0.14299685155296357
    stance_ankle: -0.049067679113587184
    swing_ankle: 0.2579151154519626
    early_time: 0.2573270662790657
    step_time_min: 0.2838709185163248
    step_time_max: 0.6978872542153668
    swing_knee_early: 1.2611983476498212
    hip_kp: 375.9197098567241
    ankle_kp: 175.2255730602742
    hip_rotation_kp: 136.80406225055606
    hip_rotation_kd: 10.984879773555845
    torso_kp: 979.2327512266052
    torso_kd: 149.5010368087061
    line_gain: 0.07702247460922293
    trunk_counter_rotation: 0.006493091532948712
