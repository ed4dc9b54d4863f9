"""One rule for a number given to a list key, the same from a YAML file, --set and --param:
a fixed-size list (initial.p_WBo, current.velocity_W, open_loop.wrench_B,
controller.posture.attitude_*) is filled with it; a list with one entry per task axis, joint
or motor (controller.Kc, joints.motors.max_torque, ...) becomes the one-value list that
stands for every entry. Either is then range-checked like any list entry, and the
controller gets one value per task axis when the run is built."""


import numpy as np
import pytest
from conftest import run, within

from auvms_drake.cli import main
from auvms_drake.scenario import ScenarioError, apply_overrides, load_scenario, scenario_from_yaml
from auvms_drake.simulation import build_simulation
from auvms_drake.simulation.controller import sized_controller
from auvms_drake.studies.sweep import sweep_specs

# key, the number given, the list expected (written out here, not taken from the module).
CASES = [
    # one entry per task axis: the number becomes ONE value, for every axis
    ("controller.Kc", "20", [20.0]),
    ("controller.Gamma", "1e-3", [0.001]),  # PyYAML reads 1e-3 as text: still a number
    ("controller.fuzzy.Ke", "2", [2.0]),
    ("controller.lpid.KP", "300", [300.0]),
    # one per arm joint or motor: the same
    ("controller.posture.joint_kp", "7", [7.0]),
    ("joints.motors.max_torque", "9", [9.0]),
    ("joints.friction.coulomb", "0.5", [0.5]),
    # fixed sizes: filled
    ("initial.p_WBo", "0", [0.0, 0.0, 0.0]),
    ("initial.twist_B", "0.25", [0.25] * 6),
    ("open_loop.wrench_B", "1", [1.0] * 6),
    ("controller.posture.attitude_kp", "7", [7.0, 7.0, 7.0]),
    ("current.velocity_W", "0.1", [0.1, 0.1, 0.1]),  # a field of a union alternative
]


def nested_yaml(key, value) -> str:
    text = value
    for part in reversed(key.split(".")):
        text = f"{{{part}: {text}}}"
    return text[1:-1] + "\n"  # the outer braces off: a top-level mapping


def get(scenario, key):
    node = scenario
    for part in key.split("."):
        node = getattr(node, part)
    return node


def by_yaml_file(tmp_path, key, value):
    path = tmp_path / "s.yaml"
    path.write_text("extends: paper\n" + nested_yaml(key, value))
    return load_scenario(str(path))


def by_set(key, value):
    return apply_overrides(load_scenario("paper"), [f"{key}={value}"])


def by_param(key, value):
    (spec,) = sweep_specs(load_scenario("paper"), [f"{key}={value}"], ["proposed"])
    return scenario_from_yaml(spec.scenario_yaml)


@pytest.mark.parametrize("key, value, expected", CASES)
def test_a_number_becomes_the_list_the_same_way_on_all_three_paths(tmp_path, key, value, expected):
    got = [get(by_yaml_file(tmp_path, key, value), key), get(by_set(key, value), key), get(by_param(key, value), key)]
    assert got == [expected] * 3


@pytest.mark.parametrize("key, value, message", [
    ("controller.Kc", "-5", "scenario key 'controller.Kc[0]' = -5.0: must be >= 0"),
    ("controller.Lambda", "-0.5", "scenario key 'controller.Lambda[0]' = -0.5: must be >= 0"),
    ("joints.motors.max_torque", "0", "scenario key 'joints.motors.max_torque[0]' = 0.0: must be > 0"),
    ("controller.Gamma", ".nan", "scenario key 'controller.Gamma[0]' = nan: must be a finite number"),
    ("controller.Kc", "fast", "scenario key 'controller.Kc' = 'fast': expected a list of numbers, or one number for every entry"),
    ("initial.p_WBo", "fast", "scenario key 'initial.p_WBo' = 'fast': expected a list of 3 numbers, or one number for every entry"),
    ("initial.p_WBo", "[1, 2]", "scenario key 'initial.p_WBo' = [1.0, 2.0]: expected 3 values, got 2"),
    ("controller.Kc", "[]", "scenario key 'controller.Kc' = []: give one value per entry, or one for every entry"),
    ("thrusters.units", "5", "scenario key 'thrusters.units' = 5: expected a list"),  # a list of structs: no broadcast
    # One value per channel of the model (nq of them) or none: neither fixed nor one-for-all.
    ("sensors.noise_std_q", "0", "scenario key 'sensors.noise_std_q' = 0: expected a list"),
])
def test_a_bad_number_names_the_range_the_same_way_on_all_three_paths(tmp_path, key, value, message):
    for path in (lambda: by_yaml_file(tmp_path, key, value), lambda: by_set(key, value), lambda: by_param(key, value)):
        with pytest.raises(ScenarioError) as error:
            path()
        assert message in str(error.value)
        assert "expected a list" not in str(error.value) or "expected a list" in message


@pytest.mark.parametrize("argv", [
    ["scenario", "show", "paper", "--set", "controller.Kc=-5"],
    ["run", "--set", "controller.Kc=-5"],
    ["sweep", "--param", "controller.Kc=5,-5"],
])
def test_the_cli_says_the_range_in_one_line(tmp_path, capsys, argv):
    with within(120):  # refused before any run; a regression would run the paper's 180 s
        assert main([*argv, *(["--out", str(tmp_path / "out")] if argv[0] != "scenario" else [])]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "controller.Kc[0]" in err[0] and "must be >= 0" in err[0]
    assert not (tmp_path / "out").exists()


def test_broadcasting_keeps_the_union_alternative_and_everything_else(tmp_path):
    path = tmp_path / "gm.yaml"
    path.write_text("extends: paper\nseed: 11\ncurrent: !GaussMarkovCurrent {mean_W: 0.05, time_constant: 30}\n"
                    "controller: {Kc: 12}\n")
    s = load_scenario(str(path))
    assert type(s.current).__name__ == "GaussMarkovCurrent"
    assert s.current.mean_W == [0.05, 0.05, 0.05] and s.current.time_constant == 30.0
    assert s.controller.Kc == [12.0] and s.seed == 11
    assert s.controller.Lambda == load_scenario("paper").controller.Lambda  # untouched keys keep the base's
    gm = apply_overrides(load_scenario("gauss_markov"), ["current.stddev=0.02"])
    assert type(gm.current).__name__ == "GaussMarkovCurrent" and gm.current.stddev == [0.02, 0.02, 0.02]


# ---------------------------------------------------------------- what the controller gets
def test_the_controller_gets_one_value_per_task_axis():
    c = apply_overrides(load_scenario("paper"), ["controller.Kc=20", "controller.Lambda=[1, 2]",
                                                 "controller.fuzzy.Ke=[0.5]"]).controller
    planar = sized_controller(c, ("x", "y"))
    assert (planar.Kc, planar.Lambda, planar.fuzzy.Ke) == ([20.0, 20.0], [1.0, 2.0], [0.5, 0.5])
    assert planar.lpid.KP == [500.0, 500.0] and planar.Gamma == [2.0, 2.0]  # the paper's one-value defaults
    spatial = sized_controller(apply_overrides(load_scenario("paper"), ["controller.Kc=20"]).controller, ("x", "y", "z"))
    assert spatial.Kc == [20.0, 20.0, 20.0]
    assert c.Kc == [20.0]  # the scenario's own branch is left as given
    with pytest.raises(ScenarioError, match=r"'controller.Lambda' = \[1.0, 2.0\]: expected 1 or 3 values \(one per task axis: x, y, z\)"):
        sized_controller(c, ("x", "y", "z"))


def test_one_value_is_every_axis_in_a_run():
    """Kc = [20] and Kc = [20, 20] are the same controller: bit-identical runs; [20, 5] is not."""
    def tool_path(kc):
        scenario = apply_overrides(load_scenario("paper"), ["duration=0.5", "controller.implementation=fused", f"controller.Kc={kc}"])
        return run(scenario, controller="proposed", budget_s=60)[1]["ee"]

    one, both, other = tool_path("20"), tool_path("[20, 20]"), tool_path("[20, 5]")
    np.testing.assert_array_equal(one, both)
    assert np.abs(other - one).max() > 1e-9


@pytest.mark.parametrize("name, overrides, message", [
    ("paper", ["controller.Kc=[1, 2, 3]"], "'controller.Kc' = [1.0, 2.0, 3.0]: expected 1 or 2 values (one per task axis: x, y)"),
    ("paper", ["controller.lpid.KD=[1, 2, 3]"], "'controller.lpid.KD' = [1.0, 2.0, 3.0]: expected 1 or 2 values"),
    ("paper", ["controller.posture.joint_kp=[1, 2, 3]"], "'controller.posture.joint_kp' = [1.0, 2.0, 3.0]: expected 1 or 2 values"),
    ("paper", ["joints.motors.max_torque=[1, 2, 3]"], "'joints.motors.max_torque' = [1.0, 2.0, 3.0]: expected 1 or 2 values"),
    ("paper", ["joints.friction.coulomb=[1, 2, 3]"], "'joints.friction.coulomb' = [1.0, 2.0, 3.0]: expected 1 or 2 values"),
    ("paper", ["water.implementation=separate", "joints.friction.viscous=[1, 2, 3]"],
     "'joints.friction.viscous' = [1.0, 2.0, 3.0]: expected 1 or 2 values"),
    ("bluerov2_heavy_alpha", ["controller.Kc=[1, 2]"], "'controller.Kc' = [1.0, 2.0]: expected 1 or 3 values (one per task axis: x, y, z)"),
])
def test_a_list_of_the_wrong_length_is_one_line_naming_the_key_when_the_run_is_built(name, overrides, message):
    scenario = apply_overrides(load_scenario(name), overrides)  # the size is the model's: loading cannot know it
    with pytest.raises(ScenarioError) as error:
        build_simulation(scenario, "l-pid")
    text = str(error.value)
    assert message in text and "\n" not in text and text.count("scenario key") == 1, text


def test_the_cli_refuses_a_wrong_length_gain_list_in_one_line(tmp_path, capsys):
    out = tmp_path / "out"
    with within(120):  # refused when the controller is built; a regression would run 0.2 s
        assert main(["run", "--set", "controller.Kc=[5, 5, 5]", "--duration", "0.2", "--no-recording", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "'controller.Kc'" in err[0] and "expected 1 or 2 values" in err[0], err
    assert not out.exists()
