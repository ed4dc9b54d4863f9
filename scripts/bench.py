"""Benchmark: the 180 s paper scenario with the proposed controller, and fuzzy inference.

Prints and saves JSON (default scripts/results/bench.json): wall time of
Simulator.AdvanceTo (best of --repeat), real-time factor, integrator steps, calls per
Python system (counted in one more, untimed run), and the cost of one fuzzy inference call (best of 7 timeit batches).

    python scripts/bench.py [--repeat 3] [--duration 180] [--controller proposed] [--out FILE]
"""

import argparse
import pathlib
import timeit

from auvms_drake.control.fuzzy import infer_scalar
from profiling import CallCounter
from bench_io import machine_info, reference_workload_s, save_and_print
from auvms_drake.scenario import apply_overrides, load_scenario
from auvms_drake.simulation import advance, build_simulation
from auvms_drake.planar.task_space import task_terms


def closed_loop(duration, controller, implementation):
    scenario = apply_overrides(load_scenario("paper"), [f"duration={duration}", f"controller.implementation={implementation}"])
    sim = build_simulation(scenario, controller=controller)
    reference = reference_workload_s()
    wall = advance(sim, duration)
    integrator = sim.simulator.get_integrator()
    return {"wall_time_s": wall, "reference_loop_s": reference, "steps": integrator.get_num_steps_taken()}


def count_calls(duration, controller, implementation):
    """Callbacks per Python system over `duration`, counted in a separate untimed run."""
    scenario = apply_overrides(load_scenario("paper"), [f"duration={duration}", f"controller.implementation={implementation}"])
    sim = build_simulation(scenario, controller=controller)
    with CallCounter(sim.station.python_systems + (sim.control.python_systems if sim.control else [])) as counter:
        advance(sim, duration)
    return counter.counts


def controller_arithmetic_us():
    """The pure-Python arithmetic of one proposed-controller sample, with no Drake: the
    nominal task model, two fuzzy inferences and the trajectory (best of 7 batches). It
    is the floor under the controller blocks' cost per 10 ms sample."""
    scenario = apply_overrides(load_scenario("paper"), ["duration=1"])
    sim = build_simulation(scenario, controller="proposed")
    model, trajectory = sim.control.model, sim.control.trajectory
    q, v = [1.2, 0.4, 0.1, 0.8, -1.4], [0.1, -0.05, 0.02, 0.1, -0.1]
    nominal, gains = [0.0, 0.785, -1.571], [4.0, 4.0, 4.0]

    def sample():
        task_terms(model, q, v, nominal, gains, gains, (0.0, 0.0, 0.0), (2.0, 2.0, 2.0))
        infer_scalar(0.37, -0.12)
        infer_scalar(-0.2, 0.5)
        trajectory.floats(42.0)

    number = 5000
    best = min(timeit.repeat(sample, number=number, repeat=7))
    return 1e6 * best / number


def fuzzy_call_us():
    number = 20000
    best = min(timeit.repeat(lambda: infer_scalar(0.37, -0.12), number=number, repeat=7))
    return 1e6 * best / number


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--duration", type=float, default=180.0)
    parser.add_argument("--controller", default="proposed")
    parser.add_argument("--implementation", default="blocks,fused", help="controller.implementation values to time")
    parser.add_argument("--out", default=str(pathlib.Path(__file__).parent / "results" / "bench.json"))
    args = parser.parse_args()
    implementations = args.implementation.split(",")
    runs = {implementation: [] for implementation in implementations}
    # Interleaved, so that a slow phase of the (drifting) machine hits every implementation.
    for _ in range(args.repeat):
        for implementation in implementations:
            runs[implementation].append(closed_loop(args.duration, args.controller, implementation))
    timings = {}
    for implementation in implementations:
        best = min(runs[implementation], key=lambda r: r["wall_time_s"])
        timings[implementation] = {
            "wall_time_s_best": best["wall_time_s"],
            "wall_time_s_all": [r["wall_time_s"] for r in runs[implementation]],
            "reference_loop_s_all": [r["reference_loop_s"] for r in runs[implementation]],
            "realtime_factor": args.duration / best["wall_time_s"],
            "steps": best["steps"],
            "python_system_calls": count_calls(args.duration, args.controller, implementation),
        }
    result = {
        "benchmark": f"paper scenario, {args.controller} controller, every effect on",
        "simulated_s": args.duration,
        "implementations": timings,
        "target_realtime_factor": 45.0,
        "fuzzy_inference_us_per_call": fuzzy_call_us(),
        "controller_arithmetic_us_per_sample": controller_arithmetic_us(),
        "target_fuzzy_us_per_call": 10.0,
        "machine": machine_info(),
    }
    save_and_print(result, args.out)


if __name__ == "__main__":
    main()
