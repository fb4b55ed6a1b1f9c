# The default suite of `biped-drake evaluate`: the nominal walk, pushes on the pelvis
# (forward, backward, to the left; six impulses of a 0.1 s push, 10 to 80 N·s; at 10 % and 50 % of the
# right leg's 4th cycle, so past the start transient), a HAT payload, slopes, friction.
duration: 15.0  # s per trial
trials:
  - {name: nominal}
  - {name: push_forward_10Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [100, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_forward_10Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [100, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_forward_20Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [200, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_forward_20Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [200, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_forward_30Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [300, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_forward_30Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [300, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_forward_45Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [450, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_forward_45Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [450, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_forward_60Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [600, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_forward_60Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [600, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_forward_80Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [800, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_forward_80Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [800, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_backward_10Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [-100, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_backward_10Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [-100, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_backward_20Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [-200, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_backward_20Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [-200, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_backward_30Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [-300, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_backward_30Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [-300, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_backward_45Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [-450, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_backward_45Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [-450, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_backward_60Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [-600, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_backward_60Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [-600, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_backward_80Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [-800, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_backward_80Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [-800, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_left_10Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [0, 100, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_left_10Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [0, 100, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_left_20Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [0, 200, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_left_20Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [0, 200, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_left_30Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [0, 300, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_left_30Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [0, 300, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_left_45Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [0, 450, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_left_45Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [0, 450, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_left_60Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [0, 600, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_left_60Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [0, 600, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_left_80Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [0, 800, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_left_80Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [0, 800, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: payload_10kg, disturbances: [!Payload {body: hat, mass: 10, offset: [-0.15, 0, 0.1]}]}
  - {name: payload_20kg, disturbances: [!Payload {body: hat, mass: 20, offset: [-0.15, 0, 0.1]}]}
  - {name: slope_up_2deg, ground: {pitch_deg: 2}}
  - {name: slope_down_2deg, ground: {pitch_deg: -2}}
  - {name: slope_up_4deg, ground: {pitch_deg: 4}}
  - {name: slope_down_4deg, ground: {pitch_deg: -4}}
  - {name: friction_0.6, ground: {friction: 0.6}}
  - {name: friction_0.4, ground: {friction: 0.4}}
