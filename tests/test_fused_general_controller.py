"""The fused general controller (controller.task_model general, implementation fused) is the
general block controller, sample for sample: on the 3-D closed loop, and on the paper's
planar AUVMS."""

import argparse

import numpy as np
import pytest

from auvms_drake.control.fused_general_controller import FusedGeneralController
from auvms_drake.physics.current import GaussMarkovCurrent
from auvms_drake.scenario import ScenarioError, apply_overrides, load_scenario
from auvms_drake.scenario.tree import Wrench
from auvms_drake.simulation import build_simulation
from conftest import advance_within, run
from profiling import CallCounter

SCENARIO = "bluerov2_heavy_alpha"
DURATION = 3.5
# The holds on a Python controller's outputs (the wrench, the joint motors' command latch,
# the diagnostics), which a controller holding its own outputs does not need.
HOLDS = {"body_wrench_hold", "torque_command_hold", "diagnostics_hold"}


def scenario_for(implementation, *overrides, duration=DURATION, name=SCENARIO):
    scenario = apply_overrides(load_scenario(name),
                               [f"duration={duration}", f"controller.implementation={implementation}", *overrides])
    assert scenario.controller.task_model == "general"
    return scenario


def series_for(law, implementation, *overrides, name=SCENARIO):
    scenario = scenario_for(implementation, *overrides, name=name)
    return run(scenario, scenario.duration, law)


def assert_series_identical(blocks, fused):
    assert set(blocks) == set(fused)
    for name in blocks:
        np.testing.assert_array_equal(fused[name], blocks[name], err_msg=name)


def system_names(system):
    """The names of every system in a diagram, its sub-diagrams' included."""
    names = set()
    for sub in system.GetSystems():
        names.add(sub.get_name())
        if hasattr(sub, "GetSystems"):
            names |= system_names(sub)
    return names


def test_the_shipped_scenario_has_every_effect_on():
    # What "every effect" below means: model error, noise and lags, current, disturbance, water.
    s = load_scenario(SCENARIO)
    assert s.controller.uncertainty == 0.8 and s.controller.estimator.enabled
    assert s.sensors.noise_enabled and s.sensors.dynamics_enabled
    assert isinstance(s.current, GaussMarkovCurrent) and any(s.current.stddev) and any(s.current.mean_W)
    assert any(isinstance(d, Wrench) and any(d.wrench) for d in s.disturbances)
    assert s.water.enabled and s.water.bodies and all(u.time_constant > 0 for u in s.thrusters.units)


@pytest.mark.parametrize("law", ["proposed", "nl-pid", "l-pid"])
def test_fused_series_are_bit_identical_to_the_blocks(law):
    blocks_sim, blocks = series_for(law, "blocks")
    fused_sim, fused = series_for(law, "fused")
    assert_series_identical(blocks, fused)
    # The loop moved: the comparison is not between two idle runs.
    assert np.ptp(blocks["tau_ct"], axis=0).min() > 0.1
    assert np.ptp(blocks["ee_desired"][:, 2]) > 0.0 or np.ptp(blocks["ee_desired"][:, 0]) > 0.0
    # Both latch their outputs at initialization: row 0 of a held signal is a command, not zero.
    assert np.all(blocks["tau_ct"][0] != 0.0)
    # The fused diagram really has the one system and no holds on the controller's outputs.
    names = system_names(fused_sim.diagram)
    assert f"controller_{law.replace('-', '_')}_fused" in names
    assert not names & HOLDS
    assert HOLDS <= system_names(blocks_sim.diagram)


@pytest.mark.parametrize("law", ["proposed", "l-pid"])
def test_fused_pose_task_is_bit_identical_to_the_blocks(law):
    # The 6-axis pose task (every effect on, as bluerov2_pose ships): numpy's solve in the
    # estimator (m > 3), the held orientation in the reference, the least-squares posture.
    _, blocks = series_for(law, "blocks", name="bluerov2_pose")
    _, fused = series_for(law, "fused", name="bluerov2_pose")
    assert_series_identical(blocks, fused)
    assert blocks["tau_ct"].shape[1] == 6 and np.ptp(blocks["tau_ct"][:, 3:], axis=0).min() > 0.0


@pytest.mark.parametrize("law", ["proposed", "l-pid"])
def test_fused_general_controller_on_the_planar_paper_is_bit_identical_to_the_blocks(law):
    # The general task model on the paper's planar AUVMS (every effect on): the planar
    # base's force split (X, Y, N in B) and the joint torques as a generalized force.
    overrides = ("controller.task_model=general",)
    _, blocks = series_for(law, "blocks", *overrides, name="paper")
    _, fused = series_for(law, "fused", *overrides, name="paper")
    assert_series_identical(blocks, fused)
    assert blocks["tau_ct"].shape[1] == 2 and np.all(blocks["tau_ct"][0] != 0.0)


def test_fused_without_estimator_matches_too():
    _, blocks = series_for("proposed", "blocks", "controller.estimator.enabled=false")
    _, fused = series_for("proposed", "fused", "controller.estimator.enabled=false")
    assert_series_identical(blocks, fused)
    assert np.all(fused["tau_dis_hat"] == 0.0)


def test_both_latch_the_first_command_at_t0():
    # Without sensor noise (whose t = 0 draw comes after the latch) the latched row 0 is the
    # command computed at t = 0, the one that acts over [0, h] and is logged at row 1.
    _, blocks = series_for("proposed", "blocks", "sensors.noise_enabled=false")
    _, fused = series_for("proposed", "fused", "sensors.noise_enabled=false")
    assert_series_identical(blocks, fused)
    for name in ("tau_ct", "tau_dis_hat", "wrench_command_B", "joint_torque"):
        assert np.any(fused[name][0] != 0.0), name
        np.testing.assert_array_equal(fused[name][0], fused[name][1], err_msg=name)
        assert np.any(fused[name][2] != fused[name][1]), name  # and the next sample moves on


def test_fused_system_computes_each_sample():
    scenario = scenario_for("fused", duration=1.0)
    sim = build_simulation(scenario, controller="proposed")
    fused = sim.diagram.GetSubsystemByName("controller_proposed_fused")
    assert isinstance(fused, FusedGeneralController)
    with CallCounter([fused]) as counter:
        advance_within(sim, scenario.duration)
    calls = counter.counts[fused.get_name()]
    # One update per 10 ms sample (t = 0 ... 0.99 s) and the latch at initialization, and
    # nothing else: the outputs are C++ state ports, so the integrator's stages never call
    # into Python for them.
    assert 100 <= calls <= 102


def test_bad_implementation_is_one_scenario_error():
    with pytest.raises(ScenarioError, match="controller.implementation"):
        apply_overrides(load_scenario(SCENARIO), ["controller.implementation=fast"])


def test_batches_take_the_implementation_flag_for_3d_scenarios():
    from auvms_drake.cli import _resolved_scenario

    args = argparse.Namespace(scenario=SCENARIO, set=None, implementation="fused", duration=None, seed=None)
    assert _resolved_scenario(args).controller.implementation == "fused"
    args.set = ["controller.implementation=blocks"]  # an explicit --set still wins
    assert _resolved_scenario(args).controller.implementation == "blocks"
