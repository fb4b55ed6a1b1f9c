# The 1.3 m/s robustness search's trials, 25 s each: the walk alone, and small pushes
# after the ramp (at the 14th and 18th right heel strikes, about 11 and 14 s).
duration: 25.0
trials:
  - {name: nominal}
  - {name: push_left_15Ns, disturbances: [!Push {body: pelvis, force: [0, 150, 0], duration: 0.1, cycle: 14, percent: 30}]}
  - {name: push_forward_15Ns, disturbances: [!Push {body: pelvis, force: [150, 0, 0], duration: 0.1, cycle: 18, percent: 60}]}
