"""What is shown or recorded never changes what is simulated; the recording shows the run.

The recording is checked by decoding the Meshcat commands embedded in recording.html
(msgpack, which the drake wheel brings along) against the logged series, and the live
view by what it drew; how the page looks was checked by eye in headless Chromium
(docs/visualization.md).
"""

from __future__ import annotations

import base64
import io
import re
import subprocess
import sys

import msgpack
import numpy as np
import pytest

from auvms_drake.report import visualization
from auvms_drake.cli import _keep_serving, main
from auvms_drake.runner import simulate_run
from auvms_drake.scenario_io import apply_overrides, load_scenario

DURATION = 3.0  # s: the old in-diagram visualizer changed q from t = 0.04 s on


def _scenario(implementation="fused", duration=DURATION):
    return apply_overrides(load_scenario("paper"), [f"duration={duration}", f"controller.implementation={implementation}"])


def _assert_same_series(a, b):
    assert a.keys() == b.keys()
    for key in a:
        assert a[key].dtype == b[key].dtype and np.array_equal(a[key], b[key]), key  # bit for bit


@pytest.mark.parametrize("implementation", ["fused", "blocks"])
def test_live_view_pacing_and_recording_leave_the_run_bit_identical(implementation):
    scenario = _scenario(implementation)
    _, plain, _ = simulate_run(scenario, "proposed")

    live = visualization.LiveView(visualization.start_meshcat(), scenario, "proposed")
    _, watched, _ = simulate_run(scenario, "proposed", live=live, realtime_rate=0.0)
    assert live.frames > 0  # it did draw while the run went on
    _assert_same_series(plain, watched)

    _, paced, metrics = simulate_run(scenario, "proposed", realtime_rate=4.0)
    _assert_same_series(plain, paced)
    assert metrics["wall_time_s"] >= 0.9 * DURATION / 4.0  # pacing did hold the run back

    before = {k: v.copy() for k, v in watched.items()}
    visualization.recording_html(scenario, "proposed", watched, scene=live.scene)
    _assert_same_series(before, watched)


def test_run_outputs_are_identical_with_and_without_the_recording(tmp_path):
    common = ["run", "--controller", "none", "--duration", "2", "--set", "open_loop.body_wrench_B=[20, -10, 3]"]
    assert main([*common, "--out", str(tmp_path / "with")]) == 0
    assert main([*common, "--no-recording", "--out", str(tmp_path / "without")]) == 0
    assert (tmp_path / "with" / "recording.html").is_file()
    assert not (tmp_path / "without" / "recording.html").exists()
    with_, without = np.load(tmp_path / "with" / "timeseries.npz"), np.load(tmp_path / "without" / "timeseries.npz")
    _assert_same_series(dict(with_), dict(without))


def _commands(page: str):
    blobs = re.findall(r'fetch\("data:application/octet-binary;base64,([^"]+)"', page)
    return [msgpack.unpackb(base64.b64decode(b), raw=False, strict_map_key=False) for b in blobs]


def _track(animation, path_end, name):
    for entry in animation["animations"]:
        if entry["path"].endswith(path_end):
            for track in entry["clip"]["tracks"]:
                if track["name"] == name:
                    return {key["time"]: key["value"] for key in track["keys"]}
    raise AssertionError(f"no {name} track for {path_end}")


def test_recording_replays_the_logged_series():
    scenario = _scenario(duration=2.0)
    _, series, _ = simulate_run(scenario, "proposed")
    page = visualization.recording_html(scenario, "proposed", series)
    commands = _commands(page)
    animation = next(c for c in commands if c["type"] == "set_animation")
    fps = animation["animations"][0]["clip"]["fps"]
    stride = round(1.0 / (fps * scenario.log_period))
    assert fps == pytest.approx(visualization.RECORDING_FPS)

    # The hull follows the logged x, y at every frame (Meshcat's frame k = sample k * stride).
    hull = _track(animation, "/auvms_planar/hull", ".position")
    frames = sorted(hull)
    assert frames == list(range(len(series["t"][::stride])))
    np.testing.assert_allclose([hull[k][:2] for k in frames], series["q"][::stride, :2], atol=1e-12)

    # Each thrust arrow's length is 0.02 m/N times its logged thrust, signed, at each frame
    # where it changed (unchanged values are not repeated; held in between).
    for i in range(4):
        keys = _track(animation, f"thrust T{i + 1} (orange, 1 m = 50 N)/arrow", ".scale")
        for k in range(len(frames)):
            held = keys[max(f for f in keys if f <= k)]
            assert held[2] == pytest.approx(0.02 * series["thrust"][k * stride, i], abs=6e-5)
    assert max(abs(v[2]) for v in keys.values()) > 0.05  # real thrusts, not zero-length arrows

    # The current arrow rides above the vehicle, 2.5 m per m/s long, pointing with the water.
    current = _track(animation, "(cyan arrow, 1 m = 0.4 m per s)/arrow", ".scale")
    speed = np.hypot(*series["current"][0])
    assert current[0][2] == pytest.approx(2.5 * speed, abs=1e-4)
    position = _track(animation, "(cyan arrow, 1 m = 0.4 m per s)", ".position")
    np.testing.assert_allclose(position[len(frames) - 1][:2], series["q"][(len(frames) - 1) * stride, :2], atol=1e-4)

    # The desired point moves along ee_desired; the actual path's pieces appear in turn.
    pin = _track(animation, "/desired point (green pin)", ".position")
    np.testing.assert_allclose(pin[len(frames) - 1][:2], series["ee_desired"][(len(frames) - 1) * stride], atol=1e-4)
    second_piece = _track(animation, "/actual path (red line)/0001", ".visible")
    assert second_piece == {0: False, round(1.0 * fps): True}

    objects = {c["path"] for c in commands if c["type"] == "set_object"}
    assert "/desired path (green band)" in objects and "/seabed (1 m grid)/sand" in objects
    background = {c["property"]: c["value"] for c in commands if c["type"] == "set_property" and c["path"].startswith("/Background")}
    assert background["top_color"] == visualization.WATER_TOP
    camera = [c for c in commands if c["type"] == "set_target"][-1]["value"]
    hull0 = series["q"][0, :2]  # three.js is y-up: target [x, z, -y], near the vehicle at the start
    assert np.hypot(camera[0] - hull0[0], -camera[2] - hull0[1]) < 0.5

    assert 'id="auvms-legend"' in page and "1 m = 50 N" in page and "viewer.gui.open()" in page
    assert "<title>auvms proposed on paper" in page


def test_meshcat_says_nothing_unless_live_and_then_prints_its_url_once(tmp_path):
    quiet = subprocess.run([sys.executable, "-m", "auvms_drake.cli", "run", "--controller", "none", "--duration", "0.3",
                            "--out", str(tmp_path / "quiet")], capture_output=True, text=True, stdin=subprocess.DEVNULL)
    assert quiet.returncode == 0, quiet.stderr
    said = quiet.stdout + quiet.stderr
    assert "Meshcat" not in said and "listening" not in said  # no "Meshcat listening ..." log line
    assert (tmp_path / "quiet" / "recording.html").is_file()

    live = subprocess.run([sys.executable, "-m", "auvms_drake.cli", "run", "--controller", "none", "--duration", "0.3",
                           "--meshcat", "--out", str(tmp_path / "live")], capture_output=True, text=True, stdin=subprocess.DEVNULL)
    assert live.returncode == 0, live.stderr
    assert (live.stdout + live.stderr).count("http://") == 1, live.stdout + live.stderr
    assert "1x real time" in live.stdout  # paced by default with --meshcat
    assert "not waiting" in live.stdout  # stdin is no terminal: it does not block


def test_bad_realtime_rate_is_one_line_with_status_2():
    result = subprocess.run([sys.executable, "-m", "auvms_drake.cli", "run", "--realtime-rate", "-1"],
                            capture_output=True, text=True)
    assert result.returncode == 2
    assert len(result.stderr.strip().splitlines()) == 1 and "-1" in result.stderr


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def test_live_view_waits_for_enter_on_a_terminal(monkeypatch, capsys):
    stdin = _Terminal("\n")
    monkeypatch.setattr(sys, "stdin", stdin)
    _keep_serving()
    assert stdin.tell() == 1  # it read the Enter
    assert "press Enter" in capsys.readouterr().out
