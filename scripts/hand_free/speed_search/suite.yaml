# The nominal walk for 20 s.
duration: 20.0
trials:
  - {name: nominal}
