# Defaults of the SIMBICON controller (controllers/simbicon/; docs/hand_free.md). A
# scenario's `controller: {factory: simbicon, params: {...}}` overrides any of them.
# Angles in rad (model.py's signs: flexion, adduction, dorsiflexion +), gains in N·m/rad
# and N·m·s/rad. The gains are SIMBICON's for a human-sized body (Yin, Loken & van de
# Panne 2007: kp 300, kd 30; the torso 1000, 100) where nothing better was measured.

first_stance: left  # the scenario's posture is the right heel strike: the left foot carries the weight
# The step: a swing lasts at least step_time_min and ends at the swing foot's contact,
# or at step_time_max whatever the foot does.
step_time_min: 0.3  # s
step_time_max: 0.7  # s
early_time: 0.25  # s: the swing's first part (knee flexed, hip driving forward)

# Swing leg: the hip in the world frame (the thigh's angle forward of vertical), SIMBICON's
# balance feedback θ = θ0 + cd·d + cv·v added, with d and v the centre of mass's position
# over the stance ankle and its velocity, along the heading.
swing_hip_early: 0.6
swing_hip_late: 0.1
cd: 0.5  # rad/m
cv: 0.2  # rad·s/m
# m/s: v in the law is the velocity less this. Not the speed the walk settles at: with
# scripts/hand_free/simbicon.yaml, 0 walks 1.00 m/s, 0.3 1.14, 0.45 1.24; 0.6 falls at
# 3.9 s and -0.3 walks backward (-0.83 m/s; 40 s walks, docs/hand_free.md).
speed_reference: 0.0
# The speed loop (off when speed_target is null): after each step the law's reference moves
# by speed_ki times the error, the goal less the centre of mass's mean speed over the
# stride that ended, so the walk settles at the goal whatever the map above. The goal moves
# from the start's forward speed toward speed_target at speed_ramp: a reference far from the
# walk's speed at the start places the first feet too far behind or ahead, and it falls.
# (While it ramps, a stride's mean speed lags the goal at its end by ramp x stride time / 2,
# and the integral winds up: scripts/hand_free/speeds.yaml's 1.3 m/s walk goes 1.52 m/s in
# the 2 s after its ramp ends, then 1.23-1.31 m/s (2 s means, to 20 s).)
speed_target: null  # m/s
# Per step. 0.3 swung simbicon.yaml's walk (cv 0.3) held to 0.5 m/s between 1.0 and -0.1
# m/s about every 9 s (stride CV 78 % over 100 s); 0.1 held it (8 % over 40 s).
speed_ki: 0.1
# m/s, or null: off. Each stride's error is cut to ±this before the integral takes it: a
# stride that a push stopped (its mean speed near 0) otherwise winds the reference up by
# speed_ki x the whole goal, and the walk runs after it.
speed_error_max: null
speed_ramp: 0.25  # m/s^2
# Holding a line: at each step the trunk's heading target turns toward the start's line
# (world y of the centre of mass at the first sample) by line_gain times the centre of
# mass's sideways offset from it, at most line_yaw_max either way, so the walk steers back
# as a person does, not crabbing. 0: off, the heading held at the start's (world +x).
line_gain: 0.0  # rad/m
line_yaw_max: 0.1  # rad
# Sideways the same law on the swing thigh's world angle toward the heading's left (+y),
# with d and v sideways, and a constant step_width outward (away from the stance foot).
lateral_cd: 0.5  # rad/m
lateral_cv: 0.3  # rad·s/m
step_width: 0.0  # rad
# rad·s/m and m/s: a push's sideways velocity is met with lateral_cv_push more, on the
# centre of mass's sideways velocity beyond ±lateral_push_band (beyond_band); within the
# band, the walk's own sway, the law is the one above. 0: off. Measured only with
# speeds_soft_sideways.yaml (docs/hand_free.md): with the band at 0.3 m/s its 1.3 m/s walk
# with the hand on pressed the legs together; at 0.4 its walks' figures moved by up to 2 %
# from the law's without the term. A 45 N·s push on its 75 kg is 0.6 m/s.
lateral_cv_push: 0.0
lateral_push_band: 0.4
# m, or null: off. The walk's contact lets the legs pass through each other (`biped-drake
# check` fails a walk whose shanks or feet overlap), and the law above crosses them when the
# centre of mass moves toward the stance side: with it set, the target is kept where the
# swing ankle lands at least this far outward of the stance ankle (foot_clearance). The
# feet are 0.096 m wide; people step 0.13 leg lengths apart, about 0.12 m (Donelan, Kram
# & Kuo 2001, Proc R Soc B 268:1985).
foot_clearance: null
swing_knee_early: 1.1
swing_knee_late: 0.05
swing_ankle: 0.1
# Stance leg: knee and ankle in joint space; the hip holds the trunk (below).
stance_knee: 0.05
stance_ankle: 0.0

# The trunk (the HAT): its world orientation error, pitch leaned forward by torso_lean,
# servoed through the stance hip, which also takes the swing hip's reaction.
torso_lean: 0.0
torso_kp: 1000.0
torso_kd: 100.0
# What the stance hip's rotation does. trunk: it gives the servo's yaw too, as SIMBICON's
# stance hip does (its feet are boxes that grip); a foot holds that moment only by its
# torsional friction, little on an ellipsoid under a light load, and with it the searched
# hand-free walkers' feet spun up to 119° in a stance, each stopped by the hip's passive
# range (`biped-drake check` fails a turn over 20°). leg: it holds the hip's rotation at 0
# with the swing hip's gains (hip_rotation_kp, _kd), the flexion and adduction give the
# servo's pitch and roll, and the heading is steered by where the swing foot's toes point
# when it lands (its hip rotated toward the heading target less the pelvis's yaw).
# vertical: as leg, but the thigh gets about the world vertical only the hold's moment;
# in leg mode the rotation axis, along a flexed or abducted thigh, tilts, and the thigh
# gets about the vertical part of the servo's pitch and roll moments too.
stance_hip_yaw: trunk
lumbar_kp: 1000.0  # the lumbar holds the HAT on the pelvis
lumbar_kd: 100.0
# rad per rad: the lumbar's axial rotation servoes the HAT against the legs instead of to 0,
# trunk_counter_rotation times the left hip's flexion less the right's (a right leg forward
# turns the HAT right), as a person's shoulders and swinging arms turn against the pelvis
# and so cancel much of the legs' angular momentum about the vertical, which the stance
# foot's torsional friction must otherwise hold (Collins, Adamczyk & Kuo 2009, Proc R Soc B
# 276:3679). 0: off. Measured only with speeds.yaml (stance_hip_yaw vertical; with trunk the
# stance hip's yaw servo would fight the twist), at 0.9 m/s: at 0.15 the nominal walk's feet
# turned at most 4.5° (8.6° at 0), and the 0.4 friction and the 4° downhill, which fell it at
# 0, walked their 12 s; but its 100 s walk pressed the legs together, at 1.3 m/s it fell at
# 15.7 s, and it survived 32 of the shipped suite's 45 trials (35 at 0; docs/hand_free.md,
# "Feet that turn").
trunk_counter_rotation: 0.0
hip_kp: 500.0
hip_kd: 50.0
hip_rotation_kp: 100.0
hip_rotation_kd: 10.0
knee_kp: 300.0
knee_kd: 30.0
ankle_kp: 300.0
ankle_kd: 10.0
# A swinging foot's inertia about its ankle is about 0.01 kg·m²: a 5 ms explicit damper
# is stable below J/h = 2 N·m·s/rad.
swing_ankle_kd: 0.5

# N·m/rad: the stiffness each joint's actuators hold while they give the asked moment
# (walker.moment_activation; lowered or raised where the caps or the net moment ask it).
stiffness: 300.0

# Gaits by speed: each a speed (m/s) and the params that differ there, interpolated
# linearly between the speeds listed by the speed loop's goal (so speed_target must be set)
# and held beyond the first and the last: a person's cadence and stride change with the
# speed, and one set of targets walks only near one speed. Empty: the params above at
# every speed.
gaits: []
