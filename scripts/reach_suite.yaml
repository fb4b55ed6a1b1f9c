# Pushes beyond the shipped suite's 80 N·s: 100, 120, 160 and 200 N·s (a 0.1 s push on the
# pelvis) forward, backward and to the left, at 10 % and 50 % of the right leg's 4th cycle
# as in the shipped suite, for where a headline there reads "(all tried)" (docs/shipped_controllers.md, "The
# balance controller"):
#   biped-drake evaluate --controller balance --suite scripts/reach_suite.yaml
duration: 15.0
trials:
  - {name: push_forward_100Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [1000, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_forward_100Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [1000, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_forward_120Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [1200, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_forward_120Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [1200, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_forward_160Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [1600, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_forward_160Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [1600, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_forward_200Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [2000, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_forward_200Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [2000, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_backward_100Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [-1000, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_backward_100Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [-1000, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_backward_120Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [-1200, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_backward_120Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [-1200, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_backward_160Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [-1600, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_backward_160Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [-1600, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_backward_200Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [-2000, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_backward_200Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [-2000, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_left_100Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [0, 1000, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_left_100Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [0, 1000, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_left_120Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [0, 1200, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_left_120Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [0, 1200, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_left_160Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [0, 1600, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_left_160Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [0, 1600, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_left_200Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [0, 2000, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_left_200Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [0, 2000, 0], duration: 0.1, cycle: 4, percent: 50}]}
