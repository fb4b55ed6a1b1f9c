"""Disturbances of the walk: each kind is one module of this package, registered in `KINDS`.

A kind is a dataclass whose name is the YAML tag of a `disturbances:` item (`!Push`), in a
scenario and in a suite's trial alike, with

- `check(self, where)`: raises ConfigError naming the first field out of bounds (`where`
  is the item's path, `disturbances[2]`); `config.validate` calls it for every item;
- optionally `add_to_plant(plant, instance, items)`, a staticmethod called with all the
  scenario's items of the kind before the plant's `Finalize` (`payload`: a welded body);
- optionally `add_to_diagram(builder, plant, items, ports)`, a staticmethod called after
  it: adds the kind's system to `builder` and returns it; `ports` are the diagram's output
  ports it may read by name ("heel_strikes", "phase"), and a `spatial_forces` output of
  the system is fed into the plant (`push`).

`add_to_plant` and `add_to_diagram` below are the hooks that `diagram` calls; they loop
over `KINDS`. A new kind is a module here and its class in `KINDS`: nothing else names it.

The dataclasses live here with their behaviour rather than in `biped_drake.config`:
config types `Scenario.disturbances` (and evaluate's trials) as `DisturbanceList`, so it
imports this package, and no kind imports config (ConfigError comes from
`biped_drake.errors`), so there is no cycle whichever is imported first.

The ground is no disturbance: it is the scenario's `ground:` section (`config.Ground`,
`contact.ground_pose`).
"""

from typing import List, Union

from pydrake.multibody.plant import ExternallyAppliedSpatialForceMultiplexer

from biped_drake.disturbances.payload import Payload
from biped_drake.disturbances.push import Push

KINDS = (Push, Payload)
# The type of a `disturbances:` list. Drake dumps an item of the first kind untagged
# (config.dump_scenario tags it).
DisturbanceList = List[Union[KINDS]]


def _by_kind(disturbances):
    """(kind, its items in the list's order) for each kind of KINDS with items."""
    for kind in KINDS:
        items = [d for d in disturbances if isinstance(d, kind)]
        if items:
            yield kind, items


def add_to_plant(plant, instance, disturbances):
    """Adds the items of `disturbances` that change the plant (the payloads) to `plant`,
    before its `Finalize`; `instance`: the body's model instance."""
    for kind, items in _by_kind(disturbances):
        if hasattr(kind, "add_to_plant"):
            kind.add_to_plant(plant, instance, items)


def add_to_diagram(builder, plant, disturbances, *, spatial_forces=(), ports=None):
    """Adds the systems of `disturbances`' kinds (a PushDisturbance named "push") to
    `builder` and feeds the plant's applied_spatial_force input from `spatial_forces` (the
    other systems' spatial-force output ports, the HAT controller's say) and the added
    systems', through a multiplexer when there are several. `ports`: {name: output port}
    the kinds may read (a push at a gait event: "heel_strikes" and "phase"). Returns
    {name: system} of the systems added."""
    systems, sources = {}, list(spatial_forces)
    for kind, items in _by_kind(disturbances):
        if hasattr(kind, "add_to_diagram"):
            system = kind.add_to_diagram(builder, plant, items, ports or {})
            systems[system.get_name()] = system
            if system.HasOutputPort("spatial_forces"):
                sources.append(system.GetOutputPort("spatial_forces"))
    if len(sources) == 1:
        builder.Connect(sources[0], plant.get_applied_spatial_force_input_port())
    elif sources:
        mux = builder.AddSystem(ExternallyAppliedSpatialForceMultiplexer(len(sources)))
        for i, source in enumerate(sources):
            builder.Connect(source, mux.get_input_port(i))
        builder.Connect(mux.get_output_port(), plant.get_applied_spatial_force_input_port())
    return systems
