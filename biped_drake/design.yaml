# Defaults of `biped-drake design`: the equilibrium-point design of the block pattern.
# Targets are the normal-gait means (data/normal_gait_sagittal.csv, Schwartz et al. 2008,
# "very slow") with the adjustments an ellipsoid-footed, pelvis-upright model needs.
blocks: 6  # equal blocks per actuator over the cycle, in each leg's own phase
stance_end_percent: 62.0  # %, stance -> swing stiffness (Schwartz 2008 foot off ~62-68 %)
# The data's hip angles are relative to a pelvis tilted 12° forward. The lumbar set-point
# below tilts the model's pelvis forward too (mean about 4° in walking), so the data
# apply almost as they are: -2° was found by trial (with an upright pelvis, -12° walks
# as well, with a 7° posterior pelvic tilt and a 15° hip RMS from normal).
hip_offset_deg: -2.0
swing_bump:  # toe clearance for the ellipsoid foot, raised-cosine ramps
  start_percent: 62.0
  end_percent: 100.0
  ramp_percent: 5.0
  hip_deg: 6.0
  knee_deg: 15.0
  ankle_deg: 8.0
# Stiffness schedule K (N·m/rad): stance, swing. Estimated (a prototype's values).
stiffness:
  hip_flexion: {stance: 600.0, swing: 300.0}
  hip_adduction: {stance: 600.0, swing: 300.0}
  hip_rotation: {stance: 150.0, swing: 100.0}
  knee: {stance: 500.0, swing: 150.0}
  ankle: {stance: 300.0, swing: 80.0}
  lumbar_extension: {stance: 3000.0, swing: 3000.0}
  lumbar_lateral_bending: {stance: 3000.0, swing: 3000.0}
  lumbar_axial_rotation: {stance: 1000.0, swing: 1000.0}
# Constant set-points (rad) of the DOFs the sagittal data do not cover.
setpoints:
  hip_adduction: 0.0
  hip_rotation: 0.0
  lumbar_extension: 0.1745  # 10°: the HAT is held upright, so the pelvis tilts forward (estimated)
  lumbar_lateral_bending: 0.0
  lumbar_axial_rotation: 0.0
# K = c·M: c (1/rad) of every actuator but the hip's (estimated; with designed K the
# walk does not depend on it).
stiffness_constant: 4.0
# The hip's terminal-stance block is a push: the extensor alone at the paper's 165 N·m.
# Its c is small (estimated), so the push is mostly moment; the hip flexor's c is then
# chosen so that no other hip-extensor block exceeds the push.
hip_extensor_c: 0.1  # 1/rad
hip_extensor_peak: 165.0  # N·m
hip_push: true
push_flexor_level: 0.0  # N·m
terminal_stance_percent: 40.0  # % at which the terminal-stance block is found
