"""Batches of independent runs: a local process pool or a Dask cluster, nothing lost.

A batch is a list of `RunSpec`s. Each holds a fully resolved scenario as YAML text, so it
pickles to any worker, which builds its own Drake diagram (`run_one`). The parent alone
writes the output folder:

    OUT/batch.json       the batch's manifest (run ids, controllers, labels, scenario hashes)
    OUT/scenario.yaml    the scenario the batch was made from (rerun any run from it)
    OUT/results.jsonl    one JSON record per finished run, appended and fsync'ed as each
                         run ends; a run that diverges or raises is recorded with its error
    OUT/runs/ID.npz      the run's task-error norm ||mu_d - mu|| over time (written before
                         its record, so a record always has its series)

`execute(..., resume=True)` reads results.jsonl, skips every run already recorded (a torn
last line from a kill is dropped) and runs the rest; `retry_failed=True` also reruns the
recorded failures. A resumed batch may grow: every run of its manifest must be in the new
list, unchanged, and the runs that are new (more Monte Carlo draws, another controller)
are appended. A run's result depends on its spec alone, so the same batch gives the
same records whatever the number of workers or the order they finish in.
"""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import hashlib
import json
import math
import multiprocessing
import os
import pathlib
import time
import traceback

import numpy as np

from auvms_drake.report.outputs import check_batch_folder, open_batch_folder, write_atomically
from auvms_drake.report.progress import Progress

RESULTS = "results.jsonl"
MANIFEST = "batch.json"
SCENARIO = "scenario.yaml"
# The error-norm series kept per run: every 10th logged sample (0.1 s at the default
# 100 Hz log), enough for the sweep figures and small enough for 1000-run batches.
SERIES_DECIMATION = 10


class BatchError(ValueError):
    """A batch that cannot start (bad folder, mismatched resume); one-line message."""


@dataclasses.dataclass(frozen=True)
class RunSpec:
    run_id: str  # unique in the batch; also the file name under runs/
    controller: str
    scenario_yaml: str  # the resolved scenario (scenario.dump_scenario)
    labels: dict = dataclasses.field(default_factory=dict)  # what this run varies

    def manifest_entry(self) -> dict:
        digest = hashlib.sha256(self.scenario_yaml.encode()).hexdigest()[:16]
        return {"run_id": self.run_id, "controller": self.controller, "labels": self.labels, "scenario_sha": digest}


# ||e|| is the tool point's error (the task's first three columns at most: planar x, y; 3-D
# x, y, z); a pose task's orientation error (columns 3-5, rad) gets its own norm, ||phi||:
# one norm over metres and radians would mean nothing.
POINT, ORIENTATION = slice(0, 3), slice(3, 6)


def error_norm_metrics(series, after: float = 0.0, columns=POINT) -> dict:
    """max, RMS and L2 of ||e|| = ||mu_d - mu|| over the task's `columns` (the tool point's
    by default: the quantity of the paper's Figs. 9, 14-16)."""
    keep = series["t"] >= after
    t = series["t"][keep]
    e = np.linalg.norm(series["ee_desired"][keep, columns] - series["ee"][keep, columns], axis=1)
    return {"max_error": float(e.max()), "rms": float(np.sqrt(np.mean(e * e))), "l2": float(np.sqrt(np.trapezoid(e * e, t)))}


def _one_line(e: BaseException) -> str:
    text = " ".join(str(e).split()) or type(e).__name__
    return text[:300]


def run_one(spec: RunSpec) -> dict:
    """Runs one spec (in a worker process); returns its record, never raises."""
    from auvms_drake.errors import SimulationDiverged
    from auvms_drake.scenario import scenario_from_yaml
    from auvms_drake.simulation.run import simulate_run

    record = {"run_id": spec.run_id, "controller": spec.controller, "labels": spec.labels}
    start = time.perf_counter()
    try:
        scenario = scenario_from_yaml(spec.scenario_yaml, dumped=True)  # RunSpec holds dump_scenario's text
        record["seed"] = scenario.seed
        _, series, metrics = simulate_run(scenario, spec.controller)
        summary = {k: metrics[k] for k in ("wall_time_s", "max_abs_thrust", "saturated_fraction")}
        if spec.controller != "none":
            summary["tracking"] = metrics["tracking"]
            summary["tracking_after_5s"] = metrics.get("tracking_after_5s")
            summary["norm"] = error_norm_metrics(series)
            summary["norm_after_5s"] = error_norm_metrics(series, 5.0) if series["t"][-1] >= 5.0 else None
            if series["ee"].shape[1] > 3:  # the pose task
                summary["orientation_norm"] = error_norm_metrics(series, columns=ORIENTATION)
                summary["orientation_norm_after_5s"] = (error_norm_metrics(series, 5.0, ORIENTATION)
                                                        if series["t"][-1] >= 5.0 else None)
            t = series["t"][::SERIES_DECIMATION]
            e = np.linalg.norm(series["ee_desired"][:, POINT] - series["ee"][:, POINT], axis=1)[::SERIES_DECIMATION]
            record["_series"] = {"t": t, "error_norm": e}
        record.update(status="ok", metrics=summary)
    except SimulationDiverged as e:
        record.update(status="diverged", error=_one_line(e))
    except Exception as e:  # a batch must survive any one run: record it and go on
        record.update(status="failed", error=f"{type(e).__name__}: {_one_line(e)}")
        record["traceback"] = traceback.format_exc(limit=4)
    record["run_wall_s"] = time.perf_counter() - start
    return record


def record_metric(record, group, metric, axis=None) -> float:
    """record["metrics"][group][axis][metric] (axis None: no per-axis level), NaN when the
    run failed or the metric is absent (e.g. `norm_after_5s` of a run shorter than 5 s)."""
    values = (record.get("metrics") or {}).get(group) or {}
    if axis is not None:
        values = values.get(axis) or {}
    return float(values.get(metric, math.nan))


def controllers_of(records) -> list[str]:
    """The controllers in a batch's records, in a fixed order (the CLI's), so tables and
    legends do not depend on which run finished first."""
    from auvms_drake.control.controller_names import WITH_OPEN_LOOP

    names = {r["controller"] for r in records}
    return [c for c in WITH_OPEN_LOOP if c in names]


def _failed(spec: RunSpec, message: str) -> dict:
    return {"run_id": spec.run_id, "controller": spec.controller, "labels": spec.labels, "status": "failed", "error": message}


# ---------------------------------------------------------------- the results file
def read_results(path) -> dict[str, dict]:
    """run_id -> record from a results file; a torn last line (a kill mid-write) is skipped."""
    path = pathlib.Path(path)
    records = {}
    if not path.exists():
        return records
    for line in path.read_bytes().splitlines():
        try:
            record = json.loads(line)
        except ValueError:  # a torn line (not JSON, or cut inside a UTF-8 character)
            continue
        if not isinstance(record, dict) or "run_id" not in record:
            continue
        records[record["run_id"]] = record  # a retried run's later record wins
    return records


class ResultsWriter:
    """Appends records to results.jsonl and their series to runs/, each durable at once."""

    def __init__(self, directory):
        self.directory = pathlib.Path(directory)
        self.path = self.directory / RESULTS
        (self.directory / "runs").mkdir(parents=True, exist_ok=True)
        self._drop_torn_tail()
        self._file = open(self.path, "a")

    def _drop_torn_tail(self):
        if not self.path.exists():
            return
        data = self.path.read_bytes()
        if data and not data.endswith(b"\n"):
            with open(self.path, "r+b") as f:
                f.truncate(data.rfind(b"\n") + 1)

    def append(self, record: dict):
        series = record.pop("_series", None)
        if series is not None:
            target = self.directory / "runs" / f"{record['run_id']}.npz"
            tmp = target.with_name(f".{target.stem}.tmp.npz")
            np.savez(tmp, **series)
            os.replace(tmp, target)
        self._file.write(json.dumps(record, sort_keys=True) + "\n")
        self._file.flush()
        os.fsync(self._file.fileno())

    def close(self):
        self._file.close()


def load_series(directory, run_id) -> dict | None:
    path = pathlib.Path(directory) / "runs" / f"{run_id}.npz"
    if not path.exists():
        return None
    with np.load(path) as data:
        return {k: data[k] for k in data.files}


# ---------------------------------------------------------------- dispatch
def default_workers() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


def _local(specs, workers):
    """Yields records from a pool of `workers` spawned processes.

    At most `workers` runs are in flight, so if a worker process dies (a crash, the OOM
    killer) only those runs are recorded as failed; the pool is then restarted.
    """
    context = multiprocessing.get_context("spawn")  # no fork of a parent holding Drake or threads
    queue = list(reversed(specs))
    while queue:
        with cf.ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
            inflight = {}
            broken = False
            while queue or inflight:
                while queue and len(inflight) < workers and not broken:
                    spec = queue.pop()
                    inflight[pool.submit(run_one, spec)] = spec
                if not inflight:
                    break
                done, _ = cf.wait(inflight, return_when=cf.FIRST_COMPLETED)
                for future in done:
                    spec = inflight.pop(future)
                    try:
                        yield future.result()
                    except cf.process.BrokenProcessPool:
                        broken = True
                        yield _failed(spec, "worker process died (crashed or was killed) during this run")
                if broken and not inflight:
                    break


def _dask(specs, scheduler):
    """Yields records from a Dask distributed cluster (address or Cluster object)."""
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise BatchError("--scheduler needs Dask: pip install 'auvms-drake[dask]'") from None
    try:
        client = Client(scheduler, timeout="20s")
    except (OSError, TimeoutError) as e:
        raise BatchError(f"cannot reach the Dask scheduler at {scheduler}: {_one_line(e)}") from None
    with client:
        futures = {client.submit(run_one, spec, pure=False): spec for spec in specs}
        for future in as_completed(futures):
            spec = futures[future]
            try:
                yield future.result()
            except Exception as e:  # KilledWorker, lost connection: recorded, the batch goes on
                yield _failed(spec, f"dask: {type(e).__name__}: {_one_line(e)}")


# ---------------------------------------------------------------- the batch
def read_manifest(out) -> dict | None:
    """The manifest of the batch in `out`, None if there is none (BatchError if unreadable)."""
    path = pathlib.Path(out) / MANIFEST
    if not path.exists():
        return None
    try:
        manifest = json.loads(path.read_bytes())
    except ValueError:
        raise BatchError(f"{path} is not a batch manifest (not JSON)") from None
    if not isinstance(manifest, dict) or not isinstance(manifest.get("runs"), list):
        raise BatchError(f"{path} is not a batch manifest (no list of runs)")
    return manifest


def scenario_differences(old_yaml: str, new_yaml: str, limit: int = 3) -> str:
    """'duration: 180 -> 60, controller.Kc: ...' for the first `limit` scenario keys whose
    values differ between two dumped scenarios ('' when every value is the same)."""
    from auvms_drake.scenario import scenario_from_yaml
    from auvms_drake.schema import leaves

    try:
        old = dict(leaves(scenario_from_yaml(old_yaml, "the batch's scenario.yaml")))
        new = dict(leaves(scenario_from_yaml(new_yaml, "this command's scenario")))
    except Exception:  # noqa: BLE001 -- a file of another version: no key to name
        return ""
    changed = [f"{key}: {old.get(key, '(none)')!s} -> {new.get(key, '(none)')!s}"
               for key in list(old) + [k for k in new if k not in old] if old.get(key) != new.get(key)]
    more = f" and {len(changed) - limit} more" if len(changed) > limit else ""
    return ", ".join(changed[:limit]) + more


def _check_folder(out: pathlib.Path, manifest: dict, resume: bool, scenario_yaml: str | None = None) -> dict[str, dict]:
    """The records already in `out`. Resuming needs every run of the batch there to be in
    this command, unchanged; runs that are new (more draws, another controller) extend it."""
    existing = read_results(out / RESULTS)
    old = read_manifest(out)
    if not resume:
        if existing or old is not None:
            raise BatchError(f"{out} already holds a batch ({len(existing)} runs recorded): pass --resume to continue it, or use another --out")
        return {}
    if old is not None and old["runs"] != manifest["runs"]:
        new_ids = {r["run_id"]: r for r in manifest["runs"]}
        for entry in old["runs"]:
            mine = new_ids.get(entry.get("run_id"))
            if mine is None:
                raise BatchError(f"--resume: run '{entry.get('run_id')}' of the batch in {out} is not in this command "
                                 "(a batch is resumed or extended, never shrunk: give at least its runs, e.g. the same --runs and --controllers)")
            if mine != entry:
                raise BatchError(f"--resume: run '{entry['run_id']}' differs from the batch in {out}: "
                                 f"{_what_differs(out, entry, mine, scenario_yaml)} (same command, scenario and auvms-drake "
                                 "version needed; --summarize rebuilds the summary alone)")
    return existing


def _what_differs(out: pathlib.Path, old: dict, new: dict, scenario_yaml: str | None) -> str:
    """The keys that make a run of this command differ from the one recorded."""
    keys = [k for k in sorted(set(old) | set(new)) if old.get(k) != new.get(k) and k != "scenario_sha"]
    parts = [f"{k}: {old.get(k)!r} -> {new.get(k)!r}" for k in keys]
    if old.get("scenario_sha") != new.get("scenario_sha"):
        recorded = out / SCENARIO
        named = ""
        if scenario_yaml is not None and recorded.is_file():
            named = scenario_differences(recorded.read_text(errors="replace"), scenario_yaml)
        parts.append(f"scenario {named}" if named else "its scenario (the draw or the version of the scenario file)")
    return "; ".join(parts)


def execute(specs, out, kind: str, workers: int = 0, scheduler=None, resume: bool = False,
            retry_failed: bool = False, progress: bool = True, scenario_yaml: str | None = None) -> list[dict]:
    """Runs every spec not already recorded in OUT; returns all records in spec order.
    `scenario_yaml`, the scenario the specs were made from, is kept as OUT/scenario.yaml."""
    ids = [s.run_id for s in specs]
    if len(set(ids)) != len(ids):
        raise BatchError("run ids in a batch must be unique")
    out = pathlib.Path(out)
    check_batch_folder(out, kind, legacy_manifest=MANIFEST)  # a folder of the user's is refused
    manifest = {"kind": kind, "runs": [s.manifest_entry() for s in specs]}
    existing = _check_folder(out, manifest, resume, scenario_yaml)
    open_batch_folder(out, kind, legacy_manifest=MANIFEST)
    write_atomically(out / MANIFEST, lambda f: f.write(json.dumps(manifest, indent=1, sort_keys=True) + "\n"))
    if scenario_yaml is not None:
        write_atomically(out / SCENARIO, lambda f: f.write(scenario_yaml))

    def finished(spec):
        record = existing.get(spec.run_id)
        return record is not None and (record["status"] == "ok" or not retry_failed)

    todo = [s for s in specs if not finished(s)]
    workers = workers or default_workers()
    bar = Progress(kind, total=len(specs), already=len(specs) - len(todo),
                   failed=sum(1 for s in specs if finished(s) and existing[s.run_id]["status"] != "ok"), enabled=progress)
    writer = ResultsWriter(out)
    try:
        records = _dask(todo, scheduler) if scheduler else _local(todo, min(workers, max(1, len(todo))))
        for record in records:
            writer.append(record)
            bar.update(record["status"] == "ok")
    finally:
        writer.close()
        bar.close()
    final = read_results(out / RESULTS)
    return [final[i] for i in ids if i in final]
