"""Extending a Monte Carlo batch: --runs N --resume on a shorter batch keeps its records
byte for byte and appends the new draws, which are the draws a fresh batch would make."""

import json

import pytest
from conftest import within

from auvms_drake.cli import main
from auvms_drake.scenario import apply_overrides, load_scenario
from auvms_drake.studies.batch import RESULTS, read_results
from auvms_drake.studies.montecarlo import montecarlo_specs

BASE = ["montecarlo", "--duration", "0.5", "--workers", "1", "--quiet"]


@pytest.fixture
def budget():
    """Each test's batches: 240 s of wall clock in all."""
    with within(240):
        yield


def comparable(record):
    """A record without its timings, which differ between any two executions."""
    r = json.loads(json.dumps(record))
    r.pop("run_wall_s", None)
    (r.get("metrics") or {}).pop("wall_time_s", None)
    return r


def lines(out):
    return (out / RESULTS).read_bytes().splitlines(keepends=True)


def test_a_batch_grows_by_runs_and_keeps_what_it_had(tmp_path, capsys, budget):
    out = tmp_path / "mc"
    assert main([*BASE, "--runs", "2", "--controllers", "l-pid", "--out", str(out)]) == 0
    first = lines(out)
    assert len(first) == 2

    # Extended to 3 draws; montecarlo.runs set too: the batch size is not part of a run.
    assert main([*BASE, "--runs", "3", "--set", "montecarlo.runs=3", "--controllers", "l-pid", "--resume", "--out", str(out)]) == 0
    grown = lines(out)
    assert grown[:2] == first and len(grown) == 3  # the first draws untouched, one appended
    assert "3 of 3 runs ok" in capsys.readouterr().out

    # A fresh 3-draw batch: the appended draw is the one it makes (draw k depends on the
    # seed and k alone), and so are the first two.
    fresh = tmp_path / "fresh"
    assert main([*BASE, "--runs", "3", "--controllers", "l-pid", "--out", str(fresh)]) == 0
    ours, theirs = read_results(out / RESULTS), read_results(fresh / RESULTS)
    assert sorted(ours) == sorted(theirs) == ["d0000-l-pid", "d0001-l-pid", "d0002-l-pid"]
    for run_id in ours:
        assert comparable(ours[run_id]) == comparable(theirs[run_id]), run_id

    # A resume without --runs/--controllers continues the batch as it is (3 draws, l-pid),
    # whatever the scenario's montecarlo.runs: nothing to run.
    assert main([*BASE, "--set", "montecarlo.runs=2", "--resume", "--out", str(out)]) == 0
    assert lines(out) == grown and "3 of 3 runs ok" in capsys.readouterr().out

    # Another controller extends it too: every draw, the l-pid records untouched.
    assert main([*BASE, "--runs", "3", "--controllers", "l-pid,nl-pid", "--resume", "--out", str(out)]) == 0
    both = lines(out)
    assert both[:3] == grown and len(both) == 6
    assert sorted(read_results(out / RESULTS)) == sorted([f"d{i:04d}-{c}" for i in range(3) for c in ("l-pid", "nl-pid")])
    summary = json.loads((out / "montecarlo.json").read_text())
    assert summary["draws"] == 3 and summary["controllers"]["nl-pid"]["ok"] == 3


def test_a_batch_is_never_shrunk(tmp_path, capsys, budget):
    out = tmp_path / "mc"
    assert main([*BASE, "--runs", "2", "--controllers", "l-pid", "--out", str(out)]) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
    capsys.readouterr()
    assert main([*BASE, "--runs", "1", "--controllers", "l-pid", "--resume", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "'d0001-l-pid'" in err[0] and "not in this command" in err[0], err
    assert {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()} == before
    # Another seed is another batch, not an extension.
    assert main([*BASE, "--runs", "3", "--seed", "8", "--controllers", "l-pid", "--resume", "--out", str(out)]) == 2
    assert "differs from the batch" in capsys.readouterr().err


def test_specs_do_not_depend_on_the_batch_size_however_it_is_given():
    s = load_scenario("paper")
    short = montecarlo_specs(s, ["proposed", "l-pid"], runs=2)
    longer = montecarlo_specs(apply_overrides(s, ["montecarlo.runs=7"]), ["proposed", "l-pid"])
    assert len(longer) == 14 and longer[:4] == short


def test_resume_with_another_duration_names_the_key_that_differs(tmp_path, capsys, budget):
    out = tmp_path / "mc"
    assert main([*BASE, "--runs", "1", "--controllers", "l-pid", "--out", str(out)]) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}
    capsys.readouterr()
    longer = [a if a != "0.5" else "0.6" for a in BASE]
    assert main([*longer, "--runs", "1", "--controllers", "l-pid", "--resume", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "duration: 0.5 -> 0.6" in err[0], err
    assert {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()} == before
