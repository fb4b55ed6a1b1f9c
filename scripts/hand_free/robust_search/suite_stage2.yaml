# The second stage's trials, 12 s each (docs/hand_free.md, "A robust walker"): the walk, and
# near the first stage's best's falls and turned feet, at impulses, phases, loads, slopes and
# a friction that no shipped suite tries.
duration: 12.0
trials:
  - {name: nominal}
  - {name: push_backward_75Ns_at_45pct, disturbances: [!Push {body: pelvis, force: [-750, 0, 0], duration: 0.1, cycle: 4, percent: 45}]}
  - {name: push_left_50Ns_at_15pct, disturbances: [!Push {body: pelvis, force: [0, 500, 0], duration: 0.1, cycle: 4, percent: 15}]}
  - {name: push_forward_70Ns_at_35pct, disturbances: [!Push {body: pelvis, force: [700, 0, 0], duration: 0.1, cycle: 4, percent: 35}]}
  - {name: payload_18kg, disturbances: [!Payload {body: hat, mass: 18, offset: [-0.15, 0, 0.1]}]}
  - {name: slope_down_3.5deg, ground: {pitch_deg: -3.5}}
  - {name: friction_0.45, ground: {friction: 0.45}}
