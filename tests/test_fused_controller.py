"""The planar fused controller (controller.task_model planar, implementation fused) is the
block diagram's controller, sample for sample."""

import numpy as np
import pytest

from profiling import CallCounter
from auvms_drake.planar.fused_controller import FusedController
from auvms_drake.scenario import apply_overrides, load_scenario
from auvms_drake.simulation import build_simulation
from conftest import advance_within, run


def scenario_for(implementation, *overrides, duration=4.0):
    scenario = apply_overrides(load_scenario("paper"),
                               [f"duration={duration}", f"controller.implementation={implementation}", *overrides])
    assert scenario.controller.task_model == "planar"
    return scenario


def series_for(law, implementation, *overrides):
    scenario = scenario_for(implementation, *overrides)
    return run(scenario, scenario.duration, law)


def fused_controller_calls(law):
    """Callbacks into the fused controller system over a 1 s run (counted from outside it)."""
    scenario = scenario_for("fused", duration=1.0)
    sim = build_simulation(scenario, controller=law)
    fused = sim.diagram.GetSubsystemByName(f"controller_{law.replace('-', '_')}_fused")
    assert isinstance(fused, FusedController)
    with CallCounter([fused]) as counter:
        advance_within(sim, scenario.duration)
    return next(iter(counter.counts.values()))


@pytest.mark.parametrize("law", ["proposed", "nl-pid", "l-pid"])
def test_fused_outputs_are_bit_identical_to_the_blocks(law):
    # Every effect on (paper scenario: noise, lags, current, disturbance, model error).
    blocks_sim, blocks = series_for(law, "blocks")
    fused_sim, fused = series_for(law, "fused")
    assert set(blocks) == set(fused)
    for name in blocks:
        np.testing.assert_array_equal(fused[name], blocks[name], err_msg=name)
    # Both latch their outputs at initialization: row 0 of a held signal is a command, not zero.
    for name in ("tau_ct", "wrench_command_B"):
        assert np.all(blocks[name][0] != 0.0), name
    # The fused diagram really has the one system and no holds on the controller's outputs.
    names = {s.get_name() for s in fused_sim.diagram.GetSystems()}
    assert f"controller_{law.replace('-', '_')}_fused" in names
    assert not names & {"body_wrench_hold", "diagnostics_hold"}
    assert {"body_wrench_hold", "diagnostics_hold"} <= {s.get_name() for s in blocks_sim.diagram.GetSystems()}
    # The fused system really computes the sample (100 samples in 1 s, plus output calls).
    assert fused_controller_calls(law) >= 100


def test_fused_without_estimator_matches_too():
    _, blocks = series_for("proposed", "blocks", "controller.estimator.enabled=false")
    _, fused = series_for("proposed", "fused", "controller.estimator.enabled=false")
    np.testing.assert_array_equal(fused["tau_ct"], blocks["tau_ct"])
    assert np.all(fused["tau_dis_hat"] == 0.0)


def test_both_latch_the_first_command_at_t0():
    # Without sensor noise (whose t = 0 draw comes after the latch) the latched row 0 is the
    # command computed at t = 0, the one that acts over [0, h] and is logged at row 1.
    _, blocks = series_for("proposed", "blocks", "sensors.noise_enabled=false")
    _, fused = series_for("proposed", "fused", "sensors.noise_enabled=false")
    for name in blocks:
        np.testing.assert_array_equal(fused[name], blocks[name], err_msg=name)
    for name in ("tau_ct", "feedback", "tau_dis_hat", "wrench_command_B"):
        assert np.all(fused[name][0] != 0.0), name
        np.testing.assert_array_equal(fused[name][0], fused[name][1], err_msg=name)
        assert np.any(fused[name][2] != fused[name][1]), name  # and the next sample moves on
