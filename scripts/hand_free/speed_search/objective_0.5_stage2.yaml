# The second 0.5 m/s search: survival and time walked first, then a person's stride at 0.5
# m/s (0.8 m) weighed three times the first search's, its steadiness, the speed and the
# sideways drift; a walk that ends less than 5 m ahead, or on strides under 0.62 m, is penalised.
terms:
  - {metric: time_walked_s, weight: -10.0}
  - {metric: survived, weight: -100.0}
  - {metric: speed_m_per_s, weight: 50.0, target: 0.5}
  - {metric: stride_mean_m, weight: 300.0, target: 0.8}
  - {metric: stride_cv, weight: 100.0}
  - {metric: lateral_drift_m, weight: 20.0}
constraints:
  - {metric: distance_m, min: 5.0, penalty: 300.0}
  - {metric: stride_mean_m, min: 0.62, penalty: 100.0}
