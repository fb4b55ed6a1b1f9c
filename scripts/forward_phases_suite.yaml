# Forward pushes of 20, 30 and 45 N·s (a 0.1 s push on the pelvis) at ten phases of the right
# leg's 4th cycle (0, 10, ..., 90 %): whether a controller catches a forward push wherever in
# the step it comes, which the shipped suite's two phases cannot say (docs/shipped_controllers.md, "The balance
# controller"):
#   biped-drake evaluate --controller balance --suite scripts/forward_phases_suite.yaml
duration: 15.0
trials:
  - {name: push_forward_20Ns_at_0pct, disturbances: [!Push {body: pelvis, force: [200, 0, 0], duration: 0.1, cycle: 4, percent: 0}]}
  - {name: push_forward_20Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [200, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_forward_20Ns_at_20pct, disturbances: [!Push {body: pelvis, force: [200, 0, 0], duration: 0.1, cycle: 4, percent: 20}]}
  - {name: push_forward_20Ns_at_30pct, disturbances: [!Push {body: pelvis, force: [200, 0, 0], duration: 0.1, cycle: 4, percent: 30}]}
  - {name: push_forward_20Ns_at_40pct, disturbances: [!Push {body: pelvis, force: [200, 0, 0], duration: 0.1, cycle: 4, percent: 40}]}
  - {name: push_forward_20Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [200, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_forward_20Ns_at_60pct, disturbances: [!Push {body: pelvis, force: [200, 0, 0], duration: 0.1, cycle: 4, percent: 60}]}
  - {name: push_forward_20Ns_at_70pct, disturbances: [!Push {body: pelvis, force: [200, 0, 0], duration: 0.1, cycle: 4, percent: 70}]}
  - {name: push_forward_20Ns_at_80pct, disturbances: [!Push {body: pelvis, force: [200, 0, 0], duration: 0.1, cycle: 4, percent: 80}]}
  - {name: push_forward_20Ns_at_90pct, disturbances: [!Push {body: pelvis, force: [200, 0, 0], duration: 0.1, cycle: 4, percent: 90}]}
  - {name: push_forward_30Ns_at_0pct, disturbances: [!Push {body: pelvis, force: [300, 0, 0], duration: 0.1, cycle: 4, percent: 0}]}
  - {name: push_forward_30Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [300, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_forward_30Ns_at_20pct, disturbances: [!Push {body: pelvis, force: [300, 0, 0], duration: 0.1, cycle: 4, percent: 20}]}
  - {name: push_forward_30Ns_at_30pct, disturbances: [!Push {body: pelvis, force: [300, 0, 0], duration: 0.1, cycle: 4, percent: 30}]}
  - {name: push_forward_30Ns_at_40pct, disturbances: [!Push {body: pelvis, force: [300, 0, 0], duration: 0.1, cycle: 4, percent: 40}]}
  - {name: push_forward_30Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [300, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_forward_30Ns_at_60pct, disturbances: [!Push {body: pelvis, force: [300, 0, 0], duration: 0.1, cycle: 4, percent: 60}]}
  - {name: push_forward_30Ns_at_70pct, disturbances: [!Push {body: pelvis, force: [300, 0, 0], duration: 0.1, cycle: 4, percent: 70}]}
  - {name: push_forward_30Ns_at_80pct, disturbances: [!Push {body: pelvis, force: [300, 0, 0], duration: 0.1, cycle: 4, percent: 80}]}
  - {name: push_forward_30Ns_at_90pct, disturbances: [!Push {body: pelvis, force: [300, 0, 0], duration: 0.1, cycle: 4, percent: 90}]}
  - {name: push_forward_45Ns_at_0pct, disturbances: [!Push {body: pelvis, force: [450, 0, 0], duration: 0.1, cycle: 4, percent: 0}]}
  - {name: push_forward_45Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [450, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_forward_45Ns_at_20pct, disturbances: [!Push {body: pelvis, force: [450, 0, 0], duration: 0.1, cycle: 4, percent: 20}]}
  - {name: push_forward_45Ns_at_30pct, disturbances: [!Push {body: pelvis, force: [450, 0, 0], duration: 0.1, cycle: 4, percent: 30}]}
  - {name: push_forward_45Ns_at_40pct, disturbances: [!Push {body: pelvis, force: [450, 0, 0], duration: 0.1, cycle: 4, percent: 40}]}
  - {name: push_forward_45Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [450, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_forward_45Ns_at_60pct, disturbances: [!Push {body: pelvis, force: [450, 0, 0], duration: 0.1, cycle: 4, percent: 60}]}
  - {name: push_forward_45Ns_at_70pct, disturbances: [!Push {body: pelvis, force: [450, 0, 0], duration: 0.1, cycle: 4, percent: 70}]}
  - {name: push_forward_45Ns_at_80pct, disturbances: [!Push {body: pelvis, force: [450, 0, 0], duration: 0.1, cycle: 4, percent: 80}]}
  - {name: push_forward_45Ns_at_90pct, disturbances: [!Push {body: pelvis, force: [450, 0, 0], duration: 0.1, cycle: 4, percent: 90}]}
