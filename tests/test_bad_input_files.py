"""A --scenario that is not a text file: one line naming the file, exit 2, nothing written."""

import os

import pytest

from auvms_drake.cli import main


def one_line_error(capsys, argv) -> str:
    assert main(argv) == 2
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


@pytest.mark.parametrize(
    "content, needle",
    [
        (b"seed: 3\n" + bytes(range(0x80, 0x100)), "byte 0x80 at offset 8 is not UTF-8"),
        (b"seed: 3\nduration: 1\xff\n", "byte 0xff at offset 19"),
        (b"seed: 3\n\x00\x00\x00", "NUL byte at offset 8"),
        (bytes(range(256)), "byte 0x80 at offset 128"),  # a NUL first, but 0x80 is not UTF-8 either
        (b"\x00seed: 3\n", "NUL byte at offset 0"),
    ],
)
@pytest.mark.parametrize("command", ["run", "table2", "diagram", "montecarlo", "scenario"])
def test_a_binary_scenario_file_is_one_line_naming_it(tmp_path, capsys, content, needle, command):
    path = tmp_path / "garbage.yaml"
    path.write_bytes(content)
    argv = ["scenario", "show", str(path)] if command == "scenario" else [command, "--scenario", str(path), "--out", str(tmp_path / "out")]
    line = one_line_error(capsys, argv)
    assert str(path) in line and "not a text file" in line and needle in line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["garbage.yaml"]


def test_a_folder_given_as_scenario(tmp_path, capsys):
    folder = tmp_path / "scenarios.yaml"
    folder.mkdir()
    line = one_line_error(capsys, ["run", "--scenario", str(folder), "--out", str(tmp_path / "out")])
    assert str(folder) in line and "is a folder" in line
    assert not (tmp_path / "out").exists()


def test_an_unreadable_scenario_file(tmp_path, capsys, monkeypatch):
    path = tmp_path / "locked.yaml"
    path.write_text("seed: 3\n")
    real_read_bytes = type(path).read_bytes

    def denied(self):
        if self.name == "locked.yaml":
            raise PermissionError(13, "Permission denied", str(self))
        return real_read_bytes(self)

    # The process may run as root, for which chmod 000 does not stop a read: fail it here.
    monkeypatch.setattr(type(path), "read_bytes", denied)
    line = one_line_error(capsys, ["run", "--scenario", str(path), "--out", str(tmp_path / "out")])
    assert str(path) in line and "cannot be read: Permission denied" in line
    assert not (tmp_path / "out").exists()


@pytest.mark.skipif(os.geteuid() == 0, reason="root reads a file whatever its mode")
def test_a_chmod_000_scenario_file(tmp_path, capsys):
    path = tmp_path / "locked.yaml"
    path.write_text("seed: 3\n")
    path.chmod(0)
    line = one_line_error(capsys, ["scenario", "show", str(path)])
    assert str(path) in line and "cannot be read" in line


def test_a_summarize_of_a_batch_whose_scenario_is_not_text(tmp_path, capsys):
    out = tmp_path / "mc"
    out.mkdir()
    (out / ".auvms-output").write_text('{"tool": "auvms-drake", "kind": "montecarlo", "version": "0"}')
    (out / "results.jsonl").write_text('{"run_id": "d0000-l-pid", "controller": "l-pid", "status": "failed", "labels": {"draw": 0}}\n')
    (out / "scenario.yaml").write_bytes(b"\x89PNG\r\n\x1a\n")
    line = one_line_error(capsys, ["montecarlo", "--summarize", "--out", str(out)])
    assert "scenario.yaml" in line and "not a text file" in line


def test_results_lines_that_are_not_text_are_skipped_not_a_traceback(tmp_path):
    from auvms_drake.studies.batch import read_results

    path = tmp_path / "results.jsonl"
    good = b'{"run_id": "a", "status": "ok", "note": "\xe2\x80\x96e\xe2\x80\x96"}\n'
    path.write_bytes(good + b"\x80\xff garbage\n" + b'["not a record"]\n' + b'{"run_id": "b", "note": "\xe2\x80')
    assert list(read_results(path)) == ["a"]
