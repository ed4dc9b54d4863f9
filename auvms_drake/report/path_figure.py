"""The tool's path against the desired one: projections, a zoom, the cross-track deviation.

Cf. the paper's Fig. 13 (the end-effector path). A 2-axis (planar) task is drawn in its
plane with a zoom on the worst deviation; a 3-D task in three projections of W. The
deviation from the desired polyline is signed in 2-D (+ to the left of travel) and a
distance in 3-D.
"""

from __future__ import annotations

import matplotlib.patches
import numpy as np

from auvms_drake.report.plotting import BOLD, MM, WINDOW, color_of, faint, fixed_layout, legend_below, moving_rms, plot, plt


# ---------------------------------------------------------------- path geometry
BLOCK = 8  # segments per block of the nearest-segment search

def path_deviation(desired, actual, window: int = 200):
    """Cross-track deviation of `actual` from the polyline `desired` (same rows, m; 2 or 3
    columns) and the arc length along `desired` of the nearest point (m).

    For sample i the nearest point is sought on the desired segments within +/- window
    samples of i (the path never comes back within millimetres of itself in 2 s, while
    a global search would jump to another leg where the path closes). In 2-D the deviation
    is signed, positive to the left of the desired direction of travel; in 3-D it is the
    distance.
    """
    desired = np.asarray(desired, dtype=float)
    actual = np.asarray(actual, dtype=float)
    n = len(desired)
    if n < 2:
        return np.zeros(n), np.zeros(n)
    a, seg = desired[:-1], np.diff(desired, axis=0)
    seg_len2 = np.einsum("ij,ij->i", seg, seg)
    arc = np.concatenate([[0.0], np.cumsum(np.sqrt(seg_len2))])
    rows = np.arange(n)

    def nearest_on(j):
        """(squared distance, fraction along) of each sample's nearest point on segment j."""
        d = actual - a[j]
        s = np.clip(np.einsum("ij,ij->i", d, seg[j]) / np.maximum(seg_len2[j], 1e-300), 0.0, 1.0)
        return np.einsum("ij,ij->i", d - s[:, None] * seg[j], d - s[:, None] * seg[j]), s

    # Exact, without trying every candidate: the segments go in blocks of BLOCK, each inside
    # a ball (centre, radius); a block whose ball is farther from a sample than the best
    # segment found so far cannot hold a nearer one. Blocks nearest first, so that most
    # samples look into one or two of their ~50 blocks.
    blocks = np.arange(0, n - 1, BLOCK)
    vertices = [desired[b:min(b + BLOCK, n - 1) + 1] for b in blocks]
    centres = np.array([v.mean(axis=0) for v in vertices])
    radii = np.array([np.sqrt(np.max(np.sum((v - c) ** 2, axis=1))) for v, c in zip(vertices, centres)])
    first = np.clip(rows - window, 0, n - 2)  # the window: segments first..last of each sample
    last = np.clip(rows + window - 1, 0, n - 2)
    lo_block, hi_block = first // BLOCK, last // BLOCK
    count = int(np.max(hi_block - lo_block)) + 1
    candidate = np.minimum(lo_block[:, None] + np.arange(count)[None, :], len(blocks) - 1)
    gap = np.linalg.norm(actual[:, None, :] - centres[candidate], axis=2) - radii[candidate]
    gap[lo_block[:, None] + np.arange(count)[None, :] > hi_block[:, None]] = np.inf
    order = np.argsort(gap, axis=1)
    best2, best_j = np.full(n, np.inf), np.zeros(n, dtype=int)
    for rank in range(count):
        block = candidate[rows, order[:, rank]]
        bound = gap[rows, order[:, rank]]
        todo = np.flatnonzero((bound <= np.sqrt(best2)) & np.isfinite(bound))
        if todo.size == 0:
            break
        for k in range(BLOCK):
            j = blocks[block[todo]] + k
            inside = (j >= first[todo]) & (j <= last[todo])
            j = np.minimum(j, n - 2)
            d = actual[todo] - a[j]
            sj = np.clip(np.einsum("ij,ij->i", d, seg[j]) / np.maximum(seg_len2[j], 1e-300), 0.0, 1.0)
            r = d - sj[:, None] * seg[j]
            d2 = np.where(inside, np.einsum("ij,ij->i", r, r), np.inf)
            # equal distances (a hold repeats a point): the first segment, as a full search finds
            better = (d2 < best2[todo]) | ((d2 == best2[todo]) & (j < best_j[todo]))
            best2[todo[better]], best_j[todo[better]] = d2[better], j[better]
    d2, s = nearest_on(best_j)
    deviation = np.sqrt(d2)
    if desired.shape[1] == 2:
        d = actual - a[best_j]
        deviation *= np.sign(seg[best_j, 0] * d[:, 1] - seg[best_j, 1] * d[:, 0])
    return deviation, arc[best_j] + s * np.sqrt(seg_len2[best_j])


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


_VIEWS = {2: ((0, 1, "top view"),), 3: ((0, 1, "top view"), (0, 2, "side view"), (1, 2, "front view"))}


def path_figure(t, desired, paths: dict, title: str, after: float = 5.0, vehicle=None):
    """The desired tool path (dashed black) with its start and direction, each actual path
    and (one run) the vehicle origin's, in the plane of a 2-axis task, or in three
    projections of a 3-D one; for a 2-axis task a zoom on the worst deviation after `after`
    s; below, the cross-track deviation (mm) along the path."""
    dims = desired.shape[1]
    views = _VIEWS[dims]
    fig = plt.figure(figsize=(11, 8.5) if dims == 2 else (13, 8.5))
    columns = 2 if dims == 2 else 3
    grid_spec = fig.add_gridspec(2, columns, height_ratios=[2.2, 1], width_ratios=[1.35, 1] if dims == 2 else None)
    view_axes = [fig.add_subplot(grid_spec[0, k]) for k in range(len(views))]
    dev_ax = fig.add_subplot(grid_spec[1, :])
    deviations = {name: path_deviation(desired, ee) for name, ee in paths.items()}
    names = "xyz"
    # The whole paths at metres: every few samples are as many as the view resolves (the zoom
    # below draws every sample).
    step = max(1, len(desired) // 3000)
    for ax, (i, j, label) in zip(view_axes, views):
        if vehicle is not None:
            ax.plot(vehicle[::step, i], vehicle[::step, j], color="tab:purple", lw=0.9, alpha=0.6, label="vehicle origin Bo")
        for name, ee in paths.items():
            ax.plot(ee[::step, i], ee[::step, j], color=color_of(name), lw=1.6, label=name, zorder=3)
        ax.plot(desired[::step, i], desired[::step, j], "k--", lw=0.9, label="desired", zorder=5)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel(f"{names[i]} (m)")
        ax.set_ylabel(f"{names[j]} (m)")
        ax.plot(*desired[0, [i, j]], "o", ms=9, mfc="none", mec="k", mew=1.5, zorder=7, label="start (t = 0)")
        ax.plot(*desired[-1, [i, j]], "s", ms=6, mfc="none", mec="k", mew=1.2, zorder=7, label="end")
        _direction_arrows(ax, desired[:, [i, j]])
        ax.set_title(f"{label} (arrows: direction of travel)" if dims == 3 else "tool path (arrows: direction of travel)",
                     fontsize=10 if dims == 2 else 9)
        ax.grid(True, alpha=0.3)
    ax = view_axes[0]
    for tk in (30, 60, 90, 120, 150):
        if t[0] <= tk <= t[-1] and dims == 2:
            p = desired[np.searchsorted(t, tk)]
            ax.plot(*p, "k.", ms=5, zorder=7)
            ax.annotate(f"{tk} s", p, xytext=(4, 4), textcoords="offset points", fontsize=8)

    late = t >= min(after, t[-1])
    if dims == 2:
        _zoom(fig.add_subplot(grid_spec[0, 1]), ax, t, desired, paths, deviations, late, after)

    for name, (d, s) in deviations.items():
        if len(paths) == 1:
            plot(dev_ax, s, MM * d, color=color_of(name), lw=0.7, label=name)
        else:  # several: the samples faint, their RMS over WINDOW (of time) in bold
            faint(dev_ax, s, MM * d, color_of(name))
            dev_ax.plot(s, MM * moving_rms(t, d, WINDOW), color=color_of(name), label=name, **BOLD)
    if len(paths) > 1:
        dev_ax.set_title(f"faint: 100 Hz samples{' (signed)' if dims == 2 else ''}; bold: RMS over {WINDOW:g} s", fontsize=9)
    ticks = _time_ticks(t, desired, _tick_times(t))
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
        dev_ax.set_ylim(-lim if dims == 2 else 0.0, lim)
        dev_ax.text(0.005, 0.97, f"start-up peak {MM * peak:.1f} mm off scale", transform=dev_ax.transAxes,
                    va="top", fontsize=8, color="0.3")
    dev_ax.axhline(0, color="k", lw=0.6)
    dev_ax.set_xlabel("arc length along the desired path (m); top: desired time")
    dev_ax.set_ylabel("cross-track deviation (mm)\n+ left of travel" if dims == 2 else "distance from the desired path (mm)")
    dev_ax.grid(True, alpha=0.3)
    handles = ax.get_legend_handles_labels()[1]
    rows = legend_below(fig, [ax], ncol=min(len(handles), 6))
    fig.suptitle(title)
    return fixed_layout(fig, hspace=0.75, wspace=1.0, legend_rows=rows)


def _tick_times(t):
    """Five to seven round times along the run for the deviation's top axis."""
    span = float(t[-1] - t[0])
    step = next((s for s in (1, 2, 5, 10, 20, 30, 60, 120, 300) if span / s <= 7), 600)
    return [float(x) for x in np.arange(step, t[-1], step)]


def _zoom(zoom, ax, t, desired, paths, deviations, late, after):
    """A window in mm around the largest deviation after the start-up, a few times its size,
    with its frame drawn on the path."""
    worst_name = max(deviations, key=lambda n: np.max(np.abs(deviations[n][0][late])))
    dev = deviations[worst_name][0]
    k = np.flatnonzero(late)[np.argmax(np.abs(dev[late]))]
    half = max(4 * abs(dev[k]), 0.004)
    centre = np.round(paths[worst_name][k], 3)
    window = slice(max(0, k - 1500), k + 1500)  # 30 s either side: enough to pass through
    for name, ee in paths.items():
        zoom.plot(MM * (ee[window, 0] - centre[0]), MM * (ee[window, 1] - centre[1]), color=color_of(name), lw=1.6, zorder=3)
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


__all__ = ["path_figure", "path_deviation"]
