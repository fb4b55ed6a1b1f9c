"""Shipped controllers, each a thin LeafSystem over tested pure functions, named by a
short name in `biped_drake.control.SHIPPED` (`controller: {factory: NAME}` in a scenario,
`biped-drake walk --controller NAME`):

- `balance` (`balance/`): SIMBICON-style balance through the paper's actuators alone:
  the HAT's world orientation servoed by the stance hip, the swing foot placed from the
  centre of mass's state, on the schedule's clock.
- `stride` (`stride/`): a PI law on the stride length through the paper's
  terminal-stance hip-extensor level, once per gait cycle.
- `simbicon` (`simbicon/`): SIMBICON on its own step clock, with no hand on the HAT.
- `linear_policy` (`linear_policy.py`): a linear feedback on the Gymnasium observation.
- `gym_policy` (`gym_policy.py`): any Gym policy (a callable observation -> action) as a
  controller.
"""
