"""Benchmark: the BlueROV2 Heavy + 4-DOF arm, 60 s open loop with every effect.

Every effect: water (buoyancy, drag, exact added mass of the vehicle and five links) with the
trim float, 8 thrusters (allocation of a constant body wrench, limits, lag, C++ Propeller),
a seeded 3-D Gauss-Markov current, a world-frame disturbance wrench, constant joint torques,
sensors (lag, seeded noise, quaternion noise), the loggers. No Meshcat.

Variants, each built from the shipped scenario file (auvms_drake/scenarios/
bluerov2_heavy_alpha.yaml, loaded as `auvms run --scenario bluerov2_heavy_alpha` loads it)
with a few fields changed:

- `defaults`: the scenario exactly as shipped (its command, integrator, sensor rate,
  eight loggers at its log_period): what `auvms run` simulates;
- `defaults_fused`: the same with water.implementation fused (one system, same forces);
- `rk3_20ms_50Hz` / `rk3_20ms_50Hz_fused`: RK3 at 20 ms with the sensors and the logs at
  50 Hz (a 100 Hz sample or log event would cut every step to 10 ms); accuracy against a
  1 ms reference: scripts/bluerov2_step_accuracy.py, docs/vehicles.md;
- `rk3_10ms_100Hz`: RK3 at 10 ms, sensors at 100 Hz, logs at 10 Hz, the wrench
  [20, 5, -10, 0, 0.5, 0.2] that works every thruster: the setting of the earlier
  measurements (docs/hydrodynamics.md 7), for comparison;
- `no_water`: not a physical run (everything falls freely): the cost of everything but
  the water.

Prints and saves JSON (default scripts/results/bench_bluerov2.json, written whole or not at
all): wall time of Simulator.AdvanceTo (best of --repeat, and every run), real-time factor,
integrator steps and derivative evaluations, a fixed pure-Python reference loop timed before
each repeat (the shared machine's speed drifts), and, from a separate shorter run under
cProfile, the share of time spent in each Python system (profiled, so only indicative).

    python scripts/bench_bluerov2.py [--repeat 3] [--duration 60] [--out FILE]
"""

import argparse
import cProfile
import json
import os
import pathlib
import pstats
import sys
import tempfile
import time

from pydrake.systems.analysis import SimulatorConfig

from bench_io import machine_info, reference_workload_s
from auvms_drake.scenario import load_scenario
from auvms_drake.simulation import build_simulation

SCENARIO = "bluerov2_heavy_alpha"
WRENCH_B = [20.0, 5.0, -10.0, 0.0, 0.5, 0.2]  # saturates nothing; every thruster works


def _rk3(step):
    return SimulatorConfig(integration_scheme="runge_kutta3", max_step_size=step, use_error_control=False)


def _fused(s):
    s.water.implementation = "fused"


def _step_20ms(s):
    s.simulator, s.sensors.sample_period, s.log_period = _rk3(0.02), 0.02, 0.02


def _earlier_setting(s):
    s.simulator, s.sensors.sample_period, s.log_period = _rk3(0.01), 0.01, 0.1
    s.open_loop.wrench_B = list(WRENCH_B)


def _no_water(s):
    s.water.enabled = False


VARIANTS = {
    "defaults": [],
    "defaults_fused": [_fused],
    "rk3_20ms_50Hz": [_step_20ms],
    "rk3_20ms_50Hz_fused": [_step_20ms, _fused],
    "rk3_10ms_100Hz": [_earlier_setting],
    "no_water": [_no_water],
}


def scenario(variant):
    s = load_scenario(SCENARIO)
    for change in VARIANTS[variant]:
        change(s)
    return s


def _settings(s):
    c = s.simulator
    return {"integration_scheme": c.integration_scheme, "max_step_size": c.max_step_size,
            "use_error_control": c.use_error_control, "sensor_sample_period": s.sensors.sample_period,
            "log_period": s.log_period, "water": s.water.implementation if s.water.enabled else "off",
            "wrench_B": list(s.open_loop.wrench_B)}


def measure(duration, variant):
    sim = build_simulation(scenario(variant))
    sim.simulator.Initialize()
    reference = reference_workload_s()
    start = time.perf_counter()
    sim.simulator.AdvanceTo(duration)
    wall = time.perf_counter() - start
    integrator = sim.simulator.get_integrator()
    q = sim.plant.GetPositions(sim.plant.GetMyContextFromRoot(sim.simulator.get_context()))
    return {
        "wall_time_s": wall,
        "real_time_factor": duration / wall,
        "reference_loop_s": reference,
        "steps": integrator.get_num_steps_taken(),
        "derivative_evaluations": integrator.get_num_derivative_evaluations(),
        "final_p_WBo": [float(x) for x in q[4:7]],
    }


def profile_shares(duration, variant):
    """Cumulative time per Python system's output function, as a share of AdvanceTo."""
    sim = build_simulation(scenario(variant))
    sim.simulator.Initialize()
    profiler = cProfile.Profile()
    profiler.enable()
    sim.simulator.AdvanceTo(duration)
    profiler.disable()
    stats = pstats.Stats(profiler).stats
    total = max(ct for (_, _, func), (_, _, _, ct, _) in stats.items() if "AdvanceTo" in func)
    shares = {}
    for (filename, _, func), (_, _, _, cumulative, _) in stats.items():
        path = pathlib.Path(filename)
        if "auvms_drake" in path.parts and func in ("_calc", "_update", "_allocate"):
            key = f"{path.parent.name}/{path.name}:{func}"
            shares[key] = round(cumulative / total, 3)
    return {"duration_s": duration, "profiled_wall_s": round(total, 3), "share_of_run": dict(sorted(shares.items(), key=lambda kv: -kv[1]))}


def write_whole(result, out):
    out = pathlib.Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    text = json.dumps(result, indent=2) + "\n"
    with tempfile.NamedTemporaryFile("w", dir=out.parent, delete=False, suffix=".tmp") as tmp:
        tmp.write(text)
    os.replace(tmp.name, out)
    print(text, end="")


def main():
    parser = argparse.ArgumentParser(description="BlueROV2 Heavy + arm open-loop benchmark")
    parser.add_argument("--repeat", type=int, default=3, help="timed runs; the best is reported (default 3)")
    parser.add_argument("--duration", type=float, default=60.0, help="simulated seconds (default 60)")
    parser.add_argument("--profile-duration", type=float, default=5.0, help="seconds of the profiled run (default 5)")
    parser.add_argument("--out", default=str(pathlib.Path(__file__).parent / "results" / "bench_bluerov2.json"))
    args = parser.parse_args()
    if args.repeat < 1 or not args.duration > 0 or not args.profile_duration > 0:
        print("error: --repeat must be >= 1 and the durations > 0", file=sys.stderr)
        return 2
    variants = {}
    # interleaved, so a slow phase of the shared machine hits both variants alike
    runs = {name: [] for name in VARIANTS}
    for _ in range(args.repeat):
        for name in runs:
            runs[name].append(measure(args.duration, name))
    for name, rs in runs.items():
        best = min(rs, key=lambda r: r["wall_time_s"])
        variants[name] = {
            "settings": _settings(scenario(name)),
            "best_wall_time_s": round(best["wall_time_s"], 3),
            "best_real_time_factor": round(best["real_time_factor"], 2),
            "real_time_factors": [round(r["real_time_factor"], 2) for r in rs],
            "runs": rs,
            "profile": profile_shares(args.profile_duration, name),
        }
    result = {
        "benchmark": "bluerov2_heavy_alpha open loop, every effect",
        "duration_s": args.duration,
        "scenario": f"{SCENARIO} (auvms_drake/scenarios/{SCENARIO}.yaml); each variant's settings listed",
        "target_real_time_factor": 20.0,
        "variants": variants,
        "machine": machine_info(),
        "command": "python scripts/bench_bluerov2.py " + " ".join(sys.argv[1:]),
    }
    write_whole(result, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
