"""`auvms sweep`: runs over a grid of scenario values, and the paper's Figs. 14-16.

A parameter is `KEY=V1,V2,...` (YAML values; `[1, 2]` lists allowed) or `KEY=START:STOP:N`
(N values, evenly spaced). A number given for a fixed-size list key fills every entry
(`controller.Kc=5` sets Kc = [5], 5 on every task axis), the rule of `--set` and YAML files
(`scenario.broadcast_value`). Several parameters make a grid. Each grid point runs once
per controller on the same scenario and seed.

Presets reproduce the paper's sweeps (PAPER.md section 6), NL-PID against the proposed
controller as in the paper's figures:
    kc      controller.Kc = 5 ... 50            (Fig. 14)
    gamma   controller.Gamma = 2 ... 7          (Fig. 15)
    lambda  controller.Lambda = 1 ... 5         (Fig. 16: the paper's 2 - 3.5 and beyond)

and one that goes past the paper, all three controllers (docs/results.md, section 6):
    gamma_wide  controller.Gamma = 2 ... 200 kg/s, log-spaced, with L-PID too: where the
                estimator outpaces the loop and the paper's ranking of Table 2 appears
"""

from __future__ import annotations

import csv
import itertools
import json
import math
import pathlib

import numpy as np
from pydrake.common.yaml import yaml_load_data

from auvms_drake.control.controller_names import TABLE_ORDER
from auvms_drake.control.task_axes import ordered
from auvms_drake.errors import ScenarioError
from auvms_drake.report.outputs import write_atomically
from auvms_drake.report.plotting import moving_rms, save_figure
from auvms_drake.scenario import apply_overrides, broadcast_value, dump_scenario
from auvms_drake.scenario.io import check_keys_and_types
from auvms_drake.scenario.tree import Scenario
from auvms_drake.studies.batch import RunSpec, controllers_of, load_series, record_metric

PRESETS = {
    "kc": ["controller.Kc=5,10,20,30,40,50"],
    "gamma": ["controller.Gamma=2,3,4,5,6,7"],
    "lambda": ["controller.Lambda=1,1.5,2,2.5,3,3.5,4,5"],
    "gamma_wide": ["controller.Gamma=2,3,5,7,10,15,20,30,50,70,100,120,150,200"],
}
# The two nonlinear laws, in Table 2's order (l-pid first there, left out here)...
PRESET_CONTROLLERS = tuple(c for c in TABLE_ORDER if c != "l-pid")
# ...but presets whose point is the comparison with the linear PID run it too.
_PRESET_CONTROLLERS_OF = {"gamma_wide": TABLE_ORDER}


def preset_controllers(preset: str) -> tuple[str, ...]:
    """The controllers a preset runs unless --controllers says otherwise."""
    return _PRESET_CONTROLLERS_OF.get(preset, PRESET_CONTROLLERS)


METRICS = ("max_error", "rms", "l2")


def _split_top_level(text: str) -> list[str]:
    """Splits on commas outside brackets and braces."""
    items, depth, current = [], 0, ""
    for ch in text:
        depth += ch in "[{"
        depth -= ch in "]}"
        if ch == "," and depth == 0:
            items.append(current)
            current = ""
        else:
            current += ch
    items.append(current)
    return [i.strip() for i in items]


def _current_value(scenario: Scenario, key: str):
    node = scenario
    for part in key.split("."):
        if isinstance(node, dict):  # e.g. controller.uncertainty_factors.coulomb: any entry
            node = node.get(part)
        elif hasattr(node, part):
            node = getattr(node, part)
        else:
            _unknown_key(key)
    return node


def _unknown_key(key: str):
    """ScenarioError for an unknown --param key in the words --set and a file use (a close
    match, a wrong case, or where a key of auvms-drake 0.1 lives now)."""
    data = None
    for part in reversed(key.split(".")):
        data = {part: data}
    try:
        check_keys_and_types(Scenario, data)
    except ScenarioError as e:
        raise ScenarioError(f"--param '{key}': {e}") from None
    raise ScenarioError(f"--param '{key}': unknown scenario key")


def parse_param(text: str, scenario: Scenario) -> tuple[str, list]:
    """('controller.Kc', [[5], [10], ...]) from 'controller.Kc=5,10' (a number for a list: scenario.broadcast_value)."""
    if "=" not in text:
        raise ScenarioError(f"--param '{text}': expected KEY=V1,V2,... or KEY=START:STOP:N")
    key, spec = (s.strip() for s in text.split("=", 1))
    _current_value(scenario, key)  # an unknown key fails here, before any value is parsed
    if spec.count(":") == 2 and "[" not in spec:
        try:
            start, stop, n = spec.split(":")
            values = [float(v) for v in np.linspace(float(start), float(stop), int(n))]
        except ValueError:
            raise ScenarioError(f"--param '{text}': START:STOP:N needs two numbers and a count") from None
    else:
        try:
            values = [yaml_load_data(data=f"v: {item}")["v"] for item in _split_top_level(spec)]
        except Exception:
            raise ScenarioError(f"--param '{text}': values must be YAML scalars or [lists]") from None
    if not values or any(v is None for v in values):
        raise ScenarioError(f"--param '{text}': empty value")
    return key, [broadcast_value(key, v) for v in values]  # the rule of --set and YAML files


def _yaml(value) -> str:
    return json.dumps(value)  # JSON is YAML for numbers, strings and lists


def _label_value(value):
    """The value that names a grid point in tables and legends: a list whose entries are
    all equal is shown as that number."""
    if isinstance(value, list) and value and all(v == value[0] for v in value):
        return value[0]
    return value


def sweep_specs(scenario: Scenario, params: list[str], controllers) -> list[RunSpec]:
    """One spec per (grid point, controller); invalid values fail here, naming the key."""
    parsed = [parse_param(p, scenario) for p in params]
    if not parsed:
        raise ScenarioError("sweep needs at least one --param or a --preset")
    keys = [key for key, _ in parsed]
    for key in keys:
        if keys.count(key) > 1:
            raise ScenarioError(f"--param '{key}' is given twice (a --preset sets its key too)")
    specs = []
    for index, combo in enumerate(itertools.product(*(values for _, values in parsed))):
        overrides = [f"{key}={_yaml(value)}" for (key, _), value in zip(parsed, combo)]
        resolved = apply_overrides(scenario, overrides)
        text = dump_scenario(resolved)
        labels = {key: _label_value(value) for (key, _), value in zip(parsed, combo)}
        for controller in controllers:
            specs.append(RunSpec(f"p{index:03d}-{controller}", controller, text, labels))
    return specs


# ---------------------------------------------------------------- summary
def _rows(records):
    rows = []
    for r in records:
        # labels already hold _label_value's form (sweep_specs)
        row = {"run_id": r["run_id"], "controller": r["controller"], **r["labels"], "status": r["status"], "error": r.get("error", "")}
        for group in ("norm", "norm_after_5s"):
            for metric in METRICS:
                row[f"{group}_{metric}"] = record_metric(r, group, metric)
        for metric in METRICS:
            for axis in ordered((r.get("metrics") or {}).get("tracking") or {}):
                row[f"{axis}_{metric}"] = record_metric(r, "tracking", metric, axis)
        rows.append(row)
    return rows


def write_summary(records, out, params_keys) -> list[pathlib.Path]:
    """sweep.csv, sweep.json, sweep.md and the two figures, each written atomically."""
    out = pathlib.Path(out)
    records = sorted(records, key=lambda r: r["run_id"])
    rows = _rows(records)
    columns = list(rows[0].keys()) if rows else []

    def csv_text(f):
        w = csv.DictWriter(f, fieldnames=columns)
        w.writeheader()
        w.writerows(rows)

    written = [write_atomically(out / "sweep.csv", csv_text)]
    written.append(write_atomically(out / "sweep.json", lambda f: json.dump(rows, f, indent=1, default=str)))
    lines = [
        "# Sweep: norm of the task-space error ‖mu_d - mu‖ (m; a pose task: of its tool point)",
        "",
        "RMS and max over the whole run and from t = 5 s on; `status` other than ok names the failure.",
        "",
        "| " + " | ".join(["controller", *params_keys, "RMS", "max", "RMS after 5 s", "max after 5 s", "status"]) + " |",
        "|" + "---|" * (len(params_keys) + 6),
    ]
    for row in rows:
        cells = [row["controller"], *(str(row[k]) for k in params_keys)]
        cells += [f"{row[c]:.4g}" for c in ("norm_rms", "norm_max_error", "norm_after_5s_rms", "norm_after_5s_max_error")]
        cells.append(row["status"] if row["status"] == "ok" else f"{row['status']}: {row['error'][:80]}")
        lines.append("| " + " | ".join(cells) + " |")
    lines += sensitivity_lines(rows, params_keys)
    written.append(write_atomically(out / "sweep.md", lambda f: f.write("\n".join(lines) + "\n")))
    written += sweep_figures(records, out, params_keys)
    return written


def sensitivity_lines(rows, params_keys) -> list[str]:
    """Per controller, the spread of each error measure over the swept values:
    min, max and max/min (1 = insensitive), over the runs that finished."""
    lines = ["", f"Spread over the swept values of {', '.join(params_keys)} (mm; max/min = 1 is insensitive):", "",
             "| controller | measure | min | max | max/min |", "|---|---|---|---|---|"]
    for controller in controllers_of(rows):
        for column, name in (("norm_rms", "RMS ‖e‖"), ("norm_max_error", "max ‖e‖"),
                             ("norm_after_5s_rms", "RMS ‖e‖, t >= 5 s"), ("norm_after_5s_max_error", "max ‖e‖, t >= 5 s")):
            values = [r[column] for r in rows if r["controller"] == controller and r["status"] == "ok" and not math.isnan(r[column])]
            if values:
                lo, hi = min(values), max(values)
                lines.append(f"| {controller} | {name} | {1000 * lo:.3f} | {1000 * hi:.3f} | {hi / lo:.2f} |")
    return lines


def sweep_figures(records, out, params_keys) -> list[pathlib.Path]:
    """fig_sweep_error_norm.png (||e(t)|| per grid point, one panel per controller, like
    the paper's Figs. 14-16) and fig_sweep_summary.png (RMS and max against the first
    parameter). mm; every grid point its own colour; legends below the axes."""
    import matplotlib.pyplot as plt

    from auvms_drake.report.plotting import BOLD, WINDOW, distinct_colors, log_bottom, log_if_decades, plain_log_ticks

    out = pathlib.Path(out)
    controllers = controllers_of(records)
    key = params_keys[0]
    others = params_keys[1:]

    def short(k):
        return k.split(".")[-1]

    # One colour per grid point (all swept values together), the same in every panel.
    points = list(dict.fromkeys(json.dumps([r["labels"][k] for k in params_keys]) for r in records))
    colors = distinct_colors(len(points))

    def point_of(r):
        return points.index(json.dumps([r["labels"][k] for k in params_keys]))

    def label_of(r):
        return ", ".join(f"{short(k)} = {r['labels'][k]}" for k in params_keys)

    fig, axes = plt.subplots(1, len(controllers), figsize=(6 * len(controllers), 4.6), sharey=True, squeeze=False,
                             layout="constrained")
    samples, legend = [], {}
    for ax, controller in zip(axes[0], controllers):
        for r in sorted((r for r in records if r["controller"] == controller), key=point_of):
            series = load_series(out, r["run_id"]) if r["status"] == "ok" else None
            if series is None:
                continue
            color = colors[point_of(r)]
            e = 1000 * series["error_norm"]
            ax.semilogy(series["t"], np.maximum(e, 1e-6), color=color, lw=0.4, alpha=0.2)
            line, = ax.semilogy(series["t"], np.maximum(moving_rms(series["t"], e, WINDOW), 1e-6), color=color, **BOLD)
            legend.setdefault(point_of(r), (line, label_of(r)))
            samples.append(e[series["t"] >= 1.0])
        ax.set_title(controller)
        ax.set_xlabel("t (s)")
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes[0]:
        log_bottom(ax, samples, share=1.0)
    axes[0][0].set_ylabel("||mu_d - mu|| (mm, log scale)")
    handles = [legend[i] for i in sorted(legend)]
    fig.legend([h for h, _ in handles], [lab for _, lab in handles], loc="outside lower center",
               ncol=min(len(handles), 7), fontsize=8, frameon=False)
    fig.suptitle(f"Norm of the task-space error for each {key} (faint: samples; bold: RMS over {WINDOW:g} s)")
    paths = [save_figure(fig, out / "fig_sweep_error_norm.png")]

    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5), sharex=True, layout="constrained")
    panels = (("norm", "rms", "RMS ‖e‖, whole run"), ("norm", "max_error", "max ‖e‖, whole run"),
              ("norm_after_5s", "rms", "RMS ‖e‖, t >= 5 s"), ("norm_after_5s", "max_error", "max ‖e‖, t >= 5 s"))
    curves = []  # (controller, tag): one colour each
    for controller in controllers:
        for r in records:
            if r["controller"] == controller:
                tag = ", ".join(f"{short(o)}={r['labels'][o]}" for o in others)
                if (controller, tag) not in curves:
                    curves.append((controller, tag))
    from auvms_drake.report.plotting import COLORS

    if others:
        curve_colors = distinct_colors(len(curves))
    else:
        curve_colors = [COLORS.get(c) for c, _ in curves]
    markers = {c: m for c, m in zip(controllers, "osD^v<>")}
    xs = []
    for ax, (group, metric, title) in zip(axes.flat, panels):
        ys = []
        for (controller, tag), color in zip(curves, curve_colors):
            pts = []
            for r in records:
                if r["controller"] != controller or not isinstance(r["labels"][key], (int, float)):
                    continue
                if ", ".join(f"{short(o)}={r['labels'][o]}" for o in others) == tag:
                    pts.append((r["labels"][key], record_metric(r, group, metric)))
            if not pts or all(math.isnan(y) for _, y in pts):
                continue  # every run of this curve failed
            pts.sort()
            x, y = zip(*pts)
            xs += list(x)
            ys.append(np.asarray(y) * 1000)
            ax.plot(x, ys[-1], marker=markers[controller], ls="-", color=color, ms=4,
                    label=controller + (f" ({tag})" if tag else ""))
        log_if_decades(ax, ys, ratio=10.0)
        ax.set_title(title)
        ax.set_ylabel("mm" + (" (log)" if ax.get_yscale() == "log" else ""))
        ax.grid(True, which="both", alpha=0.3)
    xs = [x for x in xs if isinstance(x, (int, float)) and math.isfinite(x)]
    if xs and min(xs) > 0 and max(xs) / min(xs) >= 10:
        for ax in axes.flat:
            ax.set_xscale("log")
            plain_log_ticks(ax.xaxis)
    for ax in axes[1]:
        ax.set_xlabel(key + (" (log)" if axes[1][0].get_xscale() == "log" else ""))
    handles, labels = axes[0][0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=min(len(labels), 4), fontsize=8, frameon=False)
    fig.suptitle(f"Sensitivity to {key} (missing points: runs that failed)")
    paths.append(save_figure(fig, out / "fig_sweep_summary.png"))
    return paths
