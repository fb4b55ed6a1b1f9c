# The objective of `optimize`'s second proof: the HAT controller's sagittal moment (the
# hand that holds the trunk up), without buying it back with its other axes, surviving,
# and walking as `biped-drake check` asks (strides of 0.6 m and more, within 10 %, the legs
# apart): a policy that shuffles on a 20 s trial need not walk 100 s.
terms:
  - {metric: survived, weight: -100.0}
  - {metric: time_walked_s, weight: -1.0}  # s: a fall later is better than sooner
  - {metric: hat_moment_y_rms, weight: 1.0}  # N·m, the term to halve
  - {metric: hat_moment_x_rms, weight: 0.5}  # N·m
  - {metric: hat_force_x_percent_bw, weight: 5.0}  # % BW
  - {metric: hat_force_y_percent_bw, weight: 5.0}  # % BW
constraints:
  - {metric: stride_mean_m, min: 0.6, penalty: 100.0}
  - {metric: stride_cv, max: 0.1, penalty: 100.0}
  - {metric: leg_overlap_m, max: 0.005, penalty: 100.0}
