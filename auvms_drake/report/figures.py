"""Figures like the paper's Figs. 8-13 (one run), the estimator against what it
estimates, and overlays of several controllers (Table 2's runs).

Conventions (issue 9): errors in mm; a noisy 100 Hz signal is drawn faint with its 2 s
moving RMS (or mean, for a signed signal) in bold; log axes where values span decades;
legends outside the data; 150 dpi. Nothing here changes what was simulated: every figure
is computed from the logged series.
"""

from __future__ import annotations

import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from auvms_drake.control.controller_names import WITH_OPEN_LOOP  # noqa: E402
from auvms_drake.studies.ranking import TASK_AXES, error_unit, force_unit  # noqa: E402
from auvms_drake.studies.statistics import moving_rms  # noqa: E402

COLORS = dict(zip(WITH_OPEN_LOOP, ("tab:blue", "tab:orange", "tab:green", "tab:gray")))  # proposed, nl-pid, l-pid, none
DPI = 150
WINDOW = 2.0  # s, the moving RMS of every noisy signal
# s, the moving mean of the true disturbance: it keeps the ~0.5 Hz oscillation that a 2 s
# mean would cancel (its period is ~2 s) and removes the 5-50 Hz part from the sensor noise.
SMOOTH = 0.25
BOLD = dict(lw=1.6)
LIMIT = dict(color="tab:red", ls="--", lw=0.9)
MM = 1000.0



# ---------------------------------------------------------------- helpers
def body_velocities(series):
    """u, v (m/s) in the hull frame and r (rad/s) from the logged generalized velocity."""
    psi = series["q"][:, 2]
    c, s = np.cos(psi), np.sin(psi)
    xd, yd = series["v"][:, 0], series["v"][:, 1]
    return c * xd + s * yd, -s * xd + c * yd, series["v"][:, 2]


def save_figure(fig, path) -> pathlib.Path:
    """PNG at DPI, written atomically (a reader never sees half a file); closes fig.
    Legends placed outside the axes are kept in the picture."""
    from auvms_drake.report.outputs import write_atomically

    # A constrained layout already makes room for legends outside the axes; any other
    # figure is cropped to what it draws (one extra render).
    tight = {}
    if fig.get_layout_engine() is None:
        fig.tight_layout()
        tight = {"bbox_inches": "tight"}
    write_atomically(path, lambda f: fig.savefig(f, format="png", dpi=DPI, **tight), binary=True)
    plt.close(fig)
    return pathlib.Path(path)


def moving_mean(t, x, window: float = WINDOW) -> np.ndarray:
    """Mean of x over the trailing `window` seconds (fewer samples at the start); x may
    have several columns."""
    x = np.asarray(x, dtype=float)
    cum = np.concatenate([np.zeros((1,) + x.shape[1:]), np.cumsum(x, axis=0)])
    start = np.searchsorted(t, t - window, side="left")
    n = (np.arange(1, len(t) + 1) - start).reshape((-1,) + (1,) * (x.ndim - 1))
    return (cum[1:] - cum[start]) / n


def rate_rms(t, x, window: float = WINDOW) -> np.ndarray:
    """Control-effort roughness: the moving RMS over `window` of ||dx/dt|| (x in rows,
    one column per component), dx/dt by the difference of successive samples. A smooth
    command has a small value; a command chattering at the sample rate a large one."""
    x = np.asarray(x, dtype=float).reshape(len(t), -1)
    rate = np.zeros(len(t))
    rate[1:] = np.linalg.norm(np.diff(x, axis=0), axis=1) / np.diff(t)
    return moving_rms(t, rate, window)


def faint(ax, x, y, color, alpha=0.25, buckets=1500):
    """The samples of a noisy signal, faint: the band between their min and max over
    runs of consecutive samples (as the samples themselves look at this resolution, at a
    fraction of the drawing time)."""
    x, y = np.asarray(x), np.asarray(y)
    k = len(x) // buckets
    if k < 3:
        ax.plot(x, y, color=color, lw=0.5, alpha=alpha)
        return
    start = np.arange(0, len(x), k)
    lo, hi = np.minimum.reduceat(y, start), np.maximum.reduceat(y, start)
    edges = np.append(x[start], x[-1])
    # each run covers [its first x, the next run's first x]: steps, not a smoothed curve
    ax.fill_between(np.repeat(edges, 2)[1:-1], np.repeat(lo, 2), np.repeat(hi, 2), color=color, alpha=alpha, lw=0)


def _positive(x, floor=1e-9):
    """For a log axis: zeros (e.g. ||e(0)|| = 0) would pull the axis to -infinity."""
    return np.maximum(x, floor)


def _spans_decades(*arrays, ratio=20.0) -> bool:
    values = np.concatenate([np.ravel(a) for a in arrays])
    values = values[np.isfinite(values) & (values > 0)]
    return values.size > 0 and np.percentile(values, 99) / max(np.percentile(values, 1), 1e-300) > ratio


def _scale_for(ax, arrays, skip=0):
    """Log y when the values (after `skip` leading samples) span decades, with the axis
    bottom at the data rather than at a start-up zero; linear otherwise."""
    values = np.concatenate([np.ravel(a[skip:]) for a in arrays])
    values = values[np.isfinite(values) & (values > 0)]
    if values.size == 0:
        return
    if _spans_decades(values):
        ax.set_yscale("log")
        ax.set_ylim(0.5 * np.percentile(values, 0.5), 2 * values.max())
        plain_log_ticks(ax.yaxis)
    else:
        ax.set_yscale("linear")
        ax.set_ylim(0, 1.1 * values.max())


def log_bottom(ax, samples, share=1.0):
    """The bottom of a log axis at the lowest `share` % of the samples (after the start),
    not at a zero crossing's 1e-9."""
    values = np.concatenate([np.ravel(x) for x in samples])
    values = values[np.isfinite(values) & (values > 0)]
    if values.size:
        ax.set_ylim(bottom=0.7 * np.percentile(values, share))
    if ax.get_yscale() == "log":
        plain_log_ticks(ax.yaxis)


def distinct_colors(n: int) -> list:
    """n colours no two alike: tab10 up to 10, tab20 up to 20, then evenly spaced hues."""
    if n <= 10:
        return [plt.get_cmap("tab10")(i) for i in range(n)]
    if n <= 20:
        cmap = plt.get_cmap("tab20")
        # dark shades first, then the light ones: neighbours in a legend differ most
        return [cmap(2 * i if i < 10 else 2 * (i - 10) + 1) for i in range(n)]
    return [plt.get_cmap("hsv")(i / n) for i in range(n)]


def plain_log_ticks(axis):
    """Tick labels 2, 5, 10, 20 on a log axis instead of 2 x 10^0 ... (axis: ax.xaxis or
    ax.yaxis)."""
    formatter = matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}")
    axis.set_major_formatter(formatter)
    axis.set_minor_formatter(matplotlib.ticker.FuncFormatter(
        lambda v, _: f"{v:g}" if f"{v:.1e}"[0] in "25" else ""))


def log_if_decades(ax, arrays, ratio=20.0):
    """Log y (plain tick labels) when the positive values span more than `ratio`
    (max / min)."""
    values = np.concatenate([np.ravel(a) for a in arrays]) if arrays else np.array([])
    values = values[np.isfinite(values) & (values > 0)]
    if values.size and values.max() / values.min() > ratio:
        ax.set_yscale("log")
        plain_log_ticks(ax.yaxis)


def _legend_below(fig, axes, ncol=None, **kw):
    """One legend for the figure, below the axes (never on the data)."""
    handles, labels = [], []
    for ax in np.ravel(axes):
        for h, label in zip(*ax.get_legend_handles_labels()):
            if label not in labels and not label.startswith("_"):
                handles.append(h)
                labels.append(label)
    if handles:
        fig.legend(handles, labels, loc="outside lower center", ncol=ncol or min(len(labels), 4), frameon=False, **kw)


def _color(name):
    return COLORS.get(name)


# ---------------------------------------------------------------- path geometry
def path_deviation(desired, actual, window: int = 200):
    """Signed cross-track deviation of `actual` from the polyline `desired` (same rows,
    m) and the arc length along `desired` of the nearest point (m).

    For sample i the nearest point is sought on the desired segments within +/- window
    samples of i (the path never comes back within millimetres of itself in 2 s, while
    a global search would jump to another leg where the path closes). Positive: to the
    left of the desired direction of travel.
    """
    desired = np.asarray(desired, dtype=float)
    actual = np.asarray(actual, dtype=float)
    n = len(desired)
    if n < 2:
        return np.zeros(n), np.zeros(n)
    a, b = desired[:-1], desired[1:]
    seg = b - a
    seg_len2 = np.einsum("ij,ij->i", seg, seg)
    arc = np.concatenate([[0.0], np.cumsum(np.sqrt(seg_len2))])
    deviation, along = np.empty(n), np.empty(n)
    offsets = np.arange(-window, window)
    for lo in range(0, n, 2000):
        rows = np.arange(lo, min(lo + 2000, n))
        j = np.clip(rows[:, None] + offsets[None, :], 0, n - 2)  # candidate segments
        p = actual[rows][:, None, :]
        d = p - a[j]
        s = np.clip(np.einsum("rkj,rkj->rk", d, seg[j]) / np.maximum(seg_len2[j], 1e-300), 0.0, 1.0)
        foot = a[j] + s[..., None] * seg[j]
        dist2 = np.sum((p - foot) ** 2, axis=2)
        best = np.argmin(dist2, axis=1)
        r = np.arange(len(rows))
        jb, sb = j[r, best], s[r, best]
        cross = seg[jb, 0] * d[r, best, 1] - seg[jb, 1] * d[r, best, 0]
        deviation[rows] = np.sign(cross) * np.sqrt(dist2[r, best])
        along[rows] = arc[jb] + sb * np.sqrt(seg_len2[jb])
    return deviation, along


def _time_ticks(t, desired, times):
    """(arc length, label) of the desired path at the given times."""
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(desired, axis=0), axis=1))])
    return [(float(np.interp(tk, t, arc)), f"{tk:g} s") for tk in times if t[0] <= tk <= t[-1]]


def _direction_arrows(ax, desired, count=8):
    """Arrows along the desired path, evenly spaced in arc length, showing the direction."""
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(desired, axis=0), axis=1))])
    if arc[-1] <= 0:
        return
    for s in arc[-1] * (np.arange(count) + 0.5) / count:
        i = int(np.searchsorted(arc, s))
        i = min(max(i, 1), len(desired) - 2)
        j = min(i + 5, len(desired) - 1)
        ax.annotate("", xy=desired[j], xytext=desired[i - 1],
                    arrowprops=dict(arrowstyle="-|>", color="k", lw=0.8, mutation_scale=14), zorder=6)


def path_figure(t, desired, paths: dict, title: str, after: float = 5.0):
    """The desired end-effector path (on top, dashed black) with start and direction,
    each actual path, a zoom on the worst deviation after `after` s, and the signed
    cross-track deviation (mm) along the path."""
    fig = plt.figure(figsize=(11, 8.5), layout="constrained")
    grid = fig.add_gridspec(2, 2, height_ratios=[2.2, 1], width_ratios=[1.35, 1])
    ax = fig.add_subplot(grid[0, 0])
    zoom = fig.add_subplot(grid[0, 1])
    dev_ax = fig.add_subplot(grid[1, :])
    deviations = {name: path_deviation(desired, ee) for name, ee in paths.items()}

    for name, ee in paths.items():
        ax.plot(ee[:, 0], ee[:, 1], color=_color(name), lw=1.6, label=name, zorder=3)
    ax.plot(desired[:, 0], desired[:, 1], "k--", lw=0.9, label="desired", zorder=5)
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.plot(*desired[0], "o", ms=9, mfc="none", mec="k", mew=1.5, zorder=7, label="start (t = 0) and end")
    _direction_arrows(ax, desired)
    for tk in (30, 60, 90, 120, 150):
        if t[0] <= tk <= t[-1]:
            p = desired[np.searchsorted(t, tk)]
            ax.plot(*p, "k.", ms=5, zorder=7)
            ax.annotate(f"{tk} s", p, xytext=(4, 4), textcoords="offset points", fontsize=8)
    ax.set_title("end-effector path (arrows: direction of travel)", fontsize=10)

    # Zoom, in mm about a centre: a window around the largest deviation after the
    # start-up, a few times its size.
    late = t >= min(after, t[-1])
    worst_name = max(deviations, key=lambda n: np.max(np.abs(deviations[n][0][late])))
    dev = deviations[worst_name][0]
    k = np.flatnonzero(late)[np.argmax(np.abs(dev[late]))]
    half = max(4 * abs(dev[k]), 0.004)
    centre = np.round(paths[worst_name][k], 3)
    window = slice(max(0, k - 1500), k + 1500)  # 30 s either side: enough to pass through
    for name, ee in paths.items():
        zoom.plot(MM * (ee[window, 0] - centre[0]), MM * (ee[window, 1] - centre[1]), color=_color(name), lw=1.6, zorder=3)
    zoom.plot(MM * (desired[window, 0] - centre[0]), MM * (desired[window, 1] - centre[1]), "k--", lw=0.9, zorder=5)
    zoom.set_xlim(-MM * half, MM * half)
    zoom.set_ylim(-MM * half, MM * half)
    zoom.set_aspect("equal", adjustable="box")
    zoom.set_xlabel(f"x - {centre[0]:.3f} m (mm)")
    zoom.set_ylabel(f"y - {centre[1]:.3f} m (mm)")
    zoom.grid(True, alpha=0.3)
    zoom.set_title(f"zoom on the largest deviation after {after:g} s\n"
                   f"({worst_name}: {MM * abs(dev[k]):.1f} mm at t = {t[k]:.1f} s)", fontsize=9)
    ax.add_patch(matplotlib.patches.Rectangle(centre - 3 * half, 6 * half, 6 * half, fill=False, ec="tab:red", lw=1.2, zorder=8))
    ax.annotate("zoom", (centre[0] + 3 * half, centre[1] - 3 * half), xytext=(3, -3), textcoords="offset points",
                va="top", color="tab:red", fontsize=8)

    for name, (d, s) in deviations.items():
        if len(paths) == 1:
            dev_ax.plot(s, MM * d, color=_color(name), lw=0.7, label=name)
        else:  # several: the samples faint, their RMS over WINDOW (of time) in bold
            faint(dev_ax, s, MM * d, _color(name))
            dev_ax.plot(s, MM * moving_rms(t, d, WINDOW), color=_color(name), label=name, **BOLD)
    if len(paths) > 1:
        dev_ax.set_title(f"faint: 100 Hz samples (signed); bold: RMS over {WINDOW:g} s", fontsize=9)
    ticks = _time_ticks(t, desired, (30, 60, 90, 120, 150))
    for s, _ in ticks:
        dev_ax.axvline(s, color="0.6", lw=0.6, ls=":")
    top = dev_ax.secondary_xaxis("top")
    top.set_ticks([s for s, _ in ticks], labels=[label for _, label in ticks])
    top.tick_params(labelsize=7)
    # The start-up transient is a few times the rest: keep the axis on the steady part
    # and say what is off scale.
    all_late = np.concatenate([d[late] for d, _ in deviations.values()])
    lim = 1.15 * MM * np.max(np.abs(all_late)) if all_late.size else None
    peak = max(np.max(np.abs(d)) for d, _ in deviations.values())
    if lim and MM * peak > lim:
        dev_ax.set_ylim(-lim, lim)
        dev_ax.text(0.005, 0.97, f"start-up peak {MM * peak:.1f} mm off scale", transform=dev_ax.transAxes,
                    va="top", fontsize=8, color="0.3")
    dev_ax.axhline(0, color="k", lw=0.6)
    dev_ax.set_xlabel("arc length along the desired path (m); top: desired time")
    dev_ax.set_ylabel("cross-track deviation (mm)\n+ left of travel")
    dev_ax.grid(True, alpha=0.3)
    _legend_below(fig, [ax], ncol=len(paths) + 2)
    fig.suptitle(title)
    return fig


# ---------------------------------------------------------------- actuators
def _limit_lines(ax, limit):
    ax.axhline(limit, **LIMIT)
    ax.axhline(-limit, **LIMIT)


def actuator_figure(runs: dict, title: str, max_thrust=None, max_torque=None):
    """Each thruster's force and each joint torque against its limit (red dashed)."""
    fig, axes = plt.subplots(3, 2, figsize=(11, 8), sharex=True, layout="constrained")
    channels = [("thrust", i, f"thrust {i + 1} (N)", max_thrust) for i in range(4)]
    channels += [("joint_torque", i, f"joint torque th{i + 1} (N m)", None if max_torque is None else max_torque[i])
                 for i in range(2)]
    for ax, (key, i, ylabel, limit) in zip(axes.flat, channels):
        peaks = []
        for name, s in runs.items():
            if key not in s:
                continue
            y = s[key][:, i]
            if len(runs) == 1:
                ax.plot(s["t"], y, color=_color(name), lw=0.8, label=name)
            else:  # several: samples faint, their mean over SMOOTH in bold (keeps the ~0.5 Hz part)
                faint(ax, s["t"], y, _color(name))
                ax.plot(s["t"], moving_mean(s["t"], y, SMOOTH), color=_color(name), lw=1.1, label=name)
            peaks.append(f"{name} {np.max(np.abs(y)):.3g}")
        peak = max((np.max(np.abs(s[key][:, i])) for s in runs.values() if key in s), default=0.0)
        if limit is not None and peak >= 0.2 * limit:
            _limit_lines(ax, limit)
            lo, hi = ax.get_ylim()
            ax.set_ylim(min(lo, -1.08 * limit), max(hi, 1.08 * limit))
        elif limit is not None:  # drawn to the limits the signal would be a flat line
            ax.text(0.01, 0.97, f"limits +/-{limit:g} off scale (peak {100 * peak / limit:.1f} % of the limit)",
                    transform=ax.transAxes, va="top", fontsize=8, color="tab:red")
        if limit is not None:
            right = ax.secondary_yaxis("right", functions=(lambda y, L=limit: 100 * y / L, lambda p, L=limit: p * L / 100))
            right.set_ylabel("% of limit", fontsize=8)
            right.tick_params(labelsize=7)
        ax.set_ylabel(ylabel)
        ax.set_title("peak |.|: " + ", ".join(peaks) + (f" (limit {limit:g})" if limit is not None else ""), fontsize=8)
        ax.grid(True, alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    axes[0, 0].plot([], [], **LIMIT, label="limit")
    _legend_below(fig, axes)
    fig.suptitle(title if len(runs) == 1 else f"{title} (faint: 100 Hz samples; bold: mean over {SMOOTH:g} s)")
    return fig


def control_input_figure(runs: dict, title: str):
    """||tau_ct|| (faint, with its 2 s moving RMS in bold) and the roughness of the
    commands: 2 s moving RMS of ||d tau_ct / dt|| and of ||d thrust / dt||, log scale."""
    fig, axes = plt.subplots(3, 1, figsize=(10, 8.5), sharex=True, layout="constrained")
    roughness = {1: [], 2: []}
    # A pose task's moments (N m) are left out of the norms: the force axes' (N) only.
    forces = slice(0, 3)
    for name, s in runs.items():
        t, c = s["t"], _color(name)
        norm = np.linalg.norm(s["tau_ct"][:, forces], axis=1)
        faint(axes[0], t, norm, c)
        axes[0].plot(t, moving_rms(t, norm, WINDOW), color=c, label=name, **BOLD)
        late = t >= min(5.0, t[-1])
        for k, key in ((1, "tau_ct"), (2, "thrust")):
            rough = rate_rms(t, s[key][:, forces] if key == "tau_ct" else s[key])
            roughness[k].append(rough)
            axes[k].plot(t, rough, color=c, label=name, **BOLD)
            axes[k].plot([], [], " ", label=f"  {name}: mean {np.mean(rough[late]):.3g} N/s after 5 s")
    skip = int(np.searchsorted(next(iter(runs.values()))["t"], 1.0))  # the first second starts from rest
    for k in (1, 2):
        _scale_for(axes[k], roughness[k], skip)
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
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=len(labels), frameon=False)
    fig.suptitle(title)
    return fig


# ---------------------------------------------------------------- errors
def error_norm_figure(runs: dict, title: str):
    """||mu_d - mu|| in mm, log scale: 100 Hz samples faint, 2 s moving RMS bold. A pose
    task (6 axes) gets two panels, the tool point's error (mm) and the orientation's (mrad):
    one norm over metres and radians would mean nothing."""
    m = next(iter(runs.values()))["ee"].shape[1]
    groups = [(slice(0, min(m, 3)), "||mu_d - mu||" if m <= 3 else "||p_d - p_WT||", "mm")]
    if m > 3:
        groups.append((slice(3, m), "||phi error||", "mrad"))
    fig, axes = plt.subplots(len(groups), 1, figsize=(10, 4.5 * len(groups)), sharex=True, layout="constrained",
                             squeeze=False)
    for ax, (cols, label, unit) in zip(axes[:, 0], groups):
        samples = []
        for name, s in runs.items():
            t, c = s["t"], _color(name)
            e = MM * np.linalg.norm(s["ee_desired"][:, cols] - s["ee"][:, cols], axis=1)
            faint(ax, t, _positive(e, 1e-4), c)
            ax.semilogy(t, _positive(moving_rms(t, e, WINDOW), 1e-4), color=c, label=name, **BOLD)
            samples.append(e[t >= min(1.0, t[-1])])
        log_bottom(ax, samples)
        ax.set_ylabel(f"{label} ({unit}, log)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(loc="upper left", bbox_to_anchor=(1.005, 1.0), frameon=False)
    axes[-1, 0].set_xlabel("t (s)")
    axes[0, 0].set_title(f"faint: 100 Hz samples; bold: RMS over {WINDOW:g} s", fontsize=9)
    fig.suptitle(title)
    return fig


def axis_error_figure(runs: dict, title: str):
    """Per axis: |e| = |mu_d - mu| in mm, log scale: 100 Hz samples faint, 2 s moving
    RMS bold."""
    names = TASK_AXES[: next(iter(runs.values()))["ee"].shape[1]]
    height = 3.25 if len(names) <= 3 else 2.4
    fig, axes = plt.subplots(len(names), 1, figsize=(10, height * len(names)), sharex=True, layout="constrained")
    for k, axis in enumerate(names):
        ax = axes[k]
        samples = []
        for name, s in runs.items():
            t, c = s["t"], _color(name)
            e = MM * np.abs(s["ee_desired"][:, k] - s["ee"][:, k])
            faint(ax, t, _positive(e, 1e-4), c)
            ax.semilogy(t, _positive(moving_rms(t, e, WINDOW), 1e-4), color=c, label=name, **BOLD)
            samples.append(e[t >= min(1.0, t[-1])])
        log_bottom(ax, samples, share=5.0)  # |e| of one axis dips to 0 at each crossing
        ax.set_ylabel(f"|error {axis}| ({error_unit(k)}, log)")
        ax.grid(True, which="both", alpha=0.3)
    axes[-1].set_xlabel("t (s)")
    axes[0].set_title(f"faint: 100 Hz samples; bold: RMS over {WINDOW:g} s", fontsize=9)
    _legend_below(fig, axes)
    fig.suptitle(title)
    return fig


# ---------------------------------------------------------------- estimator
def estimator_figure(series, label: str, title: str):
    """Per axis: the true lumped disturbance tau_dis (reconstructed, disturbance_
    reconstruction.py; faint samples, moving mean over SMOOTH bold) and the estimate
    tau^_dis; below, the 2 s moving RMS of the estimate's error against the smoothed
    true value, per axis (log)."""
    t = series["t"]
    true, est = series["tau_dis"], series["tau_dis_hat"]
    names = TASK_AXES[: true.shape[1]]
    height = 2.85 if len(names) <= 3 else 2.3
    fig, axes = plt.subplots(len(names) + 1, 1, figsize=(10, height * (len(names) + 1)), sharex=True, layout="constrained")
    smooth = moving_mean(t, true, SMOOTH)
    late = t >= min(5.0, t[-1])
    errors = []
    for k, axis in enumerate(names):
        ax = axes[k]
        faint(ax, t, true[:, k], "0.5", alpha=0.3)
        ax.plot(t, smooth[:, k], color="k", lw=1.1,
                label=f"true tau_dis (reconstructed; faint: 100 Hz, bold: mean over {SMOOTH:g} s)")
        ax.plot(t, est[:, k], color=_color(label) or "tab:blue", lw=1.1, label=f"estimate tau^_dis ({label})")
        both = np.concatenate([smooth[late, k], est[late, k]])
        lo, hi = np.min(both), np.max(both)
        pad = 0.3 * (hi - lo)
        ax.set_ylim(lo - pad, hi + pad)
        ax.set_ylabel(f"task force {axis} ({force_unit(k)})")
        ax.grid(True, alpha=0.3)
        err = moving_rms(t, smooth[:, k] - est[:, k], WINDOW)
        errors.append(err)
        axes[-1].plot(t, err, label=f"{axis}", lw=1.2, color=("tab:purple", "tab:brown", "tab:olive", "tab:cyan", "tab:pink", "tab:gray")[k])
        u = force_unit(k)
        ax.set_title(f"{axis}: mean after 5 s: true {np.mean(true[late, k]):.3g} {u}, estimate {np.mean(est[late, k]):.3g} {u} "
                     f"(faint samples clipped to the view)", fontsize=9)
    _scale_for(axes[-1], errors)
    axes[-1].set_ylabel("RMS of error (N" + (", N m" if len(names) > 3 else "") + ")")
    axes[-1].set_xlabel("t (s)")
    axes[-1].set_title(f"estimation error: tau_dis (mean over {SMOOTH:g} s) - tau^_dis, RMS over {WINDOW:g} s", fontsize=9)
    axes[-1].grid(True, which="both", alpha=0.3)
    axes[-1].legend(loc="upper left", bbox_to_anchor=(1.005, 1.0), frameon=False)
    _legend_below(fig, axes[:-1], ncol=1)
    fig.suptitle(title)
    return fig


def estimator_error_figure(runs: dict, title: str):
    """Per axis, the 2 s moving RMS of tau_dis (mean over SMOOTH) - tau^_dis of each run."""
    fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True, layout="constrained")
    errors = []
    for k, axis in enumerate("xy"):
        for name, s in runs.items():
            if "tau_dis" not in s:
                continue
            err = moving_rms(s["t"], moving_mean(s["t"], s["tau_dis"][:, k], SMOOTH) - s["tau_dis_hat"][:, k], WINDOW)
            errors.append(err)
            axes[k].plot(s["t"], err, color=_color(name), label=name, **BOLD)
        axes[k].set_ylabel(f"RMS error {axis} (N)")
        axes[k].grid(True, which="both", alpha=0.3)
    for ax in axes:  # one scale for both axes, so x and y compare
        _scale_for(ax, errors)
    axes[-1].set_xlabel("t (s)")
    axes[0].set_title(f"tau_dis (true, reconstructed, mean over {SMOOTH:g} s) - tau^_dis (estimate), RMS over {WINDOW:g} s",
                      fontsize=9)
    _legend_below(fig, axes)
    fig.suptitle(title)
    return fig


# ---------------------------------------------------------------- one run
def run_figures(series, directory, label="proposed", scenario=None) -> list[pathlib.Path]:
    """fig08_control_input.png ... fig14_disturbance_estimate.png for one controlled run.
    `scenario` gives the actuator limits; fig14 needs series["tau_dis"] (runner.write_run
    reconstructs it)."""
    d = pathlib.Path(directory)
    t = series["t"]
    err = series["ee_desired"] - series["ee"]
    runs = {label: series}
    written = [save_figure(control_input_figure(runs, f"Fig. 8 - control input ({label})"), d / "fig08_control_input.png")]
    max_thrust = scenario.thrusters.max_thrust if scenario is not None else None
    max_torque = list(scenario.joint_motors.max_torque) if scenario is not None else None
    if "joint_torque" in series:
        fig = actuator_figure(runs, f"Thrusts and joint torques against their limits ({label})", max_thrust, max_torque)
        written.append(save_figure(fig, d / "fig08b_actuators.png"))
    written.append(save_figure(error_norm_figure(runs, f"Fig. 9 - norm of the task-space error ({label})"),
                               d / "fig09_error_norm.png"))

    u, v, r = body_velocities(series)
    fig, ax = plt.subplots(3, 2, figsize=(10, 6.5), sharex=True, layout="constrained")
    panels = [
        (series["q"][:, 0], "x (m)"), (u, "u (m/s)"), (series["q"][:, 1], "y (m)"),
        (v, "v (m/s)"), (np.degrees(series["q"][:, 2]), "psi (deg)"), (r, "r (rad/s)"),
    ]
    for a, (y, name) in zip(ax.ravel(), panels):
        a.plot(t, y, color=_color(label), lw=0.9)
        a.set_ylabel(name)
        a.grid(True, alpha=0.3)
    ax[-1, 0].set_xlabel("t (s)")
    ax[-1, 1].set_xlabel("t (s)")
    fig.suptitle(f"Fig. 10 - vehicle motion ({label})")
    written.append(save_figure(fig, d / "fig10_vehicle_motion.png"))

    fig, ax = plt.subplots(figsize=(10, 4), layout="constrained")
    ax.plot(t, np.degrees(series["q"][:, 3]), label="theta1")
    ax.plot(t, np.degrees(series["q"][:, 4]), label="theta2")
    ax.set_ylabel("joint angle (deg)")
    ax.set_xlabel("t (s)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.005, 1.0), frameon=False)
    ax.set_title(f"Fig. 11 - joint angles ({label})")
    written.append(save_figure(fig, d / "fig11_joint_angles.png"))

    fig, ax = plt.subplots(2, 2, figsize=(11, 6), sharex=True, layout="constrained")
    late = t >= min(5.0, t[-1])
    for k, axis in enumerate("xy"):
        ax[0, k].plot(t, series["ee"][:, k], color=_color(label), lw=1.6, label=label)
        ax[0, k].plot(t, series["ee_desired"][:, k], "k--", lw=0.9, label="desired")
        ax[0, k].set_ylabel(f"{axis}_t (m)")
        e = MM * err[:, k]
        ax[1, k].plot(t, e, color=_color(label), lw=0.8)
        lim = 1.2 * np.max(np.abs(e[late]))
        if np.max(np.abs(e)) > lim > 0:
            ax[1, k].set_ylim(-lim, lim)
            ax[1, k].text(0.01, 0.97, f"start-up peak {np.max(np.abs(e)):.1f} mm off scale", transform=ax[1, k].transAxes,
                          va="top", fontsize=8, color="0.3")
        ax[1, k].axhline(0, color="k", lw=0.5)
        ax[1, k].set_ylabel(f"error {axis} (mm)")
        ax[1, k].set_xlabel("t (s)")
        for a in ax[:, k]:
            a.grid(True, alpha=0.3)
    _legend_below(fig, ax, ncol=2)
    fig.suptitle(f"Fig. 12 - task-space positions and errors ({label})")
    written.append(save_figure(fig, d / "fig12_task_space.png"))

    fig = path_figure(t, series["ee_desired"], {label: series["ee"]}, f"Fig. 13 - end-effector path ({label})")
    written.append(save_figure(fig, d / "fig13_xy_path.png"))
    if "tau_dis" in series and "tau_dis_hat" in series:
        fig = estimator_figure(series, label, f"Disturbance estimator: estimate against the true lumped disturbance ({label})")
        written.append(save_figure(fig, d / "fig14_disturbance_estimate.png"))
    return written


# ---------------------------------------------------------------- several runs
def overlay_figures(runs: dict, directory, scenario=None) -> list[pathlib.Path]:
    """Error norm, per-axis error, control input and its roughness, actuators, path and
    (where series hold tau_dis) the estimator's error of several controllers."""
    d = pathlib.Path(directory)
    written = [
        save_figure(error_norm_figure(runs, "Norm of the task-space error (cf. Fig. 9)"), d / "overlay_error_norm.png"),
        save_figure(axis_error_figure(runs, "Task-space error per axis (cf. Fig. 12)"), d / "overlay_axis_error.png"),
        save_figure(control_input_figure(runs, "Control input and its smoothness (cf. Fig. 8)"), d / "overlay_control_input.png"),
    ]
    if all("joint_torque" in s for s in runs.values()):
        max_thrust = scenario.thrusters.max_thrust if scenario is not None else None
        max_torque = list(scenario.joint_motors.max_torque) if scenario is not None else None
        fig = actuator_figure(runs, "Thrusts and joint torques against their limits", max_thrust, max_torque)
        written.append(save_figure(fig, d / "overlay_actuators.png"))
    first = next(iter(runs.values()))
    fig = path_figure(first["t"], first["ee_desired"], {name: s["ee"] for name, s in runs.items()},
                      "End-effector paths (cf. Fig. 13)")
    written.append(save_figure(fig, d / "overlay_xy_path.png"))
    if any("tau_dis" in s for s in runs.values()):
        fig = estimator_error_figure(runs, "Disturbance estimator: error against the true lumped disturbance")
        written.append(save_figure(fig, d / "overlay_disturbance_estimate.png"))
    return written
