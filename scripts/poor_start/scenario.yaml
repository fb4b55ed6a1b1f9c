# The balance controller with each of its searched gains at 0.6 of the shipped value
# (controllers/balance/balance.yaml): the poor start of `optimize`'s first proof
# (docs/optimize.md, "From a poor start").
controller:
  factory: balance
  params:
    pitch_kp: 631.61496  # 0.6 × 1052.6916
    pitch_kd: 226.12578  # 0.6 × 376.8763
    pitch_p_limit: 11.32974  # 0.6 × 18.8829
    roll_kd: 97.11702  # 0.6 × 161.8617
    push_off: 0.11652  # 0.6 × 0.1942
    push_kv: 0.38712  # 0.6 × 0.6452
    push_max: 0.13944  # 0.6 × 0.2324
    sagittal_kv: 0.20208  # 0.6 × 0.3368
    step_kv: 0.9  # 0.6 × 1.5
    lateral_gain: 0.0972  # 0.6 × 0.162
    max_shift: 0.08802  # 0.6 × 0.1467
    max_adduction: 0.16554  # 0.6 × 0.2759
