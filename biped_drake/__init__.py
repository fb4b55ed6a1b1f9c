"""biped-drake: sustained 3-D walking of Skelly & Chizeck's 19-DOF model on Drake.

    from biped_drake import load_scenario, build_diagram, simulate
    result = simulate(load_scenario())            # a RunResult: log, metrics

The three names load when first used, so that `import biped_drake` (the command line's
entry point does it) imports no pydrake yet.
"""

import importlib

__all__ = ["build_diagram", "load_scenario", "simulate"]
_HOMES = {"build_diagram": "biped_drake.diagram", "load_scenario": "biped_drake.config", "simulate": "biped_drake.run"}


def __getattr__(name):
    if name in _HOMES:
        return getattr(importlib.import_module(_HOMES[name]), name)
    raise AttributeError(f"module 'biped_drake' has no attribute {name!r}")
