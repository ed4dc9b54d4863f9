"""Figures like the paper's Figs. 8-13 (one run) and overlays of several controllers."""

from __future__ import annotations

import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLORS = {"proposed": "tab:blue", "nl-pid": "tab:orange", "l-pid": "tab:green", "none": "tab:gray"}


def body_velocities(series):
    """u, v (m/s) in the hull frame and r (rad/s) from the logged generalized velocity."""
    psi = series["q"][:, 2]
    c, s = np.cos(psi), np.sin(psi)
    xd, yd = series["v"][:, 0], series["v"][:, 1]
    return c * xd + s * yd, -s * xd + c * yd, series["v"][:, 2]


def save_figure(fig, path) -> pathlib.Path:
    """PNG at 110 dpi, written atomically (a reader never sees half a file); closes fig."""
    from auvms_drake.outputs import write_atomically

    fig.tight_layout()
    write_atomically(path, lambda f: fig.savefig(f, format="png", dpi=110), binary=True)
    plt.close(fig)
    return pathlib.Path(path)


def run_figures(series, directory, label="proposed") -> list[pathlib.Path]:
    """fig08_control_input.png ... fig13_xy_path.png for one controlled run."""
    d = pathlib.Path(directory)
    t = series["t"]
    err = series["ee_desired"] - series["ee"]
    written = []

    fig, ax = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    ax[0].plot(t, np.linalg.norm(series["tau_ct"], axis=1), color=COLORS.get(label))
    ax[0].set_ylabel("||tau_ct|| (N)")
    ax[0].set_title(f"Fig. 8 - control input ({label})")
    ax[1].plot(t, np.linalg.norm(series["thrust"], axis=1), color=COLORS.get(label))
    ax[1].set_ylabel("||thrust|| (N)")
    ax[1].set_xlabel("t (s)")
    written.append(save_figure(fig, d / "fig08_control_input.png"))

    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(t, 1000 * np.linalg.norm(err, axis=1), color=COLORS.get(label))
    ax.set_ylabel("||mu_d - mu|| (mm)")
    ax.set_xlabel("t (s)")
    ax.set_title(f"Fig. 9 - norm of task-space error ({label})")
    written.append(save_figure(fig, d / "fig09_error_norm.png"))

    u, v, r = body_velocities(series)
    fig, ax = plt.subplots(3, 2, figsize=(9, 6), sharex=True)
    panels = [
        (series["q"][:, 0], "x (m)"), (u, "u (m/s)"), (series["q"][:, 1], "y (m)"),
        (v, "v (m/s)"), (np.degrees(series["q"][:, 2]), "psi (deg)"), (r, "r (rad/s)"),
    ]
    for a, (y, name) in zip(ax.ravel(), panels):
        a.plot(t, y, color=COLORS.get(label))
        a.set_ylabel(name)
    ax[-1, 0].set_xlabel("t (s)")
    ax[-1, 1].set_xlabel("t (s)")
    fig.suptitle(f"Fig. 10 - vehicle motion ({label})")
    written.append(save_figure(fig, d / "fig10_vehicle_motion.png"))

    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(t, np.degrees(series["q"][:, 3]), label="theta1")
    ax.plot(t, np.degrees(series["q"][:, 4]), label="theta2")
    ax.set_ylabel("joint angle (deg)")
    ax.set_xlabel("t (s)")
    ax.legend()
    ax.set_title(f"Fig. 11 - joint angles ({label})")
    written.append(save_figure(fig, d / "fig11_joint_angles.png"))

    fig, ax = plt.subplots(2, 2, figsize=(9, 5), sharex=True)
    for k, axis in enumerate("xy"):
        ax[0, k].plot(t, series["ee_desired"][:, k], "k--", label="desired")
        ax[0, k].plot(t, series["ee"][:, k], color=COLORS.get(label), label=label)
        ax[0, k].set_ylabel(f"{axis}_t (m)")
        ax[1, k].plot(t, 1000 * err[:, k], color=COLORS.get(label))
        ax[1, k].set_ylabel(f"error {axis} (mm)")
        ax[1, k].set_xlabel("t (s)")
    ax[0, 0].legend()
    fig.suptitle(f"Fig. 12 - task-space positions and errors ({label})")
    written.append(save_figure(fig, d / "fig12_task_space.png"))

    fig = _path_figure(series["ee_desired"], {label: series["ee"]}, "Fig. 13 - end-effector path", 5.5, 1.5)
    written.append(save_figure(fig, d / "fig13_xy_path.png"))
    return written


def _path_figure(desired, paths: dict, title: str, size: float, lw: float):
    """The desired end-effector path (dashed) and each named actual path, in W, to scale."""
    fig, ax = plt.subplots(figsize=(size, size))
    ax.plot(desired[:, 0], desired[:, 1], "k--", label="desired")
    for name, ee in paths.items():
        ax.plot(ee[:, 0], ee[:, 1], color=COLORS.get(name), label=name, lw=lw)
    # Equal scales by widening the limits, not by shrinking the box: a short, nearly
    # straight path would otherwise leave a sliver of an axes with overlapping ticks.
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.legend()
    ax.set_title(title)
    return fig


def overlay_figures(runs: dict, directory) -> list[pathlib.Path]:
    """Error norm, per-axis error and path of several controllers on one set of axes."""
    d = pathlib.Path(directory)
    written = []
    for value, ylabel, title, filename, log, lw in (
        (lambda s: 1000 * np.linalg.norm(s["ee_desired"] - s["ee"], axis=1), "||mu_d - mu|| (mm)",
         "Norm of task-space error (cf. Fig. 9)", "overlay_error_norm.png", True, 1.5),
        (lambda s: np.linalg.norm(s["tau_ct"], axis=1), "||tau_ct|| (N)",
         "Norm of control input (cf. Fig. 8)", "overlay_control_input.png", False, 0.8),
    ):
        fig, ax = plt.subplots(figsize=(8, 4))
        for name, s in runs.items():
            ax.plot(s["t"], value(s), color=COLORS.get(name), label=name, lw=lw)
        if log:
            ax.set_yscale("log")
        ax.set_ylabel(ylabel)
        ax.set_xlabel("t (s)")
        ax.legend()
        ax.set_title(title)
        written.append(save_figure(fig, d / filename))

    desired = next(iter(runs.values()))["ee_desired"]
    paths = {name: s["ee"] for name, s in runs.items()}
    fig = _path_figure(desired, paths, "End-effector paths (cf. Fig. 13)", 6, 1)
    written.append(save_figure(fig, d / "overlay_xy_path.png"))
    return written
