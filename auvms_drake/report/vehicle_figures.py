"""Figures of the vehicle and its actuators, sized from the series' own names (any plant):

    pose_figure           position of Bo in W and roll / pitch / yaw (a planar base: x, y, yaw)
    body_velocity_figure  u, v, w, p, q, r in B with the current along B (planar: u, v, r)
    joints_figure         the arm's joint angles
    actuators_figure      each thruster's thrust and each motor's torque against its limits
                          (forward + / reverse -), one run or several overlaid

The series are the true state (no sensor noise), drawn plainly; cf. the paper's Figs. 8, 10
and 11.
"""

from __future__ import annotations

import math

import numpy as np

from auvms_drake.report.plotting import (
    LIMIT, SMOOTH, color_of, faint, fixed_layout, grid, legend_below, limit_lines, moving_mean, plot, plt, strings,
)

DEG = 180.0 / math.pi
# An actuator panel shows its limits when the signal reaches this share of them; below it the
# axis is scaled to the signal (drawn to the limits it would be a flat line) and the title
# says how far the limits are.
LIMIT_SHOWN = 0.6


def _planar(series) -> bool:
    return str(series.get("base_kind", "floating")) == "planar"


def R_BW(rpy):
    """R_BW per sample (N x 3 x 3) from roll, pitch, yaw (R_WB = Rz Ry Rx)."""
    r, p, y = rpy.T
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    R_WB = np.stack([
        np.stack([cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr], axis=-1),
        np.stack([sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr], axis=-1),
        np.stack([-sp, cp * sr, cp * cr], axis=-1),
    ], axis=1)
    return np.transpose(R_WB, (0, 2, 1))


def _hide_unused(ax, left_rows, right_rows):
    """Grids on the panels in use, the others hidden; the time axis labelled under each
    column's last panel (a shared x axis hides the labels of every panel but the bottom one)."""
    for column, rows in ((0, left_rows), (1, right_rows)):
        for a in ax[rows:, column]:
            a.set_visible(False)
        for a in ax[:rows, column]:
            grid(a)
        ax[rows - 1, column].tick_params(labelbottom=True)
        ax[rows - 1, column].set_xlabel("t (s)")


def pose_figure(series, title):
    t = series["t"]
    planar = _planar(series)
    positions = "xy" if planar else "xyz"
    angles = (("yaw (unwrapped)", 2),) if planar else (("roll", 0), ("pitch", 1), ("yaw (unwrapped)", 2))
    rows = max(len(positions), len(angles))
    fig, ax = plt.subplots(rows, 2, figsize=(11, 2.3 * rows + 0.5), sharex=True, squeeze=False)
    rpy = series["rpy_WB"].copy()
    rpy[:, 2] = np.unwrap(rpy[:, 2])  # yaw keeps turning; roll and pitch stay small
    for k, axis in enumerate(positions):
        plot(ax[k, 0], t, series["p_WBo"][:, k], color="tab:blue", lw=1.0)
        ax[k, 0].set_ylabel(f"{axis}_W (m)")
    for k, (angle, i) in enumerate(angles):
        plot(ax[k, 1], t, DEG * rpy[:, i], color="tab:purple", lw=1.0)
        ax[k, 1].set_ylabel(f"{angle} (deg)")
    _hide_unused(ax, len(positions), len(angles))
    what = "heading (the planar base)" if planar else "attitude R_WB = Rz(yaw) Ry(pitch) Rx(roll)"
    fig.suptitle(f"{title}: position of the vehicle origin Bo in W (z up) and {what}")
    return fixed_layout(fig, top=0.5, hspace=0.3, wspace=0.9)


def body_velocity_figure(series, title):
    t = series["t"]
    nu = series["nu_B"]
    planar = _planar(series)
    linear = "uv" if planar else "uvw"
    angular = (("r", 5),) if planar else (("p", 3), ("q", 4), ("r", 5))
    rows = max(len(linear), len(angular))
    fig, ax = plt.subplots(rows, 2, figsize=(11, 2.3 * rows + 0.5), sharex=True, squeeze=False)
    current_B = np.einsum("nij,nj->ni", R_BW(series["rpy_WB"]), series["current"]) if "current" in series else None
    for k, name in enumerate(linear):
        plot(ax[k, 0], t, nu[:, k], color="tab:blue", lw=1.0, label="vehicle (through the ground)")
        if current_B is not None:
            plot(ax[k, 0], t, current_B[:, k], color="tab:cyan", lw=0.9, ls="--", label="current, along B")
        ax[k, 0].set_ylabel(f"{name} (m/s)")
    for k, (name, i) in enumerate(angular):
        plot(ax[k, 1], t, DEG * nu[:, i], color="tab:purple", lw=1.0)
        ax[k, 1].set_ylabel(f"{name} (deg/s)")
    _hide_unused(ax, len(linear), len(angular))
    ax[0, 0].legend(loc="best", fontsize=8, frameon=False)
    components = "[u, v, r]" if planar else "[u, v, w, p, q, r]"
    fig.suptitle(f"{title}: body velocity {components} in the vehicle frame B")
    return fixed_layout(fig, top=0.5, hspace=0.3, wspace=0.9)


def joints_figure(series, title):
    t = series["t"]
    q_names, joint_names = strings(series, "q_names"), strings(series, "joint_q_names")
    fig, ax = plt.subplots(figsize=(11, 4))
    for name in joint_names:
        plot(ax, t, DEG * series["q"][:, q_names.index(name)], lw=1.0, label=name)
    ax.set_ylabel("joint angle (deg)")
    ax.set_xlabel("t (s)")
    ax.legend(loc="upper left", bbox_to_anchor=(1.005, 1.0), frameon=False, fontsize=8)
    grid(ax)
    ax.set_title(f"{title}: joint angles (cf. the paper's Fig. 11)")
    width = max((len(n) for n in joint_names), default=4)
    return fixed_layout(fig, top=0.4, right=0.75 + 0.075 * width)


def _channels(series, torque_limits):
    """(key, column, label, forward limit, reverse limit) of every actuator of a series."""
    channels = []
    for i, name in enumerate(strings(series, "thruster_names")):
        channels.append(("thrust", i, f"{name} (N)", float(series["thrust_max_forward"][i]), float(series["thrust_max_reverse"][i])))
    units = strings(series, "actuator_units")
    names = strings(series, "actuator_names")
    limits = list(torque_limits or [])
    if len(limits) == 1:  # one value stands for every motor
        limits *= len(names)
    for i, name in enumerate(names):
        limit = limits[i] if i < len(limits) else None
        unit = "N" if i < len(units) and units[i] == "N" else "N m"
        channels.append(("joint_torque", i, f"{name} ({unit})", limit, limit))
    return channels


def actuators_figure(runs: dict, title: str, torque_limits=None):
    """Each thruster's delivered thrust and each motor's applied torque: one run plainly,
    several with their samples faint and the mean over SMOOTH bold. A limit within reach
    (peak >= LIMIT_SHOWN of it) is drawn (forward +, reverse -), with the % of the limit on the
    right; a far one is said in words, so that the signal is not a flat line."""
    first = next(iter(runs.values()))
    channels = [c for c in _channels(first, torque_limits) if c[0] in first]
    cols = 2 if len(channels) > 1 else 1
    rows = max(1, math.ceil(len(channels) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(11, 1.9 * rows + 1.3), sharex=True, squeeze=False)
    drawn_limits = False
    for ax, (key, i, ylabel, forward, reverse) in zip(axes.flat, channels):
        peaks = []
        for name, s in runs.items():
            if key not in s:
                continue
            y = s[key][:, i]
            if len(runs) == 1:
                plot(ax, s["t"], y, color=color_of(name) or "tab:orange", lw=0.8)  # the title names the one run
            else:
                faint(ax, s["t"], y, color_of(name))
                plot(ax, s["t"], moving_mean(s["t"], y, SMOOTH), color=color_of(name), lw=1.1, label=name)
            peaks.append(f"{name} {np.max(np.abs(y)):.3g}")
        up = max((np.max(s[key][:, i]) for s in runs.values() if key in s), default=0.0)
        down = max((-np.min(s[key][:, i]) for s in runs.values() if key in s), default=0.0)
        finite = forward is not None and math.isfinite(forward) and math.isfinite(reverse)
        share = max(up / forward, down / reverse, 0.0) if finite else None
        note = ""
        if finite and share >= LIMIT_SHOWN:
            limit_lines(ax, forward, reverse)
            drawn_limits = True
            lo, hi = ax.get_ylim()
            ax.set_ylim(min(lo, -1.08 * reverse), max(hi, 1.08 * forward))
        elif finite:  # drawn to the limits the signal would be a flat line
            note = f"; limits +{forward:g} / -{reverse:g} off scale ({100 * share:.1f} % of them)"
        ax.axhline(0.0, color="k", lw=0.4)
        ax.set_ylabel(ylabel, fontsize=8)
        ax.set_title("peak |.|: " + ", ".join(peaks) + note, fontsize=7, color="tab:red" if note else "k")
        grid(ax)
    for ax in axes.flat[len(channels):]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    if drawn_limits:
        axes[0, 0].plot([], [], **LIMIT, label="limit (forward + / reverse -)")
    rows = legend_below(fig, axes, ncol=len(runs) + 1)
    fig.suptitle(title if len(runs) == 1 else f"{title} (faint: 100 Hz samples; bold: mean over {SMOOTH:g} s)")
    return fixed_layout(fig, top=0.8, hspace=0.42, wspace=0.9, legend_rows=rows)


__all__ = ["pose_figure", "body_velocity_figure", "joints_figure", "actuators_figure", "R_BW"]
