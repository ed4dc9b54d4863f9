"""Benchmark: the 180 s open-loop paper scenario with every effect on.

Prints and saves JSON (default scripts/results/bench_plant.json): wall time of
Simulator.AdvanceTo (best of --repeat; the process's CPU time beside it), real-time factor,
integrator steps and derivative evaluations, and calls per Python system (counted in one more, untimed run). No Meshcat, no output files: simulation only.
Each repeat also times a fixed pure-Python loop just before it runs
(`reference_loop_s`): the machine's speed drifts, and this tells a slow phase of the
machine from a slow build.

--implementation sets the scenario's water.implementation (planar_fast, separate, fused;
docs/modeling.md, section 5.1) and then saves to bench_plant_<implementation>.json.

    python scripts/bench_plant.py [--repeat 3] [--duration 180] [--implementation NAME] [--out FILE]
"""

import argparse
import pathlib
import time

from profiling import CallCounter
from bench_io import machine_info, reference_workload_s, save_and_print
from auvms_drake.scenario import apply_overrides, load_scenario
from auvms_drake.scenario.tree import WATER_IMPLEMENTATIONS
from auvms_drake.simulation import advance, build_simulation


def measure(duration, implementation=None):
    overrides = [f"duration={duration}"] + ([f"water.implementation={implementation}"] if implementation else [])
    scenario = apply_overrides(load_scenario("paper"), overrides)
    sim = build_simulation(scenario)
    reference = reference_workload_s()
    cpu = time.process_time()
    wall = advance(sim, duration)
    cpu = time.process_time() - cpu
    integrator = sim.simulator.get_integrator()
    return {
        "wall_time_s": wall,
        "cpu_time_s": cpu,
        "reference_loop_s": reference,
        "steps": integrator.get_num_steps_taken(),
        "derivative_evaluations": integrator.get_num_derivative_evaluations(),
    }


def count_calls(duration, implementation=None):
    """Callbacks per Python system over `duration`, counted in a separate untimed run."""
    overrides = [f"duration={duration}"] + ([f"water.implementation={implementation}"] if implementation else [])
    sim = build_simulation(apply_overrides(load_scenario("paper"), overrides))
    with CallCounter(sim.station.python_systems + (sim.control.python_systems if sim.control else [])) as counter:
        advance(sim, duration)
    return counter.counts


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--duration", type=float, default=180.0)
    parser.add_argument("--implementation", choices=WATER_IMPLEMENTATIONS, default=None,
                        help="water.implementation (default: the scenario's, planar_fast)")
    parser.add_argument("--out", default=None, help="JSON file (default scripts/results/bench_plant[_<implementation>].json)")
    args = parser.parse_args()
    suffix = f"_{args.implementation}" if args.implementation else ""
    out = args.out or str(pathlib.Path(__file__).parent / "results" / f"bench_plant{suffix}.json")
    runs = [measure(args.duration, args.implementation) for _ in range(args.repeat)]
    best = min(runs, key=lambda r: r["wall_time_s"])
    result = {
        "benchmark": "open-loop paper scenario, every effect on",
        "water_implementation": args.implementation or load_scenario("paper").water.implementation,
        "simulated_s": args.duration,
        "wall_time_s_best": best["wall_time_s"],
        "wall_time_s_all": [r["wall_time_s"] for r in runs],
        "cpu_time_s_all": [r["cpu_time_s"] for r in runs],
        "reference_loop_s_all": [r["reference_loop_s"] for r in runs],
        "realtime_factor": args.duration / best["wall_time_s"],
        "target_realtime_factor": 60.0,
        "steps": best["steps"],
        "derivative_evaluations": best["derivative_evaluations"],
        "us_per_derivative_evaluation": 1e6 * best["wall_time_s"] / best["derivative_evaluations"],
        "python_system_calls": count_calls(args.duration, args.implementation),
        "machine": machine_info(),
    }
    save_and_print(result, out)


if __name__ == "__main__":
    main()
