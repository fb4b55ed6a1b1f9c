"""Shipped controllers, each a thin LeafSystem over tested pure functions, named by a
short name in `biped_drake.control.SHIPPED` (`controller: {factory: NAME}` in a scenario,
`biped-drake walk --controller NAME`):

- `stride` (`stride.py`): a PI law on the stride length through the paper's
  terminal-stance hip-extensor level, once per gait cycle.
"""
