"""The sweep presets: the paper's Fig. 15 sweep as it was, and gamma_wide beside it."""

from auvms_drake.cli import _parser
from auvms_drake.scenario import load_scenario
from auvms_drake.studies.sweep import PRESETS, preset_controllers, sweep_specs


def _gammas(specs):
    return sorted({s.labels["controller.Gamma"] for s in specs})


def test_gamma_preset_is_still_the_papers_fig15():
    specs = sweep_specs(load_scenario("paper"), PRESETS["gamma"], preset_controllers("gamma"))
    assert _gammas(specs) == [2, 3, 4, 5, 6, 7]
    assert sorted({s.controller for s in specs}) == ["nl-pid", "proposed"]


def test_gamma_wide_spans_two_decades_with_all_three_controllers():
    specs = sweep_specs(load_scenario("paper"), PRESETS["gamma_wide"], preset_controllers("gamma_wide"))
    gammas = _gammas(specs)
    assert gammas[0] == 2 and gammas[-1] == 200 and 120 in gammas
    ratios = [b / a for a, b in zip(gammas, gammas[1:])]
    assert max(ratios) <= 2.0  # log-ish: no gap wider than a factor 2
    assert sorted({s.controller for s in specs}) == ["l-pid", "nl-pid", "proposed"]
    assert len(specs) == 3 * len(gammas)
    assert "Gamma: [120.0]" in next(s.scenario_yaml for s in specs if s.labels["controller.Gamma"] == 120)


def test_cli_accepts_the_preset():
    args = _parser().parse_args(["sweep", "--preset", "gamma_wide", "--out", "x"])
    assert args.preset == "gamma_wide"
