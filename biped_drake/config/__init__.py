"""The typed scenario: dataclasses loaded with Drake's `yaml_load_typed`.

Every default lives in `biped_drake/defaults.yaml`, and only there (`schema`), so
`Scenario()` is the shipped scenario, and `load_scenario(path)` overlays a user's file on
it. Loading checks the YAML against the schema first (`yaml_schema`), so a misspelled key,
a wrong type or a parser error is one line naming the file, the line and the field; a
controller's params are typed by its factory (`params`); `validate` then bounds every
value that makes no physical or numerical sense (`validation`). `fields` names any field
by a dotted path. The `disturbances` items' dataclasses (`Push`, `Payload`) are the kinds
of `biped_drake.disturbances`, re-exported here.
"""

import dataclasses as dc
import typing

import yaml
from pydrake.common.yaml import yaml_dump_typed

from biped_drake.config.fields import (field_location, get_field, numeric_kind, parse_assignment, set_field,  # noqa: F401
                                       with_field)
from biped_drake.config.params import complete_params, pop_raw_params, typed_params  # noqa: F401
from biped_drake.config.schema import *  # noqa: F401,F403 - the schema's dataclasses and constants
from biped_drake.config.schema import ControllerSpec, Scenario
from biped_drake.config.validation import *  # noqa: F401,F403 - validate and the bounds it states
from biped_drake.config.validation import validate
from biped_drake.config.yaml_schema import (ConfigError, check_yaml, compose, defaults_in, load_node, overlay_yaml,  # noqa: F401
                                            read_text, refuse_aliases)
from biped_drake.disturbances import KINDS, Payload, Push  # noqa: F401 - the disturbance kinds' dataclasses


def _overlay_scenario(text, where):
    """The shipped scenario with the YAML `text` on top: checked, typed, the controller's
    params typed by its factory."""
    node = compose(text, where)
    if node is None:
        return Scenario()
    refuse_aliases(node, where)
    check_yaml(node, Scenario, where)
    params_node, params = pop_raw_params(node)
    out = load_node(node, Scenario, Scenario(), where)
    if params is not None:
        out.controller.params = params
    return complete_params(out, params_node, where)


def load_scenario(path=None) -> Scenario:
    """The shipped defaults, overlaid with the YAML file at `path` if given."""
    if path is None:
        scenario = Scenario()
    else:
        scenario = _overlay_scenario(read_text(path), str(path))
    validate(scenario)
    return scenario


def load_scenario_text(text: str) -> Scenario:
    """As `load_scenario`, from YAML text (a dumped scenario, say)."""
    scenario = _overlay_scenario(text, "scenario text")
    validate(scenario)
    return scenario


# Scenario's schema with controller.params left out: Drake's YAML cannot type free YAML.
_TYPED_CONTROLLER = dc.make_dataclass("ControllerSpec", [
    (name, kind, dc.field(default=None)) for name, kind in typing.get_type_hints(ControllerSpec).items()
    if name != "params"])
_DUMP_SCHEMA = dc.make_dataclass("Scenario", [
    (name, _TYPED_CONTROLLER if name == "controller" else kind)
    for name, kind in typing.get_type_hints(Scenario).items()
])


def _tag_first_variant(text, section, tag):
    """Drake dumps an item of a list of variants untagged when it is of the first type;
    the loader asks every item for its tag, so the top-level `section` list's untagged
    items get `tag`."""
    lines, inside = text.split("\n"), False
    for i, line in enumerate(lines):
        if line and not line.startswith((" ", "-")):
            inside = line == f"{section}:"
        elif inside and line.startswith("- ") and not line.startswith("- !"):
            lines[i] = f"- {tag}\n  {line[2:]}"
    return "\n".join(lines)


def dump_scenario(scenario: Scenario) -> str:
    """YAML that `load_scenario_text` turns back into `scenario`."""
    text = _tag_first_variant(yaml_dump_typed(scenario, schema=_DUMP_SCHEMA), "disturbances", f"!{KINDS[0].__name__}")
    params = yaml.safe_dump(scenario.controller.params, default_flow_style=True, width=10**6).strip()
    head, sep, tail = text.partition("\ncontroller:\n")
    factory_line, _, rest = tail.partition("\n")
    return f"{head}{sep}{factory_line}\n  params: {params}\n{rest}"
