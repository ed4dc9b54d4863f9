"""The fused hydrodynamics block: its fast path equals the general laws."""

import numpy as np

from auvms_drake.planar.added_mass import added_mass_force
from auvms_drake.planar.drag import drag_generalized_force
from auvms_drake.planar.hydrodynamics import HullAddedMassFastPath
from auvms_drake.planar.kinematics import RigidBodyParams
from auvms_drake.scenario import HydrodynamicDragConfig


def test_fast_path_equals_general_drag_plus_added_mass(rng):
    params, drag = RigidBodyParams(), HydrodynamicDragConfig()
    for hull in [(30.0, 80.0, 30.0), (90.0, 240.0, 90.0), (50.0, 50.0, 0.0)]:
        fast = HullAddedMassFastPath(drag, hull, params)
        for _ in range(50):
            x = rng.uniform(-2, 2, 10)
            current, tau = rng.uniform(-0.3, 0.3, 2), rng.uniform(-20, 20, 5)
            f = np.array(drag_generalized_force(x[:5], x[5:], current, drag, params))
            tau_a, _ = added_mass_force(x[:5], x[5:], current, tau + f, {"hull": hull}, params)
            np.testing.assert_allclose(fast(x.tolist(), current.tolist(), tau.tolist()), f + tau_a, atol=1e-10)


def test_fast_path_without_drag_is_pure_added_mass(rng):
    params = RigidBodyParams()
    fast = HullAddedMassFastPath(None, (30.0, 80.0, 30.0), params)
    x, current, tau = rng.uniform(-2, 2, 10), rng.uniform(-0.3, 0.3, 2), rng.uniform(-20, 20, 5)
    tau_a, _ = added_mass_force(x[:5], x[5:], current, tau, {"hull": (30.0, 80.0, 30.0)}, params)
    np.testing.assert_allclose(fast(x.tolist(), current.tolist(), tau.tolist()), tau_a, atol=1e-10)


def test_drag_law_opposes_relative_motion(rng):
    """Drag power on the relative velocity is never positive (the law dissipates)."""
    params, drag = RigidBodyParams(), HydrodynamicDragConfig()
    for _ in range(200):
        x, current = rng.uniform(-2, 2, 10), rng.uniform(-0.3, 0.3, 2)
        f = np.array(drag_generalized_force(x[:5], x[5:], current, drag, params))
        v_r = x[5:].copy()
        v_r[:2] -= current
        assert f @ v_r <= 1e-12
