"""Batches: sweeps and Monte Carlo on the local pool and on Dask, failures, kill and resume."""

import json
import multiprocessing
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from conftest import within

from auvms_drake.planar.task_space import UNCERTAIN_PARAMETERS
from auvms_drake.scenario import ScenarioError, apply_overrides, load_scenario, uncertain_names
from auvms_drake.scenario.tree import JointTorques, Wrench
from auvms_drake.studies.batch import RESULTS, BatchError, ResultsWriter, execute, read_results
from auvms_drake.studies.montecarlo import apply_draw, draw, montecarlo_specs
from auvms_drake.studies.montecarlo import write_summary as montecarlo_summary
from auvms_drake.studies.sweep import parse_param, sweep_specs
from auvms_drake.studies.sweep import write_summary as sweep_summary

# joints.friction.viscous = 1000 N m s/rad makes link 2's time constant ~50 us: the fixed
# 10 ms RK3 step is unstable and the run diverges within two steps, deliberately.
DIVERGING = 1000.0


def short(duration=3.0, *overrides):
    return apply_overrides(load_scenario("paper"), [f"duration={duration}", *overrides])


def comparable(records):
    """What must not depend on the worker count: everything but timings."""
    out = {}
    for r in records:
        m = dict(r.get("metrics") or {})
        m.pop("wall_time_s", None)
        out[r["run_id"]] = (r["status"], r.get("seed"), json.dumps(m, sort_keys=True), json.dumps(r["labels"], sort_keys=True))
    return out


# ---------------------------------------------------------------- parameters and draws
def test_parse_param_lists_ranges_and_broadcast():
    s = load_scenario("paper")
    # A number for a per-axis gain is a one-value list (that value on every task axis)...
    assert parse_param("controller.Kc=5,10", s) == ("controller.Kc", [[5], [10]])
    assert parse_param("controller.Gamma=2:4:3", s) == ("controller.Gamma", [[2.0], [3.0], [4.0]])
    assert parse_param("controller.Lambda=[1, 2],[3, 4]", s) == ("controller.Lambda", [[1, 2], [3, 4]])
    # ...and fills a fixed-size list.
    assert parse_param("initial.p_WBo=0,1", s) == ("initial.p_WBo", [[0, 0, 0], [1, 1, 1]])
    assert parse_param("duration=1.5", s) == ("duration", [1.5])
    key, values = parse_param("controller.uncertainty_factors.coulomb=0.7,1.3", s)  # a dict entry
    specs = sweep_specs(s, ["controller.uncertainty_factors.coulomb=1.3"], ["l-pid"])
    assert values == [0.7, 1.3] and "coulomb: 1.3" in specs[0].scenario_yaml
    with pytest.raises(ScenarioError, match="controller.Kk"):
        parse_param("controller.Kk=1,2", s)
    with pytest.raises(ScenarioError, match="controller.Kc"):  # bad values are caught before any run
        sweep_specs(s, ["controller.Kc=5,-1"], ["proposed"])
    with pytest.raises(ScenarioError, match="given twice"):
        sweep_specs(s, ["controller.Kc=5", "controller.Kc=6"], ["proposed"])


def test_draws_are_reproducible_bounded_and_independent_of_batch_size():
    s = apply_overrides(load_scenario("paper"), ["montecarlo.current_speed=!Normal {mean: 0.2, std: 0.2, low: 0.1, high: 0.3}"])
    draws = [draw(s, i) for i in range(200)]
    assert draw(s, 17) == draws[17]
    assert len({d["seed"] for d in draws}) == 200
    assert uncertain_names(s) == UNCERTAIN_PARAMETERS  # the paper runs the planar task model
    factors = np.array([[d["uncertainty_factors"][p] for p in UNCERTAIN_PARAMETERS] for d in draws])
    assert factors.min() >= 0.7 and factors.max() <= 1.3 and abs(factors.mean() - 1.0) < 0.01
    speeds = np.array([d["current_speed"] for d in draws])
    assert speeds.min() >= 0.1 and speeds.max() <= 0.3  # truncated by redrawing
    a = montecarlo_specs(s, ["proposed", "l-pid"], runs=3)
    b = montecarlo_specs(s, ["proposed", "l-pid"], runs=5)
    assert a == b[:6]  # a longer batch extends a shorter one
    applied = apply_draw(s, draws[3])
    speed = np.hypot(*applied.current.velocity_W[:2])
    assert speed == pytest.approx(draws[3]["current_speed"]) and applied.current.velocity_W[2] == 0.0
    (wrench, torques) = applied.disturbances  # the paper's d: every constant part scaled
    assert isinstance(wrench, Wrench) and isinstance(torques, JointTorques)
    scale = draws[3]["disturbance_scale"]
    assert wrench.wrench == pytest.approx([10.0 * scale, 5.0 * scale, 0.0, 0.0, 0.0, 0.5 * scale])
    assert torques.constant == pytest.approx([0.2 * scale, 0.1 * scale])
    assert applied.controller.uncertainty_factors == draws[3]["uncertainty_factors"]


def test_gauss_markov_scenario_keeps_its_current_and_draws_the_mean():
    s = load_scenario("gauss_markov")
    applied = apply_draw(s, draw(s, 0))
    assert type(applied.current).__name__ == "GaussMarkovCurrent"
    assert np.hypot(*applied.current.mean_W[:2]) == pytest.approx(draw(s, 0)["current_speed"])


# ---------------------------------------------------------------- execution
def test_sweep_on_the_local_pool_records_a_diverging_run_and_goes_on(tmp_path):
    scenario = short(3.0)
    specs = sweep_specs(scenario, [f"joints.friction.viscous=0.3,{DIVERGING}"], ["proposed", "nl-pid"])
    with within(240):
        records = execute(specs, tmp_path / "two", "sweep", workers=2, progress=False)
    status = {r["run_id"]: r["status"] for r in records}
    assert status == {"p000-proposed": "ok", "p000-nl-pid": "ok", "p001-proposed": "diverged", "p001-nl-pid": "diverged"}
    bad = next(r for r in records if r["status"] == "diverged")
    assert "diverged at t =" in bad["error"] and "\n" not in bad["error"]
    files = sweep_summary(records, tmp_path / "two", ["joints.friction.viscous"])
    assert all(f.stat().st_size > 0 for f in files)
    assert "diverged" in (tmp_path / "two" / "sweep.md").read_text()
    # One worker gives the same records: results do not depend on the worker count.
    with within(240):
        again = execute(specs, tmp_path / "one", "sweep", workers=1, progress=False)
    assert comparable(again) == comparable(records)
    # The error series of an ok run is saved beside its record.
    with np.load(tmp_path / "one" / "runs" / "p000-proposed.npz") as z:
        assert z["t"][-1] == pytest.approx(3.0, abs=0.11) and np.all(np.isfinite(z["error_norm"]))


def test_montecarlo_on_a_dask_local_cluster_matches_the_local_pool(tmp_path):
    distributed = pytest.importorskip("distributed")
    scenario = short(2.0, "montecarlo.runs=3")
    specs = montecarlo_specs(scenario, ["proposed", "l-pid"])
    with within(300):
        local = execute(specs, tmp_path / "local", "montecarlo", workers=2, progress=False)
        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
            remote = execute(specs, tmp_path / "dask", "montecarlo", scheduler=cluster.scheduler_address, progress=False)
    assert len(remote) == 6 and all(r["status"] == "ok" for r in remote)
    assert comparable(remote) == comparable(local)
    files = montecarlo_summary(remote, tmp_path / "dask")
    summary = json.loads((tmp_path / "dask" / "montecarlo.json").read_text())
    assert summary["draws"] == 3 and set(summary["paired"]) == {"proposed - l-pid"}
    assert summary["controllers"]["proposed"]["metrics"]["x RMS"]["n"] == 3
    assert all(f.stat().st_size > 0 for f in files)


def test_an_existing_batch_is_not_overwritten_and_resume_must_match(tmp_path):
    scenario = short(1.0)
    specs = sweep_specs(scenario, ["controller.Kc=5"], ["l-pid"])
    with within(120):
        execute(specs, tmp_path, "sweep", workers=1, progress=False)
    with pytest.raises(BatchError, match="--resume"):
        execute(specs, tmp_path, "sweep", workers=1, progress=False)
    other = sweep_specs(short(1.0, "seed=3"), ["controller.Kc=5"], ["l-pid"])
    with pytest.raises(BatchError, match="p000-l-pid"):
        execute(other, tmp_path, "sweep", workers=1, resume=True, progress=False)
    # Resuming a finished batch runs nothing and returns its records.
    before = (tmp_path / RESULTS).read_text()
    assert len(execute(specs, tmp_path, "sweep", workers=1, resume=True, progress=False)) == 1
    assert (tmp_path / RESULTS).read_text() == before


def test_a_torn_last_line_is_dropped(tmp_path):
    path = tmp_path / RESULTS
    path.write_text('{"run_id": "a", "status": "ok"}\n{"run_id": "b", "sta')
    assert set(read_results(path)) == {"a"}
    writer = ResultsWriter(tmp_path)
    writer.append({"run_id": "c", "status": "ok"})
    writer.close()
    assert [json.loads(line)["run_id"] for line in path.read_text().splitlines()] == ["a", "c"]


def test_a_killed_batch_resumes_without_rerunning_finished_runs(tmp_path):
    out = tmp_path / "batch"
    command = [sys.executable, "-m", "auvms_drake.cli", "sweep", "--param", "controller.Kc=5,10,20,30,40,50",
               "--controllers", "l-pid", "--duration", "8", "--workers", "1", "--quiet", "--out", str(out)]
    proc = subprocess.Popen(command, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and len(read_results(out / RESULTS)) < 2 and proc.poll() is None:
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)  # the CLI and its worker, mid-batch
    proc.wait()
    before = read_results(out / RESULTS)
    assert 2 <= len(before) < 6, "the batch must be killed part-way for this test to mean anything"
    lines_before = (out / RESULTS).read_text().splitlines()
    result = subprocess.run(command + ["--resume"], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    lines = (out / RESULTS).read_text().splitlines()
    assert lines[: len(lines_before)] == lines_before  # finished runs untouched
    ids = [json.loads(line)["run_id"] for line in lines]
    assert sorted(ids) == [f"p{i:03d}-l-pid" for i in range(6)]  # each run recorded once
    assert (out / "sweep.md").exists() and "6 of 6 runs ok" in result.stdout


def test_cli_batch_errors_are_one_line(tmp_path):
    def auvms(*args):
        return subprocess.run([sys.executable, "-m", "auvms_drake.cli", *args], capture_output=True, text=True, timeout=120)

    for args, needle in (
        (["sweep", "--param", "controller.Kx=1,2"], "controller.Kx"),
        (["sweep", "--param", "controller.Kc=1", "--controllers", "pid"], "pid"),
        (["montecarlo", "--runs", "0"], "--runs"),
        (["montecarlo", "--set", "montecarlo.current_speed={low: -1, high: 1}"], "montecarlo.current_speed.low"),
    ):
        r = auvms(*args, "--out", str(tmp_path / "x"))
        assert r.returncode == 2 and needle in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert not (tmp_path / "x").exists()


def test_batches_run_the_fused_controller_unless_told_and_it_changes_nothing(tmp_path):
    from auvms_drake.cli import main

    def sweep(out, *extra):
        args = ["sweep", "--param", "controller.Kc=5,20", "--controllers", "proposed", "--duration", "1.5",
                "--workers", "1", "--quiet", "--out", str(tmp_path / out), *extra]
        with within(180):
            assert main(args) == 0
        dumped = load_scenario(str(tmp_path / out / "scenario.yaml")).controller.implementation
        return dumped, comparable(read_results(tmp_path / out / RESULTS).values())

    fused, by_default = sweep("default")
    blocks, with_blocks = sweep("blocks", "--implementation", "blocks")
    explicit, with_set = sweep("set", "--set", "controller.implementation=blocks")
    assert (fused, blocks, explicit) == ("fused", "blocks", "blocks")
    assert by_default == with_blocks == with_set  # bit-identical outputs, so identical metrics


def test_a_dead_worker_costs_only_its_run(tmp_path):
    import threading

    specs = sweep_specs(short(20.0), ["controller.Kc=5,10,20,30"], ["l-pid"])
    result = {}
    thread = threading.Thread(target=lambda: result.update(records=execute(specs, tmp_path, "sweep", workers=1, progress=False)))
    with within(300):
        thread.start()
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not read_results(tmp_path / RESULTS):
            time.sleep(0.02)
        workers = multiprocessing.active_children()
        assert workers, "the pool's worker process must be running"
        for w in workers:
            os.kill(w.pid, signal.SIGKILL)  # what a segfault or the OOM killer does
        thread.join(timeout=300)
    status = [r["status"] for r in result["records"]]
    assert len(status) == 4 and status.count("failed") == 1 and status.count("ok") == 3, status
    dead = next(r for r in result["records"] if r["status"] == "failed")
    assert "worker process died" in dead["error"]


def test_moving_rms_of_the_sweep_figures():
    from auvms_drake.report.plotting import moving_rms

    t = np.arange(0.0, 20.0, 0.01)
    assert np.allclose(moving_rms(t, np.full_like(t, 3.0), 2.0), 3.0)
    # a whole number of periods of a sine in the window: RMS 1/sqrt(2)
    assert moving_rms(t, np.sin(2 * np.pi * t), 2.0)[-1] == pytest.approx(1 / np.sqrt(2), rel=5e-3)
    step = moving_rms(t, (t >= 10.0).astype(float), 2.0)
    assert step[np.searchsorted(t, 11.0)] == pytest.approx(np.sqrt(0.5), abs=0.01)  # half the window past the step
