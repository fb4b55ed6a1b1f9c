"""YAML checked against a typed schema before Drake's `yaml_load_typed` reads it, so a
misspelled key, a wrong type, a tag outside YAML's core schema, a key given twice or an
alias is one line naming the file, the line and the field."""

import copy
import dataclasses as dc
import functools
import typing
from pathlib import Path
from typing import Union

import yaml
from pydrake.common.yaml import yaml_load_typed

from biped_drake.errors import ConfigError

# Tags that were once list items and now mean something else: the advice replaces
# "needs a tag", so that an old scenario says how to port it.
MOVED_TAGS = {
    "!Ground": "!Ground is no longer a disturbance: give the ground as the `ground:` section "
               "(in a suite, the trial's `ground:` field) beside `disturbances`, e.g. ground: {pitch_deg: 2}",
}


def fields_of(schema):
    """{field name: type} of a dataclass or a bound Drake config (its `__fields__`)."""
    if dc.is_dataclass(schema):
        hints = typing.get_type_hints(schema)
        return {f.name: hints[f.name] for f in dc.fields(schema)}
    return {f.name: f.type for f in schema.__fields__}


def is_schema(schema):
    return dc.is_dataclass(schema) or hasattr(schema, "__fields__")


_NUMBER_TAGS = ("tag:yaml.org,2002:int", "tag:yaml.org,2002:float")


def _scalar_error(node, schema):
    """None if the scalar node reads as `schema`, else what was expected."""
    if not isinstance(node, yaml.ScalarNode):
        return {float: "a number", int: "an integer", bool: "true or false", str: "a string"}[schema]
    if schema is str:
        return None
    if schema is bool:
        return None if node.tag == "tag:yaml.org,2002:bool" else "true or false"
    if node.tag.endswith("int") and len(node.value.lstrip("+-0")) > 18:
        return "an integer within ±2**62" if schema is int else "a number a double can hold"
    if node.tag in _NUMBER_TAGS and (schema is float or node.tag.endswith("int")):
        return None
    try:
        value = (float if schema is float else int)(node.value)
    except (ValueError, OverflowError):
        return "a number" if schema is float else "an integer"
    # Drake reads integers as C longs and floats as doubles: a larger number is none.
    return "an integer within ±2**62" if schema is int and abs(value) > 2**62 else None


_CORE_TAGS = {f"tag:yaml.org,2002:{kind}" for kind in ("str", "int", "float", "bool", "null", "map", "seq")}


def _check_plain(node, where, path):
    """Free YAML (controller.params) holds plain data: no tag outside YAML's core schema
    (`!!python/object`, say) anywhere in it."""
    if node.tag not in _CORE_TAGS:
        raise ConfigError(f"{where}:{node.start_mark.line + 1}: {path}: unsupported YAML tag {node.tag!r} "
                          "(plain numbers, strings, lists and mappings only)")
    if isinstance(node, yaml.MappingNode):
        _check_unique_keys(node, where, path)
        for key_node, value_node in node.value:
            _check_plain(key_node, where, path)
            _check_plain(value_node, where, f"{path}.{key_node.value}")
    elif isinstance(node, yaml.SequenceNode):
        for i, item in enumerate(node.value):
            _check_plain(item, where, f"{path}[{i}]")


def _check_unique_keys(node, where, path):
    """YAML lets a later key silently replace an earlier one: a key given twice is a typo."""
    seen = set()
    for key_node, _ in node.value:
        if key_node.value in seen:
            name = f"{path}.{key_node.value}" if path else key_node.value
            raise ConfigError(f"{where}:{key_node.start_mark.line + 1}: {name!r} is given twice")
        seen.add(key_node.value)


MAX_DEPTH = 32  # a scenario nests a handful of levels; far deeper is no scenario


def refuse_aliases(node, where):
    """Walks the whole document once, refusing what no scenario needs and what would trip
    the readers after it: a node reached twice (an alias, `*name`: nested ones can expand to
    billions of items), a key that is not a plain scalar, nesting deeper than MAX_DEPTH."""
    seen, stack = set(), [(node, 0)]
    while stack:
        node, depth = stack.pop()
        at = f"{where}:{node.start_mark.line + 1}"
        if id(node) in seen:
            raise ConfigError(f"{at}: YAML aliases (*name) are not supported; write the value out")
        if depth > MAX_DEPTH:
            raise ConfigError(f"{at}: nested deeper than {MAX_DEPTH} levels")
        seen.add(id(node))
        if isinstance(node, yaml.MappingNode):
            for key_node, value_node in node.value:
                if not isinstance(key_node, yaml.ScalarNode):
                    raise ConfigError(f"{where}:{key_node.start_mark.line + 1}: a key must be a plain name, "
                                      "not a list or a mapping")
                stack += [(key_node, depth + 1), (value_node, depth + 1)]
        elif isinstance(node, yaml.SequenceNode):
            stack += [(item, depth + 1) for item in node.value]


def check_yaml(node, schema, where, path="", tag=None):
    """Raises ConfigError `FILE:LINE: field: what is wrong` at the first node of the
    composed YAML `node` that `schema` cannot take. `tag`: the `!Type` tag that chose
    `schema` among a list's item types; any other tag outside YAML's core schema fails."""
    def fail(message, at=node):
        raise ConfigError(f"{where}:{at.start_mark.line + 1}: {path or 'the file'}: {message}")

    origin, args = typing.get_origin(schema), typing.get_args(schema)
    if node.tag not in _CORE_TAGS and node.tag != tag and origin is not Union:
        fail(f"unsupported YAML tag {node.tag!r}")
    if origin is Union:
        options = [a for a in args if a is not type(None)]
        if type(None) in args and node.tag == "tag:yaml.org,2002:null":
            return
        if len(options) == 1:
            return check_yaml(node, options[0], where, path)
        for option in options:
            if node.tag == f"!{option.__name__}":
                return check_yaml(node, option, where, path, tag=node.tag)
        if node.tag in MOVED_TAGS:
            fail(MOVED_TAGS[node.tag])
        # Drake would read an untagged item as the first type: a typo'd tag or a
        # forgotten one must not become a push.
        known = ", ".join("!" + o.__name__ for o in options)
        if node.tag.startswith("!") and not node.tag.startswith("!!"):
            fail(f"unknown tag {node.tag!r}, not one of {known}")
        fail(f"needs a tag, one of {known}")
    if schema is dict:  # free YAML (controller.params)
        if not isinstance(node, yaml.MappingNode):
            fail("expected a mapping")
        _check_plain(node, where, path)
        return
    if is_schema(schema) or origin is dict:
        if not isinstance(node, yaml.MappingNode):
            fail("expected a mapping of fields")
        fields = fields_of(schema) if is_schema(schema) else None
        _check_unique_keys(node, where, path)
        for key_node, value_node in node.value:
            key = key_node.value
            sub = f"{path}.{key}" if path else key
            if fields is not None and key not in fields:
                raise ConfigError(f"{where}:{key_node.start_mark.line + 1}: unknown field {sub!r}")
            check_yaml(value_node, fields[key] if fields is not None else args[1], where, sub)
        return
    if origin is list:
        if not isinstance(node, yaml.SequenceNode):
            fail("expected a list")
        for i, item in enumerate(node.value):
            check_yaml(item, args[0], where, f"{path}[{i}]")
        return
    expected = _scalar_error(node, schema)
    if expected:
        shown = node.value if isinstance(node, yaml.ScalarNode) else type(node).__name__.replace("Node", "").lower()
        fail(f"expected {expected}, got {shown!r}", node)


def compose(text, where):
    try:
        return yaml.compose(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        line = f":{mark.line + 1}" if mark else ""
        problem = str(getattr(e, "problem", None) or e).strip().splitlines()[0]
        raise ConfigError(f"{where}{line}: not valid YAML: {problem}") from None
    except RecursionError:
        raise ConfigError(f"{where}: nested too deep to read") from None


def load_node(node, schema, defaults, where):
    """`defaults` with the checked YAML `node` on top, by Drake's typed loader."""
    try:
        return yaml_load_typed(schema=schema, data=yaml.serialize(node), defaults=defaults,
                               allow_schema_with_no_yaml=True)
    except (RuntimeError, ValueError, TypeError, AssertionError, OverflowError) as e:
        lines = [line.strip() for line in str(e).splitlines() if line.strip()]
        raise ConfigError(f"{where}: {lines[0] if lines else type(e).__name__}") from None


def defaults_in(path):
    """field(name): a dataclass field whose default is a copy of the top-level `name` of
    the YAML file `path`, the one place a params dataclass's defaults live."""
    tree = functools.cache(lambda: yaml.safe_load(Path(path).read_text()))
    return lambda name: dc.field(default_factory=lambda: copy.deepcopy(tree()[name]))


def overlay_yaml(text, schema, defaults, where):
    """`defaults` (a `schema` instance) with the YAML `text` on top, checked first."""
    node = compose(text, where)
    if node is None:
        return copy.deepcopy(defaults)
    refuse_aliases(node, where)
    check_yaml(node, schema, where)
    return load_node(node, schema, defaults, where)


MAX_FILE_BYTES = 4 * 2**20  # a YAML file of this project's is kilobytes; parsing megabytes takes minutes


def read_text(path, what="config file"):
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{what} not found: {path}")
    try:
        size = path.stat().st_size
        if size > MAX_FILE_BYTES:
            raise ConfigError(f"{what} {path} is {size / 2**20:.1f} MB, more than the {MAX_FILE_BYTES // 2**20} MB "
                              "a YAML file here may hold")
        return path.read_text()
    except (OSError, UnicodeDecodeError) as e:
        raise ConfigError(f"cannot read {what} {path}: {getattr(e, 'strerror', None) or e}") from None
