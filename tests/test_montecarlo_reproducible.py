"""Monte Carlo draws and runs are the same in every process and on any number of local
workers (no Dask): draw i depends on (scenario, seed, i) alone, a run on its spec alone."""

import json
import os
import subprocess
import sys
import textwrap

import numpy as np
from conftest import within

from auvms_drake.scenario import apply_overrides, load_scenario
from auvms_drake.studies.batch import execute, load_series, run_one
from auvms_drake.studies.montecarlo import draw, montecarlo_specs

# Every random source on: sensor noise, a Gauss-Markov current, the estimator's random
# start, each from the run's drawn seed. Short runs: the point is equality, not accuracy.
OVERRIDES = ["duration=1.2", "controller.implementation=fused"]
CONTROLLERS = ["proposed", "l-pid"]


def _scenario():
    return apply_overrides(load_scenario("gauss_markov"), OVERRIDES)


def _without_timing(record):
    record = {k: v for k, v in record.items() if k not in ("run_wall_s", "_series")}
    record = json.loads(json.dumps(record))  # a deep copy, as the results file holds it
    (record.get("metrics") or {}).pop("wall_time_s", None)
    return record


def test_one_and_two_local_workers_give_identical_records_and_series(tmp_path):
    scenario = _scenario()
    specs = montecarlo_specs(scenario, CONTROLLERS, runs=3)
    with within(240):
        one = execute(specs, tmp_path / "one", "montecarlo", workers=1, progress=False)
        two = execute(specs, tmp_path / "two", "montecarlo", workers=2, progress=False)
    assert [r["run_id"] for r in one] == [r["run_id"] for r in two] == [s.run_id for s in specs]
    assert all(r["status"] == "ok" for r in one + two), [r.get("error") for r in one + two]
    assert [_without_timing(r) for r in one] == [_without_timing(r) for r in two]  # exact floats
    for spec in specs:
        a, b = load_series(tmp_path / "one", spec.run_id), load_series(tmp_path / "two", spec.run_id)
        np.testing.assert_array_equal(a["error_norm"], b["error_norm"])
    # The records carry the draws this process computes, and the draws really differ.
    for r in one:
        d = draw(scenario, r["labels"]["draw"])
        assert r["seed"] == d["seed"] and r["labels"]["current_speed"] == d["current_speed"]
    assert len({r["metrics"]["norm"]["rms"] for r in one}) == len(one)
    # The same spec run here, in the test process, gives the worker's record.
    with within(60):
        here = run_one(specs[3])
    assert _without_timing(here) == _without_timing(one[3])


_CHILD = textwrap.dedent(
    """
    import json, sys
    from auvms_drake.studies.montecarlo import draw, montecarlo_specs
    from auvms_drake.scenario import apply_overrides, load_scenario
    s = apply_overrides(load_scenario("gauss_markov"), json.loads(sys.argv[1]))
    json.dump({"draws": [draw(s, i) for i in range(40)],
               "specs": [[x.run_id, x.scenario_yaml, x.labels] for x in montecarlo_specs(s, json.loads(sys.argv[2]), runs=5)]},
              sys.stdout)
    """
)


def test_draws_in_fresh_processes_equal_the_draws_here():
    scenario = _scenario()
    here = json.loads(json.dumps({
        "draws": [draw(scenario, i) for i in range(40)],
        "specs": [[x.run_id, x.scenario_yaml, x.labels] for x in montecarlo_specs(scenario, CONTROLLERS, runs=5)],
    }))
    assert len({d["seed"] for d in here["draws"]}) == 40
    for hash_seed in ("1", "2"):  # string hashing differs between these two processes
        child = subprocess.run(
            [sys.executable, "-c", _CHILD, json.dumps(OVERRIDES), json.dumps(CONTROLLERS)],
            capture_output=True, text=True, timeout=120, env=dict(os.environ, PYTHONHASHSEED=hash_seed),
        )
        assert child.returncode == 0, child.stderr
        assert json.loads(child.stdout) == here  # json keeps every float exactly (repr round trip)
