"""The fused general controller is the 3-D closed loop's block controller, sample for sample."""

import argparse

import numpy as np
import pytest

from auvms_drake.control.fused_general_controller import FusedGeneralController
from profiling import CallCounter
from auvms_drake.scenario_io import ScenarioError, apply_overrides, load_scenario
from auvms_drake.vehicle.simulation import build_vehicle_simulation, vehicle_timeseries

SCENARIO = "bluerov2_heavy_alpha"
DURATION = 3.5


def scenario_for(implementation, *overrides, duration=DURATION, name=SCENARIO):
    return apply_overrides(load_scenario(name),
                           [f"duration={duration}", f"controller.implementation={implementation}", *overrides])


def series_for(law, implementation, *overrides, name=SCENARIO):
    scenario = scenario_for(implementation, *overrides, name=name)
    sim = build_vehicle_simulation(scenario, controller=law)
    sim.simulator.Initialize()
    sim.simulator.AdvanceTo(scenario.duration)
    return sim, vehicle_timeseries(sim)


def assert_series_identical(blocks, fused):
    assert set(blocks) == set(fused)
    for name in blocks:
        np.testing.assert_array_equal(fused[name], blocks[name], err_msg=name)


def test_the_shipped_scenario_has_every_effect_on():
    # What "every effect" below means: model error, noise and lags, current, disturbance, water.
    s = load_scenario(SCENARIO)
    assert s.controller.uncertainty == 0.8 and s.controller.estimator.enabled
    assert s.sensors.noise_enabled and s.sensors.dynamics_enabled
    assert any(s.current.stddev) and any(s.current.mean_W)
    assert s.disturbance.frame != "none" and any(s.disturbance.wrench)
    assert s.water.enabled and all(u.time_constant > 0 for u in s.thrusters.units)


@pytest.mark.parametrize("law", ["proposed", "nl-pid", "l-pid"])
def test_fused_series_are_bit_identical_to_the_blocks(law):
    blocks_sim, blocks = series_for(law, "blocks")
    fused_sim, fused = series_for(law, "fused")
    assert_series_identical(blocks, fused)
    # The loop moved: the comparison is not between two idle runs.
    assert np.ptp(blocks["tau_ct"], axis=0).min() > 0.1
    assert np.ptp(blocks["ee_desired"][:, 2]) > 0.0 or np.ptp(blocks["ee_desired"][:, 0]) > 0.0
    # The fused diagram really has the one system and no holds on the controller's outputs.
    names = {s.get_name() for s in fused_sim.diagram.GetSystems()}
    assert f"controller_{law.replace('-', '_')}_fused" in names
    assert not names & {"body_wrench_hold", "joint_torque_hold", "diagnostics_hold"}
    assert {"body_wrench_hold", "joint_torque_hold", "diagnostics_hold"} <= {s.get_name() for s in blocks_sim.diagram.GetSystems()}


@pytest.mark.parametrize("law", ["proposed", "l-pid"])
def test_fused_pose_task_is_bit_identical_to_the_blocks(law):
    # The 6-axis pose task (every effect on, as bluerov2_pose ships): numpy's solve in the
    # estimator (m > 3), the held orientation in the reference, the least-squares posture.
    _, blocks = series_for(law, "blocks", name="bluerov2_pose")
    _, fused = series_for(law, "fused", name="bluerov2_pose")
    assert_series_identical(blocks, fused)
    assert blocks["tau_ct"].shape[1] == 6 and np.ptp(blocks["tau_ct"][:, 3:], axis=0).min() > 0.0


def test_fused_without_estimator_matches_too():
    _, blocks = series_for("proposed", "blocks", "controller.estimator.enabled=false")
    _, fused = series_for("proposed", "fused", "controller.estimator.enabled=false")
    assert_series_identical(blocks, fused)
    assert np.all(fused["tau_dis_hat"] == 0.0)


def test_fused_system_computes_each_sample():
    scenario = scenario_for("fused", duration=1.0)
    sim = build_vehicle_simulation(scenario, controller="proposed")
    fused = sim.diagram.GetSubsystemByName("controller_proposed_fused")
    assert isinstance(fused, FusedGeneralController)
    sim.simulator.Initialize()
    with CallCounter([fused]) as counter:
        sim.simulator.AdvanceTo(scenario.duration)
    calls = counter.counts[fused.get_name()]
    # One update per 10 ms sample (t = 0 ... 1 s), and nothing else: the outputs are C++
    # state ports, so the integrator's stages never call into Python for them.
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
