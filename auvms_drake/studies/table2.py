"""`auvms table2`: the paper's Table 2 on any scenario, the three laws on the same conditions.

Writes table2.md, table2.csv and table2.json (max |e|, RMS and L2 per task axis, over the
whole run and from t = 5 s on, with the ranking per axis and metric: studies/ranking.py),
the overlay figures and each law's time series in its own folder. On the paper's planar
AUVMS (its model and task axes x, y) the paper's own Table 2 is set beside ours and the
rankings compared. Errors in mm (mrad on a pose task's rotational axes).
"""

from __future__ import annotations

import csv

from auvms_drake.control.controller_names import TABLE_ORDER
from auvms_drake.control.task_axes import error_unit, is_rotational
from auvms_drake.report.disturbance_reconstruction import with_true_disturbance
from auvms_drake.report.outputs import atomic_directory, write_json, write_timeseries
from auvms_drake.simulation.run import simulate_run
from auvms_drake.studies.ranking import (
    ANALYSIS, DEFAULT_REL_TOL, METRIC_NAMES, METRICS, comparison_lines, rankings, ranking_text,
)
from auvms_drake.vehicles import paper_auvms

AFTER = 5.0  # s: the ranking's window starts here (the start-up transient excluded)


def paper_reference(scenario, axes) -> dict | None:
    """The paper's Table 2 when the scenario is the paper's AUVMS on its task (else None)."""
    if scenario.model.file == paper_auvms.MODEL_URL and list(axes) == ["x", "y"]:
        return paper_auvms.TABLE2
    return None


def _unit_text(axes) -> str:
    rotational = [a for a in axes if is_rotational(a)]
    return "mm" + (f"; {', '.join(rotational)}: mrad" if rotational else "")


def table2(scenario, out, controllers=TABLE_ORDER) -> dict:
    """Runs each law on the scenario and writes the outputs of the module docstring into
    `out`. Returns {"whole": {law: tracking}, "after": {law: tracking from t = 5 s or None},
    "paper": the paper's table or None, "ranking": {...}}."""
    from auvms_drake.report.figures import overlay_figures

    controllers = list(controllers)
    results, after, runs, walls = {}, {}, {}, {}
    for name in controllers:
        sim, series, metrics = simulate_run(scenario, name)
        results[name], after[name] = metrics["tracking"], metrics.get("tracking_after_5s")
        runs[name] = with_true_disturbance(sim, series)
        walls[name] = metrics["wall_time_s"]
    axes = list(next(iter(results.values())))
    paper = paper_reference(scenario, axes)
    late = all(after.values())
    ranking = {"tolerance": DEFAULT_REL_TOL, "ours": rankings(results)}
    if late:
        ranking["ours_after_5s"] = rankings(after)
    if paper is not None:
        ranking["paper"] = rankings({k: paper[k] for k in controllers})
    units = _unit_text(axes)
    header = "| controller | " + " | ".join(f"{a} {METRIC_NAMES[m]}" for a in axes for m in METRICS) + " |"
    rule = "|---|" + "---|" * (len(axes) * len(METRICS))

    def row(label, source):
        return f"| {label} | " + " | ".join(f"{1000 * source[a][m]:.4g}" for a in axes for m in METRICS) + " |"

    lines = [f"# Table 2: task-space error ({units}), scenario '{scenario.name}', seed {scenario.seed}", "",
             f"ME = max |e|, RMS over the logged samples, L2 = sqrt(integral e^2 dt) ({units} s^0.5), over the whole run"
             + ("; the paper's numbers beside ours." if paper else "."), "", header, rule]
    for name in controllers:
        lines.append(row(f"{name} (ours)" if paper else name, results[name]))
        if paper:
            lines.append(row(f"{name} (paper)", paper[name]))
    if late:
        lines += ["", f"Ours from t = {AFTER:g} s on (the start-up transient excluded):", "", header, rule,
                  *(row(name, after[name]) for name in controllers)]
    lines += ["", f"## Ranking (best first; '=' within {100 * DEFAULT_REL_TOL:g} % of the place's best)", ""]
    if paper:
        lines += ["Whole run, ours against the paper's Table 2:", ""]
        lines += [f"- {line}" for line in comparison_lines(results, {k: paper[k] for k in controllers})]
        lines.append("")
    window = "ours_after_5s" if late else "ours"
    lines += [f"Ours {'from t = 5 s on' if late else 'over the whole run'}:", ""]
    for key, groups in ranking[window].items():
        axis, metric = key.split("_", 1)
        lines.append(f"- {axis} {METRIC_NAMES[metric]}: {ranking_text(groups)}")
    if paper:
        lines += ["", f"This run's estimator gain: controller.Gamma = {list(scenario.controller.Gamma)} kg/s. The ranking hinges "
                  f"on it; why, and at which Gamma the paper's order appears: {ANALYSIS}."]
    lines += ["", "Wall time per run (s): " + ", ".join(f"{n} {walls[n]:.1f}" for n in controllers)]
    with atomic_directory(out, kind="table2") as tmp:
        write_json(tmp / "table2.json", {"ours": results, "ours_after_5s": after, "paper": paper, "ranking": ranking,
                                         "wall_time_s": walls, "axes": axes,
                                         "units": {a: "rad" if error_unit(a) == "mrad" else "m" for a in axes}})
        with open(tmp / "table2.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["controller", "axis", "metric", "whole_run", "after_5s", "paper", "unit"])
            for name in controllers:
                for a in axes:
                    for m in METRICS:
                        late_value = after[name][a][m] if after[name] else float("nan")
                        theirs = paper[name][a][m] if paper else ""
                        unit = "rad" if is_rotational(a) else "m"
                        w.writerow([name, a, m, f"{results[name][a][m]:.6g}", f"{late_value:.6g}", theirs,
                                    f"{unit} s^0.5" if m == "l2" else unit])
        (tmp / "table2.md").write_text("\n".join(lines) + "\n")
        overlay_figures(runs, tmp, scenario.name, scenario)
        for name, series in runs.items():
            (tmp / name).mkdir()
            write_timeseries(tmp / name, series)
    return {"whole": results, "after": after, "paper": paper, "ranking": ranking}


__all__ = ["table2", "paper_reference", "AFTER"]
