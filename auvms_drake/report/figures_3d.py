"""Figures of a 3-D vehicle run (vehicle/simulation.py's series), sized from the series itself.

    fig_vehicle_pose.png      position of Bo in W and roll / pitch / yaw (from the quaternion)
    fig_body_velocity.png     u, v, w, p, q, r in B, with the current's components along B
    fig_joints.png            joint angles and applied joint torques against their limits
    fig_thrusts.png           each thruster's delivered thrust and command against its
                              forward (+) and reverse (-) limits
    fig_tool_path.png         the tool tip (and the vehicle) in three projections of W,
                              with the desired path in a closed loop
    closed loop also: fig_axis_error.png, fig_error_norm.png, fig_control_input.png and
    fig_estimator.png (the estimate against the true lumped disturbance):
    the planar run's figures, per task axis (report/figures.py)

Every array is read with its names (q_names, thruster_names, ...) from the series, so any
plant's run is drawn; nothing here knows the planar model. The series are the true state
(no sensor noise), drawn plainly.
"""

from __future__ import annotations

import math
import pathlib

import numpy as np

from auvms_drake.report.figures import LIMIT, save_figure  # (selects matplotlib's Agg backend)

import matplotlib.pyplot as plt  # noqa: E402

DEG = 180.0 / math.pi


def _names(series, key):
    return [str(s) for s in series.get(key, [])]


def _R_BW(q_vehicle):
    """R_BW per sample (N x 3 x 3) from the vehicle's [qw, qx, qy, qz] (normalized here)."""
    quat = q_vehicle / np.linalg.norm(q_vehicle, axis=1, keepdims=True)
    w, x, y, z = quat.T
    R_WB = np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], axis=-1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], axis=-1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], axis=-1),
    ], axis=1)
    return np.transpose(R_WB, (0, 2, 1))


def _vehicle_q(series):
    """The columns of q holding the vehicle's quaternion (the first '..._qw' name)."""
    names = _names(series, "q_names")
    start = next(i for i, n in enumerate(names) if n.endswith("_qw"))
    return series["q"][:, start:start + 4]


def _grid(ax):
    ax.grid(True, alpha=0.3)


def pose_figure(series, title):
    t = series["t"]
    fig, ax = plt.subplots(3, 2, figsize=(11, 7), sharex=True, layout="constrained")
    rpy = series["rpy_WB"].copy()
    rpy[:, 2] = np.unwrap(rpy[:, 2])  # yaw keeps turning; roll and pitch stay small
    for k, axis in enumerate("xyz"):
        ax[k, 0].plot(t, series["p_WBo"][:, k], color="tab:blue", lw=1.0)
        ax[k, 0].set_ylabel(f"{axis}_W (m)")
    for k, angle in enumerate(("roll", "pitch", "yaw (unwrapped)")):
        ax[k, 1].plot(t, DEG * rpy[:, k], color="tab:purple", lw=1.0)
        ax[k, 1].set_ylabel(f"{angle} (deg)")
    for a in ax.flat:
        _grid(a)
    for a in ax[-1]:
        a.set_xlabel("t (s)")
    fig.suptitle(f"{title}: position of the vehicle origin Bo in W (z up) and attitude R_WB = Rz(yaw) Ry(pitch) Rx(roll)")
    return fig


def body_velocity_figure(series, title):
    t = series["t"]
    nu = series["nu_B"]
    fig, ax = plt.subplots(3, 2, figsize=(11, 7), sharex=True, layout="constrained")
    current_B = None
    if "current" in series:
        current_B = np.einsum("nij,nj->ni", _R_BW(_vehicle_q(series)), series["current"])
    for k, name in enumerate("uvw"):
        ax[k, 0].plot(t, nu[:, k], color="tab:blue", lw=1.0, label="vehicle (through the ground)")
        if current_B is not None:
            ax[k, 0].plot(t, current_B[:, k], color="tab:cyan", lw=0.9, ls="--", label="current, along B")
        ax[k, 0].set_ylabel(f"{name} (m/s)")
    for k, name in enumerate("pqr"):
        ax[k, 1].plot(t, DEG * nu[:, 3 + k], color="tab:purple", lw=1.0)
        ax[k, 1].set_ylabel(f"{name} (deg/s)")
    for a in ax.flat:
        _grid(a)
    for a in ax[-1]:
        a.set_xlabel("t (s)")
    ax[0, 0].legend(loc="best", fontsize=8, frameon=False)
    fig.suptitle(f"{title}: body velocity nu_B = [u, v, w, p, q, r] in the vehicle frame B")
    return fig


def joints_figure(series, title, effort_limits=None):
    t = series["t"]
    q_names, joint_names = _names(series, "q_names"), _names(series, "joint_q_names")
    has_torque = "joint_torque" in series
    fig, ax = plt.subplots(2 if has_torque else 1, 1, figsize=(11, 7 if has_torque else 4), sharex=True,
                           layout="constrained", squeeze=False)
    ax = ax[:, 0]
    for name in joint_names:
        ax[0].plot(t, DEG * series["q"][:, q_names.index(name)], lw=1.0, label=name)
    ax[0].set_ylabel("joint angle (deg)")
    ax[0].legend(loc="upper left", bbox_to_anchor=(1.005, 1.0), frameon=False, fontsize=8)
    if has_torque:
        actuators = _names(series, "actuator_names")
        units = _names(series, "actuator_units")
        for i, name in enumerate(actuators):
            ax[1].plot(t, series["joint_torque"][:, i], lw=1.0, label=name)
        peak = float(np.max(np.abs(series["joint_torque"]))) if series["joint_torque"].size else 0.0
        limits = list(effort_limits or [])
        if limits and peak >= 0.2 * max(limits):
            for limit in sorted(set(limits)):
                ax[1].axhline(limit, **LIMIT)
                ax[1].axhline(-limit, **LIMIT)
            ax[1].plot([], [], **LIMIT, label="effort limit")
        elif limits:  # scaled to the limit, so that rounding-level torques read as the zero they are
            span = max(1.2 * peak, 0.05 * max(limits))
            ax[1].set_ylim(-span, span)
            ax[1].text(0.01, 0.97, f"effort limits +/-{max(limits):g} off scale (peak |torque| {peak:.3g})",
                       transform=ax[1].transAxes, va="top", fontsize=8, color="tab:red")
        unit = "N m" if set(units) <= {"Nm"} else "N m or N"
        ax[1].set_ylabel(f"applied joint torque ({unit})")
        ax[1].legend(loc="upper left", bbox_to_anchor=(1.005, 1.0), frameon=False, fontsize=8)
    for a in ax:
        _grid(a)
    ax[-1].set_xlabel("t (s)")
    fig.suptitle(f"{title}: joints")
    return fig


def thrusts_figure(series, title):
    t = series["t"]
    names = _names(series, "thruster_names")
    n = len(names)
    cols = 2 if n > 1 else 1
    rows = math.ceil(n / cols)
    fig, ax = plt.subplots(rows, cols, figsize=(11, 1.9 * rows + 1.2), sharex=True, layout="constrained", squeeze=False)
    forward, reverse = series["thrust_max_forward"], series["thrust_max_reverse"]
    for i, (a, name) in enumerate(zip(ax.flat, names)):
        f = series["thrust"][:, i]
        a.plot(t, f, color="tab:orange", lw=1.1, label="delivered")
        if "thrust_command" in series:
            a.plot(t, series["thrust_command"][:, i], color="k", lw=0.7, ls=":", label="command (after limits)")
        a.axhline(forward[i], **LIMIT)
        a.axhline(-reverse[i], **LIMIT)
        a.axhline(0.0, color="k", lw=0.4)
        a.set_ylim(-1.1 * reverse[i], 1.1 * forward[i])
        share = max(f.max() / forward[i], -f.min() / reverse[i], 0.0)
        a.set_title(f"{name}: peak {100 * share:.0f} % of its limit (+{forward[i]:g} / -{reverse[i]:g} N)", fontsize=8)
        a.set_ylabel("thrust (N)")
        _grid(a)
    for a in ax.flat[n:]:
        a.set_visible(False)
    for a in ax[-1]:
        a.set_xlabel("t (s)")
    ax.flat[0].plot([], [], **LIMIT, label="forward / reverse limit")
    ax.flat[0].legend(loc="lower right", fontsize=7, frameon=False)
    fig.suptitle(f"{title}: thrust per thruster (+ forward along its axis)")
    return fig


def tool_path_figure(series, title):
    has_tool = "p_WT" in series
    fig, ax = plt.subplots(1, 3, figsize=(13, 4.6), layout="constrained")
    views = (("x", "y", 0, 1, "top view"), ("x", "z", 0, 2, "side view"), ("y", "z", 1, 2, "front view"))
    for a, (h, v, i, j, label) in zip(ax, views):
        p = series["p_WBo"]
        a.plot(p[:, i], p[:, j], color="tab:blue", lw=0.9, alpha=0.6, label="vehicle origin Bo")
        if "ee_desired" in series:  # closed loop: the desired path, wide and pale, below
            D = series["ee_desired"]
            a.plot(D[:, i], D[:, j], color="tab:green", lw=5, alpha=0.35, solid_capstyle="round", label="desired tool path")
        if has_tool:
            T = series["p_WT"]
            a.plot(T[:, i], T[:, j], color="tab:red", lw=1.2, label="tool tip T")
            a.plot(*T[0, [i, j]], "o", color="tab:red", ms=5, mfc="white", label="tool at start")
            a.plot(*T[-1, [i, j]], "s", color="tab:red", ms=5, label="tool at end")
        a.set_xlabel(f"{h}_W (m)")
        a.set_ylabel(f"{v}_W (m)")
        a.set_aspect("equal", adjustable="datalim")
        a.set_title(label, fontsize=9)
        _grid(a)
    ax[0].legend(loc="best", fontsize=8, frameon=False)
    fig.suptitle(f"{title}: {'tool-tip and vehicle' if has_tool else 'vehicle'} path in W (z up)")
    return fig


def vehicle_run_figures(series, directory, title, effort_limits=None) -> list[pathlib.Path]:
    """Every figure of the module docstring into `directory`; returns the paths."""
    d = pathlib.Path(directory)
    written = [
        save_figure(pose_figure(series, title), d / "fig_vehicle_pose.png"),
        save_figure(body_velocity_figure(series, title), d / "fig_body_velocity.png"),
        save_figure(thrusts_figure(series, title), d / "fig_thrusts.png"),
        save_figure(tool_path_figure(series, title), d / "fig_tool_path.png"),
    ]
    if len(series.get("joint_q_names", [])):
        written.append(save_figure(joints_figure(series, title, effort_limits), d / "fig_joints.png"))
    if "ee_desired" in series:  # closed loop: the planar run's tracking figures, per task axis
        from auvms_drake.report.figures import (axis_error_figure, control_input_figure, error_norm_figure,
                                                estimator_figure)

        law = str(series["controller_name"])
        runs = {law: series}
        written += [
            save_figure(axis_error_figure(runs, f"{title}: task error per axis"), d / "fig_axis_error.png"),
            save_figure(error_norm_figure(runs, f"{title}: norm of the task error"), d / "fig_error_norm.png"),
            save_figure(control_input_figure(runs, f"{title}: task force and its smoothness"), d / "fig_control_input.png"),
        ]
        if "tau_dis" in series:
            written.append(save_figure(estimator_figure(series, law, f"{title}: disturbance estimator"), d / "fig_estimator.png"))
    return written


__all__ = ["vehicle_run_figures", "pose_figure", "body_velocity_figure", "joints_figure", "thrusts_figure", "tool_path_figure"]
