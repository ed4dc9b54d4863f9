"""Benchmark: batch throughput (runs per minute) with 1 and 2 local workers.

Runs the same small Monte Carlo batch (default 16 draws of the paper scenario, proposed
controller, 60 s each) on the local process pool with each worker count, from pool start
to the last record written, and prints and saves JSON (default
scripts/results/bench_batch.json) with runs/min and the speed-up. Target (issue 4):
>= 1.8x with 2 workers on the 2-core machine.

    python scripts/bench_batch.py [--runs 16] [--duration 60] [--workers 1,2] [--implementation fused] [--out FILE]

The controller implementation defaults to fused, as in `auvms sweep` and `auvms montecarlo`.
"""

import argparse
import pathlib
import tempfile
import time

from auvms_drake.studies.batch import execute
from bench_io import machine_info, save_and_print
from auvms_drake.studies.montecarlo import montecarlo_specs
from auvms_drake.scenario import apply_overrides, load_scenario


def throughput(specs, workers):
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        records = execute(specs, pathlib.Path(tmp) / "batch", "bench", workers=workers, progress=False)
        wall = time.perf_counter() - start
    ok = sum(r["status"] == "ok" for r in records)
    run_walls = [r["run_wall_s"] for r in records]
    return {"workers": workers, "runs": len(records), "ok": ok, "wall_time_s": wall, "runs_per_minute": 60 * len(records) / wall,
            "mean_run_wall_s": sum(run_walls) / len(run_walls)}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=16)
    parser.add_argument("--duration", type=float, default=60.0)
    parser.add_argument("--workers", default="1,2")
    parser.add_argument("--controller", default="proposed")
    parser.add_argument("--implementation", choices=("fused", "blocks"), default="fused")
    parser.add_argument("--out", default=str(pathlib.Path(__file__).parent / "results" / "bench_batch.json"))
    args = parser.parse_args()
    scenario = apply_overrides(
        load_scenario("paper"), [f"duration={args.duration}", f"controller.implementation={args.implementation}"]
    )
    specs = montecarlo_specs(scenario, [args.controller], args.runs)
    results = [throughput(specs, int(w)) for w in args.workers.split(",")]
    base = results[0]["runs_per_minute"]
    for r in results:
        r["speedup"] = r["runs_per_minute"] / base
    save_and_print(
        {
            "benchmark": f"{args.runs} Monte Carlo draws, {args.controller} controller ({args.implementation}), "
            f"{args.duration:g} s each, local process pool",
            "results": results,
            "target_speedup_2_workers": 1.8,
            "machine": machine_info(),
        },
        args.out,
    )


if __name__ == "__main__":
    main()
