"""One run, from a scenario to its series and metrics (the CLI, batches and the tests call it)."""

from __future__ import annotations

from auvms_drake.simulation.build import advance, build_simulation
from auvms_drake.simulation.metrics import run_metrics, tracking_metrics
from auvms_drake.simulation.series import timeseries


def simulate_run(scenario, controller: str = "none", live=None, realtime_rate: float = 0.0):
    """(simulation, series, metrics) of one run of any scenario.

    live: a live view drawn while it runs (report/recording.LiveView); realtime_rate: pace
    the run at this multiple of real time (0: as fast as possible). Neither changes a number.
    With a controller the metrics hold the task's tracking errors per axis, over the run and
    from t = 5 s on."""
    sim = build_simulation(scenario, controller, watch=live)
    sim.simulator.set_target_realtime_rate(realtime_rate)
    wall = advance(sim, scenario.duration)
    series = timeseries(sim)
    metrics = run_metrics(series, wall, scenario.duration)
    metrics.update(controller=controller, trim_float_volume=float(sim.station.trim[0]),
                   trim_float_p_BoT_B=[float(x) for x in sim.station.trim[1]])
    if controller != "none":
        metrics["tracking"] = tracking_metrics(series)
        if series["t"][-1] >= 5.0:
            metrics["tracking_after_5s"] = tracking_metrics(series, after=5.0)
    return sim, series, metrics


__all__ = ["simulate_run"]
