"""A controller's params, typed by the dataclass its factory declares
(`control.controller_factory(params=...)`) and completed with its defaults."""

import copy
import dataclasses as dc
import re
import typing

import yaml

from biped_drake.config.yaml_schema import ConfigError, check_yaml, fields_of, overlay_yaml


def pop_raw_params(node):
    """Removes `controller.params` (typed by its factory, not by the scenario's schema) from
    the composed scenario `node`; returns (its node, it as plain Python), or (None, None)."""
    for key, section in node.value if isinstance(node, yaml.MappingNode) else ():
        if key.value == "controller" and isinstance(section, yaml.MappingNode):
            for i, (sub, params) in enumerate(section.value):
                if sub.value == "params":
                    del section.value[i]
                    return params, yaml.SafeLoader("").construct_document(params)
    return None, None


def typed_params(schema, params, where="controller.params", node=None, file=None):
    """`params` (a mapping) checked against the dataclass `schema` and completed with its
    defaults, as plain data; `node`, the YAML it came from in `file`, for errors that name
    the line. Fields typed `dict` stay free YAML, as they were given."""
    if node is not None:
        check_yaml(node, schema, file, where)
    # Free YAML, and lists of lists, which Drake's typed YAML does not read: checked above
    # where the YAML is at hand, then taken as they are.
    free = {name for name, kind in fields_of(schema).items()
            if kind is dict or (typing.get_origin(kind) is list and typing.get_origin(typing.get_args(kind)[0]))}
    typed = {k: v for k, v in params.items() if k not in free}
    try:
        out = overlay_yaml(yaml.safe_dump(typed), schema, schema(), where) if typed else schema()
    except ConfigError as e:  # the line of a dump is no help
        raise ConfigError(re.sub(rf"^{re.escape(where)}:\d+: ", f"{where}: ", str(e))) from None
    plain = dc.asdict(out)
    plain.update({k: copy.deepcopy(v) for k, v in params.items() if k in free})
    return plain


def complete_params(scenario, node=None, where=None):
    """`scenario` with its `controller.params` typed and completed by the factory's params
    dataclass (`control.controller_factory(params=...)`), if it declares one."""
    spec = scenario.controller
    if not spec.factory:
        return scenario
    from biped_drake.control import params_schema

    schema = params_schema(spec.factory)
    if schema is None:
        return scenario
    params = typed_params(schema, spec.params, node=node, file=where)
    return dc.replace(scenario, controller=dc.replace(spec, params=params))
