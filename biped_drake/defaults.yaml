# Default scenario of biped-drake. Every constant carries its unit and its source;
# "estimated" marks the ones no source gives. docs/constants.md tables them all.
duration: 10.0  # s

plant:  # Drake's MultibodyPlantConfig
  # s; one step per 200 Hz log sample: a sample between steps costs a contact solve of its
  # own (4 ms takes 1.6x the instructions of 5 ms). With numerics.implicit_damping the 30 s
  # walk's stride is 1.335, 1.331, 1.331, 1.342, 1.327, 1.335 m at 1, 2, 2.5, 3, 4, 5 ms;
  # without it the step must stay under 1.4 ms (implicit_damping.py).
  time_step: 0.005
  # SAP integrates joint damping implicitly, which implicit_damping needs (TAMSI does
  # not, and Drake deprecates it).
  discrete_contact_approximation: sap
  contact_model: point  # point | hydroelastic | hydroelastic_with_fallback
  penetration_allowance: 0.001
  # SAP's near-rigid regime caps each contact's stiffness at what the step resolves for
  # the mass it carries: at 5 ms that cap (β = 1, Drake's default) is below the feet's
  # 2e5 N/m, so 2e5, 4e5 and 1e6 gave one and the same walk, strides 1.1 % shorter than at
  # 1 ms. 0 turns the cap off: the 5 ms walk strides as the 1 ms one, at no extra cost.
  sap_near_rigid_threshold: 0.0
  # m/s, TAMSI's slip speed under static friction (SAP regularizes friction its own
  # way); for TAMSI, 1e-3 took 12 % fewer instructions than 1e-4, with the same walk.
  stiction_tolerance: 0.001
  # Output ports (contact results, for the foot forces) computed from the current state
  # reuse that step's contact solve; sampled ones cost 10 % more instructions per step.
  use_sampled_output_ports: false

numerics:
  implicit_damping: true  # implicit_damping.py: stable explicit damping at any time step
  # The plant's joint damping D as a fraction of the worst explicit damping (implicit_damping.py):
  # 0.5 would be the trapezoidal rule at the worst; 0.6 also keeps the ankles' passive
  # stiffness at the cap stable at 5 ms; 1.0 is stable for activations 4x as strong as
  # the schedule's, at about twice the added inertia h·D (the 5 ms walk strides 1.0 %
  # shorter than at 1 ms with 1.0, as long with 0.6).
  implicit_damping_fraction: 0.6

contact:  # estimated: stiff enough to keep the feet's penetration under 5 mm
  friction: 0.9
  point_stiffness: 200000.0  # N/m
  hunt_crossley_dissipation: 5.0  # s/m
  hydroelastic_modulus: 1000000.0  # Pa
  # m, the ellipsoids' mesh size. Only the feet's meshes meet the ground, and the contact
  # solve takes one constraint per face of their contact surface: 220 faces at 2 cm, 66 at
  # 4 cm, 24 at 6 to 8 cm (one mesh). The 30 s walk strides 0.2 % and 1.1 % shorter at 4
  # and 8 cm than at 2 cm, with the HAT's effort within 1 %; 8 cm runs 2.0x slower than
  # point contact, 2 cm 11x (scripts/benchmark.py --only hydro).
  hydroelastic_resolution_hint: 0.08
  hydroelastic_slab_thickness: 0.05  # m
  hydroelastic_compliant_side: segments
  # The body's own segments never collide but, with this, the right leg's shank and foot
  # with the left's: a walk that crosses its legs then trips, as a body would. Off, the
  # legs pass through each other, and only the replay (`biped-drake check`) sees it.
  legs_collide: false

# The ground: a half space through the origin where the body starts, flat by default
# (docs/scenario.md, "The ground"). A suite's trial may change it (its `ground:` field).
ground:
  pitch_deg: 0.0  # deg, uphill +: the ground rises along +x
  roll_deg: 0.0  # deg, cross slope +: the ground rises toward -y
  friction: null  # Coulomb coefficient on both sides of every contact; null keeps contact.friction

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
  # Actuator caps (biped_drake/strength.py): a published set of peak joint moments
  # (data/strength.yaml: "adult_75kg"; "": none), then caps by hand in N·m, by generic DOF
  # (both its actuators) or by actuator (knee_extensor). None: the paper's are uncapped.
  strength: ""
  max_moment: {}
  # Generated by `biped-drake design` with its defaults (biped_drake/design.yaml):
  # set-points from normal gait, a stance/swing stiffness schedule, 6 blocks.
  # The hip extensor's terminal-stance block (33-50 %) is a push at the paper's 165 N·m.
  dofs:
    hip_flexion:
      flexor_c: 3.5363451644274355
      extensor_c: 0.1
      flexor: [{start_percent: 0.0, end_percent: 16.666666666666668, level: 165.00089799659602}, {start_percent: 16.666666666666668, end_percent: 33.333333333333336, level: 165.0008618699056}, {start_percent: 33.333333333333336, end_percent: 50.0, level: 0.0}, {start_percent: 50.0, end_percent: 66.66666666666667, level: 141.9007292243284}, {start_percent: 66.66666666666667, end_percent: 83.33333333333334, level: 82.50046991937965}, {start_percent: 83.33333333333334, end_percent: 100.0, level: 82.50056403222845}]
      extensor: [{start_percent: 0.0, end_percent: 16.666666666666668, level: 164.99872243553173}, {start_percent: 16.666666666666668, end_percent: 33.333333333333336, level: 165.0}, {start_percent: 33.333333333333336, end_percent: 50.0, level: 165.0}, {start_percent: 50.0, end_percent: 66.66666666666667, level: 141.90042378819354}, {start_percent: 66.66666666666667, end_percent: 83.33333333333334, level: 82.49862137610639}, {start_percent: 83.33333333333334, end_percent: 100.0, level: 82.49529322092876}]
    hip_adduction:
      flexor_c: 4.0
      extensor_c: 4.0
      flexor: [{start_percent: 0.0, end_percent: 16.666666666666668, level: 75.0}, {start_percent: 16.666666666666668, end_percent: 33.333333333333336, level: 75.0}, {start_percent: 33.333333333333336, end_percent: 50.0, level: 75.0}, {start_percent: 50.0, end_percent: 66.66666666666667, level: 64.5}, {start_percent: 66.66666666666667, end_percent: 83.33333333333334, level: 37.5}, {start_percent: 83.33333333333334, end_percent: 100.0, level: 37.5}]
      extensor: [{start_percent: 0.0, end_percent: 16.666666666666668, level: 75.0}, {start_percent: 16.666666666666668, end_percent: 33.333333333333336, level: 75.0}, {start_percent: 33.333333333333336, end_percent: 50.0, level: 75.0}, {start_percent: 50.0, end_percent: 66.66666666666667, level: 64.5}, {start_percent: 66.66666666666667, end_percent: 83.33333333333334, level: 37.5}, {start_percent: 83.33333333333334, end_percent: 100.0, level: 37.5}]
    hip_rotation:
      flexor_c: 4.0
      extensor_c: 4.0
      flexor: [{start_percent: 0.0, end_percent: 16.666666666666668, level: 18.75}, {start_percent: 16.666666666666668, end_percent: 33.333333333333336, level: 18.75}, {start_percent: 33.333333333333336, end_percent: 50.0, level: 18.75}, {start_percent: 50.0, end_percent: 66.66666666666667, level: 17.0}, {start_percent: 66.66666666666667, end_percent: 83.33333333333334, level: 12.5}, {start_percent: 83.33333333333334, end_percent: 100.0, level: 12.5}]
      extensor: [{start_percent: 0.0, end_percent: 16.666666666666668, level: 18.75}, {start_percent: 16.666666666666668, end_percent: 33.333333333333336, level: 18.75}, {start_percent: 33.333333333333336, end_percent: 50.0, level: 18.75}, {start_percent: 50.0, end_percent: 66.66666666666667, level: 17.0}, {start_percent: 66.66666666666667, end_percent: 83.33333333333334, level: 12.5}, {start_percent: 83.33333333333334, end_percent: 100.0, level: 12.5}]
    knee:
      flexor_c: 4.0
      extensor_c: 4.0
      flexor: [{start_percent: 0.0, end_percent: 16.666666666666668, level: 62.499391669386966}, {start_percent: 16.666666666666668, end_percent: 33.333333333333336, level: 62.49940875504957}, {start_percent: 33.333333333333336, end_percent: 50.0, level: 62.499552850108834}, {start_percent: 50.0, end_percent: 66.66666666666667, level: 50.24999961436042}, {start_percent: 66.66666666666667, end_percent: 83.33333333333334, level: 18.75000053817652}, {start_percent: 83.33333333333334, end_percent: 100.0, level: 18.750000002386884}]
      extensor: [{start_percent: 0.0, end_percent: 16.666666666666668, level: 62.500608330613034}, {start_percent: 16.666666666666668, end_percent: 33.333333333333336, level: 62.50059124495043}, {start_percent: 33.333333333333336, end_percent: 50.0, level: 62.500447149891166}, {start_percent: 50.0, end_percent: 66.66666666666667, level: 50.25000038563958}, {start_percent: 66.66666666666667, end_percent: 83.33333333333334, level: 18.74999946182348}, {start_percent: 83.33333333333334, end_percent: 100.0, level: 18.749999997613116}]
    ankle:
      flexor_c: 4.0
      extensor_c: 4.0
      flexor: [{start_percent: 0.0, end_percent: 16.666666666666668, level: 37.49997468337444}, {start_percent: 16.666666666666668, end_percent: 33.333333333333336, level: 37.49999485412867}, {start_percent: 33.333333333333336, end_percent: 50.0, level: 37.50000150029744}, {start_percent: 50.0, end_percent: 66.66666666666667, level: 29.7999989046555}, {start_percent: 66.66666666666667, end_percent: 83.33333333333334, level: 9.999997895537955}, {start_percent: 83.33333333333334, end_percent: 100.0, level: 9.999998619653686}]
      extensor: [{start_percent: 0.0, end_percent: 16.666666666666668, level: 37.50002531662556}, {start_percent: 16.666666666666668, end_percent: 33.333333333333336, level: 37.50000514587133}, {start_percent: 33.333333333333336, end_percent: 50.0, level: 37.49999849970256}, {start_percent: 50.0, end_percent: 66.66666666666667, level: 29.800001095344502}, {start_percent: 66.66666666666667, end_percent: 83.33333333333334, level: 10.000002104462045}, {start_percent: 83.33333333333334, end_percent: 100.0, level: 10.000001380346314}]
    lumbar_extension:
      flexor_c: 4.0
      extensor_c: 4.0
      flexor: [{start_percent: 0.0, end_percent: 16.666666666666668, level: 375.20094385808324}, {start_percent: 16.666666666666668, end_percent: 33.333333333333336, level: 375.20094385808324}, {start_percent: 33.333333333333336, end_percent: 50.0, level: 375.20094385808324}, {start_percent: 50.0, end_percent: 66.66666666666667, level: 375.20094385808324}, {start_percent: 66.66666666666667, end_percent: 83.33333333333334, level: 375.20094385808324}, {start_percent: 83.33333333333334, end_percent: 100.0, level: 375.20094385808324}]
      extensor: [{start_percent: 0.0, end_percent: 16.666666666666668, level: 374.79905614191676}, {start_percent: 16.666666666666668, end_percent: 33.333333333333336, level: 374.79905614191676}, {start_percent: 33.333333333333336, end_percent: 50.0, level: 374.79905614191676}, {start_percent: 50.0, end_percent: 66.66666666666667, level: 374.79905614191676}, {start_percent: 66.66666666666667, end_percent: 83.33333333333334, level: 374.79905614191676}, {start_percent: 83.33333333333334, end_percent: 100.0, level: 374.79905614191676}]
    lumbar_lateral_bending:
      flexor_c: 4.0
      extensor_c: 4.0
      flexor: [{start_percent: 0.0, end_percent: 16.666666666666668, level: 375.0}, {start_percent: 16.666666666666668, end_percent: 33.333333333333336, level: 375.0}, {start_percent: 33.333333333333336, end_percent: 50.0, level: 375.0}, {start_percent: 50.0, end_percent: 66.66666666666667, level: 375.0}, {start_percent: 66.66666666666667, end_percent: 83.33333333333334, level: 375.0}, {start_percent: 83.33333333333334, end_percent: 100.0, level: 375.0}]
      extensor: [{start_percent: 0.0, end_percent: 16.666666666666668, level: 375.0}, {start_percent: 16.666666666666668, end_percent: 33.333333333333336, level: 375.0}, {start_percent: 33.333333333333336, end_percent: 50.0, level: 375.0}, {start_percent: 50.0, end_percent: 66.66666666666667, level: 375.0}, {start_percent: 66.66666666666667, end_percent: 83.33333333333334, level: 375.0}, {start_percent: 83.33333333333334, end_percent: 100.0, level: 375.0}]
    lumbar_axial_rotation:
      flexor_c: 4.0
      extensor_c: 4.0
      flexor: [{start_percent: 0.0, end_percent: 16.666666666666668, level: 125.0}, {start_percent: 16.666666666666668, end_percent: 33.333333333333336, level: 125.0}, {start_percent: 33.333333333333336, end_percent: 50.0, level: 125.0}, {start_percent: 50.0, end_percent: 66.66666666666667, level: 125.0}, {start_percent: 66.66666666666667, end_percent: 83.33333333333334, level: 125.0}, {start_percent: 83.33333333333334, end_percent: 100.0, level: 125.0}]
      extensor: [{start_percent: 0.0, end_percent: 16.666666666666668, level: 125.0}, {start_percent: 16.666666666666668, end_percent: 33.333333333333336, level: 125.0}, {start_percent: 33.333333333333336, end_percent: 50.0, level: 125.0}, {start_percent: 50.0, end_percent: 66.66666666666667, level: 125.0}, {start_percent: 66.66666666666667, end_percent: 83.33333333333334, level: 125.0}, {start_percent: 83.33333333333334, end_percent: 100.0, level: 125.0}]

hat_controller:  # estimated (the paper gives no gains)
  rotation_kp: 1000.0  # N·m/rad
  rotation_kd: 100.0  # N·m·s/rad
  lateral_kp: 1000.0  # N/m
  lateral_kd: 200.0  # N·s/m
  forward_kv: 100.0  # N·s/m
  forward_v_ref: 0.35  # m/s, below the natural speed: on average it brakes
  reference_rpy: [0.0, 0.0, 0.0]  # rad

initial_state:
  # The designed posture at right heel strike (left leg at 50 %), rad.
  joint_angles:
    right_hip_flexion: 0.4930066444693422
    right_hip_adduction: 0.0
    right_hip_rotation: 0.0
    right_knee: 0.0844547371747536
    right_ankle: -0.0492147942477361
    left_hip_flexion: 0.019704767255015982
    left_hip_adduction: 0.0
    left_hip_rotation: 0.0
    left_knee: 0.16019679072355153
    left_ankle: 0.22873587044936886
  joint_velocities: {}
  forward_speed: 0.5  # m/s
  foot_penetration: 0.001  # m

fall:
  pelvis_height_fraction: 0.6
  max_hat_tilt: 45.0  # deg

log:
  sample_rate: 200.0  # Hz
  replay_rate: 30.0  # frames/s
  # Logged beside the state; hat_wrench and foot_forces feed the gait metrics. A 600 s
  # walk's process peaks at 465 MB with all five, 344 MB with those two alone.
  outputs: [activation, passive_moment, actuator_moment, hat_wrench, foot_forces]

gym:  # the Gymnasium environment (biped_drake.gym, docs/gym.md) and the policy controllers' action
  control_period: 0.02  # s, each step() holds its action this long: a whole number of plant steps
  # "setpoint": a set-point (rad) and a stiffness (N·m/rad) per actuated DOF, turned into
  # flexor and extensor moments by control.equilibrium_point_moments; "raw": the flexor
  # then the extensor moments (N·m).
  action_mode: setpoint
  relative: true  # actions are offsets from the open-loop pattern: a zero action walks as the schedule does
  max_moment: 500.0  # N·m, each actuator's range is [0, max_moment]; estimated, above the largest block (375)
  target_speed: 0.7  # m/s, the shipped pattern's speed (docs/model.md: 0.71 m/s over 100 s)
  # reward = progress_weight·progress - hat_effort_weight·hat_effort - actuator_work_weight·actuator_work,
  # each term over one control period (biped_drake/gym/reward.py). Estimated: at a zero action
  # (10 s, seed 0) the three shares are 0.70, -0.09 and -0.11 per simulated second (the HAT's
  # effort 0.043, the actuators' absolute power 440 W).
  progress_weight: 1.0  # 1/s
  hat_effort_weight: 2.0  # 1/s
  actuator_work_weight: 0.00025  # 1/J
  # Reset perturbs every joint angle and rate of initial_state by normal noise of these SDs,
  # drawn from reset(seed=...)'s generator.
  initial_angle_noise: 0.01  # rad
  initial_rate_noise: 0.05  # rad/s

controller:
  factory: ""  # "": the open-loop schedule alone; or module:function, or a shipped short name
  params: {}
  update_period: 0.0  # s; 0: the controller's output is read at every plant step
  sensor_delay: 0.0  # s, on the controller's state input
  sensor_noise: {position: 0.0, velocity: 0.0, seed: 0}  # SD: rad or m, rad/s or m/s

# Pushes and payloads: a list of !Push and !Payload items, one tag per kind of
# biped_drake.disturbances.KINDS (docs/scenario.md, "Disturbances").
disturbances: []
