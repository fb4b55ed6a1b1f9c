# Defaults of the balance controller (controllers/balance/; docs/shipped_controllers.md, "The balance
# controller"). A scenario's `controller: {factory: balance, params: {...}}` overrides
# any of them. The structure (which terms are on) and the first values came from the
# scans docs/shipped_controllers.md records (20 s walks on the default scenario with the HAT controller
# at its shipped gains); "0: off" marks the terms that measured worse here or no better and
# are kept for experiments, each with what it measured (HAT effort RMS on the 20 s nominal
# walk against the shipped defaults' roll 9.8, pitch 16.6, yaw 9.24 N·m, lateral force 1.84 % BW). The values with four digits are where a (1+1) search over
# 15 of them stopped (docs/shipped_controllers.md, "The balance controller": 16 trials of the shipped suite
# scored, the 100 s walking bars as constraints); survival of a single trial changes
# with a change of 1 % in a gain, so they are a point that scored, not an optimum.

# The base pattern: design.py's equilibrium-point design over design.yaml with these
# overrides ("design"), or the scenario's own schedule ("feedforward").
base_pattern: design
design:
  hip_push: false  # every block a set-point: the servo cannot act through a push (K ≈ 16 N·m/rad)
  # A smaller swing bump than design.yaml's (knee 15°, ankle 8°): closer to normal gait,
  # and with the push-off below the foot still clears the floor.
  swing_bump: {knee_deg: 12.0, ankle_deg: 7.0}
hip_amplitude: 1.0  # 1, the base hip flexion set-points' excursion about their cycle mean
update_period: 0.005  # s, the controller's sample time (the log's rate)

# Torso servo: the HAT's world orientation error through the stance hips.
# N·m/rad: the stance hip that holds the trunk also drives the walk; at 1000-2000
# without pitch_p_limit it slowed the walk until it walked backward, and the limit is
# what lets the search's 1053 walk.
pitch_kp: 1052.6916
pitch_kd: 376.8763  # N·m·s/rad
# N·m, the largest moment of the pitch servo's kp·e: the stance hip that holds the
# trunk also drives the walk, and a trunk leaning back for long (a payload behind it,
# uphill) must not brake the walk to a stop (without the limit both trials walked
# backward and fell; at 25 N·m uphill still did).
pitch_p_limit: 18.8829
pitch_ki: 0.0  # N·m/(rad·s); 0: off (the mean back-lean is the stance hip's push; taking it away stalls the walk)
roll_kp: 0.0  # N·m/rad; 0: off (the stance leg pivots on one contact point and tips instead)
roll_kd: 161.8617  # N·m·s/rad; 120 by hand (30 s walks: HAT frontal moment 10.5, 10.0, 9.6, 9.0 N·m RMS at 50, 80, 120, 200), 162 from the search
roll_ki: 0.0  # N·m/(rad·s); 0: off (50: HAT moments unchanged to 0.2 %)
yaw_kp: 0.0  # N·m/rad; 0: off (100: HAT yaw moment 9.22 against 9.24 N·m RMS)
yaw_kd: 0.0  # N·m·s/rad; 0: off (20: yaw 8.83 against 9.24 N·m RMS, roll 10.0 against 9.8)
integral_limit: 100.0  # N·m
max_shift: 0.1467  # rad, the largest set-point shift of the servo and the placement (0.35 before the search)
swing_compensation: 0.0  # 0..1, SIMBICON's -τ_swing in the stance hip; 0: off (1: pitch 15.1 against 16.6 N·m RMS,
                        # lateral force 1.36 against 1.84 % BW; not yet tried on the suite)
gravity_roll: 0.0  # 0..1, of the gravity moment about the stance hip; 0: off (1: roll 36.2 against 9.8 N·m RMS)
gravity_pitch: 0.0  # 0..1; 0: off (1: pitch 21.6 against 16.6 N·m RMS)
follow_flexion: 0.0  # 0..1; 0: off (1: SIMBICON's torque-only stance hip; it fell backward in 2 s)
follow_adduction: 0.0  # 0..1; 0: off (1: falls at 2.3 s)
follow_rotation: 0.0  # 0..1; 0: off (1: roll 21.3, pitch 21.5 N·m RMS)
ramp_in_percent: 10.3697  # % of the gait phase after heel strike over which a leg takes the servo
stance_end_percent: 62.0  # %, by which it has handed it on (design.yaml's stance end)
ramp_out_percent: 12.0  # %

# Ankle push-off: propulsion the stance hip then need not give (its push pitches the
# trunk back: the HAT's mean pitch moment was 37 N·m without it, 14 with it); more push
# cuts that further but walks faster than speed_target (0.3 rad, by hand with push_max
# 0.5: 7 N·m, 0.42 m/s); the search capped it lower.
push_off: 0.1942  # rad of plantarflexion in the stance ankle's set-point
push_kv: 0.6452  # rad per m/s above speed_target taken off the push
push_max: 0.2324  # rad
push_start_percent: 35.0  # % of the leg's gait phase
push_end_percent: 62.0  # %

# Speed and foot placement.
speed_target: 0.3544  # m/s, near the HAT controller's forward_v_ref (0.35)
speed_from_com: true  # the centre of mass's forward speed (false: the last strides')
speed_ki: 0.0  # 1/s; 0: off (0.5: pitch 31.9 against 16.6 N·m RMS, 0.36 against 0.39 m/s)
speed_integral_limit: 0.3  # m/s
# rad per m/s: the cadence is the schedule's, so a walk faster than speed_target takes
# a shorter step (the swing hip flexes less), the opposite of SIMBICON's c_v.
sagittal_kv: 0.3368
# rad per m/s of the centre of mass's speed error beyond step_deadband: SIMBICON's c_v,
# a longer step when fast, which catches a push (by hand, without it every forward push
# of 20 N·s fell; with the search's max_shift of 0.15 rad the step saturates 0.1 m/s past
# the deadband, and forward 20 N·s falls again); the deadband keeps it out of the steady
# walk, which sagittal_kv holds.
step_kv: 1.5
step_deadband: 0.1549  # m/s
lateral_weight: 1.0  # 0..1, the swing hip adduction's share of the lateral placement
# Laterally the feet land near one line under the centre of mass: every metre of step
# width is a lateral sway that the HAT's 1000 N/m spring pays for.
lateral_offset: 0.0  # m, outside the target on each foot's side (Hof's b)
lateral_gain: 0.1620  # 1, of ξ - y_ref (Hof: 1)
leg_length: 0.9  # m, ω0 = √(g/l) of the extrapolated centre of mass
max_adduction: 0.2759  # rad, the swing hip adduction's limit either way
# m, or null: off. The walk's contact lets the legs pass through each other, and the
# targets above put both feet on one line, so the feet crossed (by up to 116 mm over the
# 100 s walk, docs/hand_free.md): with it set, each foot's target is kept at least this far
# outward of the other foot's ankle (world y), as simbicon's foot_clearance. It bounds the
# target, which the swing hip follows by lateral_weight and within max_adduction.
foot_clearance: null

# Ankle brake: in stance before the push-off, a walk faster than speed_target plantarflexes
# the stance ankle's set-point (the ankle strategy), a slower one dorsiflexes it. On forward
# pushes of 20, 30 and 45 N·s at ten phases of the cycle (15 s trials, before brake_slow_kv)
# it survived 21 of 30 without the brake; 22 and 27 at brake_kv 1 and 2 acting from the start, 28 and 29 at brake_kv 3 and 4 acting after
# brake_after_strikes (the open-loop pattern: 26); brake_kv 3 with a deadband of 0.1 m/s,
# from the start, 23. 3.5 is the middle of the three settings measured after
# brake_after_strikes (3, 3.5, 4: 44 of 45 each on the shipped suite, 41, 41, 42 of 43 on
# the held-out one, 28, 29, 29 of 30 forward).
brake_kv: 3.5  # rad per m/s of v_x - speed_target beyond the deadband
# rad per m/s of speed_target - v_x beyond the deadband: a slow walk's stance ankle
# dorsiflexes, the centre of pressure toward the heel, which speeds the body over the foot.
# On reach_suite.yaml it survives 200 N·s backward at both phases with 1, 1.5 and 2, 120
# with 3.5 and 100 without it; on the shipped suite it kept 44 of 45 at 1, 42 and 43 at 1.5
# and 2 (two forward pushes at 50 % fell, one at 10 %) and 43 at 3.5 (the 20 kg backpack fell).
brake_slow_kv: 1.0
brake_deadband: 0.05  # m/s, either side of speed_target
brake_max: 0.3  # rad
# Heel strikes (both legs counted) before the brake acts: the walk starts at 0.5 m/s, and
# braking that start made the stance foot bounce (extra heel strikes at 0.4 s; at
# brake_kv 4, a foot that chattered through the walk).
brake_after_strikes: 4
