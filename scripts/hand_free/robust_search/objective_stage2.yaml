# The second stage's objective (docs/hand_free.md, "A robust walker"): objective.yaml with a
# foot's turn costing four times as much (2 per degree).
terms:
  - {metric: survived, weight: -200.0}
  - {metric: time_walked_s, weight: -10.0}
  - {metric: stance_foot_turn_deg, weight: 2.0}
  - {metric: leg_overlap_m, weight: 1000.0}
constraints:
  - {metric: speed_m_per_s, trial: nominal, min: 0.84, max: 0.96, penalty: 100.0}
  - {metric: stride_mean_m, trial: nominal, min: 0.6, penalty: 100.0}
  - {metric: stride_cv, trial: nominal, max: 0.08, penalty: 50.0}
  - {metric: lateral_drift_m, trial: nominal, max: 0.5, penalty: 50.0}
