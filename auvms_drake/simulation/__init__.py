"""A scenario as a Drake diagram, simulated, and its logs, for every AUVMS.

    from auvms_drake.simulation import advance, build_simulation, timeseries
    sim = build_simulation(scenario, "proposed")   # station.py + controller.py + loggers
    advance(sim, scenario.duration)
    series = timeseries(sim)

`plant_model` (the plant, the vehicle's base, the layout, the initial state, the water
bodies), `station` (add_auvms: the AUVMS in water with named ports), `controller` (the
paper's laws on it), `build` (the diagram, the Simulator, advance), `series` and `metrics`
(what is logged and summarized), `run` (simulate_run).
"""

from auvms_drake.simulation.build import BuiltSimulation, advance, build_simulation
from auvms_drake.simulation.metrics import run_metrics, tracking_metrics
from auvms_drake.simulation.run import simulate_run
from auvms_drake.simulation.series import series_columns, timeseries

__all__ = ["BuiltSimulation", "advance", "build_simulation", "timeseries", "series_columns", "run_metrics",
           "tracking_metrics", "simulate_run"]
