# The SIMBICON walker with no hand at 0.9 m/s, searched for robustness (docs/hand_free.md,
# "A robust walker"): speeds.yaml's walker as one gait, on 4 cm meshes. The 23 params of
# scripts/hand_free/robust_search/space.yaml are the best of that search (generation 6's
# candidate 5; the walk and six trials at impulses, phases, loads and slopes no shipped suite
# tries); the rest are speeds.yaml's at 0.9 m/s. Every HAT gain 0, a 75 kg man's strength,
# hydroelastic feet, the legs colliding, the stance hip holding the vertical; the speed loop
# ramps from the start's 0.5 m/s to 0.9 at 0.1 m/s², each stride's error cut to ±0.3 m/s
# (speed_error_max, after the search: a backward push that stopped a stride wound the
# integral up, and the walk ran until it fell; the one value tried on the suites).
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
    swing_hip_early: 0.43906313322760987
    swing_hip_late: -0.08292942581860148
    cd: 0.6802530674098428
    cv: 0.2819882497510249
    lateral_cd: 0.6179867393443764
    lateral_cv: 0.2502114882736408
    step_width: 0.005934590758191817
    torso_lean: 0.030407260223632798
    stance_knee: 0.12836379264489892
    stance_ankle: -0.07003549367438255
    swing_ankle: 0.25096775666207827
    early_time: 0.23423028090489356
    step_time_min: 0.2768861241931436
    step_time_max: 0.7148023531937094
    swing_knee_early: 1.244022523500758
    hip_kp: 456.03924897529424
    ankle_kp: 164.78110453358076
    hip_rotation_kp: 151.92928405684077
    hip_rotation_kd: 9.338482697435259
    torso_kp: 967.0207720483872
    torso_kd: 136.30758296871088
    line_gain: 0.059904154418303726
    trunk_counter_rotation: 0.008565951644231946
