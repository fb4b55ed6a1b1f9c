# Survival of every trial and time walked first, then the speed, a person's stride at 1.3
# m/s (1.35 m), its steadiness and the sideways drift.
terms:
  - {metric: time_walked_s, weight: -10.0}
  - {metric: survived, weight: -100.0}
  - {metric: speed_m_per_s, weight: 50.0, target: 1.3}
  - {metric: stride_mean_m, weight: 20.0, target: 1.35}
  - {metric: stride_cv, weight: 100.0}
  - {metric: lateral_drift_m, weight: 20.0}
constraints:
  - {metric: distance_m, min: 5.0, penalty: 300.0}
