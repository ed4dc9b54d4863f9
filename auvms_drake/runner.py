"""One run from scenario to output folder, and the paper's Table 2 from three runs."""

from __future__ import annotations

import csv
import math
import pathlib

from auvms_drake.control.controller_names import TABLE_ORDER
from auvms_drake.report.disturbance_reconstruction import model_for, reconstruct
from auvms_drake.report.outputs import atomic_directory, write_json, write_timeseries
from auvms_drake.scenario import Scenario
from auvms_drake.scenario_io import dump_scenario, scenario_kind
from auvms_drake.simulate import advance, build_simulation, metric_units, open_loop_metrics, timeseries, tracking_metrics

# Table 2 of the paper (m), keyed like `--controller`.
PAPER_TABLE2 = {
    "l-pid": {"x": {"max_error": 0.0117, "rms": 0.0037, "l2": 0.0520}, "y": {"max_error": 0.0065, "rms": 0.0021, "l2": 0.0295}},
    "nl-pid": {"x": {"max_error": 0.0041, "rms": 0.0010, "l2": 0.0149}, "y": {"max_error": 0.0027, "rms": 5.9587e-4, "l2": 0.0084}},
    "proposed": {"x": {"max_error": 0.0038, "rms": 5.3609e-4, "l2": 0.0076}, "y": {"max_error": 0.0024, "rms": 3.6017e-4, "l2": 0.0051}},
}


def simulate_run(scenario: Scenario, controller: str, live=None, realtime_rate: float = 0.0):
    """(simulation, series, metrics) for one scenario (planar or vehicle3d) and controller.

    live: a visualization.LiveView drawn while it runs; realtime_rate: pace the run at
    this multiple of real time (0: as fast as possible). Neither changes the numbers.
    """
    if scenario_kind(scenario) == "vehicle3d":  # a 3-D vehicle: run_3d.py (no live view yet)
        from auvms_drake.run_3d import simulate_vehicle_run

        return simulate_vehicle_run(scenario, controller, realtime_rate)
    sim = build_simulation(scenario, controller=controller, watch=live)
    sim.simulator.set_target_realtime_rate(realtime_rate)
    wall = advance(sim, scenario.duration)
    series = timeseries(sim)
    metrics = open_loop_metrics(series, wall, scenario.duration)
    metrics["controller"] = controller
    if controller != "none":
        metrics["tracking"] = tracking_metrics(series)
        if series["t"][-1] >= 5.0:
            metrics["tracking_after_5s"] = tracking_metrics(series, after=5.0)
    return sim, series, metrics


def write_run(directory, scenario, controller, sim, series, metrics, record=False, live=None):
    """Writes every output of one run into `directory` (an existing, empty folder).

    record: write recording.html, replayed from the logged series (the replay also goes
    to the live view's browser when there is one).
    """
    from auvms_drake.report.diagram_graph import render_graphs
    from auvms_drake.report.figures import run_figures
    from auvms_drake.report.visualization import recording_html

    directory = pathlib.Path(directory)
    if controller != "none" and math.isclose(scenario.log_period, scenario.control_period):
        # What the estimator estimates, from the logged motion (figure 14, column tau_dis).
        series = {**series, "tau_dis": reconstruct(series["t"], series["q"], series["v"], series["tau_ct"], sim.control.model)}
    write_timeseries(directory, series, controller)
    write_json(directory / "metrics.json", {**metrics, "units": metric_units(metrics)})
    (directory / "scenario.yaml").write_text(dump_scenario(scenario))
    if record:
        html = recording_html(scenario, controller, series, scene=live.scene if live is not None else None)
        (directory / "recording.html").write_text(html)
    render_graphs(sim.diagram, directory, sim.control.diagram if sim.control else None)
    if controller != "none":
        run_figures(series, directory, controller, scenario)


def _with_reconstruction(scenario: Scenario, runs: dict) -> dict:
    """The runs with the true lumped disturbance (for the estimator overlay), when the
    log samples every control period (disturbance_reconstruction.py)."""
    if not math.isclose(scenario.log_period, scenario.control_period):
        return runs
    model = model_for(scenario)
    return {name: {**s, "tau_dis": reconstruct(s["t"], s["q"], s["v"], s["tau_ct"], model)} for name, s in runs.items()}


def table2(scenario: Scenario, out, controllers=TABLE_ORDER) -> dict:
    """Runs each controller on the scenario; writes table2.{md,csv,json} and overlays.
    table2.md and table2.json also state the ranking per axis and metric (ranking.py)."""
    from auvms_drake.report.figures import overlay_figures
    from auvms_drake.studies.ranking import DEFAULT_REL_TOL, rankings, table2_ranking_lines

    results, after, runs = {}, {}, {}
    for name in controllers:
        _, series, metrics = simulate_run(scenario, name)
        results[name] = metrics["tracking"]
        after[name] = metrics.get("tracking_after_5s")
        runs[name] = series
    paper = {k: PAPER_TABLE2[k] for k in controllers}
    # Who did best, per axis and metric (ranking.py), stated beside the numbers.
    ranking = {"tolerance": DEFAULT_REL_TOL, "ours": rankings(results), "paper": rankings(paper)}
    if all(after.values()):
        ranking["ours_after_5s"] = rankings(after)
    with atomic_directory(out, kind="table2") as tmp:
        write_json(
            tmp / "table2.json",
            {"ours": results, "ours_after_5s": after, "paper": paper, "ranking": ranking},
        )
        with open(tmp / "table2.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["controller", "axis", "metric", "ours", "paper"])
            for name in controllers:
                for axis in "xy":
                    for metric in ("max_error", "rms", "l2"):
                        w.writerow([name, axis, metric, f"{results[name][axis][metric]:.6g}", PAPER_TABLE2[name][axis][metric]])
        lines = [
            f"# Table 2 — task-space error (m), scenario '{scenario.name}', seed {scenario.seed}",
            "",
            "ME = max |e|, RMS over the 100 Hz samples, L2 = sqrt(integral e^2 dt), over the whole run.",
            "",
            "| controller | x ME | x RMS | x L2 | y ME | y RMS | y L2 |",
            "|---|---|---|---|---|---|---|",
        ]
        for name in controllers:
            for label, source in (("ours", results[name]), ("paper", PAPER_TABLE2[name])):
                cells = [f"{source[a][m]:.4g}" for a in "xy" for m in ("max_error", "rms", "l2")]
                lines.append(f"| {name} ({label}) | " + " | ".join(cells) + " |")
        if all(after.values()):
            lines += ["", "Ours from t = 5 s on (the start-up transient excluded):", "",
                      "| controller | x ME | x RMS | x L2 | y ME | y RMS | y L2 |", "|---|---|---|---|---|---|---|"]
            for name in controllers:
                cells = [f"{after[name][a][m]:.4g}" for a in "xy" for m in ("max_error", "rms", "l2")]
                lines.append(f"| {name} | " + " | ".join(cells) + " |")
        lines += table2_ranking_lines(results, paper, after if all(after.values()) else None, scenario.controller.Gamma)
        (tmp / "table2.md").write_text("\n".join(lines) + "\n")
        runs = _with_reconstruction(scenario, runs)
        overlay_figures(runs, tmp, scenario)
        for name, series in runs.items():
            write_timeseries_dir = tmp / name
            write_timeseries_dir.mkdir()
            write_timeseries(write_timeseries_dir, series, name)
    return results


__all__ = ["simulate_run", "write_run", "table2", "PAPER_TABLE2"]
