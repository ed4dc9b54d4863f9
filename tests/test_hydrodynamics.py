"""The fused hydrodynamics block: its fast path equals the general laws.

The coefficients are the paper scenario's (its water.bodies, read into the fast path's
Appendix A names by planar.parameters.fast_path_parameters, as the station does)."""

import dataclasses as dc

import numpy as np

from auvms_drake.planar.added_mass import added_mass_force
from auvms_drake.planar.drag import drag_generalized_force
from auvms_drake.planar.hydrodynamics import HullAddedMassFastPath
from auvms_drake.planar.parameters import fast_path_parameters
from auvms_drake.scenario import load_scenario
from auvms_drake.simulation.plant_model import scenario_plant


def _paper_fast_path():
    scenario = load_scenario("paper")
    built = scenario_plant(scenario)
    return fast_path_parameters(built.plant, built.layout.base, built.bodies, scenario.joints.friction,
                                built.layout.motor_joints, "water.implementation")


FAST = _paper_fast_path()


def test_the_scenario_gives_appendix_a():
    drag = FAST.drag
    assert (drag.Xu, drag.Yv, drag.Yr, drag.Nv, drag.Nr) == (70.0, 100.0, 40.0, 30.0, 50.0)
    assert (drag.Xuu, drag.Yvv, drag.Yrr, drag.Nvv, drag.Nrr) == (100.0, 200.0, 80.0, 60.0, 100.0)
    assert (drag.link1, drag.link2) == ([0.5, 1.5, 0.5], [0.3, 0.9, 0.3])
    assert FAST.added_mass.hull == [30.0, 80.0, 30.0]
    assert FAST.added_mass.link1 == FAST.added_mass.link2 == [0.0, 0.0, 0.0]


def test_fast_path_equals_general_drag_plus_added_mass(rng):
    params, drag = FAST.params, FAST.drag
    for hull in [(30.0, 80.0, 30.0), (90.0, 240.0, 90.0), (50.0, 50.0, 0.0)]:
        fast = HullAddedMassFastPath(drag, hull, params)
        for _ in range(50):
            x = rng.uniform(-2, 2, 10)
            current, tau = rng.uniform(-0.3, 0.3, 2), rng.uniform(-20, 20, 5)
            f = np.array(drag_generalized_force(x[:5], x[5:], current, drag, params))
            tau_a, _ = added_mass_force(x[:5], x[5:], current, tau + f, {"hull": hull}, params)
            np.testing.assert_allclose(fast(x.tolist(), current.tolist(), tau.tolist()), f + tau_a, atol=1e-10)


def test_fast_path_without_drag_is_pure_added_mass(rng):
    params = FAST.params
    fast = HullAddedMassFastPath(None, (30.0, 80.0, 30.0), params)
    x, current, tau = rng.uniform(-2, 2, 10), rng.uniform(-0.3, 0.3, 2), rng.uniform(-20, 20, 5)
    tau_a, _ = added_mass_force(x[:5], x[5:], current, tau, {"hull": (30.0, 80.0, 30.0)}, params)
    np.testing.assert_allclose(fast(x.tolist(), current.tolist(), tau.tolist()), tau_a, atol=1e-10)


def test_drag_law_opposes_relative_motion(rng):
    """Drag power on the relative velocity is never positive (the law dissipates)."""
    params, drag = FAST.params, FAST.drag
    assert dc.asdict(drag) != dc.asdict(type(drag)())  # the paper's coefficients, not the zero defaults
    for _ in range(200):
        x, current = rng.uniform(-2, 2, 10), rng.uniform(-0.3, 0.3, 2)
        f = np.array(drag_generalized_force(x[:5], x[5:], current, drag, params))
        v_r = x[5:].copy()
        v_r[:2] -= current
        assert f @ v_r <= 1e-12
