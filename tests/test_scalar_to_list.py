"""One rule for a number given to a fixed-size list key, the same from a YAML file, --set
and --param: it fills every entry, which is then range-checked like any list entry."""

import pytest

from auvms_drake.cli import main
from auvms_drake.scenario_io import ScenarioError, apply_overrides, load_scenario, scenario_from_yaml
from auvms_drake.studies.sweep import sweep_specs

# key, the number given, the list expected (written out here, not taken from the module).
CASES = [
    ("controller.Kc", "20", [20.0, 20.0]),
    ("controller.Gamma", "1e-3", [0.001, 0.001]),  # PyYAML reads 1e-3 as text: still a number
    ("initial.v", "0.25", [0.25, 0.25, 0.25, 0.25, 0.25]),
    ("sensors.noise_std_q", "0", [0.0, 0.0, 0.0, 0.0, 0.0]),
    ("controller.null_space.kp", "7", [7.0, 7.0, 7.0]),
    ("current.velocity_W", "0.1", [0.1, 0.1]),  # a field of a union alternative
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
    path.write_text(nested_yaml(key, value))
    return load_scenario(str(path))


def by_set(key, value):
    return apply_overrides(load_scenario("paper"), [f"{key}={value}"])


def by_param(key, value):
    (spec,) = sweep_specs(load_scenario("paper"), [f"{key}={value}"], ["proposed"])
    return scenario_from_yaml(spec.scenario_yaml)


@pytest.mark.parametrize("key, value, expected", CASES)
def test_a_number_fills_every_entry_the_same_way_on_all_three_paths(tmp_path, key, value, expected):
    got = [get(by_yaml_file(tmp_path, key, value), key), get(by_set(key, value), key), get(by_param(key, value), key)]
    assert got == [expected] * 3


@pytest.mark.parametrize("key, value, message", [
    ("controller.Kc", "-5", "scenario key 'controller.Kc[0]' = -5.0: must be >= 0"),
    ("controller.Lambda", "-0.5", "scenario key 'controller.Lambda[0]' = -0.5: must be >= 0"),
    ("joint_motors.max_torque", "0", "scenario key 'joint_motors.max_torque[0]' = 0.0: must be > 0"),
    ("controller.Gamma", ".nan", "scenario key 'controller.Gamma[0]' = nan: must be a finite number"),
    ("controller.Kc", "fast", "scenario key 'controller.Kc' = 'fast': expected a list of 2 numbers, or one number for every entry"),
    ("thrusters.units", "5", "scenario key 'thrusters.units' = 5: expected a list"),  # a list of structs: no broadcast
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
    assert main([*argv, *(["--out", str(tmp_path / "out")] if argv[0] != "scenario" else [])]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "controller.Kc[0]" in err[0] and "must be >= 0" in err[0]
    assert not (tmp_path / "out").exists()


def test_broadcasting_keeps_the_union_alternative_and_everything_else(tmp_path):
    path = tmp_path / "gm.yaml"
    path.write_text("seed: 11\ncurrent: !GaussMarkovCurrent {mean_W: 0.05, time_constant: 30}\ncontroller: {Kc: 12}\n")
    s = load_scenario(str(path))
    assert type(s.current).__name__ == "GaussMarkovCurrent"
    assert s.current.mean_W == [0.05, 0.05] and s.current.time_constant == 30.0
    assert s.controller.Kc == [12.0, 12.0] and s.seed == 11
    assert s.controller.Lambda == load_scenario("paper").controller.Lambda  # untouched keys keep defaults
    gm = apply_overrides(load_scenario("gauss_markov"), ["current.stddev=0.02"])
    assert type(gm.current).__name__ == "GaussMarkovCurrent" and gm.current.stddev == [0.02, 0.02]
