"""Figures of the task: the control input and its roughness, the error norm and the error per
axis, the tool's coordinates against the desired ones, and the disturbance estimator against
the true lumped disturbance (cf. the paper's Figs. 8, 9 and 12). Each takes {controller:
series} (one run, or a Table 2's overlay) and reads the task's axes from the series.
"""

from __future__ import annotations

import numpy as np

from auvms_drake.control.task_axes import error_unit, force_unit, is_rotational
from auvms_drake.report.plotting import (
    BOLD, MM, SMOOTH, WINDOW, color_of, faint, fixed_layout, legend_below, log_bottom, moving_mean, moving_rms, plt,
    plot, positive, rate_rms, scale_for, strings,
)


def axes_of(series) -> list:
    """The task's axis names (series["task_axes"])."""
    return strings(series, "task_axes")


def control_input_figure(runs: dict, title: str):
    """||tau_ct|| (faint, with its 2 s moving RMS in bold) and the roughness of the
    commands: 2 s moving RMS of ||d tau_ct / dt|| and of ||d thrust / dt||, log scale."""
    fig, axes = plt.subplots(3, 1, figsize=(10, 8.5), sharex=True)
    roughness = {1: [], 2: []}
    # A pose task's moments (N m) are left out of the norms: the force axes' (N) only.
    forces = slice(0, min(3, next(iter(runs.values()))["tau_ct"].shape[1]))
    for name, s in runs.items():
        t, c = s["t"], color_of(name)
        norm = np.linalg.norm(s["tau_ct"][:, forces], axis=1)
        faint(axes[0], t, norm, c)
        plot(axes[0], t, moving_rms(t, norm, WINDOW), color=c, label=name, **BOLD)
        late = t >= min(5.0, t[-1])
        for k, key in ((1, "tau_ct"), (2, "thrust")):
            if key not in s:
                continue
            rough = rate_rms(t, s[key][:, forces] if key == "tau_ct" else s[key])
            roughness[k].append(rough)
            plot(axes[k], t, rough, color=c, label=name, **BOLD)
            axes[k].plot([], [], " ", label=f"  {name}: mean {np.mean(rough[late]):.3g} N/s after 5 s")
    skip = int(np.searchsorted(next(iter(runs.values()))["t"], 1.0))  # the first second starts from rest
    for k in (1, 2):
        scale_for(axes[k], roughness[k], skip)
        _note_off_scale(axes[k], roughness[k], "N/s")
    pose = next(iter(runs.values()))["tau_ct"].shape[1] > 3
    axes[0].set_ylabel("||tau_ct|| (N" + ", force axes)" if pose else "||tau_ct|| (N)")
    axes[0].set_title(f"task force command (faint: 100 Hz samples; bold: RMS over {WINDOW:g} s)", fontsize=9)
    axes[1].set_ylabel("RMS ||d tau_ct/dt|| (N/s)")
    axes[1].set_title(f"roughness of the task force command (RMS over {WINDOW:g} s; lower is smoother)", fontsize=9)
    axes[2].set_ylabel("RMS ||d f/dt|| (N/s)")
    axes[2].set_title(f"roughness of the thrusts (RMS over {WINDOW:g} s)", fontsize=9)
    axes[2].set_xlabel("t (s)")
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes[1:]:
        handles, labels = ax.get_legend_handles_labels()
        keep = [(h, lab) for h, lab in zip(handles, labels) if lab.startswith("  ")]
        ax.legend([h for h, _ in keep], [lab.strip() for _, lab in keep], loc="upper left",
                  bbox_to_anchor=(1.005, 1.0), fontsize=8, frameon=False, handlelength=0)
    rows = 0
    if len(runs) > 1:  # one run: the title names it
        handles, labels = axes[0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="lower center", bbox_to_anchor=(0.5, 0.005), ncol=len(labels), frameon=False)
        rows = 1
    fig.suptitle(title)
    longest = max(len(name) for name in runs)
    return fixed_layout(fig, right=2.1 + 0.07 * longest, hspace=0.5, legend_rows=rows)


def _note_off_scale(ax, arrays, unit):
    """Says, in the panel, how high a start-up peak cut by the axis went."""
    peak = max((float(np.nanmax(a)) for a in arrays if len(a)), default=0.0)
    top = ax.get_ylim()[1]
    if peak > top:
        ax.text(0.01, 0.97, f"start-up peak {peak:.3g} {unit} off scale", transform=ax.transAxes, va="top", fontsize=8,
                color="0.3")


def error_norm_figure(runs: dict, title: str):
    """||mu_d - mu|| in mm, log scale: 100 Hz samples faint, 2 s moving RMS bold. A pose
    task (6 axes) gets two panels, the tool point's error (mm) and the orientation's (mrad):
    one norm over metres and radians would mean nothing."""
    m = next(iter(runs.values()))["ee"].shape[1]
    groups = [(slice(0, min(m, 3)), "||mu_d - mu||" if m <= 3 else "||p_d - p_WT||", "mm")]
    if m > 3:
        groups.append((slice(3, m), "||phi error||", "mrad"))
    fig, axes = plt.subplots(len(groups), 1, figsize=(10, 4.5 * len(groups)), sharex=True,
                             squeeze=False)
    for ax, (cols, label, unit) in zip(axes[:, 0], groups):
        samples = []
        for name, s in runs.items():
            t, c = s["t"], color_of(name)
            e = MM * np.linalg.norm(s["ee_desired"][:, cols] - s["ee"][:, cols], axis=1)
            faint(ax, t, positive(e, 1e-4), c)
            ax.semilogy(t, positive(moving_rms(t, e, WINDOW), 1e-4), color=c, label=name, **BOLD)
            samples.append(e[t >= min(1.0, t[-1])])
        log_bottom(ax, samples)
        ax.set_ylabel(f"{label} ({unit}, log)")
        ax.grid(True, which="both", alpha=0.3)
        if len(runs) > 1:  # one run: the title names it
            ax.legend(loc="upper left", bbox_to_anchor=(1.005, 1.0), frameon=False)
    axes[-1, 0].set_xlabel("t (s)")
    axes[0, 0].set_title(f"faint: 100 Hz samples; bold: RMS over {WINDOW:g} s", fontsize=9)
    fig.suptitle(title)
    right = 0.6 + 0.1 * max(len(name) for name in runs) if len(runs) > 1 else 0.3
    return fixed_layout(fig, right=right, hspace=0.45)


def axis_error_figure(runs: dict, title: str):
    """Per axis: |e| = |mu_d - mu| in mm, log scale: 100 Hz samples faint, 2 s moving
    RMS bold."""
    names = axes_of(next(iter(runs.values())))
    height = 3.25 if len(names) <= 3 else 2.4
    fig, axes = plt.subplots(len(names), 1, figsize=(10, height * len(names)), sharex=True)
    for k, axis in enumerate(names):
        ax = axes[k]
        samples = []
        for name, s in runs.items():
            t, c = s["t"], color_of(name)
            e = MM * np.abs(s["ee_desired"][:, k] - s["ee"][:, k])
            faint(ax, t, positive(e, 1e-4), c)
            ax.semilogy(t, positive(moving_rms(t, e, WINDOW), 1e-4), color=c, label=name, **BOLD)
            samples.append(e[t >= min(1.0, t[-1])])
        log_bottom(ax, samples, share=5.0)  # |e| of one axis dips to 0 at each crossing
        ax.set_ylabel(f"|error {axis}| ({error_unit(axis)}, log)")
        ax.grid(True, which="both", alpha=0.3)
    axes[-1].set_xlabel("t (s)")
    axes[0].set_title(f"faint: 100 Hz samples; bold: RMS over {WINDOW:g} s", fontsize=9)
    rows = legend_below(fig, axes) if len(runs) > 1 else 0  # one run: the title names it
    fig.suptitle(title)
    return fixed_layout(fig, hspace=0.25, legend_rows=rows)


def estimator_figure(series, label: str, title: str):
    """Per axis: the true lumped disturbance tau_dis (reconstructed, disturbance_
    reconstruction.py; faint samples, moving mean over SMOOTH bold) and the estimate
    tau^_dis; below, the 2 s moving RMS of the estimate's error against the smoothed
    true value, per axis (log)."""
    t = series["t"]
    true, est = series["tau_dis"], series["tau_dis_hat"]
    names = axes_of(series)[: true.shape[1]]
    height = 2.85 if len(names) <= 3 else 2.3
    fig, axes = plt.subplots(len(names) + 1, 1, figsize=(10, height * (len(names) + 1)), sharex=True)
    smooth = moving_mean(t, true, SMOOTH)
    late = t >= min(5.0, t[-1])
    errors = []
    for k, axis in enumerate(names):
        ax = axes[k]
        faint(ax, t, true[:, k], "0.5", alpha=0.3)
        plot(ax, t, smooth[:, k], color="k", lw=1.1,
                label=f"true tau_dis (reconstructed; faint: 100 Hz, bold: mean over {SMOOTH:g} s)")
        plot(ax, t, est[:, k], color=color_of(label) or "tab:blue", lw=1.1, label=f"estimate tau^_dis ({label})")
        both = np.concatenate([smooth[late, k], est[late, k]])
        lo, hi = np.min(both), np.max(both)
        pad = 0.3 * (hi - lo)
        ax.set_ylim(lo - pad, hi + pad)
        ax.set_ylabel(f"task {'moment' if is_rotational(axis) else 'force'} {axis} ({force_unit(axis)})")
        ax.grid(True, alpha=0.3)
        err = moving_rms(t, smooth[:, k] - est[:, k], WINDOW)
        errors.append(err)
        plot(axes[-1], t, err, label=f"{axis}", lw=1.2, color=("tab:purple", "tab:brown", "tab:olive", "tab:cyan", "tab:pink", "tab:gray")[k])
        u = force_unit(axis)
        ax.set_title(f"{axis}: mean after 5 s: true {np.mean(true[late, k]):.3g} {u}, estimate {np.mean(est[late, k]):.3g} {u} "
                     f"(faint samples clipped to the view)", fontsize=9)
    scale_for(axes[-1], errors)
    axes[-1].set_ylabel("RMS of error (N" + (", N m" if len(names) > 3 else "") + ")")
    axes[-1].set_xlabel("t (s)")
    axes[-1].set_title(f"estimation error: tau_dis (mean over {SMOOTH:g} s) - tau^_dis, RMS over {WINDOW:g} s", fontsize=9)
    axes[-1].grid(True, which="both", alpha=0.3)
    axes[-1].legend(loc="upper left", bbox_to_anchor=(1.005, 1.0), frameon=False)
    rows = legend_below(fig, axes[:-1], ncol=1)
    fig.suptitle(title)
    return fixed_layout(fig, right=0.9, hspace=0.45, legend_rows=rows)


def estimator_error_figure(runs: dict, title: str):
    """Per axis, the 2 s moving RMS of tau_dis (mean over SMOOTH) - tau^_dis of each run."""
    names = axes_of(next(iter(runs.values())))
    fig, axes = plt.subplots(len(names), 1, figsize=(10, 3 * len(names)), sharex=True, squeeze=False)
    axes = axes[:, 0]
    errors = []
    for k, axis in enumerate(names):
        for name, s in runs.items():
            if "tau_dis" not in s:
                continue
            err = moving_rms(s["t"], moving_mean(s["t"], s["tau_dis"][:, k], SMOOTH) - s["tau_dis_hat"][:, k], WINDOW)
            errors.append(err)
            plot(axes[k], s["t"], err, color=color_of(name), label=name, **BOLD)
        axes[k].set_ylabel(f"RMS error {axis} ({force_unit(axis)})")
        axes[k].grid(True, which="both", alpha=0.3)
    for ax in axes:  # one scale for every axis, so they compare
        scale_for(ax, errors)
    axes[-1].set_xlabel("t (s)")
    axes[0].set_title(f"tau_dis (true, reconstructed, mean over {SMOOTH:g} s) - tau^_dis (estimate), RMS over {WINDOW:g} s",
                      fontsize=9)
    rows = legend_below(fig, axes)
    fig.suptitle(title)
    return fixed_layout(fig, hspace=0.25, legend_rows=rows)


def task_space_figure(series, label: str, title: str):
    """Per task axis: the tool's coordinate and the desired one, and the error (mm, mrad),
    its start-up peak cut and noted when it dwarfs the rest (cf. the paper's Fig. 12)."""
    t = series["t"]
    names = axes_of(series)
    err = series["ee_desired"] - series["ee"]
    fig, ax = plt.subplots(len(names), 2, figsize=(11, 2.6 * len(names) + 0.8), sharex=True, squeeze=False)
    late = t >= min(5.0, t[-1])
    for k, axis in enumerate(names):
        unit, big = ("rad", "mrad") if is_rotational(axis) else ("m", "mm")
        plot(ax[k, 0], t, series["ee"][:, k], color=color_of(label), lw=1.6, label=label)
        plot(ax[k, 0], t, series["ee_desired"][:, k], "k--", lw=0.9, label="desired")
        ax[k, 0].set_ylabel(f"{axis} ({unit})")
        e = MM * err[:, k]
        plot(ax[k, 1], t, e, color=color_of(label), lw=0.8)
        lim = 1.2 * np.max(np.abs(e[late]))
        if np.max(np.abs(e)) > lim > 0:
            ax[k, 1].set_ylim(-lim, lim)
            ax[k, 1].text(0.01, 0.97, f"start-up peak {np.max(np.abs(e)):.1f} {big} off scale", transform=ax[k, 1].transAxes,
                          va="top", fontsize=8, color="0.3")
        ax[k, 1].axhline(0, color="k", lw=0.5)
        ax[k, 1].set_ylabel(f"error {axis} ({big})")
        for a in ax[k]:
            a.grid(True, alpha=0.3)
    for a in ax[-1]:
        a.set_xlabel("t (s)")
    rows = legend_below(fig, ax, ncol=2)
    fig.suptitle(title)
    return fixed_layout(fig, top=0.5, hspace=0.25, wspace=0.95, legend_rows=rows)


__all__ = ["control_input_figure", "error_norm_figure", "axis_error_figure", "task_space_figure",
           "estimator_figure", "estimator_error_figure", "axes_of"]
