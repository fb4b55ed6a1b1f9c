# The narrow-steps search's objective (docs/hand_free.md, "A robust walker"): the robustness
# search's, from the robust walker, with its steps' width held toward a person's 0.12 m
# (0.13 leg lengths; Donelan, Kram & Kuo 2001): 100 per m from it, so that 0.2 m narrower
# is worth less than one of the seven trials survived (200 / 7).
terms:
  - {metric: survived, weight: -200.0}
  - {metric: time_walked_s, weight: -10.0}
  - {metric: stance_foot_turn_deg, weight: 0.5}
  - {metric: leg_overlap_m, weight: 1000.0}
  - {metric: step_width_m, weight: 100.0, target: 0.12}
constraints:
  - {metric: speed_m_per_s, trial: nominal, min: 0.84, max: 0.96, penalty: 100.0}
  - {metric: stride_mean_m, trial: nominal, min: 0.6, penalty: 100.0}
  - {metric: stride_cv, trial: nominal, max: 0.08, penalty: 50.0}
  - {metric: lateral_drift_m, trial: nominal, max: 0.5, penalty: 50.0}
