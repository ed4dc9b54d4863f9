"""Loading, overriding, checking and printing scenarios.

Bad input must give one line that names the key and the value, never a traceback. pydrake's
`yaml_load_typed` does the conversion; before it, `_check_keys_and_types` walks the raw YAML
against the schema so an unknown key or a wrong type is reported with its full dotted path
(and a close match for a typo); after it, `validate` checks ranges, sizes and finiteness.
"""

from __future__ import annotations

import copy
import dataclasses as dc
import difflib
import math
import pathlib
import typing

from pydrake.common.yaml import yaml_dump, yaml_dump_typed, yaml_load_data, yaml_load_typed

from auvms_drake.scenario import Scenario

BUILTIN_DIR = pathlib.Path(__file__).parent / "scenarios"


class ScenarioError(ValueError):
    """A scenario that cannot be run; the message is one line naming key and value."""


# ---------------------------------------------------------------- schema walking
def _fields(schema) -> dict[str, typing.Any]:
    """name -> type of a dataclass or of a pydrake config struct (which has __fields__)."""
    if dc.is_dataclass(schema):
        hints = typing.get_type_hints(schema)
        return {f.name: hints[f.name] for f in dc.fields(schema)}
    return {f.name: f.type for f in getattr(schema, "__fields__", ())}


def _is_struct(schema) -> bool:
    return dc.is_dataclass(schema) or hasattr(schema, "__fields__")


def _union_options(tp):
    return typing.get_args(tp) if typing.get_origin(tp) is typing.Union else ()


def _type_name(tp) -> str:
    return getattr(tp, "__name__", str(tp))


def _check_value(path: str, tp, value, sizes=None):
    """Raises ScenarioError if `value` (raw YAML data) does not fit type `tp`; returns the
    value to load, which differs from `value` only where a scalar was broadcast.
    sizes: the fixed list sizes of the schema being checked (default: the planar `_SIZES`)."""
    options = _union_options(tp)
    if options:
        tag = value.get("_tag") if isinstance(value, dict) else None
        if tag is None:
            chosen = options[0]
        else:
            by_name = {o.__name__: o for o in options}
            chosen = by_name.get(tag.lstrip("!"))
            if chosen is None:
                raise ScenarioError(
                    f"scenario key '{path}': unknown type tag {tag}; choose one of "
                    + ", ".join("!" + n for n in by_name)
                )
        return _check_value(path, chosen, value, sizes)
    if _is_struct(tp):
        if not isinstance(value, dict):
            raise ScenarioError(f"scenario key '{path}' = {value!r}: expected a mapping of {_type_name(tp)} fields")
        _check_keys_and_types(tp, value, path, sizes)
        return value
    origin = typing.get_origin(tp)
    if origin in (list, typing.List):
        (item_tp,) = typing.get_args(tp)
        if not isinstance(value, list):
            value = _broadcast(path, item_tp, value, sizes)
        for i, item in enumerate(value):
            value[i] = _check_value(f"{path}[{i}]", item_tp, item, sizes)
        return value
    ok = {
        # PyYAML reads 1e-12 (no dot) as a string; yaml_load_typed converts it with float().
        float: (isinstance(value, (int, float)) and not isinstance(value, bool)) or _is_float_text(value),
        int: isinstance(value, int) and not isinstance(value, bool),
        bool: isinstance(value, bool),
        str: isinstance(value, str),
    }.get(tp, True)
    if not ok:
        raise ScenarioError(f"scenario key '{path}' = {value!r}: expected {_type_name(tp)}")
    return value


def _broadcast(path: str, item_tp, value, sizes=None) -> list:
    """The one rule for a scalar given to a list-valued key (YAML file, --set, --param):
    a number given to a fixed-size list of numbers (`_SIZES`) fills every entry, so
    `controller.Kc: 20` is Kc = [20, 20]; the entries are then range-checked like any
    list (`validate`). Any other scalar for a list is an error naming the key."""
    size = (_SIZES if sizes is None else sizes).get(path)
    if size is None or item_tp not in (float, int):
        raise ScenarioError(f"scenario key '{path}' = {value!r}: expected a list")
    is_number = isinstance(value, (int, float)) and not isinstance(value, bool)
    if not (is_number and (item_tp is float or isinstance(value, int))) and not (item_tp is float and _is_float_text(value)):
        raise ScenarioError(
            f"scenario key '{path}' = {value!r}: expected a list of {size} numbers, or one number for every entry"
        )
    return [value] * size


def broadcast_value(key: str, value, schema=Scenario, task=None):
    """`value` as `--set`/a YAML file would load it for `key` of `schema` (the planar
    Scenario or a VehicleScenario, whose controller.task is `task`): a number given to a
    fixed-size list of numbers becomes that list (see `_broadcast`); anything else as is."""
    is_number = isinstance(value, (int, float)) and not isinstance(value, bool)
    sizes = _sizes_for(schema, task)
    if key in sizes and is_number and _item_type(key, schema) in (float, int):
        return [value] * sizes[key]
    return value  # loaded as given: a wrong one gets the same message as from --set


def _item_type(key: str, schema=None):
    """The entry type of the list-valued scenario key `key` (None if it is not one)."""
    tp = Scenario if schema is None else schema
    for part in key.split("."):
        options = _union_options(tp) or (tp,)
        tp = next((_fields(o)[part] for o in options if _is_struct(o) and part in _fields(o)), None)
        if tp is None:
            return None
    if typing.get_origin(tp) not in (list, typing.List):
        return None
    return typing.get_args(tp)[0]


def _is_float_text(value) -> bool:
    if not isinstance(value, str):
        return False
    try:
        float(value)
    except ValueError:
        return False
    return True


def _check_keys_and_types(schema, data: dict, prefix: str = "", sizes=None):
    fields = _fields(schema)
    for key, value in data.items():
        if key == "_tag":
            continue
        path = f"{prefix}.{key}" if prefix else key
        if key not in fields:
            close = difflib.get_close_matches(key, fields, n=1)
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise ScenarioError(f"unknown scenario key '{path}'{hint}")
        data[key] = _check_value(path, fields[key], value, sizes)


# ---------------------------------------------------------------- loading
def builtin_names() -> list[str]:
    return sorted(p.stem for p in BUILTIN_DIR.glob("*.yaml"))


# The `kind:` key at a file's top level picks the schema: absent or "planar", the paper's
# planar AUVMS (auvms_drake.scenario.Scenario, which has no such field); "vehicle3d", a 3-D
# vehicle on any MultibodyPlant (auvms_drake.vehicle.scenario.VehicleScenario). docs/vehicles.md.
KINDS = ("planar", "vehicle3d")


def _defaults_for_kind(data: dict, source: str):
    """The default scenario of the schema `data`'s `kind` names (a planar `kind` is removed)."""
    kind = data.get("kind", "planar")
    if kind == "planar":
        data.pop("kind", None)
        return Scenario()
    if kind == "vehicle3d":
        from auvms_drake.vehicle.scenario import VehicleScenario

        return VehicleScenario()
    raise ScenarioError(f"{source}: scenario key 'kind' = {kind!r}: use one of {', '.join(KINDS)} (absent: planar)")


def _sizes_for(schema, task=None) -> dict:
    """Fixed list sizes of a schema's keys (the scalar-to-list rule and `validate`); for a
    vehicle scenario the controller's per-axis gains have one entry per axis of `task`."""
    if schema is Scenario:
        return _SIZES
    from auvms_drake.vehicle.scenario_checks import sizes_for_task

    return sizes_for_task(task)


def scenario_kind(scenario) -> str:
    """"planar" or "vehicle3d"."""
    return getattr(scenario, "kind", "planar")


def _load_text(text: str, defaults, source: str):
    """A scenario from YAML text over `defaults` (None: the defaults of the file's kind)."""
    try:
        data = yaml_load_data(data=text) if text.strip() else {}
    except Exception as e:  # the YAML parser's own message is multi-line
        problem = getattr(e, "problem", None) or " ".join(str(e).split())
        mark = getattr(e, "problem_mark", None)
        where = f" at column {mark.column + 1}" if mark is not None else ""
        raise ScenarioError(f"{source}: not valid YAML{where}: {problem}") from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ScenarioError(f"{source}: the top level must be a mapping of scenario fields")
    as_given = copy.deepcopy(data)
    if defaults is None:
        defaults = _defaults_for_kind(data, source)
    schema = type(defaults)
    given = data.get("controller")
    task = given.get("task") if isinstance(given, dict) and "task" in given else getattr(getattr(defaults, "controller", None), "task", None)
    _check_keys_and_types(schema, data, sizes=_sizes_for(schema, task))  # broadcasts scalars given to lists, in place
    if data != as_given:
        text = yaml_dump(data)  # union tags survive as _tag (yaml_load_data / yaml_dump)
    try:
        return yaml_load_typed(schema=schema, data=text, defaults=defaults)
    except Exception as e:
        raise ScenarioError(f"{source}: {' '.join(str(e).split())}") from None


def read_text_file(path, what: str = "scenario file") -> str:
    """The UTF-8 text of a file, or a one-line ScenarioError naming it: a folder, a file
    that cannot be read, or one that is not text (not UTF-8, or holding a NUL byte)."""
    path = pathlib.Path(path)
    if path.is_dir():
        raise ScenarioError(f"{what} '{path}' is a folder, not a YAML file")
    try:
        data = path.read_bytes()
    except OSError as e:
        raise ScenarioError(f"{what} '{path}' cannot be read: {e.strerror or type(e).__name__}") from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise ScenarioError(
            f"{what} '{path}' is not a text file: byte 0x{data[e.start]:02x} at offset {e.start} is not UTF-8"
        ) from None
    if "\x00" in text:
        raise ScenarioError(f"{what} '{path}' is not a text file: a NUL byte at offset {data.index(0)}")
    return text


def load_scenario(name_or_path: str):
    """A built-in scenario by name, or a YAML file whose top level is Scenario's fields
    (or, with `kind: vehicle3d`, VehicleScenario's).

    Missing fields take the defaults of `Scenario()` (the paper's conditions), or of
    `VehicleScenario()` (the BlueROV2 Heavy + arm).
    """
    path = pathlib.Path(name_or_path)
    if name_or_path in builtin_names():
        path = BUILTIN_DIR / f"{name_or_path}.yaml"
    elif not path.exists():
        raise ScenarioError(
            f"scenario '{name_or_path}' is neither a built-in ({', '.join(builtin_names())}) nor a YAML file"
        )
    scenario = _load_text(read_text_file(path), None, str(path.name))
    validate(scenario)
    return scenario


def scenario_from_yaml(text: str, source: str = "scenario"):
    """A scenario from YAML text (as written by dump_scenario), validated."""
    scenario = _load_text(text, None, source)
    validate(scenario)
    return scenario


def _tag_for(scenario: Scenario, parts: list[str]) -> list[str]:
    """YAML tags to write before each path element that crosses a tagged union."""
    tags, node, schema = [], scenario, type(scenario)
    for part in parts:
        tp = _fields(schema).get(part)
        value = getattr(node, part, None)
        options = _union_options(tp) if tp is not None else ()
        tags.append(f"!{type(value).__name__} " if options else "")
        node, schema = value, type(value)
    return tags


def apply_overrides(scenario: Scenario, overrides: typing.Sequence[str]) -> Scenario:
    """Applies `key.sub=value` strings (value in YAML syntax) and re-validates."""
    for item in overrides:
        if "=" not in item:
            raise ScenarioError(f"--set '{item}': expected key=value")
        key, value = item.split("=", 1)
        parts = key.strip().split(".")
        if not all(parts):
            raise ScenarioError(f"--set '{item}': empty key")
        tags = _tag_for(scenario, parts)
        if value.strip().startswith("!"):
            tags[-1] = ""  # the value names its own union alternative
        # Nested flow mapping: {a: !Tag {b: value}}
        text = value.strip() or "''"
        for part, tag in zip(reversed(parts), reversed(tags)):
            text = f"{{{part}: {tag}{text}}}"
        scenario = _load_text(text, scenario, f"--set {key}")
    validate(scenario)
    return scenario


def dump_scenario(scenario: Scenario) -> str:
    return yaml_dump_typed(scenario)


# ---------------------------------------------------------------- validation
# Sizes of list-valued keys, and the lower bound each value must respect.
_SIZES = {
    "initial.end_effector_W": 2, "initial.v": 5,
    "current.velocity_W": 2, "current.mean_W": 2, "current.stddev": 2, "current.max_deviation": 2,
    "drag.link1": 3, "drag.link2": 3,
    "added_mass.hull": 3, "added_mass.link1": 3, "added_mass.link2": 3,
    "thrusters.units": 4,
    "joint_motors.max_torque": 2,
    "joint_friction.coulomb": 2, "joint_friction.viscous": 2,
    "sensors.time_constant_q": 5, "sensors.time_constant_v": 5,
    "sensors.noise_std_q": 5, "sensors.noise_std_v": 5,
    "disturbance.constant": 5, "disturbance.amplitude": 5,
    "open_loop.body_wrench_B": 3, "open_loop.joint_torques": 2,
    "controller.Kc": 2, "controller.Lambda": 2, "controller.Gamma": 2,
    "controller.fuzzy.Ke": 2, "controller.fuzzy.Kd": 2, "controller.fuzzy.K1": 2, "controller.fuzzy.K2": 2,
    "controller.lpid.KP": 2, "controller.lpid.KI": 2, "controller.lpid.KD": 2,
    "controller.nlpid.KP": 2, "controller.nlpid.KI": 2, "controller.nlpid.KD": 2,
    "controller.null_space.kp": 3, "controller.null_space.kd": 3, "controller.null_space.ki": 3,
    "controller.trajectory.start_W": 2,
}
_NONNEGATIVE = (
    "drag.", "added_mass.", "joint_friction.", "sensors.time_constant", "sensors.noise_std",
    "thrusters.time_constant", "joint_motors.time_constant", "current.stddev",
    "current.max_deviation", "disturbance.frequency_hz", "seed", "controller.Kc", "controller.Lambda",
    "controller.Gamma", "controller.fuzzy", "controller.lpid", "controller.nlpid", "controller.null_space",
    "controller.estimator.initial_range", "controller.estimator.s_coupling", "batch.workers",
)
_POSITIVE = (
    "duration", "control_period", "log_period", "current.time_constant", "current.sample_period",
    "thrusters.max_thrust", "joint_motors.max_torque", "joint_friction.smoothing_velocity",
    "sensors.sample_period", "simulator.max_step_size", "simulator.accuracy", "controller.uncertainty",
)
WATER_IMPLEMENTATIONS = ("planar_fast", "general", "fused")
_MAY_BE_INFINITE = ("current.max_deviation", "montecarlo.")
_SCHEMES = (
    "runge_kutta2", "runge_kutta3", "runge_kutta5", "radau1", "radau3", "implicit_euler",
    "semi_explicit_euler", "explicit_euler", "bogacki_shampine3", "velocity_implicit_euler",
)


def _leaves(obj, prefix=""):
    """(dotted path, value) of every scalar in the scenario tree."""
    if _is_struct(type(obj)):
        for name in _fields(type(obj)):
            yield from _leaves(getattr(obj, name), f"{prefix}.{name}" if prefix else name)
    elif isinstance(obj, list):
        for i, item in enumerate(obj):
            yield from _leaves(item, f"{prefix}[{i}]")
    else:
        yield prefix, obj


def _root(path: str) -> str:
    return path.split("[", 1)[0]


def validate(scenario: Scenario) -> None:
    """Raises ScenarioError naming the first key whose value cannot be run."""
    if not isinstance(scenario, Scenario):
        from auvms_drake.vehicle.scenario_checks import validate_vehicle_scenario

        return validate_vehicle_scenario(scenario)
    for path, value in _leaves(scenario):
        root = _root(path)
        if isinstance(value, float) and not isinstance(value, bool):
            if math.isnan(value) or (math.isinf(value) and not root.startswith(_MAY_BE_INFINITE)):
                raise ScenarioError(f"scenario key '{path}' = {value}: must be a finite number")
            if root.startswith(_POSITIVE) and not value > 0:
                raise ScenarioError(f"scenario key '{path}' = {value}: must be > 0")
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            if root.startswith(_NONNEGATIVE) and value < 0:
                raise ScenarioError(f"scenario key '{path}' = {value}: must be >= 0")
    for key, size in _SIZES.items():
        node = scenario
        for part in key.split("."):
            node = getattr(node, part, None)
        if node is None:
            continue  # a field of the other union alternative
        if len(node) != size:
            raise ScenarioError(f"scenario key '{key}' = {node}: expected {size} values, got {len(node)}")
    for i, unit in enumerate(scenario.thrusters.units):
        if len(unit.position_B) != 2:
            raise ScenarioError(f"scenario key 'thrusters.units[{i}].position_B' = {unit.position_B}: expected [x, y]")
    if scenario.sensors.dynamics_enabled:
        for key in ("time_constant_q", "time_constant_v"):
            for i, tc in enumerate(getattr(scenario.sensors, key)):
                if not tc > 0:
                    raise ScenarioError(
                        f"scenario key 'sensors.{key}[{i}]' = {tc}: must be > 0 while sensors.dynamics_enabled is true"
                    )
    if scenario.disturbance.frame not in ("world", "body", "end_effector"):
        raise ScenarioError(
            f"scenario key 'disturbance.frame' = '{scenario.disturbance.frame}': use 'world', 'body' or 'end_effector'"
        )
    if scenario.simulator.integration_scheme not in _SCHEMES:
        raise ScenarioError(
            f"scenario key 'simulator.integration_scheme' = '{scenario.simulator.integration_scheme}': "
            f"use one of {', '.join(_SCHEMES)}"
        )
    if scenario.controller.implementation not in ("blocks", "fused"):
        raise ScenarioError(
            f"scenario key 'controller.implementation' = '{scenario.controller.implementation}': use 'blocks' or 'fused'"
        )
    if scenario.controller.task_model not in ("planar", "general"):
        raise ScenarioError(
            f"scenario key 'controller.task_model' = '{scenario.controller.task_model}': use 'planar' or 'general'"
        )
    if scenario.controller.task_model == "general" and scenario.controller.implementation == "fused":
        raise ScenarioError(
            "scenario key 'controller.task_model' = 'general': the fused controller is the planar fast path; "
            "use controller.implementation = blocks with it"
        )
    if scenario.controller.task_model == "general" and scenario.controller.uncertainty_factors:
        raise ScenarioError(
            "scenario key 'controller.uncertainty_factors': the general task model takes one factor "
            "(controller.uncertainty), not the planar model's per-parameter factors"
        )
    if scenario.water.implementation not in WATER_IMPLEMENTATIONS:
        raise ScenarioError(
            f"scenario key 'water.implementation' = '{scenario.water.implementation}': "
            f"use one of {', '.join(WATER_IMPLEMENTATIONS)}"
        )
    _validate_montecarlo(scenario.montecarlo)
    if scenario.log_period > scenario.duration:
        raise ScenarioError(f"scenario key 'log_period' = {scenario.log_period}: longer than duration {scenario.duration}")


# Lower bounds a drawn value must respect (a model factor or a speed cannot be negative).
_DRAW_LOWER = {"uncertainty_factor": 0.0, "current_speed": 0.0, "disturbance_scale": 0.0}


def _validate_montecarlo(mc) -> None:
    if mc.runs < 1:
        raise ScenarioError(f"scenario key 'montecarlo.runs' = {mc.runs}: must be >= 1")
    for name in ("uncertainty_factor", "current_speed", "current_direction_deg", "disturbance_scale"):
        dist = getattr(mc, name)
        key = f"montecarlo.{name}"
        if dist.low > dist.high:
            raise ScenarioError(f"scenario key '{key}.low' = {dist.low}: above {key}.high = {dist.high}")
        if hasattr(dist, "std"):
            if not dist.std >= 0:
                raise ScenarioError(f"scenario key '{key}.std' = {dist.std}: must be >= 0")
            if not dist.low - 3 * dist.std <= dist.mean <= dist.high + 3 * dist.std:
                raise ScenarioError(f"scenario key '{key}.mean' = {dist.mean}: more than 3 std outside [low, high]")
        lower = _DRAW_LOWER.get(name)
        if lower is not None and not dist.low >= lower and not (hasattr(dist, "std") and dist.std == 0 and dist.mean >= lower):
            raise ScenarioError(f"scenario key '{key}.low' = {dist.low}: must be >= {lower:g} (a {name} below it is not physical)")
        if name == "uncertainty_factor" and not (dist.high > 0):
            raise ScenarioError(f"scenario key '{key}.high' = {dist.high}: must be > 0")
