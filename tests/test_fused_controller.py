"""The fused controller is the block diagram's controller, sample for sample."""

import numpy as np
import pytest

from profiling import CallCounter
from auvms_drake.scenario_io import apply_overrides, load_scenario
from auvms_drake.simulate import advance, build_simulation, timeseries


def series_for(law, implementation, *overrides):
    scenario = apply_overrides(load_scenario("paper"), ["duration=4", f"controller.implementation={implementation}", *overrides])
    sim = build_simulation(scenario, controller=law)
    advance(sim, scenario.duration)
    return sim, timeseries(sim)


def fused_controller_calls(law):
    """Callbacks into the fused controller system over a 1 s run (counted from outside it)."""
    scenario = apply_overrides(load_scenario("paper"), ["duration=1", "controller.implementation=fused"])
    sim = build_simulation(scenario, controller=law)
    fused = sim.diagram.GetSubsystemByName(f"controller_{law.replace('-', '_')}_fused")
    with CallCounter([fused]) as counter:
        advance(sim, scenario.duration)
    return next(iter(counter.counts.values()))


@pytest.mark.parametrize("law", ["proposed", "nl-pid", "l-pid"])
def test_fused_outputs_are_bit_identical_to_the_blocks(law):
    # Every effect on (paper scenario: noise, lags, current, disturbance, model error).
    _, blocks = series_for(law, "blocks")
    _, fused = series_for(law, "fused")
    assert set(blocks) == set(fused)
    for name in blocks:
        np.testing.assert_array_equal(fused[name], blocks[name], err_msg=name)
    # The fused system really computes the sample (100 samples in 1 s, plus output calls).
    assert fused_controller_calls(law) >= 100


def test_fused_without_estimator_matches_too():
    _, blocks = series_for("proposed", "blocks", "controller.estimator.enabled=false")
    _, fused = series_for("proposed", "fused", "controller.estimator.enabled=false")
    np.testing.assert_array_equal(fused["tau_ct"], blocks["tau_ct"])
    assert np.all(fused["tau_dis_hat"] == 0.0)
