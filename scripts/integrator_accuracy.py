"""How accurate is each integrator setting on the paper plant? (prints and saves JSON)

Runs 60 s of the paper scenario (every effect on, a constant push so that everything
moves) with each setting and compares the end-effector path with RK5 at accuracy 1e-10.

    python scripts/integrator_accuracy.py [--duration 60] [--out FILE]
"""

import argparse
import pathlib

import numpy as np

from bench_io import machine_info, save_and_print
from auvms_drake.scenario import apply_overrides, load_scenario
from auvms_drake.simulation import advance, build_simulation, timeseries

SETTINGS = {
    "rk3, error control 1e-4": ["simulator.use_error_control=true"],
    "rk3, fixed 10 ms (default)": [],
    "rk2, fixed 10 ms": ["simulator.integration_scheme=runge_kutta2"],
    "explicit euler, fixed 10 ms": ["simulator.integration_scheme=explicit_euler"],
}
REFERENCE = ["simulator.integration_scheme=runge_kutta5", "simulator.use_error_control=true", "simulator.accuracy=1e-10"]


def simulate(duration, overrides):
    push = ["open_loop.wrench_B=[30, -20, 0, 0, 0, 3]", "open_loop.joint_torques=[0.5, -0.3]"]
    scenario = apply_overrides(load_scenario("paper"), [f"duration={duration}"] + push + overrides)
    sim = build_simulation(scenario)
    wall = advance(sim, duration)
    return wall, timeseries(sim), sim.simulator.get_integrator().get_num_derivative_evaluations()


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--duration", type=float, default=60.0)
    parser.add_argument("--out", default=str(pathlib.Path(__file__).parent / "results" / "integrator_accuracy.json"))
    args = parser.parse_args()
    _, reference, _ = simulate(args.duration, REFERENCE)
    rows = {}
    for name, overrides in SETTINGS.items():
        wall, series, evals = simulate(args.duration, overrides)
        rows[name] = {
            "max_end_effector_error_m": float(np.abs(series["p_WT"] - reference["p_WT"]).max()),
            "max_joint_error_rad": float(np.abs(series["q"][:, 3:] - reference["q"][:, 3:]).max()),
            "wall_time_s": wall,
            "derivative_evaluations": evals,
        }
    result = {"duration_s": args.duration, "reference": "runge_kutta5, accuracy 1e-10", "settings": rows, "machine": machine_info()}
    save_and_print(result, args.out)


if __name__ == "__main__":
    main()
