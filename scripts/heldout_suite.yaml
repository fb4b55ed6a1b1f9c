# A held-out suite: the shipped suite's kinds of trial at phases, loads and slopes it does not
# try (pushes at 30 % and 70 % of the right leg's 4th cycle, backpacks of 5 and 15 kg, slopes of
# ±1° and ±3°), to check a controller tuned on the shipped suite (docs/shipped_controllers.md, "The balance controller"):
#   biped-drake evaluate --controller balance --suite scripts/heldout_suite.yaml
duration: 15.0
trials:
  - {name: nominal}
  - {name: push_forward_10Ns_at_30pct, disturbances: [!Push {body: pelvis, force: [100, 0, 0], duration: 0.1, cycle: 4, percent: 30}]}
  - {name: push_forward_10Ns_at_70pct, disturbances: [!Push {body: pelvis, force: [100, 0, 0], duration: 0.1, cycle: 4, percent: 70}]}
  - {name: push_forward_20Ns_at_30pct, disturbances: [!Push {body: pelvis, force: [200, 0, 0], duration: 0.1, cycle: 4, percent: 30}]}
  - {name: push_forward_20Ns_at_70pct, disturbances: [!Push {body: pelvis, force: [200, 0, 0], duration: 0.1, cycle: 4, percent: 70}]}
  - {name: push_forward_30Ns_at_30pct, disturbances: [!Push {body: pelvis, force: [300, 0, 0], duration: 0.1, cycle: 4, percent: 30}]}
  - {name: push_forward_30Ns_at_70pct, disturbances: [!Push {body: pelvis, force: [300, 0, 0], duration: 0.1, cycle: 4, percent: 70}]}
  - {name: push_forward_45Ns_at_30pct, disturbances: [!Push {body: pelvis, force: [450, 0, 0], duration: 0.1, cycle: 4, percent: 30}]}
  - {name: push_forward_45Ns_at_70pct, disturbances: [!Push {body: pelvis, force: [450, 0, 0], duration: 0.1, cycle: 4, percent: 70}]}
  - {name: push_forward_60Ns_at_30pct, disturbances: [!Push {body: pelvis, force: [600, 0, 0], duration: 0.1, cycle: 4, percent: 30}]}
  - {name: push_forward_60Ns_at_70pct, disturbances: [!Push {body: pelvis, force: [600, 0, 0], duration: 0.1, cycle: 4, percent: 70}]}
  - {name: push_forward_80Ns_at_30pct, disturbances: [!Push {body: pelvis, force: [800, 0, 0], duration: 0.1, cycle: 4, percent: 30}]}
  - {name: push_forward_80Ns_at_70pct, disturbances: [!Push {body: pelvis, force: [800, 0, 0], duration: 0.1, cycle: 4, percent: 70}]}
  - {name: push_backward_10Ns_at_30pct, disturbances: [!Push {body: pelvis, force: [-100, 0, 0], duration: 0.1, cycle: 4, percent: 30}]}
  - {name: push_backward_10Ns_at_70pct, disturbances: [!Push {body: pelvis, force: [-100, 0, 0], duration: 0.1, cycle: 4, percent: 70}]}
  - {name: push_backward_20Ns_at_30pct, disturbances: [!Push {body: pelvis, force: [-200, 0, 0], duration: 0.1, cycle: 4, percent: 30}]}
  - {name: push_backward_20Ns_at_70pct, disturbances: [!Push {body: pelvis, force: [-200, 0, 0], duration: 0.1, cycle: 4, percent: 70}]}
  - {name: push_backward_30Ns_at_30pct, disturbances: [!Push {body: pelvis, force: [-300, 0, 0], duration: 0.1, cycle: 4, percent: 30}]}
  - {name: push_backward_30Ns_at_70pct, disturbances: [!Push {body: pelvis, force: [-300, 0, 0], duration: 0.1, cycle: 4, percent: 70}]}
  - {name: push_backward_45Ns_at_30pct, disturbances: [!Push {body: pelvis, force: [-450, 0, 0], duration: 0.1, cycle: 4, percent: 30}]}
  - {name: push_backward_45Ns_at_70pct, disturbances: [!Push {body: pelvis, force: [-450, 0, 0], duration: 0.1, cycle: 4, percent: 70}]}
  - {name: push_backward_60Ns_at_30pct, disturbances: [!Push {body: pelvis, force: [-600, 0, 0], duration: 0.1, cycle: 4, percent: 30}]}
  - {name: push_backward_60Ns_at_70pct, disturbances: [!Push {body: pelvis, force: [-600, 0, 0], duration: 0.1, cycle: 4, percent: 70}]}
  - {name: push_backward_80Ns_at_30pct, disturbances: [!Push {body: pelvis, force: [-800, 0, 0], duration: 0.1, cycle: 4, percent: 30}]}
  - {name: push_backward_80Ns_at_70pct, disturbances: [!Push {body: pelvis, force: [-800, 0, 0], duration: 0.1, cycle: 4, percent: 70}]}
  - {name: push_left_10Ns_at_30pct, disturbances: [!Push {body: pelvis, force: [0, 100, 0], duration: 0.1, cycle: 4, percent: 30}]}
  - {name: push_left_10Ns_at_70pct, disturbances: [!Push {body: pelvis, force: [0, 100, 0], duration: 0.1, cycle: 4, percent: 70}]}
  - {name: push_left_20Ns_at_30pct, disturbances: [!Push {body: pelvis, force: [0, 200, 0], duration: 0.1, cycle: 4, percent: 30}]}
  - {name: push_left_20Ns_at_70pct, disturbances: [!Push {body: pelvis, force: [0, 200, 0], duration: 0.1, cycle: 4, percent: 70}]}
  - {name: push_left_30Ns_at_30pct, disturbances: [!Push {body: pelvis, force: [0, 300, 0], duration: 0.1, cycle: 4, percent: 30}]}
  - {name: push_left_30Ns_at_70pct, disturbances: [!Push {body: pelvis, force: [0, 300, 0], duration: 0.1, cycle: 4, percent: 70}]}
  - {name: push_left_45Ns_at_30pct, disturbances: [!Push {body: pelvis, force: [0, 450, 0], duration: 0.1, cycle: 4, percent: 30}]}
  - {name: push_left_45Ns_at_70pct, disturbances: [!Push {body: pelvis, force: [0, 450, 0], duration: 0.1, cycle: 4, percent: 70}]}
  - {name: push_left_60Ns_at_30pct, disturbances: [!Push {body: pelvis, force: [0, 600, 0], duration: 0.1, cycle: 4, percent: 30}]}
  - {name: push_left_60Ns_at_70pct, disturbances: [!Push {body: pelvis, force: [0, 600, 0], duration: 0.1, cycle: 4, percent: 70}]}
  - {name: push_left_80Ns_at_30pct, disturbances: [!Push {body: pelvis, force: [0, 800, 0], duration: 0.1, cycle: 4, percent: 30}]}
  - {name: push_left_80Ns_at_70pct, disturbances: [!Push {body: pelvis, force: [0, 800, 0], duration: 0.1, cycle: 4, percent: 70}]}
  - {name: payload_5kg, disturbances: [!Payload {body: hat, mass: 5, offset: [-0.15, 0, 0.1]}]}
  - {name: payload_15kg, disturbances: [!Payload {body: hat, mass: 15, offset: [-0.15, 0, 0.1]}]}
  - {name: slope_up_1deg, ground: {pitch_deg: 1}}
  - {name: slope_down_1deg, ground: {pitch_deg: -1}}
  - {name: slope_up_3deg, ground: {pitch_deg: 3}}
  - {name: slope_down_3deg, ground: {pitch_deg: -3}}
