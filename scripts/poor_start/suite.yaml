# The trials of `optimize`'s first proof (docs/optimize.md, "From a poor start"): eight of
# the shipped suite's (biped_drake/suite.yaml), the hardest the balance controller meets, at
# 12 s (a push at cycle 4 comes near 8 s). scripts/heldout_suite.yaml judges the result.
duration: 12.0  # s per trial
trials:
  - {name: push_forward_60Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [600, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_forward_80Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [800, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_backward_80Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [-800, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_left_60Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [0, 600, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_left_80Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [0, 800, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: payload_20kg, disturbances: [!Payload {body: hat, mass: 20, offset: [-0.15, 0, 0.1]}]}
  - {name: slope_down_2deg, ground: {pitch_deg: -2}}
  - {name: slope_down_4deg, ground: {pitch_deg: -4}}
