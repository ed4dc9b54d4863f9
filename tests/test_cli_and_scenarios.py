"""Scenario loading and the command line: outputs, files that start from other files, model
paths relative to the scenario file, and bad input that names itself in one line."""

import json
import pathlib
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest
from conftest import within

from auvms_drake.cli import main
from auvms_drake.scenario import ScenarioError, apply_overrides, dump_scenario, load_scenario, scenario_from_yaml, validate
from auvms_drake.scenario.tree import JointTorques, Scenario, Wrench
from auvms_drake.studies.sweep import sweep_specs

MODELS = pathlib.Path(__file__).resolve().parents[1] / "models"
# Every subprocess and every in-process run of this file: stopped and failed past this.
BUDGET_S = 120


def _auvms(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "auvms_drake.cli", *args], capture_output=True, text=True,
                          timeout=BUDGET_S, cwd=cwd)


def one_line_error(result, status=2) -> str:
    """The one stderr line of a refused command (exit `status`, no traceback)."""
    lines = result.stderr.strip().splitlines()
    assert result.returncode == status and len(lines) == 1 and "Traceback" not in result.stderr, result.stderr
    return lines[0]


# ---------------------------------------------------------------- the shipped scenario
def test_paper_scenario_holds_the_papers_conditions_and_round_trips():
    scenario = load_scenario("paper")
    text = dump_scenario(scenario)
    assert dump_scenario(scenario_from_yaml(text)) == text
    wrench, torques = scenario.disturbances  # section 5's d = [10, 5, 0.5, 0.2, 0.1]
    assert isinstance(wrench, Wrench) and wrench.wrench == [10.0, 5.0, 0.0, 0.0, 0.0, 0.5] and wrench.frame == "world"
    assert isinstance(torques, JointTorques) and torques.joints == ["th1", "th2"] and torques.constant == [0.2, 0.1]
    assert scenario.current.velocity_W == [0.2, 0.1, 0.0]
    # The tree's own defaults are a neutral start, not a vehicle: they name no model.
    neutral = Scenario()
    assert neutral.water.bodies == [] and neutral.thrusters.units == [] and neutral.disturbances == []
    with pytest.raises(ScenarioError, match="model.file"):
        validate(neutral)


def test_scenario_show_prints_resolved_override(capsys):
    assert main(["scenario", "show", "paper", "--set", "water.density=1010.5", "--set", "controller.Kc=7.5"]) == 0
    out = capsys.readouterr().out
    assert "density: 1010.5" in out and "Kc: [7.5]" in out
    assert "linear_damping: [70.0, 0.0" in out  # the hull's coefficients, untouched


def test_yaml_file_with_missing_fields_takes_the_defaults_of_what_it_extends(tmp_path):
    path = tmp_path / "mine.yaml"
    path.write_text("extends: paper\nseed: 4\njoints: {motors: {time_constant: 0.05}}\n")
    scenario = load_scenario(str(path))
    paper = load_scenario("paper")
    assert scenario.seed == 4 and scenario.joints.motors.time_constant == 0.05
    assert scenario.joints.motors.max_torque == paper.joints.motors.max_torque == [20.0, 10.0]  # a branch merges
    assert scenario.water.bodies == paper.water.bodies and scenario.water.bodies[0].linear_damping[0] == 70.0
    # Without `extends`, the missing fields are the neutral defaults.
    bare = tmp_path / "bare.yaml"
    bare.write_text(f"model: {{file: {MODELS / 'auvms_planar.urdf'}, vehicle_body: hull}}\nseed: 4\n")
    alone = load_scenario(str(bare))
    assert alone.seed == 4 and alone.water.bodies == [] and alone.thrusters.units == [] and alone.disturbances == []


# ---------------------------------------------------------------- extends
def test_a_file_extends_a_builtin_and_a_file_extends_a_file_by_relative_path(tmp_path):
    (tmp_path / "base").mkdir()
    (tmp_path / "studies" / "deep").mkdir(parents=True)
    (tmp_path / "base" / "calm.yaml").write_text(
        "extends: paper\nname: calm\nseed: 5\ncurrent: !ConstantCurrent {velocity_W: [0.1, 0.0, 0.0]}\n")
    (tmp_path / "studies" / "deep" / "calm_slow.yaml").write_text(
        "extends: ../../base/calm.yaml\nname: calm_slow\nseed: 6\ncontroller: {Gamma: [4.0]}\n")
    calm = load_scenario(str(tmp_path / "base" / "calm.yaml"))
    paper = load_scenario("paper")
    assert calm.name == "calm" and calm.seed == 5 and calm.current.velocity_W == [0.1, 0.0, 0.0]
    assert calm.model == paper.model and calm.water == paper.water and calm.controller == paper.controller
    child = load_scenario(str(tmp_path / "studies" / "deep" / "calm_slow.yaml"))
    assert child.name == "calm_slow" and child.seed == 6 and child.controller.Gamma == [4.0]
    assert child.current.velocity_W == [0.1, 0.0, 0.0]  # from calm.yaml
    assert child.controller.Kc == paper.controller.Kc and child.duration == paper.duration  # from paper
    assert child.extends == ""  # resolved: the dump stands alone
    assert dump_scenario(scenario_from_yaml(dump_scenario(child))) == dump_scenario(child)
    # The relative path is the file's, not the working directory's.
    result = _auvms("scenario", "show", str(tmp_path / "studies" / "deep" / "calm_slow.yaml"), cwd=tmp_path / "base")
    assert result.returncode == 0 and "name: calm_slow" in result.stdout, result.stderr


def test_a_circle_of_extends_is_one_line(tmp_path):
    (tmp_path / "one.yaml").write_text("extends: two.yaml\nname: one\n")
    (tmp_path / "two.yaml").write_text("extends: one.yaml\nname: two\n")
    (tmp_path / "self.yaml").write_text("extends: self.yaml\n")
    line = one_line_error(_auvms("run", "--scenario", "one.yaml", "--duration", "0.2", "--out", "out", cwd=tmp_path))
    assert "one.yaml': 'extends' goes round in a circle through it" in line, line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["one.yaml", "self.yaml", "two.yaml"]
    for name in ("two.yaml", "self.yaml"):
        with pytest.raises(ScenarioError, match=f"{name}': 'extends' goes round in a circle"):
            load_scenario(str(tmp_path / name))


# ---------------------------------------------------------------- model.file relative to the scenario file
def test_a_model_file_is_relative_to_the_scenario_file_from_any_working_directory(tmp_path, capsys, monkeypatch):
    mine = tmp_path / "mine"
    mine.mkdir()
    shutil.copy(MODELS / "auvms_planar.urdf", mine / "my_auvms.urdf")
    (mine / "s.yaml").write_text("extends: paper\nname: my_auvms\nmodel: {file: my_auvms.urdf}\n")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()  # holds no my_auvms.urdf: a path read against the working directory fails
    result = _auvms("run", "--scenario", "../mine/s.yaml", "--controller", "none", "--duration", "0.2",
                    "--no-recording", "--out", "run", cwd=elsewhere)
    assert result.returncode == 0, result.stderr
    dumped = load_scenario(str(elsewhere / "run" / "scenario.yaml"))  # absolute once loaded: reloads anywhere
    assert dumped.model.file == str(mine / "my_auvms.urdf")
    assert np.load(elsewhere / "run" / "timeseries.npz")["t"][-1] == pytest.approx(0.2)
    # A missing model file is named as the scenario resolved it, in one line.
    (mine / "my_auvms.urdf").unlink()
    monkeypatch.chdir(elsewhere)
    with within(BUDGET_S):  # refused when the plant is built; a regression would run 0.2 s
        status = main(["run", "--scenario", "../mine/s.yaml", "--controller", "none", "--duration", "0.2",
                       "--no-recording", "--out", "run2"])
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2 and len(err) == 1, err
    assert "'model.file'" in err[0] and str(mine / "my_auvms.urdf") in err[0] and "no such file" in err[0], err
    assert not (elsewhere / "run2").exists()


def test_a_model_file_given_by_set_is_relative_to_the_working_directory(tmp_path, monkeypatch):
    shutil.copy(MODELS / "auvms_planar.urdf", tmp_path / "copy.urdf")
    monkeypatch.chdir(tmp_path)
    scenario = apply_overrides(load_scenario("paper"), ["model.file=copy.urdf"])
    assert scenario.model.file == str(tmp_path / "copy.urdf")


# ---------------------------------------------------------------- bad input, one line
@pytest.mark.parametrize(
    "yaml_text, key",
    [
        ("water: {densty: 1000}\n", "water.densty"),
        ("watr: {density: 1000}\n", "watr"),
        ("joints: {motors: {time_constant: fast}}\n", "joints.motors.time_constant"),
        ("joints: {motors: {time_constant: -0.1}}\n", "joints.motors.time_constant"),
        ("sensors: {noise_std_q: [.nan, 0, 0, 0, 0]}\n", "sensors.noise_std_q[0]"),
        ("seed: 1.5\n", "seed"),
    ],
)
def test_bad_input_exits_2_with_one_line_naming_the_key(tmp_path, yaml_text, key):
    path = tmp_path / "bad.yaml"
    path.write_text("extends: paper\n" + yaml_text)
    out = tmp_path / "out"
    line = one_line_error(_auvms("run", "--scenario", str(path), "--out", str(out)))
    assert key in line
    assert not out.exists()
    assert not any(p.name.startswith(".out") for p in tmp_path.iterdir())


@pytest.mark.parametrize("source", ["file", "set", "param"])
def test_a_wrong_case_key_gets_did_you_mean(tmp_path, capsys, source):
    if source == "file":
        (tmp_path / "case.yaml").write_text("extends: paper\ncontroller: {kc: [3.0]}\n")
        argv = ["scenario", "show", str(tmp_path / "case.yaml")]
    elif source == "set":
        argv = ["scenario", "show", "paper", "--set", "controller.kc=3"]
    else:
        argv = ["sweep", "--param", "controller.kc=3,4", "--out", str(tmp_path / "out")]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "'controller.kc'" in err[0] and "did you mean 'Kc'?" in err[0], err
    assert not (tmp_path / "out").exists()


def test_a_yaml_syntax_error_names_the_file_as_given_the_line_and_the_column(tmp_path):
    (tmp_path / "studies").mkdir()
    # Line 4 opens a flow list that line 5 does not close: the parser stops at line 5's ':'
    # (column 9, 1-based).
    (tmp_path / "studies" / "bad.yaml").write_text("extends: paper\nseed: 3\ncontroller:\n  Kc: [1, 2\n  Lambda: [3]\n")
    line = one_line_error(_auvms("run", "--scenario", "studies/bad.yaml", "--out", "out", cwd=tmp_path))
    assert line.startswith("auvms: error: studies/bad.yaml:5:9: not valid YAML"), line
    assert str(tmp_path) not in line  # the path as the user typed it
    assert not (tmp_path / "out").exists()
    # The same in a file that another extends: that file is named.
    (tmp_path / "child.yaml").write_text("extends: studies/bad.yaml\n")
    line = one_line_error(_auvms("scenario", "show", "child.yaml", cwd=tmp_path))
    assert "bad.yaml:5:9: not valid YAML" in line


@pytest.mark.parametrize("value, column", [("[1, 2", 6), (": x", 1), ("{a: 1", 6)])
def test_a_bad_set_value_is_reported_against_what_the_user_typed(capsys, value, column):
    assert main(["scenario", "show", "paper", "--set", f"controller.Kc={value}"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert f"--set controller.Kc={value}: not valid YAML at column {column}:" in err[0], err


def test_a_bad_set_value_of_the_right_syntax_names_the_key_and_the_value(capsys):
    assert main(["scenario", "show", "paper", "--set", "controller.Kc=fast"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["auvms: error: scenario key 'controller.Kc' = 'fast': expected a list of numbers, or one number for every entry"]


@pytest.mark.parametrize(
    "yaml_text, old, new",
    [
        ("control_period: 0.02\n", "control_period", "'controller.period'"),
        ("drag: {Xu: 1}\n", "drag", "water.bodies"),
        ("extends: paper\ndrag: {Xu: 1}\n", "drag", "water.bodies"),
        ("joint_motors: {max_torque: [20, 10]}\n", "joint_motors", "'joints.motors'"),
        ("thrusters: {max_thrust: 80}\n", "thrusters.max_thrust", "max_forward"),
        ("initial: {end_effector_W: [2.5, 0.5]}\n", "initial.end_effector_W", "'initial.p_WT'"),
        ("kind: planar\nseed: 1\n", "kind", "extends: paper"),
    ],
)
def test_an_old_planar_file_is_refused_with_one_line_naming_the_new_key(tmp_path, capsys, yaml_text, old, new):
    path = tmp_path / "old.yaml"
    path.write_text(yaml_text)
    with within(BUDGET_S):  # refused before any run; a regression would run 0.2 s
        status = main(["run", "--scenario", str(path), "--duration", "0.2", "--no-recording", "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err.strip().splitlines()
    assert status == 2 and len(err) == 1, err
    assert f"'{old}'" in err[0] and new in err[0] and "auvms-drake 0.1" in err[0], err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.yaml"]


def test_an_old_planar_file_exits_2_from_the_command_line(tmp_path):
    (tmp_path / "old.yaml").write_text("control_period: 0.02\n")
    line = one_line_error(_auvms("run", "--scenario", "old.yaml", "--duration", "0.2", "--out", "out", cwd=tmp_path))
    assert line == ("auvms: error: unknown scenario key 'control_period' "
                    "(auvms-drake 0.1's planar key: now 'controller.period')"), line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["old.yaml"]


def test_bad_override_is_named():
    with pytest.raises(ScenarioError, match="joints.motors.time_constant"):
        apply_overrides(load_scenario("paper"), ["joints.motors.time_constant=-1"])
    with pytest.raises(ScenarioError, match="joints.motors.time_constant"):  # the --param path too
        sweep_specs(load_scenario("paper"), ["joints.motors.time_constant=0.02,-1"], ["l-pid"])


def test_diverging_run_names_the_time_and_writes_nothing(tmp_path):
    out = tmp_path / "out"
    result = _auvms(
        "run", "--controller", "none", "--out", str(out), "--no-recording", "--duration", "5",
        "--set", "joints.motors.max_torque=[1e9, 1e9]", "--set", "open_loop.joint_torques=[1e8, 0]",
    )
    line = one_line_error(result, status=1)
    assert "diverged at t =" in line
    assert not out.exists()


# ---------------------------------------------------------------- a run's outputs
def test_run_writes_every_output(tmp_path):
    out = tmp_path / "run"
    with within(BUDGET_S):
        assert main(["run", "--controller", "none", "--out", str(out), "--duration", "1.0", "--seed", "3"]) == 0
    data = np.load(out / "timeseries.npz")
    n = len(data["t"])
    assert n == 101
    shapes = {"q": 5, "v": 5, "q_measured": 5, "v_measured": 5, "p_WT": 3, "p_WBo": 3, "thrust": 4, "joint_torque": 2,
              "current": 3}
    for key, width in shapes.items():
        assert data[key].shape == (n, width), key
    np.testing.assert_allclose(data["p_WT"][0], [2.5, 0.5, 0.0], atol=1e-12)  # the paper's start of the tool
    header = (out / "timeseries.csv").read_text().splitlines()[0].split(",")
    q_columns = [f"{name}_{unit}" for name, unit in zip(data["q_names"], data["q_units"])]
    assert header[0] == "t_s" and header[1:6] == q_columns
    assert "t4_N" in header and "th2_Nm" in header and "current_z_m_per_s" in header
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["duration_s"] == 1.0 and metrics["samples"] == n
    html = (out / "recording.html").read_text()
    assert "meshcat" in html.lower() and len(html) > 100_000
    dot = (out / "diagram.dot").read_text()
    for block in ("plant", "current", "hydrodynamics", "thrusters", "thrust_allocation", "thrust_to_generalized_force",
                  "joint_motors", "joint_friction", "sensors"):
        assert re.search(rf"^name={block}$", dot, flags=re.M), block  # the named systems of the diagram
    assert load_scenario(str(out / "scenario.yaml")).seed == 3


def test_bad_option_is_one_line_with_status_2():
    line = one_line_error(_auvms("run", "--controller", "pid2"))
    assert "pid2" in line


def test_live_meshcat_prints_a_localhost_url(tmp_path):
    result = _auvms("run", "--controller", "none", "--meshcat", "--no-recording", "--duration", "0.2",
                    "--out", str(tmp_path / "live"))
    assert result.returncode == 0, result.stderr
    url = [line for line in result.stdout.splitlines() if line.startswith("Meshcat: ")]
    assert url and url[0].startswith("Meshcat: http://localhost:")
    assert (tmp_path / "live" / "timeseries.npz").is_file()


@pytest.mark.parametrize("name", ["paper", "bluerov2_heavy_alpha", "bluerov2_pose", "gauss_markov"])
def test_a_batch_runs_scenario_is_read_the_same_in_one_typed_parse(name):
    """scenario_from_yaml(dumped=True), a batch's fast read of dump_scenario's text, gives the
    scenario the checked path gives (compared by their dumps), on Monte Carlo draws; a text it
    cannot read still gets the checked path's one-line message naming the key."""
    from auvms_drake.studies.montecarlo import montecarlo_specs

    for spec in montecarlo_specs(load_scenario(name), ["proposed"], runs=2):
        checked = scenario_from_yaml(spec.scenario_yaml)
        fast = scenario_from_yaml(spec.scenario_yaml, dumped=True)
        assert dump_scenario(fast) == dump_scenario(checked) == spec.scenario_yaml
    broken = dump_scenario(load_scenario(name)).replace("duration:", "duraton:", 1)
    with pytest.raises(ScenarioError, match="duraton.*did you mean 'duration'"):
        scenario_from_yaml(broken, dumped=True)
