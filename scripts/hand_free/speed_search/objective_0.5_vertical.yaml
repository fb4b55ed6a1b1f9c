# Survival and time walked first, then the speed, a person's stride at 0.5 m/s (0.8 m) and
# its steadiness; penalised: a walk that ends less than 5 m ahead, strides under 0.62 m (the
# check asks 0.6), a foot that turns more than 15° in a stance or legs more than 3 mm into
# each other (the checks ask 20° and 5 mm).
terms:
  - {metric: time_walked_s, weight: -10.0}
  - {metric: survived, weight: -100.0}
  - {metric: speed_m_per_s, weight: 50.0, target: 0.5}
  - {metric: stride_mean_m, weight: 100.0, target: 0.8}
  - {metric: stride_cv, weight: 100.0}
constraints:
  - {metric: distance_m, min: 5.0, penalty: 300.0}
  - {metric: stride_mean_m, min: 0.62, penalty: 100.0}
  - {metric: stance_foot_turn_deg, max: 15.0, penalty: 100.0}
  - {metric: leg_overlap_m, max: 0.003, penalty: 100.0}
