"""Shared output of the benchmark scripts in scripts/: machine facts and the JSON file."""

from __future__ import annotations

import json
import os
import pathlib
import platform
import time


def machine_info() -> dict:
    return {"python": platform.python_version(), "processor": platform.processor() or platform.machine(), "cpus": os.cpu_count()}


def save_and_print(result: dict, out) -> None:
    """Writes `result` as JSON to `out` (folders created) and prints it."""
    out = pathlib.Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    text = json.dumps(result, indent=2) + "\n"
    out.write_text(text)
    print(text, end="")


def reference_workload_s(n: int = 3_000_000) -> float:
    """Seconds for a fixed pure-Python float loop, the machine's speed at that moment.

    Wall times on the development machine (a shared virtual machine) drift by up to 1.6x
    over minutes; each benchmark repeat records this figure just before it runs. It
    flags grossly slow moments of the machine, but does not track the whole drift (see
    the README's Performance section).
    """
    start = time.perf_counter()
    acc, x = 0.0, 1.0
    for _ in range(n):
        acc = acc * 0.5 + x * x
    return time.perf_counter() - start
