"""Benchmark: what recording.html and a live view cost on the 180 s paper run.

The recording is made after the run, by replaying the logged series through a
visualization-only diagram (docs/visualization.md), so its cost is wall time added after
the simulation, never a change to it. Prints and saves JSON (default
scripts/results/bench_recording.json): the simulation alone, the replay + page (best of
--repeat), the page size, and the simulation with a live view at rate 0 (as fast as
possible; frames throttled to 32 per simulated and per wall second).

    python scripts/bench_recording.py [--repeat 3] [--duration 180] [--out FILE]
"""

import argparse
import pathlib
import time

from bench_io import machine_info, reference_workload_s, save_and_print
from auvms_drake.simulation import simulate_run
from auvms_drake.scenario import apply_overrides, load_scenario
from auvms_drake.report.recording import LiveView, recording_html, start_meshcat


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--duration", type=float, default=180.0)
    parser.add_argument("--out", default=str(pathlib.Path(__file__).parent / "results" / "bench_recording.json"))
    args = parser.parse_args()
    scenario = apply_overrides(load_scenario("paper"), [f"duration={args.duration}"])

    runs, pages, live_runs = [], [], []
    for _ in range(args.repeat):
        reference = reference_workload_s()
        _, series, metrics = simulate_run(scenario, "proposed")
        start = time.perf_counter()
        page = recording_html(scenario, "proposed", series)
        pages.append({"recording_s": time.perf_counter() - start, "reference_loop_s": reference})
        runs.append(metrics["wall_time_s"])
        live = LiveView(start_meshcat(), scenario, "proposed")
        _, _, live_metrics = simulate_run(scenario, "proposed", live=live, realtime_rate=0.0)
        live_runs.append({"wall_time_s": live_metrics["wall_time_s"], "frames": live.frames})
    best = min(pages, key=lambda p: p["recording_s"])
    save_and_print({
        "machine": machine_info(),
        "duration_s": args.duration,
        "simulation_wall_s_best": min(runs),
        "recording_wall_s_best": best["recording_s"],
        "recording_wall_s_all": [p["recording_s"] for p in pages],
        "reference_loop_s_of_best": best["reference_loop_s"],
        "recording_bytes": len(page.encode()),
        "live_view_rate0_wall_s_best": min(r["wall_time_s"] for r in live_runs),
        "live_view_rate0_runs": live_runs,
    }, args.out)


if __name__ == "__main__":
    main()
