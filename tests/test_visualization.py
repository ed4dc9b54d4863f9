"""What is shown or recorded never changes what is simulated; the recording shows the run;
the recording page is self-contained. For the paper's planar AUVMS and the 3-D BlueROV2 +
arm alike (report/recording.py is one module for every run).

The recording is checked by decoding the Meshcat commands embedded in recording.html
(msgpack, which the drake wheel brings along) against the logged series, and the live
view by what it drew; how the page looks was checked by eye in headless Chromium
(docs/visualization.md).
"""

from __future__ import annotations

import base64
import io
import json
import re
import subprocess
import sys
import time

import msgpack
import numpy as np
import pytest

from auvms_drake.cli import _keep_serving, main
from auvms_drake.report import recording
from auvms_drake.report.meshcat_tools import RECORDING_FPS, WATER_TOP
from auvms_drake.scenario import apply_overrides, load_scenario
from auvms_drake.simulation import run as run_module
from auvms_drake.simulation import simulate_run
from conftest import DEFAULT_BUDGET_S, advance_within

DURATION = 3.0  # s: the old in-diagram visualizer changed q from t = 0.04 s on
PLANAR, FLOATING = "paper", "bluerov2_heavy_alpha"
SUBPROCESS_BUDGET_S = 300.0  # wall clock of one `auvms run` in a subprocess


def _budgeted_advance(sim, duration):
    """simulation.build.advance (returns the wall time) within the tests' wall-clock budget."""
    start = time.perf_counter()
    advance_within(sim, duration, DEFAULT_BUDGET_S)
    return time.perf_counter() - start


@pytest.fixture(autouse=True)
def budget(monkeypatch):
    """Every simulate_run here (and the CLI's, in this process) runs within the budget."""
    monkeypatch.setattr(run_module, "advance", _budgeted_advance)


def _scenario(name=PLANAR, implementation="fused", duration=DURATION):
    return apply_overrides(load_scenario(name), [f"duration={duration}", f"controller.implementation={implementation}"])


def _assert_same_series(a, b):
    assert a.keys() == b.keys()
    for key in a:
        assert a[key].dtype == b[key].dtype and np.array_equal(a[key], b[key]), key  # bit for bit


@pytest.mark.parametrize("name, implementation", [(PLANAR, "fused"), (PLANAR, "blocks"), (FLOATING, "blocks"), (FLOATING, "fused")])
def test_live_view_pacing_and_recording_leave_the_run_bit_identical(name, implementation):
    scenario = _scenario(name, implementation)
    _, plain, _ = simulate_run(scenario, "proposed")

    live = recording.LiveView(recording.start_meshcat(), scenario, "proposed")
    _, watched, _ = simulate_run(scenario, "proposed", live=live, realtime_rate=0.0)
    assert live.frames > 0  # it did draw while the run went on
    _assert_same_series(plain, watched)

    _, paced, metrics = simulate_run(scenario, "proposed", realtime_rate=4.0)
    _assert_same_series(plain, paced)
    assert metrics["wall_time_s"] >= 0.9 * DURATION / 4.0  # pacing did hold the run back

    before = {k: v.copy() for k, v in watched.items()}
    recording.recording_html(scenario, "proposed", watched, scene=live.scene)
    _assert_same_series(before, watched)


def test_run_outputs_are_identical_with_and_without_the_recording(tmp_path):
    """Through `auvms run` (write_run), on the planar AUVMS; the 3-D run's recording is held to
    the same by test_live_view_pacing_and_recording_leave_the_run_bit_identical."""
    common = ["run", "--controller", "none", "--duration", "2", "--set",
              "open_loop.wrench_B=[20, -10, 0, 0, 0, 3]"]  # X, Y and N: what a planar base takes
    assert main([*common, "--out", str(tmp_path / "with")]) == 0
    assert main([*common, "--no-recording", "--out", str(tmp_path / "without")]) == 0
    assert (tmp_path / "with" / "recording.html").is_file()
    assert not (tmp_path / "without" / "recording.html").exists()
    with_, without = np.load(tmp_path / "with" / "timeseries.npz"), np.load(tmp_path / "without" / "timeseries.npz")
    _assert_same_series(dict(with_), dict(without))
    assert np.abs(with_["thrust"][-1]).max() > 1.0  # the open loop did push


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


def _assert_self_contained(page: str):
    """Nothing is loaded from elsewhere: no external script, style sheet, image or frame,
    and every embedded fetch reads a data: URL (the scene's commands)."""
    assert not re.search(r"<(script|img|iframe)[^>]*\bsrc\s*=", page, re.IGNORECASE)
    assert not re.search(r"<link\b", page, re.IGNORECASE) and "@import" not in page
    fetched = re.findall(r'fetch\(\s*["\']([^"\']*)', page)
    assert fetched and all(url.startswith("data:") for url in fetched)


@pytest.mark.parametrize("name", [PLANAR, FLOATING])
def test_recording_replays_the_logged_series(name):
    scenario = _scenario(name, duration=2.0)
    sim, series, _ = simulate_run(scenario, "proposed")
    page = recording.recording_html(scenario, "proposed", series)
    _assert_self_contained(page)
    commands = _commands(page)
    animation = next(c for c in commands if c["type"] == "set_animation")
    fps = animation["animations"][0]["clip"]["fps"]
    stride = round(1.0 / (fps * scenario.log_period))
    assert fps == pytest.approx(RECORDING_FPS)
    planar = name == PLANAR

    # The vehicle follows the logged p_WBo at every frame (Meshcat's frame k = sample k * stride);
    # in 3-D its attitude too (three.js quaternion [x, y, z, w]; q starts with [w, x, y, z]).
    vehicle = f"/{scenario.model.vehicle_body}"
    hull = _track(animation, vehicle, ".position")
    frames = sorted(hull)
    assert frames == list(range(len(series["t"][::stride])))
    np.testing.assert_allclose([hull[k] for k in frames], series["p_WBo"][::stride], atol=1e-12)
    if planar:
        np.testing.assert_allclose([hull[k][:2] for k in frames], series["q"][::stride, :2], atol=1e-12)
    else:
        attitude = _track(animation, vehicle, ".quaternion")
        wxyz = np.array([attitude[k] for k in frames])[:, [3, 0, 1, 2]]
        q_WB = series["q"][::stride, :4]
        np.testing.assert_allclose(wxyz * np.sign(np.sum(wxyz * q_WB, axis=1))[:, None], q_WB, atol=1e-9)

    # Each thrust arrow's shaft is THRUST_PEAK_SIZES vehicle sizes (twice the farthest thruster's
    # distance from Bo) long at the run's largest |thrust|, times its logged thrust, signed, at
    # each frame where it changed (unchanged values are not repeated; held in between); its head
    # sits at the shaft's end; the arrow starts THRUST_OFFSET_SIZES sizes beyond the thruster,
    # on the side it points to.
    units = scenario.thrusters.units
    size = max(0.3, 2 * max(np.linalg.norm(u.p_BoT_B) for u in units))
    m_per_n = recording.THRUST_PEAK_SIZES * size / np.max(np.abs(series["thrust"]))
    label = f"(orange, 1 m = {1 / m_per_n:.3g} N)"

    def held(keys, k):
        return keys[max(f for f in keys if f <= k)]

    for i, unit in enumerate(units):
        arrow = f"thrust {unit.name} {label}/arrow"
        shaft, head = _track(animation, f"{arrow}/shaft", ".scale"), _track(animation, f"{arrow}/head", ".position")
        start = _track(animation, arrow, ".position")
        for k in range(len(frames)):
            length = m_per_n * series["thrust"][k * stride, i]
            if abs(length) < 2e-3:
                continue
            assert held(shaft, k)[2] == pytest.approx(length, abs=6e-5)
            assert held(head, k)[2] == pytest.approx(length, abs=6e-5)
            assert held(start, k)[2] == pytest.approx(np.sign(length) * recording.THRUST_OFFSET_SIZES * size, abs=6e-5)
    largest = max(abs(v[2]) for u in units for v in _track(animation, f"thrust {u.name} {label}/arrow/shaft", ".scale").values())
    # the run's peak (over the recorded frames: the peak itself may fall between two)
    assert largest == pytest.approx(m_per_n * np.max(np.abs(series["thrust"][::stride])), abs=1e-4)
    assert largest <= recording.THRUST_PEAK_SIZES * size + 1e-4

    # The current arrow rides above the vehicle, 2.5 m per m/s long, pointing with the water.
    current = _track(animation, "(cyan arrow, 1 m = 0.4 m per s)/arrow", ".scale")
    speed = np.linalg.norm(series["current"][0])
    assert speed > 0.1 and current[0][2] == pytest.approx(2.5 * speed, abs=1e-4)
    position = _track(animation, "(cyan arrow, 1 m = 0.4 m per s)", ".position")
    last = len(frames) - 1
    np.testing.assert_allclose(position[last], series["p_WBo"][last * stride] + [0.0, 0.0, recording.CURRENT_ABOVE], atol=1e-4)

    # The desired point moves along ee_desired; the travelled paths' pieces appear in turn.
    pin = _track(animation, "/desired tool point now (green)", ".position")
    np.testing.assert_allclose(pin[last][:series["ee_desired"].shape[1]], series["ee_desired"][last * stride], atol=1e-4)
    for path in ["/tool path (red line)"] + ([] if planar else ["/vehicle path (blue line)"]):
        second_piece = _track(animation, f"{path}/0001", ".visible")
        assert second_piece == {0: False, round(1.0 * fps): True}, path

    objects = {c["path"] for c in commands if c["type"] == "set_object"}
    assert "/seabed (1 m grid)/sand" in objects
    if planar or np.ptp(series["ee_desired"][:, :3], axis=0).max() > 1e-3:  # a 3-D path that moves (not a hold)
        assert any(o.startswith("/desired tool path (green)") for o in objects)
    background = {c["property"]: c["value"] for c in commands if c["type"] == "set_property" and c["path"].startswith("/Background")}
    assert background["top_color"] == WATER_TOP
    camera = [c for c in commands if c["type"] == "set_target"][-1]["value"]
    # three.js is y-up: target [x, z, -y]; planar: between the vehicle and the tool at the
    # start, in the plane; 3-D: the vehicle at the start.
    p_WBo0, p_WT0 = series["p_WBo"][0], series["p_WT"][0]
    target = np.array([*(0.5 * (p_WBo0[:2] + p_WT0[:2])), 0.0]) if planar else p_WBo0
    np.testing.assert_allclose([camera[0], -camera[2], camera[1]], target, atol=1e-9)

    assert 'id="auvms-legend"' in page and f"1 m = {1 / m_per_n:.3g} N" in page and "viewer.gui.open()" in page
    # The camera follows the vehicle's frame, with a switch to the whole run.
    view = json.loads(re.search(r"const view = (\{.*?\});", page).group(1))
    assert view["follow"] and "/".join(view["path"]).endswith(scenario.model.vehicle_body) and 'id="auvms-camera"' in page
    if not planar:  # a translucent hull, tubes for the paths, the desired path's shadow
        opacity = {c["value"] for c in commands if c["type"] == "set_property" and c["property"] == "modulated_opacity"}
        assert opacity and all(abs(v - recording.HULL_OPACITY) <= 0.02 for v in opacity)  # the slider's steps
        assert "/desired path's shadow and drop lines/drops" in objects
        if np.ptp(series["ee_desired"][:, :3], axis=0).max() > 1e-3:  # a path that moves (not a hold)
            assert {"/desired tool path (green)/tube", "/desired path's shadow and drop lines/shadow"} <= objects
    assert f"<title>auvms proposed on {scenario.name}" in page


def _auvms_run(*args):
    return subprocess.run([sys.executable, "-m", "auvms_drake.cli", "run", *args], capture_output=True, text=True,
                          stdin=subprocess.DEVNULL, timeout=SUBPROCESS_BUDGET_S)


def test_meshcat_says_nothing_unless_live_and_then_prints_its_url_once(tmp_path):
    """Quiet on the planar AUVMS, live on the 3-D one (--meshcat works for every scenario;
    what it prints is the same code for both)."""
    quiet = _auvms_run("--controller", "none", "--duration", "0.3", "--out", str(tmp_path / "quiet"))
    assert quiet.returncode == 0, quiet.stderr
    said = quiet.stdout + quiet.stderr
    assert "Meshcat" not in said and "listening" not in said  # no "Meshcat listening ..." log line
    assert (tmp_path / "quiet" / "recording.html").is_file()

    live = _auvms_run("--scenario", FLOATING, "--controller", "none", "--duration", "0.3", "--meshcat",
                      "--out", str(tmp_path / "live"))
    assert live.returncode == 0, live.stderr
    assert (live.stdout + live.stderr).count("http://") == 1, live.stdout + live.stderr
    assert "1x real time" in live.stdout  # paced by default with --meshcat
    assert "not waiting" in live.stdout  # stdin is no terminal: it does not block
    assert (tmp_path / "live" / "recording.html").is_file()


def test_bad_realtime_rate_is_one_line_with_status_2():
    result = _auvms_run("--realtime-rate", "-1")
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


def test_a_tube_lies_at_its_radius_around_the_path_without_twisting():
    """report/meshcat_tools.tube on a helix: each ring's vertices are `radius` from their
    centre point, in the plane normal to the path, evenly around it; the faces join
    neighbouring rings only."""
    from auvms_drake.report.meshcat_tools import tube

    s = np.linspace(0, 4 * np.pi, 400)
    helix = np.column_stack([np.cos(s), np.sin(s), 0.2 * s])
    vertices, faces = tube(helix, 0.05, sides=8)
    rings = vertices.T.reshape(len(helix), 8, 3)
    offsets = rings - helix[:, None, :]
    np.testing.assert_allclose(np.linalg.norm(offsets, axis=2), 0.05, rtol=1e-9)
    tangent = np.gradient(helix, axis=0)
    tangent /= np.linalg.norm(tangent, axis=1)[:, None]
    assert np.max(np.abs(np.einsum("nkj,nj->nk", offsets, tangent))) < 1e-12
    # evenly around: neighbouring vertices of a ring 45 degrees apart
    chord = np.linalg.norm(np.diff(rings, axis=1), axis=2)
    np.testing.assert_allclose(chord, 2 * 0.05 * np.sin(np.pi / 8), rtol=1e-9)
    # no twist: a vertex's offset turns little from one ring to the next
    turn = np.einsum("nkj,nkj->nk", offsets[1:], offsets[:-1]) / 0.05 ** 2
    assert turn.min() > np.cos(0.1)
    ring_of = faces // 8
    assert faces.max() < len(vertices.T) and np.all(ring_of.max(axis=0) - ring_of.min(axis=0) == 1)
