# The nominal walk for 20 s: long enough that a walk must keep its balance, not only start.
duration: 20.0
trials:
  - {name: nominal}
