"""`biped-drake tune`: refining a designed pattern, as a search of `optimize`'s.

The search runs over the design's targets (tune_space.yaml: set-point offsets, the swing
bump, the stance/swing edge, stiffnesses on a log scale), never over raw block amplitudes
(those are a needle in a haystack: the set-point lives in a tiny net moment on top of
large co-contraction). Each candidate's pattern is designed anew (`optimize`'s `design.`
paths), then walked on one nominal trial, against the `tune` preset of
optimize_presets.yaml: time walked and stride regularity, less the HAT's effort. With
`extras` the initial speed is searched too; the HAT's gains only in a space its user
writes (`biped-drake optimize --space`): no preset buys survival with the hand.
"""

import dataclasses as dc
from pathlib import Path

from biped_drake import evaluate, search_space
from biped_drake.config import overlay_yaml, read_text

SPACE_PATH = Path(__file__).with_name("tune_space.yaml")
PRESET = "tune"
EXTRAS = (search_space.Dimension(path="initial_state.forward_speed", lower=0.0, upper=2.0, step=0.1),)  # m/s


def space(scenario, design_path=None, extras=False) -> search_space.Space:
    """tune_space.yaml (and the extras), checked against `scenario` and the design YAML at
    `design_path` over design.yaml."""
    out = overlay_yaml(read_text(SPACE_PATH, "space file"), search_space.Space, search_space.Space(), str(SPACE_PATH))
    if extras:
        out.parameters += [dc.replace(d) for d in EXTRAS]
    return search_space.check_space(out, scenario, str(SPACE_PATH), design_path)


def suite(duration) -> evaluate.Suite:
    """One nominal walk of `duration` s."""
    return evaluate.Suite(duration=duration, trials=[evaluate.Trial(name="nominal")])
