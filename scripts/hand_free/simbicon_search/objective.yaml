# Time walked and forward distance, survival first; a walk that ends less than 5 m ahead
# (one that walked backward, as a search of this controller finds first) is penalised.
# The HAT's gains are 0 in the scenario: there is no hand to buy survival with.
terms:
  - {metric: time_walked_s, weight: -10.0}
  - {metric: survived, weight: -100.0}
  - {metric: distance_m, weight: -20.0}
constraints:
  - {metric: distance_m, min: 5.0, penalty: 300.0}
