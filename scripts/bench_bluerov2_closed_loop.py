"""Benchmark: the BlueROV2 Heavy + 4-link arm, 60 s closed loop of each law, with every effect.

The shipped scenario (auvms_drake/scenarios/bluerov2_heavy_alpha.yaml, as `auvms run
--scenario bluerov2_heavy_alpha --controller LAW` loads it): water (buoyancy, drag, exact
added mass), trim float, 8 thrusters with allocation, limits and lag, the 3-D current, the
disturbance, 20 % model error, sensor noise and lag, joint motors, the loggers; the
controller sub-diagram of vehicle/closed_loop.py (PlantTaskModel on the nominal plant copy,
fuzzy PID or PID, the law, the estimator, GeneralizedForceSplit), or the same sample fused
into one system (controller.implementation=fused, control/fused_general_controller.py,
bit-identical). No Meshcat.

Per configuration (--implementations x --water: the controller's and the water's
implementation; the shipped scenario is blocks / separate) and law, the repeats
interleaved (each repeat runs every configuration and law once): wall time of Simulator.AdvanceTo(duration) (best of --repeat, and every repeat,
each with the fixed pure-Python reference workload timed just before it: the shared machine
drifts and other jobs may run, and the load average), the real-time factor, integrator
steps and derivative evaluations, and from one more, untimed, run the number of callbacks
into each Python system (auvms_drake.profiling.CallCounter; its hook costs more than the
callbacks, so never in the timed run).

Monte Carlo throughput (unless --mc-runs 0): `auvms montecarlo --scenario
bluerov2_heavy_alpha --runs N --controllers proposed,nl-pid,l-pid` through
auvms_drake.studies.batch.execute (what the CLI calls), with 1 and with 2 local workers:
runs per minute, from pool start to the last record; with the controller implementation
that `auvms montecarlo` uses by default (--mc-implementation, fused).

Prints and saves JSON (default scripts/results/bench_bluerov2_closed_loop.json; with
--scenario S other than the shipped one, ..._S.json).

    python scripts/bench_bluerov2_closed_loop.py [--repeat 3] [--duration 60] [--laws proposed,nl-pid,l-pid]
                                                 [--implementations blocks,fused] [--water separate,fused]
                                                 [--mc-runs 2] [--mc-implementation fused] [--scenario S] [--out FILE]
"""

import argparse
import os
import pathlib
import tempfile
import time

from bench_io import machine_info, reference_workload_s, save_and_print
from profiling import CallCounter
from auvms_drake.scenario import apply_overrides, load_scenario
from auvms_drake.simulation import build_simulation

SCENARIO = "bluerov2_heavy_alpha"
LAWS = "proposed,nl-pid,l-pid"


def python_systems(system):
    """Every LeafSystem written in Python inside `system` (a Diagram), depth first."""
    out = []
    for s in system.GetSystems():
        if hasattr(s, "GetSystems"):
            out.extend(python_systems(s))
        elif not type(s).__module__.startswith("pydrake"):
            out.append(s)
    return out


def load_average():
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except OSError:
        return None


def timed_run(scenario, law, duration):
    sim = build_simulation(scenario, controller=law)
    simulator = sim.simulator
    simulator.Initialize()
    start = time.perf_counter()
    cpu = time.process_time()
    simulator.AdvanceTo(duration)
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu
    integrator = simulator.get_integrator()
    return wall, cpu, simulator.get_num_steps_taken(), integrator.get_num_derivative_evaluations()


def call_counts(scenario, law, duration):
    sim = build_simulation(scenario, controller=law)
    sim.simulator.Initialize()
    with CallCounter(python_systems(sim.diagram)) as counter:
        sim.simulator.AdvanceTo(duration)
    return counter.counts


def montecarlo_throughput(scenario, laws, runs, workers):
    from auvms_drake.studies.batch import execute
    from auvms_drake.studies.montecarlo import montecarlo_specs

    specs = montecarlo_specs(scenario, laws, runs)
    load = load_average()
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        records = execute(specs, pathlib.Path(tmp) / "batch", "montecarlo", workers=workers, progress=False)
        wall = time.perf_counter() - start
    walls = [r["run_wall_s"] for r in records]
    return {
        "workers": workers, "runs": len(records), "ok": sum(r["status"] == "ok" for r in records),
        "wall_time_s": round(wall, 2), "runs_per_minute": round(60 * len(records) / wall, 2),
        "mean_run_wall_s": round(sum(walls) / len(walls), 2), "load_average_before": load,
    }


def timed_repeat(scenario, law, duration):
    load, reference = load_average(), reference_workload_s()
    wall, cpu, steps, derivatives = timed_run(scenario, law, duration)
    return {"wall_s": round(wall, 3), "cpu_s": round(cpu, 3), "reference_workload_s": round(reference, 4),
            "load_average": load, "steps": steps, "derivative_evaluations": derivatives}


def summary(repeats, duration, counts, count_duration):
    best = min(r["wall_s"] for r in repeats)
    return {
        "best_wall_s": best,
        "realtime_factor": round(duration / best, 2),
        "worst_wall_s": max(r["wall_s"] for r in repeats),
        "repeats": [{k: r[k] for k in ("wall_s", "cpu_s", "reference_workload_s", "load_average")} for r in repeats],
        "steps": repeats[-1]["steps"],
        "derivative_evaluations": repeats[-1]["derivative_evaluations"],
        "calls_per_simulated_second": {name: round(n / count_duration, 1) for name, n in counts.items()},
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--laws", default=LAWS)
    ap.add_argument("--implementations", default="blocks,fused", help="controller.implementation values to time")
    ap.add_argument("--water", default="separate,fused", help="water.implementation values to time")
    ap.add_argument("--mc-runs", type=int, default=2, help="Monte Carlo draws (each run by every law); 0 skips it")
    ap.add_argument("--mc-implementation", default="fused", help="controller.implementation of the Monte Carlo runs")
    ap.add_argument("--count-duration", type=float, default=10.0, help="simulated seconds of the call-count run")
    ap.add_argument("--scenario", default=SCENARIO, help="a vehicle3d scenario (bluerov2_pose: the 6-axis pose task)")
    ap.add_argument("--out", default=None, help="default: scripts/results/bench_bluerov2_closed_loop[_<scenario>].json")
    args = ap.parse_args()
    laws = args.laws.split(",")
    name = args.scenario
    suffix = "" if name == SCENARIO else "_" + pathlib.Path(name).stem
    out = args.out or str(pathlib.Path(__file__).parent / "results" / f"bench_bluerov2_closed_loop{suffix}.json")

    # closed_loop["<controller>/<water>"][law]. Interleaved: each repeat runs every
    # configuration and law once, so that a drift of the shared machine (measured: the same
    # run 5.7-9.4 s within minutes) falls on all of them alike rather than on one.
    configs = {}
    for implementation in args.implementations.split(","):
        for water in args.water.split(","):
            configs[f"{implementation}/{water}"] = apply_overrides(load_scenario(name), [
                f"duration={args.duration}", f"controller.implementation={implementation}",
                f"water.implementation={water}"])
    repeats = {(key, law): [] for key in configs for law in laws}
    for i in range(args.repeat):
        for key, scenario in configs.items():
            for law in laws:
                r = timed_repeat(scenario, law, args.duration)
                repeats[key, law].append(r)
                print(f"repeat {i + 1}: {key} {law}: {r['wall_s']:.2f} s (reference {r['reference_workload_s']:.3f} s)",
                      flush=True)
    closed_loop = {key: {} for key in configs}
    for key, scenario in configs.items():
        for law in laws:
            counts = call_counts(scenario, law, args.count_duration)
            closed_loop[key][law] = summary(repeats[key, law], args.duration, counts, args.count_duration)
            print(f"controller/water {key}, {law}: best {closed_loop[key][law]['best_wall_s']:.2f} s wall = "
                  f"{closed_loop[key][law]['realtime_factor']:.1f}x real time", flush=True)

    mc = None
    if args.mc_runs > 0:
        mc_scenario = apply_overrides(load_scenario(name), [f"controller.implementation={args.mc_implementation}"])
        mc = {"draws": args.mc_runs, "controllers": laws, "duration_s": mc_scenario.duration,
              "controller_implementation": args.mc_implementation,
              "results": [montecarlo_throughput(mc_scenario, laws, args.mc_runs, w) for w in (1, 2)]}
        mc["speedup_2_workers"] = round(mc["results"][1]["runs_per_minute"] / mc["results"][0]["runs_per_minute"], 2)

    save_and_print({
        "benchmark": f"{name}, {args.duration:g} s closed loop per law, every effect, no Meshcat; "
                     "closed_loop keyed by '<controller.implementation>/<water.implementation>'",
        "target_realtime_factor": 10.0,
        "duration_s": args.duration,
        "closed_loop": closed_loop,
        "montecarlo": mc,
        "call_count_duration_s": args.count_duration,
        "machine": machine_info(),
    }, out)


if __name__ == "__main__":
    main()
