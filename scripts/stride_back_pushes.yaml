# The four backward pushes of the shipped suite that the first stride law recovered from slowest, in 30 s trials:
#   biped-drake evaluate --controller stride --suite scripts/stride_back_pushes.yaml
duration: 30.0
trials:
  - {name: push_backward_45Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [-450, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_backward_60Ns_at_10pct, disturbances: [!Push {body: pelvis, force: [-600, 0, 0], duration: 0.1, cycle: 4, percent: 10}]}
  - {name: push_backward_60Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [-600, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
  - {name: push_backward_80Ns_at_50pct, disturbances: [!Push {body: pelvis, force: [-800, 0, 0], duration: 0.1, cycle: 4, percent: 50}]}
