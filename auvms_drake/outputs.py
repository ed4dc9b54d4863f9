"""Writing a run's outputs whole or not at all.

Everything goes into a fresh temporary folder beside the target; only when every file is
written is it renamed into place (replacing an older run's folder). An error half-way
leaves the target as it was and removes the temporary folder.
"""

from __future__ import annotations

import contextlib
import json
import os
import pathlib
import shutil
import tempfile

import numpy as np


@contextlib.contextmanager
def atomic_directory(target):
    """Yields a temporary directory that becomes `target` when the block succeeds."""
    target = pathlib.Path(target).resolve()
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = pathlib.Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=target.parent))
    umask = os.umask(0)
    os.umask(umask)
    tmp.chmod(0o777 & ~umask)  # mkdtemp makes it private; a results folder is not
    try:
        yield tmp
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    old = None
    if target.exists():
        old = target.with_name(f".{target.name}.old-{os.getpid()}")
        os.replace(target, old)
    os.replace(tmp, target)
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def write_atomically(path, write, binary=False) -> pathlib.Path:
    """Calls write(file) on a temporary file beside `path`, then renames it into place:
    a reader sees the old file or the whole new one, never half of it."""
    path = pathlib.Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "wb" if binary else "w", **({} if binary else {"newline": ""})) as f:
            write(f)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise
    return path


def _umask() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return umask


def write_json(path, data):
    pathlib.Path(path).write_text(json.dumps(data, indent=2, sort_keys=True) + "\n")


# Column names of each array, in the order of PAPER.md / issue 2.
COLUMNS = {
    "q": ["x", "y", "psi", "th1", "th2"],
    "v": ["xdot", "ydot", "psidot", "th1dot", "th2dot"],
    "q_measured": ["x_meas", "y_meas", "psi_meas", "th1_meas", "th2_meas"],
    "v_measured": ["xdot_meas", "ydot_meas", "psidot_meas", "th1dot_meas", "th2dot_meas"],
    "ee": ["ee_x", "ee_y"],
    "ee_desired": ["ee_x_desired", "ee_y_desired"],
    "thrust": ["thrust_1", "thrust_2", "thrust_3", "thrust_4"],
    "current": ["current_x", "current_y"],
    "saturation_scale": ["saturation_scale"],
}


def write_timeseries(directory, series: dict):
    """timeseries.npz (arrays as named) and timeseries.csv (one column per channel)."""
    directory = pathlib.Path(directory)
    np.savez(directory / "timeseries.npz", **series)
    header, columns = ["t"], [series["t"][:, None]]
    for name, names in COLUMNS.items():
        if name in series:
            arr = np.asarray(series[name])
            columns.append(arr.reshape(len(arr), -1))
            header += names
    np.savetxt(directory / "timeseries.csv", np.hstack(columns), delimiter=",", header=",".join(header), comments="")
