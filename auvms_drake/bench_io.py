"""Shared output of the benchmark scripts in scripts/: machine facts and the JSON file."""

from __future__ import annotations

import json
import os
import pathlib
import platform


def machine_info() -> dict:
    return {"python": platform.python_version(), "processor": platform.processor() or platform.machine(), "cpus": os.cpu_count()}


def save_and_print(result: dict, out) -> None:
    """Writes `result` as JSON to `out` (folders created) and prints it."""
    out = pathlib.Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    text = json.dumps(result, indent=2) + "\n"
    out.write_text(text)
    print(text, end="")
