"""Scenario loading and the command line: outputs, and bad input that names itself."""

import json
import subprocess
import sys

import numpy as np
import pytest

from auvms_drake.cli import main
from auvms_drake.scenario import Scenario
from auvms_drake.scenario_io import ScenarioError, apply_overrides, dump_scenario, load_scenario


def _auvms(*args):
    return subprocess.run([sys.executable, "-m", "auvms_drake.cli", *args], capture_output=True, text=True)


def test_paper_scenario_is_the_defaults_and_round_trips():
    scenario = load_scenario("paper")
    assert dump_scenario(scenario) == dump_scenario(Scenario(name="paper"))
    reloaded = apply_overrides(Scenario(), [])
    assert reloaded.disturbance.constant == [10.0, 5.0, 0.5, 0.2, 0.1]
    assert scenario.current.velocity_W == [0.2, 0.1]


def test_scenario_show_prints_resolved_override(capsys):
    assert main(["scenario", "show", "paper", "--set", "drag.Xu=71.5"]) == 0
    out = capsys.readouterr().out
    assert "Xu: 71.5" in out and "Xuu: 100.0" in out


def test_yaml_file_with_missing_fields_takes_defaults(tmp_path):
    path = tmp_path / "mine.yaml"
    path.write_text("seed: 4\nthrusters: {max_thrust: 80}\n")
    scenario = load_scenario(str(path))
    assert scenario.seed == 4 and scenario.thrusters.max_thrust == 80.0
    assert scenario.drag.Xu == 70.0


@pytest.mark.parametrize(
    "yaml_text, key",
    [
        ("drag: {Xuu_: 3}\n", "drag.Xuu_"),
        ("added_mas: {hull: [1, 2, 3]}\n", "added_mas"),
        ("thrusters: {time_constant: fast}\n", "thrusters.time_constant"),
        ("thrusters: {time_constant: -0.1}\n", "thrusters.time_constant"),
        ("sensors: {noise_std_q: [.nan, 0, 0, 0, 0]}\n", "sensors.noise_std_q[0]"),
        ("seed: 1.5\n", "seed"),
    ],
)
def test_bad_input_exits_2_with_one_line_naming_the_key(tmp_path, yaml_text, key):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml_text)
    out = tmp_path / "out"
    result = _auvms("run", "--scenario", str(path), "--out", str(out))
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and key in lines[0] and "Traceback" not in result.stderr
    assert not out.exists()
    assert not any(p.name.startswith(".out") for p in tmp_path.iterdir())


def test_bad_override_is_named():
    with pytest.raises(ScenarioError, match="joint_motors.time_constant"):
        apply_overrides(Scenario(), ["joint_motors.time_constant=-1"])


def test_diverging_run_names_the_time_and_writes_nothing(tmp_path):
    out = tmp_path / "out"
    result = _auvms(
        "run", "--controller", "none", "--out", str(out), "--no-recording", "--duration", "5",
        "--set", "joint_motors.max_torque=[1e9, 1e9]", "--set", "open_loop.joint_torques=[1e8, 0]",
    )
    assert result.returncode == 1
    assert "diverged at t =" in result.stderr and len(result.stderr.strip().splitlines()) == 1
    assert not out.exists()


def test_run_writes_every_output(tmp_path):
    out = tmp_path / "run"
    assert main(["run", "--controller", "none", "--out", str(out), "--duration", "1.0", "--seed", "3"]) == 0
    data = np.load(out / "timeseries.npz")
    n = len(data["t"])
    assert n == 101
    shapes = {"q": 5, "v": 5, "q_measured": 5, "v_measured": 5, "ee": 2, "thrust": 4, "current": 2}
    for key, width in shapes.items():
        assert data[key].shape == (n, width), key
    np.testing.assert_allclose(data["ee"][0], [2.5, 0.5], atol=1e-12)
    header = (out / "timeseries.csv").read_text().splitlines()[0].split(",")
    assert header[:3] == ["t_s", "x_m", "y_m"] and "thrust_4_N" in header and "joint_torque_th2_Nm" in header
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["duration_s"] == 1.0 and metrics["samples"] == n
    html = (out / "recording.html").read_text()
    assert "meshcat" in html.lower() and len(html) > 100_000
    dot = (out / "diagram.dot").read_text()
    for block in ("hydrodynamics", "thrusters", "thrust_allocation", "thrust_to_generalized_force", "sensors", "auvms_plant", "ocean_current"):
        assert block in dot
    assert load_scenario(str(out / "scenario.yaml")).seed == 3


def test_bad_option_is_one_line_with_status_2():
    result = _auvms("run", "--controller", "pid2")
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and "pid2" in lines[0]


def test_live_meshcat_prints_a_localhost_url(tmp_path):
    result = _auvms("run", "--controller", "none", "--meshcat", "--no-recording", "--duration", "0.2",
                    "--out", str(tmp_path / "live"))
    assert result.returncode == 0, result.stderr
    url = [line for line in result.stdout.splitlines() if line.startswith("Meshcat: ")]
    assert url and url[0].startswith("Meshcat: http://localhost:")
    assert (tmp_path / "live" / "timeseries.npz").is_file()
