# Default scenario of biped-drake. Every constant carries its unit and its source;
# "estimated" marks the ones no source gives. docs/MODEL.md tables them all.
duration: 10.0  # s

plant:  # Drake's MultibodyPlantConfig
  time_step: 0.001  # s; a discrete plant (a continuous one with Python systems is 100x slower)
  discrete_contact_approximation: lagged
  contact_model: point  # point | hydroelastic | hydroelastic_with_fallback
  penetration_allowance: 0.001
  stiction_tolerance: 0.0001

contact:  # estimated: soft enough for 1 ms steps, stiff enough to keep penetration ~3 mm
  friction: 0.9
  point_stiffness: 200000.0  # N/m
  hunt_crossley_dissipation: 5.0  # s/m
  hydroelastic_modulus: 1000000.0  # Pa
  hydroelastic_resolution_hint: 0.02  # m
  hydroelastic_slab_thickness: 0.05  # m
  hydroelastic_compliant_side: segments

passive:
  # Anderson & Pandy 1999 (CMBBE 2:201-231; Anderson PhD thesis Table G.2), as tabulated
  # in antoinefalisse/3dpredictsim PassiveMoments/PassiveMomentsData.m, rewritten in
  # equation 1's form for this model's signs (model.py). Ligaments only, no passive muscle.
  hysteresis_fraction: 0.1  # estimated: no published branch pairs
  velocity_band: 0.5  # rad/s, estimated
  moment_cap: 100.0  # N·m, estimated; keeps explicit steps stable (tests/test_passive.py)
  dofs:
    lumbar_extension: {a1: 0.25, k1: 20.36, theta1: -0.5236, a2: 0.35, k2: -30.72, theta2: 0.17,
                       source: "Anderson & Pandy 1999, lumbar extension (extension +)"}
    lumbar_lateral_bending: {a1: 0.25, k1: 20.36, theta1: -0.3491, a2: 0.25, k2: -20.36, theta2: 0.3491,
                             source: "Anderson & Pandy 1999, trunk lateral bending"}
    lumbar_axial_rotation: {a1: 0.25, k1: 20.36, theta1: -0.3491, a2: 0.25, k2: -20.36, theta2: 0.3491,
                            source: "Anderson & Pandy 1999, trunk axial rotation"}
    hip_flexion: {a1: 1.51, k1: 21.88, theta1: -0.6981, a2: 2.44, k2: -5.05, theta2: 1.81,
                  source: "Anderson & Pandy 1999, hip flexion (Falisse's theta -0.6981)"}
    hip_adduction: {a1: 0.03, k1: 14.94, theta1: -0.5, a2: 0.03, k2: -14.94, theta2: 0.5,
                    source: "Anderson & Pandy 1999, hip adduction"}
    hip_rotation: {a1: 0.03, k1: 14.94, theta1: -0.92, a2: 0.03, k2: -14.94, theta2: 0.92,
                   source: "Anderson & Pandy 1999, hip rotation"}
    knee: {a1: 6.09, k1: 33.94, theta1: -0.13, a2: 11.03, k2: -11.33, theta2: 2.4,
           source: "Anderson & Pandy 1999, knee (OpenSim sign flipped: flexion +)"}
    ankle: {a1: 0.18, k1: 12.12, theta1: -0.74, a2: 2.03, k2: -38.11, theta2: 0.52,
            source: "Anderson & Pandy 1999, ankle (dorsiflexion +)"}

actuation:
  period: 1.85  # s, Skelly & Chizeck 2001
  left_phase_offset: 0.5  # Skelly & Chizeck 2001: "offset by approximately 50 %"
  damping_ratio: 0.2  # Skelly & Chizeck 2001
  dofs: {}

hat_controller:  # estimated (the paper gives no gains)
  rotation_kp: 1000.0  # N·m/rad
  rotation_kd: 100.0  # N·m·s/rad
  lateral_kp: 1000.0  # N/m
  lateral_kd: 200.0  # N·s/m
  forward_kv: 100.0  # N·s/m
  forward_v_ref: 0.0  # m/s
  reference_rpy: [0.0, 0.0, 0.0]  # rad

initial_state:
  joint_angles: {}
  joint_velocities: {}
  forward_speed: 0.0  # m/s
  foot_penetration: 0.001  # m

fall:
  pelvis_height_fraction: 0.6
  max_hat_tilt: 45.0  # deg

log:
  sample_rate: 200.0  # Hz
  replay_rate: 30.0  # frames/s
