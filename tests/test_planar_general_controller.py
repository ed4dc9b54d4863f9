"""Issue 11, item 5: the paper's planar run through the general controller blocks (the task
model and force split that serve any AUVMS) equals the planar fast path.

Per sample the blocks are compared in test_general_task_model.py; here the closed loop:
every logged series of each law within 1e-6 (measured: ~1e-13) over 30 s with every
effect on, and the Table 2 metrics to four significant digits. The whole 180 s run is
measured by scripts/planar_general_controller_equality.py (JSON).
"""

import numpy as np
import pytest

from auvms_drake.scenario_io import ScenarioError, apply_overrides, load_scenario
from auvms_drake.simulate import advance, build_simulation, timeseries, tracking_metrics


def run(law, task_model, duration=30.0):
    scenario = apply_overrides(load_scenario("paper"), [f"duration={duration}", f"controller.task_model={task_model}"])
    sim = build_simulation(scenario, controller=law)
    advance(sim, duration)
    return sim, timeseries(sim)


@pytest.mark.parametrize("law", ["proposed", "nl-pid", "l-pid"])
def test_general_blocks_give_the_planar_run(law):
    sim, general = run(law, "general")
    # The general path really is in the diagram: the plant-based task model, not the hand one.
    control = sim.diagram.GetSubsystemByName(f"controller_{law.replace('-', '_')}")
    assert type(control.GetSubsystemByName("nominal_task_model")).__name__ == "PlantTaskModel"
    assert type(control.GetSubsystemByName("redundancy_resolution")).__name__ == "GeneralizedForceSplit"
    _, planar = run(law, "planar")
    assert planar.keys() == general.keys()
    for name in planar:
        np.testing.assert_allclose(general[name], planar[name], rtol=0, atol=1e-6, err_msg=name)
    a, b = tracking_metrics(planar), tracking_metrics(general)
    for axis in a:
        for metric in a[axis]:
            assert f"{b[axis][metric]:.4g}" == f"{a[axis][metric]:.4g}", (axis, metric)


def test_general_task_model_refuses_what_it_cannot_model():
    for extra, message in (
        (["controller.implementation=fused"], "fused controller is the planar fast path"),
        (["controller.uncertainty_factors={m: 0.5}"], "takes one factor"),
    ):
        with pytest.raises(ScenarioError, match=message):
            apply_overrides(load_scenario("paper"), ["controller.task_model=general", *extra])
