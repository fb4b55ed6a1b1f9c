"""biped-drake: sustained 3-D walking of Skelly & Chizeck's 19-DOF model on Drake.

    from biped_drake import load_scenario, build_diagram, simulate
    result = simulate(load_scenario())            # a RunResult: log, metrics
"""

from biped_drake.config import load_scenario
from biped_drake.diagram import build_diagram
from biped_drake.run import simulate

__all__ = ["build_diagram", "load_scenario", "simulate"]
