"""The paper scenario through the general controller blocks
(controller.task_model = general: the plant-based task model and force split that serve
any AUVMS) against the planar fast path, over the whole 180 s run, every law.

Prints and saves JSON (default scripts/results/planar_general_controller_equality.json):
per law, the largest difference of every logged series, the Table 2 metrics of both paths,
whether they agree to four significant digits, and each path's wall time.

    python scripts/planar_general_controller_equality.py [--duration 180] [--out FILE]
"""

import argparse
import pathlib

import numpy as np

from bench_io import machine_info, save_and_print
from auvms_drake.scenario import apply_overrides, load_scenario
from auvms_drake.simulation import advance, build_simulation, timeseries, tracking_metrics


def run(law, task_model, duration):
    scenario = apply_overrides(load_scenario("paper"), [f"duration={duration}", f"controller.task_model={task_model}"])
    sim = build_simulation(scenario, controller=law)
    wall = advance(sim, duration)
    return timeseries(sim), wall


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--duration", type=float, default=180.0)
    parser.add_argument("--out", default=str(pathlib.Path(__file__).parent / "results" / "planar_general_controller_equality.json"))
    args = parser.parse_args()
    laws = {}
    for law in ("proposed", "nl-pid", "l-pid"):
        planar, wall_planar = run(law, "planar", args.duration)
        general, wall_general = run(law, "general", args.duration)
        a, b = tracking_metrics(planar), tracking_metrics(general)
        laws[law] = {
            "max_abs_difference": {k: float(np.max(np.abs(planar[k] - general[k]))) for k in planar
                                   if np.asarray(planar[k]).dtype.kind == "f"},
            "table2_planar": a,
            "table2_general": b,
            "table2_equal_to_4_significant_digits": all(
                f"{a[x][m]:.4g}" == f"{b[x][m]:.4g}" for x in a for m in a[x]),
            "wall_time_s": {"planar": wall_planar, "general": wall_general},
        }
    worst = max(max(v["max_abs_difference"].values()) for v in laws.values())
    save_and_print({"benchmark": "paper scenario: general controller blocks vs the planar fast path",
                    "simulated_s": args.duration, "worst_series_difference": worst, "laws": laws,
                    "machine": machine_info()}, args.out)


if __name__ == "__main__":
    main()
