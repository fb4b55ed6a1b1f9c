# SIMBICON with no hand on the HAT (controllers/simbicon/; docs/hand_free.md): every HAT
# controller gain 0, every actuator within a 75 kg man's published strength, hydroelastic
# feet (one point per foot has no torsional friction). The params are the second search's
# best (docs/hand_free.md, "SIMBICON with no hand"), as its history prints them, with three
# changes that the replay's checks asked for ("Feet that spin, legs that cross"): the stance
# hip holds its rotation (stance_hip_yaw leg; the search's walker servoed the trunk's yaw
# through it and its feet spun up to 119° in a stance), the step width 0 (its -0.019 crossed
# the legs by up to 65 mm), and the speed loop at 1.0 m/s (with the feet gripping, the
# searched law alone walks backward); the rest are simbicon.yaml's defaults. Its legs
# collide with each other (contact.legs_collide): its walk never brings them together (0.0
# mm over 100 s), but a push that would cross them makes it trip.
plant:
  contact_model: hydroelastic_with_fallback
contact:
  legs_collide: true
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
    stance_hip_yaw: leg
    speed_target: 1.0
    speed_ki: 0.3
    step_time_min: 0.2747182
    early_time: 0.223332244
    swing_hip_early: 0.478914518
    swing_hip_late: -0.0532807065
    cd: 0.753035897
    cv: 0.151276422
    lateral_cd: 0.435992955
    lateral_cv: 0.317212256
    step_width: 0.0
    swing_knee_early: 1.11765902
    swing_ankle: 0.200699583
    stance_knee: 0.12431279
    stance_ankle: -0.0571859307
    torso_lean: 0.066314886
    torso_kp: 746.16398
    torso_kd: 105.760009
    hip_kp: 530.040482
    hip_kd: 50.0
    hip_rotation_kp: 101.331159
    hip_rotation_kd: 8.18332453
    ankle_kp: 219.332293
    ankle_kd: 10.0
