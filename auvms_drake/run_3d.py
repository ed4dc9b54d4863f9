"""One run of a 3-D vehicle scenario (open loop or one of the paper's laws), from scenario to output folder.

The outputs are the planar run's kinds (runner.write_run), sized and named from the plant:

    timeseries.npz   every logged array (vehicle/simulation.vehicle_timeseries), with the
                     name arrays q_names, v_names, thruster_names, ... and the units
    timeseries.csv   one column per component of every time series, named from those
                     names with the unit last (e.g. bluerov2_x_m, axis_e_q_rad, t1_front_right_N)
    metrics.json     the summary (vehicle/simulation.vehicle_metrics) and its "units"
    scenario.yaml    the resolved scenario (loads back to the same run)
    recording.html   Meshcat replay (visualization_3d.py), unless record=False
    diagram.dot/.svg, overview.dot/.svg   the simulated diagram (diagram_graph.py)
    fig_*.png        figures_3d.py
"""

from __future__ import annotations

import math
import pathlib

from auvms_drake.report.outputs import write_json, write_named_timeseries
from auvms_drake.scenario_io import dump_scenario
from auvms_drake.simulate import advance, tracking_metrics
from auvms_drake.vehicle.simulation import (
    METRIC_UNITS,
    build_vehicle_simulation,
    series_columns,
    task_axis_columns,
    vehicle_metrics,
    vehicle_timeseries,
)


def simulate_vehicle_run(scenario, controller: str = "none", realtime_rate: float = 0.0):
    """(simulation, series, metrics) of one run; realtime_rate paces it (0: as fast as
    possible) without changing a number. With a controller the metrics hold the task's
    tracking errors per axis (as the planar run's), over the run and from t = 5 s on."""
    sim = build_vehicle_simulation(scenario, controller=controller)
    sim.simulator.set_target_realtime_rate(realtime_rate)
    wall = advance(sim, scenario.duration)
    series = vehicle_timeseries(sim)
    metrics = vehicle_metrics(series, wall, scenario.duration)
    metrics.update(controller=controller, scenario_kind=scenario.kind, trim_float_volume=float(sim.trim[0]),
                   trim_float_p_BoT_B=[float(x) for x in sim.trim[1]])
    if controller != "none":
        metrics["tracking"] = tracking_metrics(series)
        if series["t"][-1] >= 5.0:
            metrics["tracking_after_5s"] = tracking_metrics(series, after=5.0)
    return sim, series, metrics


def with_true_disturbance(scenario, sim, series) -> dict:
    """The series with `tau_dis`, the true lumped task-space disturbance the estimator
    estimates (report/disturbance_reconstruction.reconstruct_general, from the logged motion
    with the controller's nominal model), when a controller ran and the log samples every
    control period; else the series as they are."""
    if sim.control is None or not math.isclose(scenario.log_period, scenario.controller.period):
        return series
    from auvms_drake.report.disturbance_reconstruction import reconstruct_general

    tau_dis = reconstruct_general(series["t"], series["q"], series["v"], series["tau_ct"], sim.control.model)
    return {**series, "tau_dis": tau_dis}


def write_vehicle_run(directory, scenario, sim, series, metrics, record: bool = True):
    """Writes every output of the module docstring into `directory` (an existing empty
    folder; outputs.atomic_directory gives one that becomes --out only when all is written)."""
    from auvms_drake.report.diagram_graph import render_graphs
    from auvms_drake.report.figures_3d import vehicle_run_figures

    directory = pathlib.Path(directory)
    series, columns = with_true_disturbance(scenario, sim, series), series_columns(series)
    if "tau_dis" in series:
        columns["tau_dis"] = task_axis_columns("tau_dis_{}", "N", series["tau_dis"].shape[1])
    write_named_timeseries(directory, series, columns)
    write_json(directory / "metrics.json", {**metrics, "units": {k: METRIC_UNITS.get(k, "unstated") for k in metrics}})
    (directory / "scenario.yaml").write_text(dump_scenario(scenario))
    if record:
        from auvms_drake.report.visualization_3d import recording_html_3d

        (directory / "recording.html").write_text(recording_html_3d(scenario, metrics["controller"], series))
    render_graphs(sim.diagram, directory, sim.control.diagram if sim.control is not None else None)
    controller = metrics["controller"]
    label = "open loop" if controller == "none" else controller
    vehicle_run_figures(series, directory, f"{scenario.name}, {label}", scenario.model.joint_effort_limits)


def vehicle_table2(scenario, out, controllers=None) -> dict:
    """The three laws on a 3-D scenario, as the planar Table 2: writes table2.{md,csv,json}
    (max |e|, RMS, L2 per task axis, over the run and from t = 5 s on, with the ranking per
    axis and metric; the paper has no 3-D numbers to compare with), overlay figures and
    each law's time series in its own folder. Returns {law: tracking metrics}."""
    import csv

    from auvms_drake.control.controller_names import TABLE_ORDER
    from auvms_drake.report.figures import axis_error_figure, control_input_figure, error_norm_figure, save_figure
    from auvms_drake.report.outputs import atomic_directory
    from auvms_drake.studies.ranking import DEFAULT_REL_TOL, METRIC_NAMES, METRICS, ranking_text, rankings

    controllers = list(controllers or TABLE_ORDER)
    results, after, runs, walls = {}, {}, {}, {}
    for name in controllers:
        _, series, metrics = simulate_vehicle_run(scenario, name)
        results[name], after[name], runs[name] = metrics["tracking"], metrics.get("tracking_after_5s"), series
        walls[name] = metrics["wall_time_s"]
    axes = list(next(iter(results.values())))
    ranking = {"tolerance": DEFAULT_REL_TOL, "ours": rankings(results)}
    if all(after.values()):
        ranking["ours_after_5s"] = rankings(after)
    header = "| controller | " + " | ".join(f"{a} {METRIC_NAMES[m]}" for a in axes for m in METRICS) + " |"
    rule = "|---|" + "---|" * (len(axes) * len(METRICS))

    def rows(source):
        return [f"| {name} | " + " | ".join(f"{1000 * source[name][a][m]:.4g}" for a in axes for m in METRICS) + " |"
                for name in controllers]

    units = "mm" if len(axes) <= 3 else "mm; rx, ry, rz: mrad"
    l2_units = "mm s^0.5" if len(axes) <= 3 else "mm s^0.5; rx, ry, rz: mrad s^0.5"
    lines = [f"# Table 2 on a 3-D vehicle: task-space error ({units}), scenario '{scenario.name}', seed {scenario.seed}", "",
             f"ME = max |e|, RMS over the logged samples, L2 = sqrt(integral e^2 dt) ({l2_units}), over the whole run.",
             "", header, rule, *rows(results)]
    if all(after.values()):
        lines += ["", "From t = 5 s on (the start-up transient excluded):", "", header, rule, *rows(after)]
    lines += ["", f"Ranking, best first ('=' within {100 * DEFAULT_REL_TOL:g} %), from t = 5 s on where given:", ""]
    for key, groups in ranking.get("ours_after_5s", ranking["ours"]).items():
        lines.append(f"- {key}: {ranking_text(groups)}")
    lines += ["", "Wall time per run (s): " + ", ".join(f"{n} {walls[n]:.1f}" for n in controllers)]
    with atomic_directory(out, kind="table2") as tmp:
        write_json(tmp / "table2.json", {"ours": results, "ours_after_5s": after, "ranking": ranking,
                                         "wall_time_s": walls, "units": "m" if len(axes) <= 3 else "m; rx, ry, rz: rad"})
        with open(tmp / "table2.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["controller", "axis", "metric", "whole_run_m_or_rad", "after_5s_m_or_rad"] if len(axes) > 3
                       else ["controller", "axis", "metric", "whole_run_m", "after_5s_m"])
            for name in controllers:
                for a in axes:
                    for m in METRICS:
                        late = after[name][a][m] if after[name] else float("nan")
                        w.writerow([name, a, m, f"{results[name][a][m]:.6g}", f"{late:.6g}"])
        (tmp / "table2.md").write_text("\n".join(lines) + "\n")
        title = f"{scenario.name}"
        save_figure(error_norm_figure(runs, f"Norm of the task-space error, {title}"), tmp / "overlay_error_norm.png")
        save_figure(axis_error_figure(runs, f"Task-space error per axis, {title}"), tmp / "overlay_axis_error.png")
        save_figure(control_input_figure(runs, f"Control input and its smoothness, {title}"), tmp / "overlay_control_input.png")
        for name, series in runs.items():
            (tmp / name).mkdir()
            write_named_timeseries(tmp / name, series, series_columns(series))
    return results


__all__ = ["simulate_vehicle_run", "write_vehicle_run", "vehicle_table2"]
