"""One way to name a field, for `sweep --parameter`, `--set` and `optimize`'s spaces: attribute or
mapping names joined by dots, list items by index (`actuation.dofs.knee.flexor[0].level`,
`controller.params.weights[3][7]`)."""

import copy
import dataclasses as dc
import math
import re
import typing

import yaml

from biped_drake.config.params import complete_params
from biped_drake.config.schema import Scenario
from biped_drake.config.validation import validate
from biped_drake.config.yaml_schema import ConfigError

_PART = re.compile(r"([A-Za-z_]\w*)((?:\[\d+\])*)")  # a name, then any number of [i]


def _get(container, key):
    return container[key] if isinstance(container, (dict, list)) else getattr(container, key)


def field_location(obj, path):
    """(container, key) of the field at dotted `path` in `obj` (a Scenario, a DesignConfig,
    ...), or ConfigError naming the part that is not there."""
    parts = path.split(".")
    for depth, part in enumerate(parts):
        match = _PART.fullmatch(part)
        if not match:
            raise ConfigError(f"parameter {path!r}: cannot parse {part!r}")
        name, indices = match.group(1), [int(i) for i in re.findall(r"\d+", match.group(2))]
        where = ".".join(parts[: depth + 1])
        if isinstance(obj, dict):
            if name not in obj:
                raise ConfigError(f"parameter {path!r}: no field {where!r}")
        elif name.startswith("_") or not hasattr(obj, name) or callable(getattr(obj, name)):
            raise ConfigError(f"parameter {path!r}: no field {where!r}")
        container, key = obj, name
        for index in indices:
            seq = _get(container, key)
            if not isinstance(seq, list) or index >= len(seq):
                raise ConfigError(f"parameter {path!r}: {where!r} has no such item")
            container, key = seq, index
        if depth == len(parts) - 1:
            return container, key
        obj = _get(container, key)


def get_field(obj, path):
    """The value at dotted `path` in `obj`."""
    return _get(*field_location(obj, path))


def set_field(obj, path, value):
    """Sets the field at dotted `path` in `obj` to `value`, in place."""
    container, key = field_location(obj, path)
    if isinstance(container, (dict, list)):
        container[key] = value
    else:
        setattr(container, key, value)


def numeric_kind(obj, path):
    """int or float: the kind of number the field at `path` holds, or None if it holds none.
    A field left unset (None) of a declared Optional[float] (`ground.friction`) is a float."""
    container, key = field_location(obj, path)
    current = _get(container, key)
    if isinstance(current, bool):
        return None
    if isinstance(current, (int, float)):
        return type(current)
    if current is None:
        kinds = [k for k in typing.get_args(_declared_type(obj, container, path, key)) if k in (int, float)]
        return kinds[0] if kinds else None
    return None


def _accepts_none(obj, path):
    """Whether the field at `path` is declared Optional (null unsets it: `ground.friction`,
    simbicon's `speed_target`)."""
    container, key = field_location(obj, path)
    return type(None) in typing.get_args(_declared_type(obj, container, path, key))


def _declared_type(obj, container, path, key):
    """The type the dataclass `container` declares for `key`, or that the controller's params
    dataclass declares for the param `key`, or None."""
    if dc.is_dataclass(container):
        return {f.name: f.type for f in dc.fields(container)}.get(key)
    if isinstance(obj, Scenario) and obj.controller.factory and path == f"controller.params.{key}":
        from biped_drake.control import params_schema

        schema = params_schema(obj.controller.factory)
        return {f.name: f.type for f in dc.fields(schema)}.get(key) if schema else None
    return None


def _as_number(value, integer):
    """`value` as the number a field of that kind holds, or None if it is none."""
    if isinstance(value, str):  # YAML reads 1e-3 (no dot) as a string
        try:
            value = float(value)
        except ValueError:
            return None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or abs(value) > 2**62:
        return None  # larger, Drake's YAML reads no integer and no sane double
    if integer:
        return int(value) if math.isfinite(value) and value == int(value) else None
    return float(value)


def with_field(scenario: Scenario, path: str, value) -> Scenario:
    """A validated copy of `scenario` with the field at `path` set to `value`, which must be
    of the field's kind: a number for a number (an integer for an integer), true or false,
    a string, a list; None (null) for a field declared Optional. The copy goes through YAML
    as a saved config would, so what is set here is what `walk --config DIR/config.yaml`
    reads back."""
    from biped_drake.config import dump_scenario, load_scenario_text

    scenario = complete_params(scenario)  # a typed controller's every param has a field
    current = get_field(scenario, path)
    number_kind = numeric_kind(scenario, path)
    if value is None:
        ok = _accepts_none(scenario, path)
    elif isinstance(current, bool) or isinstance(value, bool):
        ok = isinstance(current, bool) and isinstance(value, bool)
    elif number_kind is not None:
        number = _as_number(value, number_kind is int)
        ok, value = number is not None, (number if number is not None else value)
    else:
        ok = isinstance(value, type(current)) and not isinstance(current, (dict,)) and not dc.is_dataclass(current)
    if not ok:
        kind = {int: "an integer within ±2**62", float: "a number"}.get(number_kind, type(current).__name__)
        if value is None:
            raise ConfigError(f"parameter {path!r} cannot be null (only an Optional field can); it takes {kind}")
        raise ConfigError(f"parameter {path!r} takes {kind}, got {value!r}")
    out = copy.deepcopy(scenario)
    set_field(out, path, value)
    validate(out)
    try:
        text = dump_scenario(out)
    except (TypeError, ValueError) as e:  # a list of the wrong items, say
        raise ConfigError(f"parameter {path!r}: {value!r} is not what the field holds ({e})") from None
    try:
        return load_scenario_text(text)
    except ConfigError as e:
        raise ConfigError(f"parameter {path!r}: {str(e).replace('scenario text', 'the value set')}") from None


def parse_assignment(text):
    """(path, value) of `PATH=VALUE`, VALUE read as YAML (3, 0.5, true, [1, 2], text)."""
    path, sep, raw = text.partition("=")
    if not sep or not path.strip() or not raw.strip():  # YAML reads an empty value as null: say null
        raise ConfigError(f"--set takes PATH=VALUE (null to unset an Optional field), got {text!r}")
    try:
        value = yaml.safe_load(raw)
    except yaml.YAMLError:
        raise ConfigError(f"--set {path.strip()}: cannot read the value {raw!r}") from None
    return path.strip(), value
