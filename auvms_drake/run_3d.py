"""One open-loop run of a 3-D vehicle scenario, from scenario to output folder.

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

import pathlib

from auvms_drake.report.outputs import write_json, write_named_timeseries
from auvms_drake.scenario_io import dump_scenario
from auvms_drake.simulate import advance
from auvms_drake.vehicle.simulation import (
    METRIC_UNITS,
    build_vehicle_simulation,
    series_columns,
    vehicle_metrics,
    vehicle_timeseries,
)


def simulate_vehicle_run(scenario, realtime_rate: float = 0.0):
    """(simulation, series, metrics) of an open-loop run; realtime_rate paces it (0: as
    fast as possible) without changing a number."""
    sim = build_vehicle_simulation(scenario)
    sim.simulator.set_target_realtime_rate(realtime_rate)
    wall = advance(sim, scenario.duration)
    series = vehicle_timeseries(sim)
    metrics = vehicle_metrics(series, wall, scenario.duration)
    metrics.update(controller="none", scenario_kind=scenario.kind, trim_float_volume=float(sim.trim[0]),
                   trim_float_p_BoT_B=[float(x) for x in sim.trim[1]])
    return sim, series, metrics


def write_vehicle_run(directory, scenario, sim, series, metrics, record: bool = True):
    """Writes every output of the module docstring into `directory` (an existing empty
    folder; outputs.atomic_directory gives one that becomes --out only when all is written)."""
    from auvms_drake.report.diagram_graph import render_graphs
    from auvms_drake.report.figures_3d import vehicle_run_figures

    directory = pathlib.Path(directory)
    write_named_timeseries(directory, series, series_columns(series))
    write_json(directory / "metrics.json", {**metrics, "units": {k: METRIC_UNITS.get(k, "unstated") for k in metrics}})
    (directory / "scenario.yaml").write_text(dump_scenario(scenario))
    if record:
        from auvms_drake.report.visualization_3d import recording_html_3d

        (directory / "recording.html").write_text(recording_html_3d(scenario, "none", series))
    render_graphs(sim.diagram, directory)
    vehicle_run_figures(series, directory, f"{scenario.name}, open loop", scenario.model.joint_effort_limits)


__all__ = ["simulate_vehicle_run", "write_vehicle_run"]
