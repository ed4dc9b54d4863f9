"""The planar AUVMS through the general water systems against its hand-expanded fast path.

Measures (and saves as JSON, default scripts/results/planar_water_equality.json):

1. open loop, 20 s, the paper scenario with every effect on, `--controller none` with a
   constant body wrench and joint torques, in the constant and in a Gauss-Markov current:
   the largest absolute difference of every logged channel between
   `water.implementation` separate (and fused) and planar_fast;
2. closed loop, the paper's Table 2 (three controllers, 180 s): the metrics of each
   implementation and their largest relative difference.

    python scripts/planar_water_equality.py [--duration 20] [--table2-duration 180] [--no-table2]
"""

import argparse
import pathlib
import time

import numpy as np

from bench_io import machine_info, save_and_print
from auvms_drake.simulation import simulate_run
from auvms_drake.scenario import apply_overrides, load_scenario
from auvms_drake.simulation import advance, build_simulation, timeseries

OPEN_LOOP = ["open_loop.wrench_B=[30.0, -20.0, 0.0, 0.0, 0.0, 5.0]", "open_loop.joint_torques=[1.0, -0.5]"]
CURRENTS = {"constant": "paper", "gauss_markov": "gauss_markov"}
GENERAL = ("separate", "fused")


def open_loop_series(scenario_name, implementation, duration):
    scenario = apply_overrides(
        load_scenario(scenario_name), OPEN_LOOP + [f"duration={duration}", f"water.implementation={implementation}"]
    )
    sim = build_simulation(scenario)
    wall = advance(sim, duration)
    return timeseries(sim), wall


def open_loop_differences(duration):
    out = {}
    for current, scenario_name in CURRENTS.items():
        reference, wall = open_loop_series(scenario_name, "planar_fast", duration)
        out[current] = {"wall_time_s": {"planar_fast": wall}}
        for implementation in GENERAL:
            series, wall = open_loop_series(scenario_name, implementation, duration)
            out[current]["wall_time_s"][implementation] = wall
            out[current][implementation] = {
                name: float(np.max(np.abs(np.asarray(series[name]) - np.asarray(values))))
                for name, values in reference.items() if np.asarray(values).dtype.kind == "f"
            }
    return out


def _flatten(metrics, prefix=""):
    for key, value in metrics.items():
        if isinstance(value, dict):
            yield from _flatten(value, f"{prefix}{key}.")
        else:
            yield f"{prefix}{key}", value


def table2_differences(duration, implementations=("planar_fast", "separate")):
    out = {}
    for controller in ("l-pid", "nl-pid", "proposed"):
        runs = {}
        for implementation in implementations:
            scenario = apply_overrides(load_scenario("paper"), [f"duration={duration}", f"water.implementation={implementation}"])
            start = time.perf_counter()
            _, _, metrics = simulate_run(scenario, controller)
            runs[implementation] = {
                "tracking": metrics["tracking"], "tracking_after_5s": metrics.get("tracking_after_5s"),
                "wall_time_s": time.perf_counter() - start,
            }
        ref = dict(_flatten({k: runs["planar_fast"][k] for k in ("tracking", "tracking_after_5s")}))
        for implementation in implementations[1:]:
            other = dict(_flatten({k: runs[implementation][k] for k in ("tracking", "tracking_after_5s")}))
            runs[f"max_relative_difference_{implementation}"] = max(abs(other[k] - v) / abs(v) for k, v in ref.items())
        out[controller] = runs
    return out


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--duration", type=float, default=20.0, help="open-loop duration, s")
    parser.add_argument("--table2-duration", type=float, default=180.0)
    parser.add_argument("--no-table2", action="store_true")
    parser.add_argument("--out", default=str(pathlib.Path(__file__).parent / "results" / "planar_water_equality.json"))
    args = parser.parse_args()
    result = {
        "what": "planar AUVMS: water.implementation separate / fused against planar_fast",
        "open_loop": {"duration_s": args.duration, "commands": OPEN_LOOP, "max_abs_difference": open_loop_differences(args.duration)},
    }
    if not args.no_table2:
        result["table2"] = {"duration_s": args.table2_duration, "runs": table2_differences(args.table2_duration)}
    result["machine"] = machine_info()
    save_and_print(result, args.out)


if __name__ == "__main__":
    main()
