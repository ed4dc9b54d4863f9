"""Which figures a run (or a Table 2's runs) gets: the same functions for every AUVMS, sized by
the task's axes and the plant's names in the series.

One run (`run_figures`), always: fig_vehicle_pose, fig_body_velocity, fig_actuators,
fig_path (the tool's, with the desired path in a closed loop), fig_joints (with an arm).
Closed loop also: fig_control_input (cf. the paper's Fig. 8), fig_error_norm (Fig. 9),
fig_axis_error, fig_task_space (Fig. 12), fig_estimator (the estimate against the true
lumped disturbance, when the series hold tau_dis). Several runs (`overlay_figures`):
overlay_error_norm, overlay_axis_error, overlay_control_input, overlay_actuators,
overlay_path, overlay_disturbance_estimate.
"""

from __future__ import annotations

import pathlib

from auvms_drake.report.path_figure import path_figure
from auvms_drake.report.plotting import save_figure
from auvms_drake.report.tracking_figures import (
    axis_error_figure, control_input_figure, error_norm_figure, estimator_error_figure, estimator_figure, task_space_figure,
)
from auvms_drake.report.vehicle_figures import actuators_figure, body_velocity_figure, joints_figure, pose_figure


def torque_limits(scenario):
    """The motors' torque limits of a scenario (None: none given)."""
    if scenario is None:
        return None
    return list(scenario.joints.motors.max_torque) or None


def _tool_path(series):
    """(desired, actual) of the tool point's axes for the path figure, or None without a tool."""
    if "ee_desired" in series:
        m = min(series["ee_desired"].shape[1], 3)
        return series["ee_desired"][:, :m], series["ee"][:, :m]
    if "p_WT" in series:
        dims = 2 if str(series.get("base_kind", "")) == "planar" else 3
        return series["p_WT"][:, :dims], series["p_WT"][:, :dims]
    return None


def run_figures(series, directory, label: str, title: str, scenario=None) -> list[pathlib.Path]:
    """Every figure of one run (module docstring) into `directory`; returns the paths.
    label: the controller (colour, legend); title: what the figures' titles name."""
    d = pathlib.Path(directory)
    limits = torque_limits(scenario)
    written = [
        save_figure(pose_figure(series, title), d / "fig_vehicle_pose.png"),
        save_figure(body_velocity_figure(series, title), d / "fig_body_velocity.png"),
    ]
    if "thrust" in series or "joint_torque" in series:
        written.append(save_figure(actuators_figure({label: series}, f"{title}: thrusts and joint torques", limits),
                                   d / "fig_actuators.png"))
    path = _tool_path(series)
    if path is not None:
        desired, actual = path
        written.append(save_figure(path_figure(series["t"], desired, {label: actual}, f"{title}: tool path (cf. the paper's Fig. 13)",
                                               vehicle=series["p_WBo"][:, :desired.shape[1]]), d / "fig_path.png"))
    if len(series.get("joint_q_names", [])):
        written.append(save_figure(joints_figure(series, title), d / "fig_joints.png"))
    if "ee_desired" in series:
        runs = {label: series}
        written += [
            save_figure(control_input_figure(runs, f"{title}: control input and its smoothness (cf. the paper's Fig. 8)"),
                        d / "fig_control_input.png"),
            save_figure(error_norm_figure(runs, f"{title}: norm of the task-space error (cf. the paper's Fig. 9)"),
                        d / "fig_error_norm.png"),
            save_figure(axis_error_figure(runs, f"{title}: task-space error per axis"), d / "fig_axis_error.png"),
            save_figure(task_space_figure(series, label, f"{title}: task-space coordinates and errors (cf. the paper's Fig. 12)"),
                        d / "fig_task_space.png"),
        ]
        if "tau_dis" in series:
            written.append(save_figure(estimator_figure(series, label, f"{title}: disturbance estimate against the true lumped disturbance"),
                                       d / "fig_estimator.png"))
    return written


def overlay_figures(runs: dict, directory, title: str, scenario=None) -> list[pathlib.Path]:
    """Error norm, per-axis error, control input and its roughness, actuators, path and
    (where series hold tau_dis) the estimator's error of several controllers."""
    d = pathlib.Path(directory)
    written = [
        save_figure(error_norm_figure(runs, f"{title}: norm of the task-space error (cf. Fig. 9)"), d / "overlay_error_norm.png"),
        save_figure(axis_error_figure(runs, f"{title}: task-space error per axis (cf. Fig. 12)"), d / "overlay_axis_error.png"),
        save_figure(control_input_figure(runs, f"{title}: control input and its smoothness (cf. Fig. 8)"),
                    d / "overlay_control_input.png"),
        save_figure(actuators_figure(runs, f"{title}: thrusts and joint torques", torque_limits(scenario)), d / "overlay_actuators.png"),
    ]
    first = next(iter(runs.values()))
    m = min(first["ee_desired"].shape[1], 3)
    written.append(save_figure(path_figure(first["t"], first["ee_desired"][:, :m], {n: s["ee"][:, :m] for n, s in runs.items()},
                                           f"{title}: tool paths (cf. Fig. 13)"), d / "overlay_path.png"))
    if any("tau_dis" in s for s in runs.values()):
        written.append(save_figure(estimator_error_figure(runs, f"{title}: disturbance estimator's error against the true lumped disturbance"),
                                   d / "overlay_disturbance_estimate.png"))
    return written


__all__ = ["run_figures", "overlay_figures"]
