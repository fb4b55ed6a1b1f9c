"""The controller API: what a walking controller is given and how it speaks to the body.

A controller is a LeafSystem with an output port `activation` (the flexor then the
extensor moments of every actuated DOF, N·m, >= 0) and any of the optional inputs in
`CONTROLLER_INPUTS`, which the builder connects by name. It is built by a factory
`factory(walker, **params)` that receives the `walker.Walker` (the finalized plant and
what is derived from the scenario), so it looks its indices up by name
(`walker.StateView`, `walker.ActivationView`), never by counting. A factory is
named in the scenario (`controller.factory`) as "package.module:function" or by the
short name of a shipped controller (`SHIPPED`), so sweeps and Dask workers rebuild it
from YAML; a named factory must be marked `@controller_factory`, and a Gym policy that
the `gym_policy` controller names, `@gym_policy`.

`equilibrium_point_moments` turns a set-point and a stiffness per joint into the two
moments of the paper's actuator, so a controller can command joint terms.
"""

import ast
import dataclasses
import importlib
import importlib.util
from pathlib import Path

import numpy as np
from pydrake.common.containers import namedview

from biped_drake.config import ConfigError
from biped_drake.passive import PassiveParams, mean_passive_moment

# Shipped controllers by short name (biped_drake/controllers/).
SHIPPED = {"balance": "biped_drake.controllers.balance.system:make",
           "stride": "biped_drake.controllers.stride.system:make",
           "linear_policy": "biped_drake.controllers.linear_policy:make",
           "gym_policy": "biped_drake.controllers.gym_policy:make",
           "simbicon": "biped_drake.controllers.simbicon.system:make"}

# Optional controller inputs -> what the builder connects to them.
CONTROLLER_INPUTS = {
    "state": "the plant's [q; v] (StateView names its entries), as sensed: controller.sensor_delay and _noise",
    "feedforward_activation": "the open-loop schedule's activation (ActivationView names it)",
    "schedule_phase": "the schedule's phase: the right leg's fraction of the pattern's cycle, [0, 1)",
    "body_poses": "the sensed state's body poses (abstract: a list of RigidTransform, by BodyIndex)",
    "body_spatial_velocities": "the sensed state's body spatial velocities (abstract: a list of SpatialVelocity)",
    "center_of_mass": "the sensed state's whole-body centre of mass, world: position (m), then velocity (m/s)",
    "contact": "GaitPhaseEstimator: each foot in contact (1) or not (0), right then left",
    "phase": "GaitPhaseEstimator: % of each leg's current cycle",
    "heel_strikes": "GaitPhaseEstimator: heel strikes counted per leg",
    "last_heel_strike_time": "GaitPhaseEstimator: s",
    "last_toe_off_time": "GaitPhaseEstimator: s",
    "stride_length": "GaitPhaseEstimator: each leg's last stride, m",
    "step_length": "GaitPhaseEstimator: each leg's last step, m",
    "cycle_time": "GaitPhaseEstimator: each leg's last cycle time, s",
}


def state_view(plant):
    """A namedview class over the plant's [q; v], by the plant's own coordinate names
    (`right_knee_q`, `right_knee_w`, `pelvis_z`, `pelvis_vx`, ...):

        StateView = state_view(plant)
        x = StateView(state_port.Eval(context))
        x.right_knee_q, x.pelvis_vx
    """
    names = plant.GetPositionNames(add_model_instance_prefix=False) + plant.GetVelocityNames(
        add_model_instance_prefix=False)
    return namedview("StateView", names)


def activation_view(joint_names):
    """A namedview class over an activation vector: `right_knee_flexor`, ..., then
    `right_knee_extensor`, ... in `joint_names` order (diagram.actuated_joints)."""
    return namedview("ActivationView", [f"{j}_flexor" for j in joint_names] + [f"{j}_extensor" for j in joint_names])


@dataclasses.dataclass(frozen=True)
class EquilibriumPoint:
    flexor_moment: np.ndarray  # N·m
    extensor_moment: np.ndarray  # N·m
    clamped: np.ndarray  # bool: the stiffness was too low to hold the set-point; a moment was cut to 0


def equilibrium_point_moments(*, theta_ref, stiffness, flexor_c, extensor_c, passive: PassiveParams):
    """The flexor and extensor moments that set each joint's stiffness to `stiffness`
    (N·m/rad) and its reference angle to `theta_ref` (rad), from

        M_f - M_e = -P_mean(θ_ref),   c_f·M_f + c_e·M_e = K,   M_f, M_e >= 0.

    Where K is too low for the net moment the set-point needs (K < c·|M_net| on the
    loaded side), the negative moment is clamped to 0 and `clamped` says so: the
    actuator then pulls toward a set-point short of θ_ref.
    """
    theta_ref, stiffness = np.asarray(theta_ref, float), np.asarray(stiffness, float)
    if np.any(stiffness < 0) or not np.all(np.isfinite(stiffness)):
        raise ValueError(f"stiffness must be finite and >= 0 N·m/rad, got {stiffness}")
    m_net = -mean_passive_moment(theta_ref, passive)
    total = flexor_c + extensor_c
    m_f = (stiffness + extensor_c * m_net) / total
    m_e = (stiffness - flexor_c * m_net) / total
    clamped = (m_f < 0) | (m_e < 0)
    return EquilibriumPoint(np.maximum(m_f, 0.0), np.maximum(m_e, 0.0), clamped)


FACTORY_MARK = "__biped_drake_controller_factory__"
POLICY_MARK = "__biped_drake_gym_policy__"


@dataclasses.dataclass(frozen=True)
class _Marked:
    """A kind of callable that a name in a file may reach, and how errors say it."""

    noun: str  # the name's kind in errors: controller 'module:function'
    what: str  # what the callable is
    decorator: str  # the mark, a function of this module
    attribute: str  # what the mark sets on the callable


_FACTORY = _Marked("controller", "a controller factory", "controller_factory", FACTORY_MARK)
_POLICY = _Marked("policy", "a Gym policy", "gym_policy", POLICY_MARK)
_UNMARKED = "{kind.noun} {name!r}: {where} is not {kind.what}; mark it with @biped_drake.control.{kind.decorator}"


PARAMS_MARK = "__biped_drake_controller_params__"


def controller_factory(function=None, *, params=None):
    """Marks `function` (or a class) as a controller factory, which `controller.factory`
    may then name as "package.module:function". A name reaches code from a YAML file, so
    only marked factories are called, never any other function of any module.

    params: the dataclass of the factory's keyword arguments. With it, `controller.params`
    loads typed, as the rest of the scenario does (a misspelled key or a wrong type names
    its file and line), and every param's default is known (so `sweep --parameter
    controller.params.NAME` and `--set` reach a param the YAML leaves out):

        @controller_factory(params=MyParams)
        def make(walker, **params): ...
    """
    if params is not None:
        if not dataclasses.is_dataclass(params):
            raise TypeError(f"controller_factory(params={params!r}): params must be a dataclass")
        postponed = [f.name for f in dataclasses.fields(params) if isinstance(f.type, str)]
        if postponed:  # Drake's typed YAML reads the types themselves
            raise TypeError(f"controller_factory(params={getattr(params, '__name__', repr(params))}): its fields' "
                            f"types are strings ({', '.join(postponed)}): drop `from __future__ import annotations` "
                            "from its module")
        try:
            params()
        except TypeError as e:
            raise TypeError(f"controller_factory(params={params!r}): a params dataclass needs a default for every "
                            f"field ({e})") from None

    def mark(f):
        setattr(f, FACTORY_MARK, True)
        setattr(f, PARAMS_MARK, params)
        return f

    return mark if function is None else mark(function)


def params_schema(name):
    """The params dataclass of the factory named `name`, or None if it declares none."""
    return getattr(resolve_factory(name), PARAMS_MARK, None)


CONTROL_MODULE = "biped_drake.control"


def _source_marks(tree, function_name, decorator):
    """How the module's syntax tree defines `function_name` at its top level: "marked"
    (decorated with, or assigned from, this module's `decorator`), "unmarked", "imported"
    (by name from another module) or None. A mark counts only as the module binds it at
    that point: imported from biped_drake.control (by name, or as an attribute of the
    module imported under any name), not a function of the same name of its own."""
    marks, modules, roots = set(), set(), set()  # names bound to the mark, to biped_drake.control, to biped_drake

    def bind(names, kind=None):
        for name in names:
            for bound in (marks, modules, roots):
                bound.discard(name)
            if kind is not None:
                kind.add(name)

    def is_control(node):
        if isinstance(node, ast.Name):
            return node.id in modules
        return (isinstance(node, ast.Attribute) and node.attr == control_name and isinstance(node.value, ast.Name)
                and node.value.id in roots)

    def is_mark(node):
        while isinstance(node, ast.Call):  # controller_factory(...)(f), controller_factory(params=P)
            node = node.func
        return (isinstance(node, ast.Name) and node.id in marks) or (
            isinstance(node, ast.Attribute) and node.attr == decorator and is_control(node.value))

    # Any other binding at the module's level (a tuple or annotated assignment, a for, a
    # with, an import under an if) of the name or of a mark's: too clever to read, refused.
    simple = (ast.Import, ast.ImportFrom, ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)
    other = set()
    for node in tree.body:
        if isinstance(node, simple) or (isinstance(node, ast.Assign)
                                        and all(isinstance(t, ast.Name) for t in node.targets)):
            continue
        stack = [node]
        while stack:
            n = stack.pop()
            if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Store):
                other.add(n.id)
            elif isinstance(n, (ast.Import, ast.ImportFrom)):
                other.update((a.asname or a.name).split(".")[0] for a in n.names)
            elif isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                other.add(n.name)  # a def under an if: its body is a scope of its own
                continue
            if not isinstance(n, ast.Lambda):
                stack.extend(ast.iter_child_nodes(n))
    control_package, _, control_name = CONTROL_MODULE.rpartition(".")
    if other & {function_name, decorator, control_name, control_package}:
        return "unmarked"

    found = None
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            if node.name == function_name:
                found = "marked" if any(is_mark(d) for d in node.decorator_list) else "unmarked"
            bind([node.name])
        elif isinstance(node, ast.Assign):
            targets = [t.id for t in node.targets if isinstance(t, ast.Name)]
            if function_name in targets:
                found = "marked" if isinstance(node.value, ast.Call) and is_mark(node.value) else "unmarked"
            bind(targets)
        elif isinstance(node, ast.ImportFrom):
            for a in node.names:
                name = a.asname or a.name
                if name == function_name:
                    found = "imported"
                if node.level == 0 and node.module == CONTROL_MODULE and a.name == decorator:
                    bind([name], marks)
                elif node.level == 0 and node.module == control_package and a.name == control_name:
                    bind([name], modules)
                else:
                    bind([name])
        elif isinstance(node, ast.Import):
            for a in node.names:
                if a.asname:
                    bind([a.asname], modules if a.name == CONTROL_MODULE else None)
                else:  # import biped_drake.control binds biped_drake
                    root = a.name.split(".")[0]
                    bind([root], roots if root == control_package else None)
    return found


def _check_source(name, module_name, function_name, kind=_FACTORY):
    """Reads the module's source before importing it, so that a module whose factory (or
    policy) is not marked never runs: its import side effects included. (A dotted module's
    parent packages are imported to find it.)"""
    try:
        spec = importlib.util.find_spec(module_name)
    except Exception as e:  # a parent package that fails to import
        raise ConfigError(f"{kind.noun} {name!r}: cannot import {module_name!r} ({type(e).__name__}: {e})") from None
    if spec is None:
        raise ConfigError(f"{kind.noun} {name!r}: cannot import {module_name!r} (no module of that name on the "
                          "Python path)")
    source = None
    try:
        if spec.origin and spec.origin.endswith(".py"):
            source = Path(spec.origin).read_text()
        elif hasattr(spec.loader, "get_source"):
            source = spec.loader.get_source(module_name)
    except (ImportError, OSError, UnicodeDecodeError):
        pass
    if source is None:
        raise ConfigError(f"{kind.noun} {name!r}: {module_name} has no Python source to hold {kind.what}")
    try:
        tree = ast.parse(source, filename=spec.origin or module_name)
    except SyntaxError as e:
        raise ConfigError(f"{kind.noun} {name!r}: {e.filename}:{e.lineno}: {e.msg}") from None
    found = _source_marks(tree, function_name, kind.decorator)
    if found is None:
        raise ConfigError(f"{kind.noun} {name!r}: {module_name} defines no function {function_name!r} ({kind.what} "
                          f"is a function marked @biped_drake.control.{kind.decorator})")
    if found == "unmarked":
        raise ConfigError(_UNMARKED.format(kind=kind, name=name, where=f"{module_name}.{function_name}"))
    if found == "imported":  # its mark cannot be read without running another module
        raise ConfigError(f"{kind.noun} {name!r}: {module_name} imports {function_name!r} from another module; name "
                          "the module that defines it")


def _import_marked(name, kind):
    """The callable that `name` ("package.module:function") names, its source checked for
    `kind`'s mark before its module is imported, and the mark checked after."""
    module_name, _, function_name = name.partition(":")
    _check_source(name, module_name, function_name, kind)
    try:
        module = importlib.import_module(module_name)
    except Exception as e:  # a SyntaxError, or anything the module raises as it imports
        first = str(e).strip().splitlines()
        raise ConfigError(f"{kind.noun} {name!r}: importing {module_name!r} failed: {type(e).__name__}"
                          + (f": {first[0]}" if first else "")) from None
    function = getattr(module, function_name, None)
    if not callable(function):
        raise ConfigError(f"{kind.noun} {name!r}: {module_name} has no function {function_name!r}")
    if not getattr(function, kind.attribute, False):
        raise ConfigError(_UNMARKED.format(kind=kind, name=name, where=f"{module_name}.{function_name}"))
    return function


def resolve_factory(name):
    """The factory named `name`: a shipped short name or "package.module:function", which
    must be marked with `controller_factory`."""
    if name in SHIPPED:
        name = SHIPPED[name]
    module_name, sep, function_name = name.partition(":")
    if not sep or not module_name or not function_name:
        known = ", ".join(sorted(SHIPPED)) or "none"
        raise ConfigError(f"controller {name!r}: give package.module:function or a shipped name ({known})")
    return _import_marked(name, _FACTORY)


def gym_policy(policy):
    """Marks `policy`, a callable observation -> action (np.ndarray each, as the Gym
    environment's), as one that the `gym_policy` controller may name in YAML
    (`params: {policy: "package.module:function"}`). As for factories, only marked
    callables are called, and the module's source is read for the mark before it is
    imported. Mark a function, or assign a callable object: `policy = gym_policy(Policy())`."""
    try:
        setattr(policy, POLICY_MARK, True)
    except AttributeError:  # a bound method (model.predict) takes no attribute
        raise TypeError(f"gym_policy cannot mark {policy!r}: mark a function that calls it") from None
    return policy


def resolve_policy(name):
    """The policy that `name` ("package.module:function") names, marked with `gym_policy`."""
    module_name, sep, function_name = name.partition(":")
    if not sep or not module_name or not function_name:
        raise ConfigError(f"policy {name!r}: give package.module:function, a callable marked "
                          "@biped_drake.control.gym_policy")
    policy = _import_marked(name, _POLICY)
    if isinstance(policy, type):  # calling it would make an instance, not an action
        raise ConfigError(f"policy {name!r}: {module_name}.{function_name} is a class; mark a function or an "
                          "instance (policy = gym_policy(MyPolicy()))")
    return policy


def build_controller(controller, walker):
    """The controller System from a System, a factory(walker), or None (the scenario's
    `controller` section, its params as keyword arguments; None if it names no factory)."""
    from pydrake.systems.framework import System

    if isinstance(controller, System):
        return controller
    params = {}
    if controller is None:
        spec = walker.scenario.controller
        if not spec.factory:
            return None
        controller, params = resolve_factory(spec.factory), spec.params
    name = getattr(controller, "__name__", repr(controller))
    try:
        system = controller(walker, **params)
    except (ConfigError, KeyboardInterrupt):
        raise
    except (Exception, SystemExit) as e:  # a factory that exits is a factory that failed
        first = str(e).strip().splitlines()
        raise ConfigError(f"controller factory {name} failed: {type(e).__name__}: {first[0] if first else ''}"
                          ) from None
    if not isinstance(system, System):
        raise ConfigError(f"controller factory {name} returned {type(system).__name__}, not a Drake System")
    return system


def check_ports(controller, sizes, exported=()):
    """Raises ConfigError for a controller input the builder does not know, or any port
    of the wrong size or kind. `sizes`: {port name: size, or None for an abstract port} of
    `activation` and every known input. `exported`: names of the controller's ports that
    become the diagram's own, of any size (each must be one of its inputs or outputs)."""
    from pydrake.systems.framework import PortDataType

    if not controller.HasOutputPort("activation"):
        raise ConfigError("controller has no output port 'activation'")
    for name in exported:
        if not (controller.HasInputPort(name) or controller.HasOutputPort(name)):
            raise ConfigError(f"controller has no port {name!r} to export")
    ports = [controller.GetOutputPort("activation")]
    if controller.HasOutputPort("schedule_phase"):
        ports.append(controller.GetOutputPort("schedule_phase"))
    ports += [controller.get_input_port(i) for i in range(controller.num_input_ports())
              if controller.get_input_port(i).get_name() not in exported]
    sizes = {**sizes, "schedule_phase": 1}
    for port in ports:
        name = port.get_name()
        if name not in sizes:
            raise ConfigError(f"controller input {name!r} is not one the builder connects; known: "
                              f"{', '.join(CONTROLLER_INPUTS)}")
        abstract = port.get_data_type() == PortDataType.kAbstractValued
        if sizes[name] is None or abstract:
            if not (sizes[name] is None and abstract):
                kind = "an abstract (AbstractValue) port" if sizes[name] is None else f"a vector of {sizes[name]}"
                raise ConfigError(f"controller port {name!r} must be {kind}")
        elif port.size() != sizes[name]:
            raise ConfigError(f"controller port {name!r} has {port.size()} entries, needs {sizes[name]}")
