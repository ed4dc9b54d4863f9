"""--out never destroys what auvms did not write: every writing command, every case of the rule.

Each case goes through `auvms_drake.cli.main` and checks the exit status, the one-line
message, and that the user's files are untouched byte for byte (with nothing left beside
them: no hidden temporary or `.old` folders).
"""

import json
import os

import pytest
from conftest import within

from auvms_drake.cli import main
from auvms_drake.report.outputs import MARKER, OutputError, atomic_directory, read_marker

RUN = ["run", "--controller", "none", "--duration", "0.2", "--no-recording"]
# Not text, not the tool's: what a user might keep in a folder.
USER_BYTES = bytes(range(256)) * 3
# Wall clock each test's runs (in this process and in a batch's workers) may take in all.
BUDGET_S = 180


@pytest.fixture(autouse=True)
def budget():
    """Every test here runs the CLI: its simulations within BUDGET_S."""
    with within(BUDGET_S):
        yield


def snapshot(folder):
    """Every path under `folder` (the folder itself included) -> its bytes (None for a folder)."""
    out = {}
    for root, dirs, files in os.walk(folder):
        out[os.path.relpath(root, folder)] = None
        for name in files:
            path = os.path.join(root, name)
            with open(path, "rb") as f:
                out[os.path.relpath(path, folder)] = f.read()
    return out


def user_folder(path):
    path.mkdir()
    (path / "notes.bin").write_bytes(USER_BYTES)
    (path / "sub").mkdir()
    (path / "sub" / "thesis.txt").write_text("chapter 1\n")
    return snapshot(path)


def refused(capsys, argv, *needles):
    """Runs the CLI, expects exit 2 and one line on stderr holding every needle."""
    assert main(argv) == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    for needle in needles:
        assert needle in lines[0], lines[0]
    return lines[0]


def siblings(tmp_path):
    return sorted(p.name for p in tmp_path.iterdir())


# ---------------------------------------------------------------- run (and the whole-folder rule)
def test_run_writes_a_new_or_empty_folder_and_marks_it(tmp_path):
    assert main([*RUN, "--out", str(tmp_path / "new")]) == 0
    (tmp_path / "empty").mkdir()
    assert main([*RUN, "--out", str(tmp_path / "empty")]) == 0
    for name in ("new", "empty"):
        marker = read_marker(tmp_path / name)
        assert marker["kind"] == "run" and marker["tool"] == "auvms-drake" and marker["version"]
        written = sorted(str(p.relative_to(tmp_path / name)) for p in (tmp_path / name).rglob("*") if p.is_file())
        assert sorted(marker["files"] + [MARKER]) == written  # it lists exactly what it wrote
    assert siblings(tmp_path) == ["empty", "new"]


def test_an_earlier_run_output_is_replaced_whole_leaving_nothing_behind(tmp_path):
    out = tmp_path / "run"
    assert main(["run", "--controller", "l-pid", "--duration", "0.2", "--no-recording", "--seed", "5", "--out", str(out)]) == 0
    first = {p.name for p in out.iterdir()}
    assert main([*RUN, "--seed", "6", "--out", str(out)]) == 0  # open loop: no tracking figures
    second = {p.name for p in out.iterdir()}
    assert first - second  # the figures of the first run are gone: replaced whole, not merged
    assert second == set(read_marker(out)["files"]) | {MARKER}
    assert "seed: 6" in (out / "scenario.yaml").read_text()
    assert siblings(tmp_path) == ["run"]  # no .run.old-PID, no temporary folder


def test_run_refuses_a_folder_of_user_files_and_leaves_it_untouched(tmp_path, capsys):
    out = tmp_path / "mine"
    before = user_folder(out)
    refused(capsys, [*RUN, "--out", str(out)], str(out), "not an auvms output")
    assert snapshot(out) == before
    assert siblings(tmp_path) == ["mine"]


def test_run_refuses_an_existing_plain_file(tmp_path, capsys):
    path = tmp_path / "results"
    path.write_bytes(USER_BYTES)
    refused(capsys, [*RUN, "--out", str(path)], str(path), "is a file")
    assert path.read_bytes() == USER_BYTES
    assert siblings(tmp_path) == ["results"]  # no hidden .results.old-PID


def test_a_file_added_to_an_earlier_output_protects_the_whole_folder(tmp_path, capsys):
    out = tmp_path / "run"
    assert main([*RUN, "--out", str(out)]) == 0
    (out / "my_analysis.py").write_text("print('mine')\n")
    before = snapshot(out)
    refused(capsys, [*RUN, "--out", str(out)], "my_analysis.py", "not written by auvms")
    assert snapshot(out) == before


def test_a_marker_that_is_not_ours_does_not_make_a_folder_ours(tmp_path, capsys):
    out = tmp_path / "mine"
    out.mkdir()
    (out / MARKER).write_bytes(b"\xff\xfe not json")
    before = snapshot(out)
    refused(capsys, [*RUN, "--out", str(out)], "not an auvms output")
    assert snapshot(out) == before


def test_a_failed_run_leaves_an_earlier_output_as_it_was(tmp_path, capsys):
    out = tmp_path / "run"
    assert main([*RUN, "--out", str(out)]) == 0
    before = snapshot(out)
    diverging = ["run", "--controller", "none", "--no-recording", "--duration", "5", "--out", str(out),
                 "--set", "joints.motors.max_torque=[1e9, 1e9]", "--set", "open_loop.joint_torques=[1e8, 0]"]
    assert main(diverging) == 1
    assert snapshot(out) == before and siblings(tmp_path) == ["run"]


def test_a_file_added_while_a_run_is_being_written_is_not_lost(tmp_path):
    out = tmp_path / "run"
    with atomic_directory(out) as tmp:
        (tmp / "a.txt").write_text("first")
    with pytest.raises(OutputError, match="late.txt"):
        with atomic_directory(out) as tmp:
            (tmp / "a.txt").write_text("second")
            (out / "late.txt").write_bytes(USER_BYTES)  # the user, while the run is written
    assert (out / "late.txt").read_bytes() == USER_BYTES and (out / "a.txt").read_text() == "first"
    assert siblings(tmp_path) == ["run"]


# ---------------------------------------------------------------- table2
def test_table2_refuses_before_running_and_replaces_its_own_output(tmp_path, capsys):
    mine = tmp_path / "mine"
    before = user_folder(mine)
    refused(capsys, ["table2", "--duration", "0.3", "--out", str(mine)], str(mine))
    assert snapshot(mine) == before
    out = tmp_path / "t2"
    assert main(["table2", "--duration", "0.3", "--out", str(out)]) == 0
    assert read_marker(out)["kind"] == "table2" and "proposed/timeseries.npz" in read_marker(out)["files"]
    assert main(["table2", "--duration", "0.3", "--seed", "9", "--out", str(out)]) == 0
    assert "seed 9" in (out / "table2.md").read_text()
    (tmp_path / "file").write_bytes(USER_BYTES)
    refused(capsys, ["table2", "--duration", "0.3", "--out", str(tmp_path / "file")], "is a file")
    assert (tmp_path / "file").read_bytes() == USER_BYTES
    assert siblings(tmp_path) == ["file", "mine", "t2"]


def test_a_run_never_replaces_a_batch_folder(tmp_path, capsys):
    out = tmp_path / "batch"
    out.mkdir()
    (out / MARKER).write_text(json.dumps({"tool": "auvms-drake", "kind": "montecarlo", "version": "0"}))
    (out / "results.jsonl").write_text('{"run_id": "d0000-proposed", "status": "ok"}\n')
    before = snapshot(out)
    refused(capsys, [*RUN, "--out", str(out)], "montecarlo batch")
    assert snapshot(out) == before


# ---------------------------------------------------------------- diagram: a folder shared with the user
def test_diagram_writes_beside_user_files_and_replaces_only_its_own(tmp_path, capsys):
    out = tmp_path / "diagrams"
    before = user_folder(out)
    assert main(["diagram", "--out", str(out)]) == 0
    marker = read_marker(out)
    assert marker["kind"] == "diagram" and "diagram.dot" in marker["files"]
    assert not any(name in marker["files"] for name in ("notes.bin", "sub"))
    mine = {k: v for k, v in snapshot(out).items() if k in before}
    assert mine == before  # the user's files, byte for byte
    (out / "diagram.dot").write_text("stale")
    assert main(["diagram", "--controller", "l-pid", "--out", str(out)]) == 0  # its own file: replaced
    assert (out / "diagram.dot").read_text().startswith("digraph")
    assert {k: v for k, v in snapshot(out).items() if k in before} == before
    assert sorted(p.name for p in out.iterdir() if p.name.startswith(".")) == [MARKER]  # no temporary left


def test_diagram_refuses_to_overwrite_a_file_it_did_not_write(tmp_path, capsys):
    out = tmp_path / "diagrams"
    out.mkdir()
    (out / "diagram.dot").write_bytes(USER_BYTES)
    (out / "keep.txt").write_text("mine")
    before = snapshot(out)
    refused(capsys, ["diagram", "--out", str(out)], "diagram.dot", "did not write it")
    assert snapshot(out) == before  # nothing at all written, not even the other graphs
    (tmp_path / "plain").write_bytes(USER_BYTES)
    refused(capsys, ["diagram", "--out", str(tmp_path / "plain")], "is a file")
    assert (tmp_path / "plain").read_bytes() == USER_BYTES


def test_diagram_refuses_a_run_output(tmp_path, capsys):
    out = tmp_path / "run"
    assert main([*RUN, "--out", str(out)]) == 0
    before = snapshot(out)
    refused(capsys, ["diagram", "--out", str(out)], "auvms run output")
    assert snapshot(out) == before


def test_the_repository_diagrams_folder_is_marked_as_the_tools():
    import pathlib

    folder = pathlib.Path(__file__).resolve().parent.parent / "diagrams"
    marker = read_marker(folder)
    assert marker is not None and marker["kind"] == "diagram"
    assert set(marker["files"]) == {p.name for p in folder.iterdir() if p.name != MARKER}


# ---------------------------------------------------------------- batches: appended, never replaced
BATCHES = (
    ["sweep", "--param", "controller.Kc=5", "--controllers", "l-pid", "--duration", "0.5", "--workers", "1", "--quiet"],
    ["montecarlo", "--runs", "1", "--controllers", "l-pid", "--duration", "0.5", "--workers", "1", "--quiet"],
)


@pytest.mark.parametrize("argv", BATCHES, ids=["sweep", "montecarlo"])
def test_batches_refuse_user_folders_plain_files_and_other_outputs(tmp_path, capsys, argv):
    mine = tmp_path / "mine"
    before = user_folder(mine)
    refused(capsys, [*argv, "--out", str(mine)], str(mine), "not an auvms batch")
    refused(capsys, [*argv, "--resume", "--out", str(mine)], str(mine))
    refused(capsys, [*argv, "--summarize", "--out", str(mine)], str(mine))
    assert snapshot(mine) == before
    (tmp_path / "plain").write_bytes(USER_BYTES)
    refused(capsys, [*argv, "--out", str(tmp_path / "plain")], "is a file")
    assert (tmp_path / "plain").read_bytes() == USER_BYTES
    run = tmp_path / "run"
    assert main([*RUN, "--out", str(run)]) == 0
    run_before = snapshot(run)
    refused(capsys, [*argv, "--out", str(run)], "auvms run output", f"not a {argv[0]} batch")
    assert snapshot(run) == run_before
    assert siblings(tmp_path) == ["mine", "plain", "run"]


def test_a_batch_folder_is_marked_resumed_and_a_pre_marker_batch_is_recognised(tmp_path, capsys):
    out = tmp_path / "sweep"
    out.mkdir()  # empty: fine
    argv = ["sweep", "--param", "controller.Kc=5,10", *BATCHES[0][3:], "--out", str(out)]
    assert main(argv) == 0
    assert read_marker(out)["kind"] == "sweep"
    refused(capsys, BATCHES[1] + ["--resume", "--out", str(out)], "auvms sweep output", "not a montecarlo batch")
    results = (out / "results.jsonl").read_bytes()
    (out / MARKER).unlink()  # a batch written before markers existed: its batch.json names it
    assert main([*argv, "--resume"]) == 0
    assert (out / "results.jsonl").read_bytes() == results  # nothing rerun, nothing lost
    assert read_marker(out)["kind"] == "sweep"
