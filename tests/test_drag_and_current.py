"""Drag against terminal velocities; the current, constant and Gauss-Markov."""

import copy
import math

import numpy as np
import pytest
from pydrake.common import RandomGenerator
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from auvms_drake.physics.current import GaussMarkovCurrent, OceanCurrent
from auvms_drake.scenario import load_scenario, validate
from conftest import make_scenario, run

XU, XUU = 70.0, 100.0
STRAIGHT_ARM = ["initial.joint_positions=[0.0, 0.0]", "initial.rpy_WB=[0.0, 0.0, 0.0]"]


def with_paper_water(scenario, link_drag=True):
    """The scenario with the paper's water bodies (hull drag and added mass, link drag);
    link_drag False: the links' damping zeroed (the hull's Xu, Xuu alone then act in surge)."""
    bodies = copy.deepcopy(load_scenario("paper").water.bodies)
    for body in bodies:
        if body.body != "hull" and not link_drag:
            body.linear_damping = [0.0] * 6
            body.quadratic_damping = [0.0] * 6
    scenario.water.bodies = bodies
    validate(scenario)
    return scenario


def _surge_root(force):
    """Positive root of Xu u + Xuu u^2 = F."""
    return (-XU + math.sqrt(XU**2 + 4 * XUU * force)) / (2 * XUU)


@pytest.mark.parametrize("force", [20.0, 60.0])
def test_terminal_surge_speed_is_root_of_damping_balance(force):
    # Link drag off: the hull's Xu, Xuu alone must balance the thrust.
    scenario = with_paper_water(make_scenario(
        f"open_loop.wrench_B=[{force}, 0, 0, 0, 0, 0]", "duration=40", *STRAIGHT_ARM,
    ), link_drag=False)
    _, series = run(scenario)
    assert series["v"][-1, 0] == pytest.approx(_surge_root(force), rel=1e-6)
    assert abs(series["v"][-1, 1]) < 1e-9 and abs(series["v"][-1, 2]) < 1e-9


def test_terminal_speed_is_relative_to_the_current():
    # A current along the thrust: a cross current would also turn the hull (Munk moment
    # and the Nv coupling) towards an undetermined final heading.
    force, current = 40.0, (0.2, 0.0)
    scenario = with_paper_water(make_scenario(
        f"current=!ConstantCurrent {{velocity_W: [{current[0]}, {current[1]}, 0.0]}}",
        f"open_loop.wrench_B=[{force}, 0, 0, 0, 0, 0]", "duration=60", *STRAIGHT_ARM,
    ), link_drag=False)
    _, series = run(scenario)
    assert series["v"][-1, 0] == pytest.approx(_surge_root(force) + current[0], rel=1e-6)
    assert series["v"][-1, 1] == pytest.approx(current[1], rel=1e-6)


def test_with_no_thrust_the_vehicle_drifts_with_the_current():
    scenario = with_paper_water(make_scenario(
        "joints.friction.enabled=true", "current=!ConstantCurrent {velocity_W: [0.2, 0.1, 0.0]}", "duration=60",
    ))
    _, series = run(scenario)
    np.testing.assert_allclose(series["v"][-1, :2], [0.2, 0.1], atol=1e-5)
    np.testing.assert_allclose(series["v"][-1, 2:], 0.0, atol=1e-5)
    assert np.hypot(*series["v"][len(series["t"]) // 100, :2]) < 0.2  # it started at rest


def _simulate_current(cfg, duration, seed=3):
    builder = DiagramBuilder()
    current = builder.AddSystem(OceanCurrent(cfg))
    log = LogVectorOutput(current.GetOutputPort("velocity_W"), builder, cfg.sample_period)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    diagram.SetRandomContext(simulator.get_mutable_context(), RandomGenerator(seed))
    simulator.AdvanceTo(duration)
    return log.FindLog(simulator.get_context()).data().T


def test_gauss_markov_stationary_mean_variance_and_correlation():
    cfg = GaussMarkovCurrent(mean_W=[0.2, -0.1, 0.0], time_constant=1.0, stddev=[0.05, 0.02, 0.0], sample_period=0.1)
    samples = _simulate_current(cfg, 6000.0)[200:]  # drop 20 time constants of start-up
    assert samples.shape[1] == 3
    np.testing.assert_array_equal(samples[:, 2], 0.0)  # no vertical spread: the mean's 0 throughout
    phi = math.exp(-cfg.sample_period / cfg.time_constant)
    n_eff = len(samples) * (1 - phi) / (1 + phi)  # independent samples in an AR(1) series
    for axis in range(2):
        x = samples[:, axis]
        sigma = cfg.stddev[axis]
        assert abs(x.mean() - cfg.mean_W[axis]) < 5 * sigma / math.sqrt(n_eff)
        assert x.var() == pytest.approx(sigma**2, rel=5 * math.sqrt(2 / n_eff))
        d = x - x.mean()
        assert (d[1:] @ d[:-1]) / (d @ d) == pytest.approx(phi, abs=0.02)


def test_gauss_markov_bound_and_seed():
    cfg = GaussMarkovCurrent(mean_W=[0.2, 0.1, 0.0], time_constant=5.0, stddev=[0.05, 0.05, 0.05],
                             max_deviation=[0.03, 0.01, 0.02], sample_period=0.1)
    a = _simulate_current(cfg, 500.0, seed=1)
    assert np.all(np.abs(a - [0.2, 0.1, 0.0]) <= np.array([0.03, 0.01, 0.02]) + 1e-15)
    assert np.all(np.max(np.abs(a - [0.2, 0.1, 0.0]), axis=0) > 0.9 * np.array([0.03, 0.01, 0.02]))  # the bound binds
    np.testing.assert_array_equal(a, _simulate_current(cfg, 500.0, seed=1))
    assert not np.array_equal(a, _simulate_current(cfg, 500.0, seed=2))
