"""Range, size and choice checks of a 3-D vehicle scenario (one-line ScenarioError each).

scenario_io checks keys and types against the schema before loading and calls
`validate_vehicle_scenario` after it, as it calls `validate` for a planar scenario. What
depends on the model (one torque per actuator, one thrust per thruster, body and frame
names) is checked where the plant is built (vehicle/simulation.py), with the same kind of
message.
"""

from __future__ import annotations

import math
import re

from auvms_drake.scenario_io import _SCHEMES, ScenarioError, _leaves, _validate_montecarlo
from auvms_drake.vehicle.scenario import KIND, TASK_AXES, Coefficients, VehicleScenario

# Fixed sizes of list-valued keys (a single number given to one fills it: docs/cli.md).
SIZES = {
    "initial.p_WBo": 3, "initial.rpy_WB": 3, "initial.twist_B": 6,
    "current.velocity_W": 3, "current.mean_W": 3, "current.stddev": 3, "current.max_deviation": 3,
    "disturbance.p_BoQ_B": 3, "disturbance.wrench": 6,
    "open_loop.wrench_B": 6,
    # the vehicle attitude's gains in the null-space posture (roll, pitch, yaw)
    **{f"controller.posture.{k}": 3 for k in ("attitude_kp", "attitude_kd", "attitude_ki")},
}
# The controller's per-task-axis gains: one value per axis of controller.task.
TASK_AXIS_KEYS = tuple(f"controller.{k}" for k in ("Kc", "Lambda", "Gamma", "fuzzy.Ke", "fuzzy.Kd", "fuzzy.K1", "fuzzy.K2",
                                                   "nlpid.KP", "nlpid.KI", "nlpid.KD", "lpid.KP", "lpid.KI", "lpid.KD"))


def sizes_for_task(task=None) -> dict:
    """SIZES and the per-task-axis keys sized for controller.task `task` (None or not a
    task name: the position task's 3), for the scalar-to-list rule (scenario_io._broadcast)."""
    m = len(TASK_AXES.get(task if isinstance(task, str) else "position", TASK_AXES["position"]))
    return {**SIZES, **{key: m for key in TASK_AXIS_KEYS}}


# Sizes of keys inside list entries (thrusters.units[i].p_BoT_B, water.bodies[i].p_BoC_B, ...).
_ENTRY_SIZES = {
    "p_BoT_B": 3, "axis_B": 3, "p_BoBc_B": 3, "p_BoBr_B": 3, "p_BoC_B": 3, "size": 3,
    "semi_axes": 3, "drag_coefficients": 3, "quadratic_damping": 6,
}
_POSITIVE = (
    "duration", "controller.period", "controller.uncertainty", "controller.fuzzy.integral_limit", "controller.nlpid.integral_limit",
    "controller.lpid.integral_limit", "controller.posture.integral_limit", "log_period", "water.density", "current.time_constant", "current.sample_period",
    "sensors.sample_period", "simulator.max_step_size", "simulator.accuracy",
    "max_forward", "max_reverse", "radius", "length", "size", "semi_axes",
)
_NONNEGATIVE = (
    "seed", "controller.Kc", "controller.Lambda", "controller.Gamma", "controller.fuzzy.", "controller.nlpid.", "controller.lpid.", "controller.posture.",
    "controller.estimator.initial_range", "controller.estimator.orientation_initial_range", "model.joint_effort_limits", "current.stddev", "current.max_deviation", "sensors.", "time_constant",
    "volume", "quadratic_damping", "drag_coefficient", "axial_drag_coefficient", "drag_coefficients",
)
_MAY_BE_INFINITE = ("current.max_deviation", "montecarlo.")
_CHOICES = {
    "disturbance.frame": ("world", "body", "none"),
    "open_loop.thruster_command": ("wrench", "thrust"),
    "water.implementation": ("separate", "fused"),
    "controller.implementation": ("blocks", "fused"),
    "controller.task": tuple(TASK_AXES),
}


def _field(path: str) -> str:
    """The last field name of a dotted path without indices: 'thrusters.units[0].p_BoT_B[1]' -> 'p_BoT_B'."""
    return re.sub(r"\[\d+\]", "", path).rsplit(".", 1)[-1]


def _root(path: str) -> str:
    return re.sub(r"\[\d+\]$", "", path)


def _matches(path: str, prefixes) -> bool:
    plain = re.sub(r"\[\d+\]", "", path)
    return plain.startswith(prefixes) or _field(path) in prefixes


def validate_vehicle_scenario(scenario: VehicleScenario) -> None:
    """Raises ScenarioError naming the first key whose value cannot be run."""
    if scenario.kind != KIND:
        raise ScenarioError(f"scenario key 'kind' = {scenario.kind!r}: a {KIND} scenario stays {KIND} (load another file instead)")
    for path, value in _leaves(scenario):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            continue
        root = _root(path)
        if isinstance(value, float):
            if math.isnan(value) or (math.isinf(value) and not root.startswith(_MAY_BE_INFINITE)):
                raise ScenarioError(f"scenario key '{path}' = {value}: must be a finite number")
            if _matches(root, _POSITIVE) and not value > 0:
                raise ScenarioError(f"scenario key '{path}' = {value}: must be > 0")
        if _matches(root, _NONNEGATIVE) and value < 0:
            raise ScenarioError(f"scenario key '{path}' = {value}: must be >= 0")
    for key, size in SIZES.items():
        node = scenario
        for part in key.split("."):
            node = getattr(node, part, None)
        if node is not None and len(node) != size:
            raise ScenarioError(f"scenario key '{key}' = {node}: expected {size} values, got {len(node)}")
    for key, allowed in _CHOICES.items():
        branch, name = key.split(".")
        value = getattr(getattr(scenario, branch), name)
        if value not in allowed:
            raise ScenarioError(f"scenario key '{key}' = {value!r}: use one of {', '.join(allowed)}")
    task = scenario.controller.task
    axes = ", ".join(TASK_AXES[task])
    m = len(TASK_AXES[task])
    hint = " (scenario bluerov2_pose lists them)" if task == "pose" else ""
    for key in TASK_AXIS_KEYS:
        node = scenario
        for part in key.split("."):
            node = getattr(node, part)
        if len(node) != m:
            raise ScenarioError(f"scenario key '{key}' = {node}: the {task} task has {m} axes ({axes}): give one value per axis{hint}")
    if scenario.simulator.integration_scheme not in _SCHEMES:
        raise ScenarioError(
            f"scenario key 'simulator.integration_scheme' = '{scenario.simulator.integration_scheme}': "
            f"use one of {', '.join(_SCHEMES)}"
        )
    if scenario.log_period > scenario.duration:
        raise ScenarioError(f"scenario key 'log_period' = {scenario.log_period}: longer than duration {scenario.duration}")
    if not scenario.model.file:
        raise ScenarioError("scenario key 'model.file' = '': give a URDF or SDF file or a package:// URL")
    if not scenario.model.vehicle_body:
        raise ScenarioError("scenario key 'model.vehicle_body' = '': name the model's floating vehicle body")
    if scenario.sensors.dynamics_enabled:
        for key in ("time_constant_q", "time_constant_v"):
            if not getattr(scenario.sensors, key) > 0:
                raise ScenarioError(
                    f"scenario key 'sensors.{key}' = {getattr(scenario.sensors, key)}: must be > 0 while sensors.dynamics_enabled is true"
                )
    _check_thrusters(scenario)
    _check_water_bodies(scenario)
    if scenario.controller.period > scenario.duration:
        raise ScenarioError(f"scenario key 'controller.period' = {scenario.controller.period}: longer than duration {scenario.duration}")
    _validate_montecarlo(scenario.montecarlo)


def _check_entry_sizes(prefix: str, entry) -> None:
    for name, size in _ENTRY_SIZES.items():
        value = getattr(entry, name, None)
        if value is not None and len(value) != size:
            raise ScenarioError(f"scenario key '{prefix}.{name}' = {value}: expected {size} values, got {len(value)}")


def _check_thrusters(scenario) -> None:
    units = scenario.thrusters.units
    if not units:
        raise ScenarioError("scenario key 'thrusters.units' = []: at least one thruster is needed")
    names = set()
    for i, unit in enumerate(units):
        key = f"thrusters.units[{i}]"
        if not unit.name or unit.name in names:
            why = "empty" if not unit.name else "used twice"
            raise ScenarioError(f"scenario key '{key}.name' = {unit.name!r}: a thruster name must be unique and non-empty ({why})")
        names.add(unit.name)
        if not unit.body:
            raise ScenarioError(f"scenario key '{key}.body' = '': name the body that carries the thruster")
        _check_entry_sizes(key, unit)
        if math.hypot(*unit.axis_B) < 1e-12:
            raise ScenarioError(f"scenario key '{key}.axis_B' = {unit.axis_B}: must be a nonzero direction")
    lags = [u.time_constant for u in units]
    if any(lags) and not all(T > 0 for T in lags):
        raise ScenarioError(f"scenario key 'thrusters.units[*].time_constant' = {lags}: all > 0 or all 0")
    command = scenario.open_loop
    if command.thruster_command == "thrust" and len(command.thrust) != len(units):
        raise ScenarioError(
            f"scenario key 'open_loop.thrust' = {command.thrust}: thruster_command 'thrust' needs one value per thruster "
            f"({len(units)}: {', '.join(u.name for u in units)})"
        )
    if command.thruster_command == "wrench" and len({u.body for u in units}) != 1:
        raise ScenarioError(
            "scenario key 'open_loop.thruster_command' = 'wrench': a body wrench is allocated over thrusters on one body; "
            f"these are on {sorted({u.body for u in units})} (use 'thrust')"
        )


def _check_water_bodies(scenario) -> None:
    for i, body in enumerate(scenario.water.bodies):
        key = f"water.bodies[{i}]"
        if not body.body:
            raise ScenarioError(f"scenario key '{key}.body' = '': name the model's body")
        _check_entry_sizes(key, body)
        if isinstance(body, Coefficients):
            for name in ("added_mass", "linear_damping"):
                value = getattr(body, name)
                if len(value) not in (6, 36):
                    raise ScenarioError(
                        f"scenario key '{key}.{name}' = {value}: expected 6 values (the diagonal) or 36 (6 x 6, row by row), "
                        f"got {len(value)}"
                    )
