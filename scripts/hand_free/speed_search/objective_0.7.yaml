# Survival and time walked first, then the speed, a person's stride at 0.7 m/s (0.95 m) and
# its steadiness; a walk that ends less than 5 m ahead, or on strides under 0.65 m, is penalised.
terms:
  - {metric: time_walked_s, weight: -10.0}
  - {metric: survived, weight: -100.0}
  - {metric: speed_m_per_s, weight: 50.0, target: 0.7}
  - {metric: stride_mean_m, weight: 100.0, target: 0.95}
  - {metric: stride_cv, weight: 100.0}
constraints:
  - {metric: distance_m, min: 5.0, penalty: 300.0}
  - {metric: stride_mean_m, min: 0.65, penalty: 100.0}
