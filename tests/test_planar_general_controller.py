"""The paper's planar run through the general task model (controller.task_model general:
the plant-based task model and force split that serve any AUVMS) equals the planar fast
path (controller.task_model planar: planar/task_space.py, planar/redundancy.py); and the
paper run itself meets the paper's 1 cm.

Per sample the task models are compared in test_general_task_model.py; here the closed loop
over the WHOLE 180 s paper run with every effect on, each law: every logged series within
1e-9 (measured: ~7e-12), and the Table 2 metrics to four significant digits
(scripts/planar_general_controller_equality.py measures the same and saves it as JSON).

The runs use the fused controllers (controller.implementation fused), each bit-identical to
its block diagram (test_fused_controller.py: planar; test_fused_general_controller.py:
general, on this scenario too) and faster. The six 180 s runs are independent, so they run
two at a time in worker processes (a spawned pool, as studies/batch.py runs batches), each
within its wall-clock budget.
"""

import concurrent.futures as cf
import multiprocessing

import numpy as np
import pytest

from auvms_drake.scenario import ScenarioError, apply_overrides, load_scenario
from auvms_drake.simulation import build_simulation, tracking_metrics
from conftest import run

LAWS = ("proposed", "nl-pid", "l-pid")
TASK_MODELS = ("planar", "general")
DURATION = 180.0
BUDGET_S = 300.0  # per run: two run at once on the 2-core machine


def scenario_for(task_model, implementation="fused"):
    scenario = apply_overrides(load_scenario("paper"), [f"duration={DURATION}", f"controller.task_model={task_model}",
                                                        f"controller.implementation={implementation}"])
    # The shipped paper run: every effect on.
    assert scenario.controller.uncertainty == 0.8
    assert scenario.sensors.noise_enabled and scenario.disturbances and any(scenario.current.velocity_W)
    return scenario


def series_of_run(law, task_model):
    """The series of the whole paper run of `law` with `task_model` (in a worker process)."""
    scenario = scenario_for(task_model)
    _, series = run(scenario, DURATION, law, budget_s=BUDGET_S)
    return series


@pytest.fixture(scope="module")
def runs():
    """{(law, task_model): series} of the six runs."""
    context = multiprocessing.get_context("spawn")  # no fork of a process holding Drake
    with cf.ProcessPoolExecutor(max_workers=2, mp_context=context) as pool:
        futures = {(law, tm): pool.submit(series_of_run, law, tm) for law in LAWS for tm in TASK_MODELS}
        return {key: future.result() for key, future in futures.items()}


@pytest.mark.parametrize("law", LAWS)
def test_the_diagrams_hold_the_planar_and_the_general_task_models(law):
    # The general path really is in the general diagram (the plant-based task model and the
    # general force split, not the hand ones), and the planar one in the planar diagram.
    from auvms_drake.control.general_task import GeneralTaskModel
    from auvms_drake.planar.task_space import NominalModel

    expected = {"planar": {"nominal_task_model": "NominalTaskModel", "redundancy_resolution": "RedundancyResolution"},
                "general": {"plant_task_model": "PlantTaskModel", "force_split": "GeneralizedForceSplit"}}
    fused_kind = {"planar": "FusedController", "general": "FusedGeneralController"}
    model_kind = {"planar": NominalModel, "general": GeneralTaskModel}
    name = f"controller_{law.replace('-', '_')}"
    for task_model, blocks in expected.items():
        sim = build_simulation(scenario_for(task_model, "blocks"), controller=law)
        control = sim.diagram.GetSubsystemByName(name)
        names = {s.get_name() for s in control.GetSystems()}
        for block, kind in blocks.items():
            assert type(control.GetSubsystemByName(block)).__name__ == kind
        other = expected["general" if task_model == "planar" else "planar"]
        assert not names & set(other)
        assert isinstance(sim.control.model, model_kind[task_model])
        # The fused controller (the runs below) of the same task model.
        sim = build_simulation(scenario_for(task_model, "fused"), controller=law)
        assert type(sim.diagram.GetSubsystemByName(f"{name}_fused")).__name__ == fused_kind[task_model]
        assert isinstance(sim.control.model, model_kind[task_model])


@pytest.mark.parametrize("law", LAWS)
def test_general_task_model_gives_the_planar_run_over_the_whole_180_s(runs, law):
    planar, general = runs[law, "planar"], runs[law, "general"]
    assert planar["t"][-1] == pytest.approx(DURATION) and len(planar["t"]) == round(DURATION / 0.01) + 1
    assert planar.keys() == general.keys()
    for name in planar:
        if planar[name].dtype.kind in "fc":
            np.testing.assert_allclose(general[name], planar[name], rtol=0, atol=1e-9, err_msg=name)
        else:  # names, units, the law
            np.testing.assert_array_equal(general[name], planar[name], err_msg=name)
    a, b = tracking_metrics(planar), tracking_metrics(general)
    for axis in a:
        for metric in a[axis]:
            assert f"{b[axis][metric]:.4g}" == f"{a[axis][metric]:.4g}", (axis, metric)


@pytest.mark.parametrize("law", LAWS)
def test_paper_scenario_end_to_end(runs, law):
    """The paper run (uncertain condition, the whole 180 s path; the shipped planar task
    model) held to the paper's 1 cm: max task error after the first 5 s below 0.01 m on each
    axis (section 4.3's criterion; measured 3.2-7.3 mm in x, 2.4-2.8 mm in y,
    docs/control.md section 8). The first seconds' start-up transient (13-24 mm for the
    model-based laws) is outside it. (From tests/test_control.py: the same runs as above.)"""
    assert load_scenario("paper").controller.task_model == "planar"
    series = runs[law, "planar"]
    assert np.all(np.isfinite(series["q"]))
    assert series["t"][-1] == pytest.approx(180.0)
    assert series["ee_desired"].shape == series["ee"].shape
    assert str(series["controller_name"]) == law
    metrics = tracking_metrics(series, after=5.0)
    assert metrics["x"]["max_error"] < 0.01 and metrics["y"]["max_error"] < 0.01, metrics


def test_each_task_model_refuses_what_it_cannot_model():
    for extra, message in (
        # The model error's names are those of the task model chosen.
        (["controller.task_model=general", "controller.uncertainty_factors={m: 0.5}"],
         "controller.uncertainty_factors.m': the general task model has no such parameter"),
        (["controller.task_model=planar", "controller.uncertainty_factors={mass: 0.5}"],
         "controller.uncertainty_factors.mass': the planar task model has no such parameter"),
    ):
        with pytest.raises(ScenarioError, match=message):
            apply_overrides(load_scenario("paper"), extra)
    # The planar fast path is the paper's AUVMS only.
    scenario = apply_overrides(load_scenario("bluerov2_heavy_alpha"), ["controller.task_model=planar"])
    with pytest.raises(ScenarioError, match="controller.task_model'.*paper's AUVMS only.*floating base"):
        build_simulation(scenario, controller="proposed")
