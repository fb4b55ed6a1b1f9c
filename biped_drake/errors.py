"""`ConfigError`, the one error of a scenario that cannot be run, and `require`.

A module of its own that imports nothing: the disturbance kinds raise it from their
checks, and the config package, which types its scenario with their dataclasses, imports
them; from inside `biped_drake.config` the two would import each other.
"""


class ConfigError(ValueError):
    """A scenario that cannot be run; the message names the offending field."""


def require(condition, message):
    """Raises ConfigError(`message`) unless `condition`."""
    if not condition:
        raise ConfigError(message)
