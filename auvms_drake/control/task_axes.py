"""The task axes, defined once: their names, which a task has, and their units.

A position task moves the tool point p_WT along the world axes x, y, z (x, y on a planar
vehicle, whose tool stays in its plane); the pose task adds the tool frame's orientation
error rx, ry, rz (an SO(3) rotation vector in W, rad; docs/control.md 10.3). Tables,
figures, CSV columns and batch records take the names and units from here. No imports.
"""

AXIS_NAMES = ("x", "y", "z", "rx", "ry", "rz")
POSITION_AXES = {"floating": ("x", "y", "z"), "planar": ("x", "y")}


def task_axes(task: str, base_kind: str) -> tuple:
    """The axes of controller.task ("position" or "pose") on a base of kind "floating" or "planar"."""
    if task == "position":
        return POSITION_AXES[base_kind]
    if task == "pose" and base_kind == "floating":
        return AXIS_NAMES
    raise ValueError(f"no task axes for task {task!r} on a {base_kind} base")


def is_rotational(axis: str) -> bool:
    return axis.startswith("r")


def error_unit(axis: str) -> str:
    """The printed unit of an axis's error (x 1000): mm, or mrad on a rotational axis."""
    return "mrad" if is_rotational(axis) else "mm"


def force_unit(axis: str) -> str:
    """The unit of an axis's task force: N, or N m on a rotational axis."""
    return "N m" if is_rotational(axis) else "N"


def ordered(axes) -> tuple:
    """Axis names in the task's order (records read back from JSON may hold them sorted)."""
    return tuple(sorted(axes, key=lambda a: AXIS_NAMES.index(a) if a in AXIS_NAMES else len(AXIS_NAMES)))


__all__ = ["AXIS_NAMES", "POSITION_AXES", "task_axes", "is_rotational", "error_unit", "force_unit", "ordered"]
