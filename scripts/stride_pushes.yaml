# The stride controller's push test (scripts/stride_tracking.py --config scripts/stride_pushes.yaml):
# the shipped scenario and the default target schedule (1.20 m, 1.45 m from 35 s, 1.30 m
# from 70 s), with one push on the pelvis in each target segment, each at about 30 % of a
# right gait cycle (the walk's right heel strikes fall at 0.12 s + k·1.85 s). The pushes are
# timed, not given as `cycle:`, because the GaitPhaseEstimator counts some toe scuffs as
# heel strikes, so a strike count falls at different times in runs with different gains.
disturbances:
  - !Push {body: pelvis, force: [150, 0, 0], duration: 0.1, start_time: 19.18}   # forward, cycle 10
  - !Push {body: pelvis, force: [-150, 0, 0], duration: 0.1, start_time: 52.48}  # backward, cycle 28
  - !Push {body: pelvis, force: [0, 250, 0], duration: 0.1, start_time: 85.78}   # sideways, cycle 46
