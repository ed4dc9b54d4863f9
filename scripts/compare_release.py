"""Benchmark: the README's benchmarks for this tree and for an earlier release, in one invocation.

The machine's speed drifts by up to 1.6x between minutes (docs/performance.md), so two
releases timed on different days, or one after the other, are not comparable. This runs
each benchmark script of the README once per release, alternating (old, new, new, old, ...)
--repeat times, each script with its own --repeat 1, and reports the best wall time of each
release side by side, with the ratio new / old (< 1: faster now). The earlier release's own
scripts run on its own code (a checkout of it: `git worktree add ../old <commit>`), so each
side is measured as it was shipped.

    python scripts/compare_release.py --baseline ../old [--repeat 3] [--only plant,closed_loop,...] [--out FILE]

Prints and saves JSON (default scripts/results/compare_release.json).
"""

import argparse
import json
import os
import pathlib
import subprocess
import sys
import tempfile
import time

from bench_io import machine_info, save_and_print

HERE = pathlib.Path(__file__).resolve().parent


def _get(data, path):
    for part in path.split("/"):
        data = data[part]
    return float(data)


# name: (script and its arguments, {metric: JSON path of a wall time or a rate}, "lower" or "higher" is better)
BENCHMARKS = {
    "plant": (["bench_plant.py", "--repeat", "1"], {"planar 180 s open loop, s": "wall_time_s_best"}, "lower"),
    "closed_loop": (["bench.py", "--repeat", "1"], {
        "planar 180 s closed loop, fused, s": "implementations/fused/wall_time_s_best",
        "planar 180 s closed loop, blocks, s": "implementations/blocks/wall_time_s_best"}, "lower"),
    "batch": (["bench_batch.py", "--workers", "2"], {"planar Monte Carlo, 2 workers, runs/min": "results/2/runs_per_minute"}, "higher"),
    "bluerov2": (["bench_bluerov2.py", "--repeat", "1"], {
        "BlueROV2 60 s open loop, defaults, s": "variants/defaults/best_wall_time_s",
        "BlueROV2 60 s open loop, RK3 20 ms, s": "variants/rk3_20ms_50Hz/best_wall_time_s"}, "lower"),
    "bluerov2_closed_loop": (["bench_bluerov2_closed_loop.py", "--repeat", "1", "--mc-runs", "2"], {
        **{f"BlueROV2 60 s closed loop, fused, {law}, s": f"closed_loop/fused/separate/{law}/best_wall_s" for law in ("proposed", "nl-pid", "l-pid")},
        **{f"BlueROV2 60 s closed loop, blocks, {law}, s": f"closed_loop/blocks/separate/{law}/best_wall_s" for law in ("proposed", "nl-pid", "l-pid")},
        "3-D Monte Carlo, 1 worker, runs/min": "montecarlo/results/1/runs_per_minute",
        "3-D Monte Carlo, 2 workers, runs/min": "montecarlo/results/2/runs_per_minute"}, "mixed"),
    "pose": (["bench_bluerov2_closed_loop.py", "--repeat", "1", "--mc-runs", "0", "--scenario", "bluerov2_pose",
              "--water", "separate", "--implementations", "fused"], {
        f"pose task 60 s closed loop, fused, {law}, s": f"closed_loop/fused/separate/{law}/best_wall_s" for law in ("proposed", "nl-pid", "l-pid")},
        "lower"),
}


def _normalise(data):
    """Both releases' JSON in one shape: the closed-loop keys 'impl/water' split into levels,
    the Monte Carlo and batch lists keyed by their worker count."""
    if "closed_loop" in data:
        nested = {}
        for key, laws in data["closed_loop"].items():
            impl, water = key.split("/")
            nested.setdefault(impl, {})[water] = laws
        data["closed_loop"] = nested
    for holder in (data, data.get("montecarlo") or {}):
        if isinstance(holder.get("results"), list):
            holder["results"] = {str(entry["workers"]): entry for entry in holder["results"]}
    return data


def run_once(checkout: pathlib.Path, args) -> dict:
    """The JSON a script of `checkout` writes, run on that checkout's own package."""
    with tempfile.TemporaryDirectory() as tmp:
        out = pathlib.Path(tmp) / "result.json"
        env = {**os.environ, "PYTHONPATH": f"{checkout}{os.pathsep}{checkout / 'scripts'}"}
        script = checkout / "scripts" / args[0]
        done = subprocess.run([sys.executable, str(script), *args[1:], "--out", str(out)], cwd=checkout, env=env,
                              capture_output=True, text=True)
        if done.returncode != 0:
            raise RuntimeError(f"{script} failed: {done.stderr[-1500:]}")
        return _normalise(json.loads(out.read_text()))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", required=True, help="a checkout of the earlier release")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--only", default=",".join(BENCHMARKS), help=f"comma-separated of {', '.join(BENCHMARKS)}")
    parser.add_argument("--out", default=str(HERE / "results" / "compare_release.json"))
    args = parser.parse_args()
    releases = {"previous": pathlib.Path(args.baseline).resolve(), "this": HERE.parent}
    results = {}
    for name in args.only.split(","):
        script, metrics, better = BENCHMARKS[name]
        values = {rel: {m: [] for m in metrics} for rel in releases}
        for i in range(args.repeat):
            # Alternating, and each in turn first: a slow phase hits both, and neither always
            # runs right after the other (in two sequences of six pairs of the closed-loop
            # run, the release that ran second had the slower best, by 11 % and by 1 %).
            order = list(releases.items())
            for rel, checkout in (order if i % 2 == 0 else order[::-1]):
                data = run_once(checkout, script)
                for metric, path in metrics.items():
                    values[rel][metric].append(_get(data, path))
        for metric in metrics:
            higher = metric.endswith("runs/min")
            pick = max if higher else min
            best = {rel: pick(values[rel][metric]) for rel in releases}
            results[metric] = {
                "previous_best": best["previous"], "this_best": best["this"],
                "this_over_previous": best["this"] / best["previous"],
                "better_is": "higher" if higher else "lower",
                "previous_all": values["previous"][metric], "this_all": values["this"][metric],
            }
            print(f"{metric}: previous {best['previous']:.3g}, this {best['this']:.3g} ({best['this'] / best['previous']:.3f}x)",
                  flush=True)
    save_and_print({"benchmark": "README benchmarks, this tree against an earlier release, alternating",
                    "baseline": str(releases["previous"]), "repeat": args.repeat, "results": results,
                    "finished": time.strftime("%Y-%m-%d %H:%M:%S"), "machine": machine_info()}, args.out)


if __name__ == "__main__":
    main()
