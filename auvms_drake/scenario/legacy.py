"""Scenario files of auvms-drake 0.1: the 3-D ones load as they did, the planar ones name the new keys.

Release 0.1 had two schemas. A 3-D file (`kind: vehicle3d`) took the BlueROV2 Heavy + arm as
its defaults; such a file loads as before: `translate` makes it `extends:
bluerov2_heavy_alpha` (the shipped scenario holds exactly those defaults), renames the
current's tags (!ConstantCurrent3D, !GaussMarkovCurrent3D), `model.joint_effort_limits`
(joints.motors.max_torque) and turns its one `disturbance` into the `disturbances` list.
A planar file (no `kind`, or `kind: planar`) took the paper's AUVMS; its keys have new
places and shapes, so it is refused at its first old key with one line that names the new
key (`new_name`), and docs/scenarios.md shows the translation (start it with `extends:
paper`). Nothing loads with a silently changed meaning.
"""

from __future__ import annotations

import copy

from auvms_drake.errors import ScenarioError

# Keys of the planar schema of 0.1 ('[]': any list index) -> where their content is now.
_PLANAR = {
    "kind": "gone: a planar scenario of 0.1 is written over the paper's, starting with 'extends: paper'",
    "control_period": "now 'controller.period'",
    "drag": "now the hull's and links' water.bodies entries (!Coefficients linear_damping, quadratic_damping; see paper.yaml)",
    "added_mass": "now the added_mass of the water.bodies entries (see paper.yaml)",
    "joint_motors": "now 'joints.motors' (max_torque, time_constant)",
    "joint_friction": "now 'joints.friction'",
    "disturbance": "now 'disturbances', a list of !Wrench and !JointTorques entries (see paper.yaml)",
    "thrusters.max_thrust": "now each 'thrusters.units[i].max_forward' and 'max_reverse'",
    "thrusters.time_constant": "now each 'thrusters.units[i].time_constant'",
    "thrusters.units[].position_B": "now 'thrusters.units[i].p_BoT_B' (3 values) with 'body'",
    "thrusters.units[].direction_deg": "now 'thrusters.units[i].axis_B', a direction in B",
    "initial.end_effector_W": "now 'initial.p_WT' (3 values)",
    "initial.psi": "now 'initial.rpy_WB' (its yaw)",
    "initial.th1": "now 'initial.joint_positions'",
    "initial.th2": "now 'initial.joint_positions'",
    "initial.v": "now 'initial.twist_B' and 'initial.joint_velocities'",
    "open_loop.body_wrench_B": "now 'open_loop.wrench_B' (6 values: X, Y, Z, K, M, N)",
    "controller.null_space": "now 'controller.posture' (attitude_kp/kd/ki, joint_kp/kd/ki)",
    "controller.trajectory.segments[].to": None,  # a 0.1 planar segment: see _SEGMENT
    "sensors.time_constant_q": None,
}
_SEGMENT = "the planar path's segments are now 'controller.trajectory.segments' of kind step, arc, hold or spline (see paper.yaml)"
# Keys of the 3-D schema of 0.1 that moved.
_VEHICLE3D = {"model.joint_effort_limits": "now 'joints.motors.max_torque'"}
_TAGS = {"!ConstantCurrent3D": "!ConstantCurrent", "!GaussMarkovCurrent3D": "!GaussMarkovCurrent"}


def new_name(plain_key: str) -> str | None:
    """Where an unknown key of an earlier release lives now (None: not such a key). The key
    is in check_keys_and_types' form, list indices as '[]'."""
    if plain_key in _VEHICLE3D:
        return f"auvms-drake 0.1's 3-D key: {_VEHICLE3D[plain_key]}"
    if plain_key.startswith("controller.trajectory.segments[]") or plain_key == "controller.trajectory.start_W":
        return f"auvms-drake 0.1's planar path: {_SEGMENT}"
    text = _PLANAR.get(plain_key)
    if text is None:
        return None
    return f"auvms-drake 0.1's planar key: {text}"


def _wrench_entry(old: dict) -> list:
    """disturbance: {frame, body, p_BoQ_B, wrench} of 0.1 (defaults: world, bluerov2, 0, the
    study's push) as the disturbances list."""
    frame = old.get("frame", "world")
    if frame == "none":
        return []
    entry = {"_tag": "!Wrench", "body": old.get("body", "bluerov2"), "p_BoQ_B": old.get("p_BoQ_B", [0.0, 0.0, 0.0]),
             "frame": frame, "wrench": old.get("wrench", [2.0, 1.0, 0.0, 0.0, 0.0, 0.05])}
    return [entry]


def _retag(node):
    if isinstance(node, dict):
        if node.get("_tag") in _TAGS:
            node["_tag"] = _TAGS[node["_tag"]]
        for value in node.values():
            _retag(value)
    elif isinstance(node, list):
        for value in node:
            _retag(value)


def translate(data: dict, source: str) -> dict:
    """Raw YAML data of any release as this release's (module docstring)."""
    if "kind" not in data:
        return data
    kind = data["kind"]
    if kind == "planar":
        raise ScenarioError(f"{source}: scenario key 'kind' = 'planar' (auvms-drake 0.1's planar schema): {_PLANAR['kind']}")
    if kind != "vehicle3d":
        raise ScenarioError(f"{source}: scenario key 'kind' = {kind!r}: auvms-drake 0.1 knew 'planar' and 'vehicle3d'; "
                            "this release has one schema and no 'kind'")
    data = copy.deepcopy(data)
    del data["kind"]
    if "extends" in data:
        raise ScenarioError(f"{source}: a 0.1 file ('kind: vehicle3d') cannot also have 'extends'")
    data["extends"] = "bluerov2_heavy_alpha"
    current = data.get("current")
    if isinstance(current, dict) and "_tag" not in current:
        # 0.1's 3-D current was Union[GaussMarkovCurrent3D, ConstantCurrent3D]: untagged (as its
        # own dumps wrote the default) meant the Gauss-Markov one; this release's first option is
        # the constant current.
        current["_tag"] = "!GaussMarkovCurrent3D"
    _retag(data)
    model = data.get("model")
    if isinstance(model, dict) and "joint_effort_limits" in model:
        data.setdefault("joints", {}).setdefault("motors", {})["max_torque"] = model.pop("joint_effort_limits")
    if "disturbance" in data:
        old = data.pop("disturbance")
        if not isinstance(old, dict):
            raise ScenarioError(f"{source}: scenario key 'disturbance' = {old!r}: expected a mapping (auvms-drake 0.1's 3-D key)")
        data["disturbances"] = _wrench_entry(old)
    return data


__all__ = ["translate", "new_name"]
