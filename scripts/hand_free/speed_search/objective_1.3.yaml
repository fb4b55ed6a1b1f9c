# Survival and time walked first, then the speed and a person's stride at 1.3 m/s (1.35 m);
# a walk that ends less than 5 m ahead is penalised.
terms:
  - {metric: time_walked_s, weight: -10.0}
  - {metric: survived, weight: -100.0}
  - {metric: speed_m_per_s, weight: 50.0, target: 1.3}
  - {metric: stride_mean_m, weight: 20.0, target: 1.35}
constraints:
  - {metric: distance_m, min: 5.0, penalty: 300.0}
