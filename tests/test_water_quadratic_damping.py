"""Fossen's general quadratic damping D_n(nu) = sum_j |nu_j| D_j in the water package.

Against formulas written here: the planar hull's coupled law (Appendix A: Yrr |r| r in
sway, Nvv |v| v in yaw) on the planar plant through the Drag system, and the general
tensor on stacked bodies by explicit loops in Fossen's order.
"""

import math

import numpy as np
import pytest

from auvms_drake.planar.parameters import PlanarDrag
from auvms_drake.water import HydroBody, shapes
from auvms_drake.water.fossen import damping_force
from auvms_drake.water.stacked import StackedDrag

# Drake [w; v] index of each Fossen [v; w] index.
DRAKE_INDEX = [3, 4, 5, 0, 1, 2]


def fossen_to_drake(x):
    out = np.zeros(6)
    for i in range(6):
        out[DRAKE_INDEX[i]] = x[i]
    return out


def drake_to_fossen(x):
    return np.array([x[DRAKE_INDEX[i]] for i in range(6)])


def quadratic_wrench_by_loops(D, p_r, nu_drake):
    """The water's wrench at Bo (Drake order) of -D_n(nu_Br) nu_Br stated at Br = p_r:
    velocity moved to Br, force there, moment carried back to Bo, all by hand."""
    nu = drake_to_fossen(nu_drake)
    v, w = nu[:3], nu[3:]
    nu_p = np.concatenate((v + np.cross(w, p_r), w))
    f = np.zeros(6)
    for a in range(6):
        for j in range(6):
            for k in range(6):
                f[a] -= abs(nu_p[j]) * D[j][a][k] * nu_p[k]
    force, moment_at_r = f[:3], f[3:]
    return fossen_to_drake(np.concatenate((force, moment_at_r + np.cross(p_r, force))))


def dissipative_tensor(rng, scale=1.0):
    """Each D_j = A A' + S, S skew (no power), so every term dissipates; not symmetric."""
    D = np.zeros((6, 6, 6))
    for j in range(6):
        A, S = rng.normal(size=(6, 3)), rng.normal(size=(6, 6))
        D[j] = scale * (A @ A.T + S - S.T)
    return D


def planar_tensor(c):
    D = np.zeros((6, 6, 6))
    D[0, 0, 0] = c["Xuu"]
    D[1, 1, 1], D[1, 5, 1] = c["Yvv"], c["Nvv"]
    D[5, 1, 5], D[5, 5, 5] = c["Yrr"], c["Nrr"]
    return D


PAPER = dict(Xuu=100.0, Yvv=200.0, Yrr=80.0, Nvv=60.0, Nrr=100.0)
# Appendix A's linear hull damping (the planar drag's defaults in release 0.1; PlanarDrag's are zero).
PAPER_LINEAR = dict(Xu=70.0, Yv=100.0, Yr=40.0, Nv=30.0, Nr=50.0)


@pytest.mark.parametrize("which", ["tensor", "column", "diagonal"])
def test_stacked_quadratic_damping_equals_the_loops_in_each_form(rng, which):
    """Three bodies, each with its own D_n stated about a point off Bo; every evaluation form
    (general tensor, column form, diagonal) against the triple loop."""
    tensors = []
    for _ in range(3):
        if which == "tensor":
            tensors.append(dissipative_tensor(rng))
        elif which == "column":
            c = {k: v * rng.uniform(0.5, 1.5) for k, v in PAPER.items()}
            tensors.append(planar_tensor(c))
        else:
            D = np.zeros((6, 6, 6))
            for j in range(6):
                D[j, j, j] = rng.uniform(1, 50)
            tensors.append(D)
    points = [rng.uniform(-0.3, 0.3, 3) for _ in tensors]
    bodies = [HydroBody(f"b{i}", quadratic_damping=D, p_BoBr_B=p) for i, (D, p) in enumerate(zip(tensors, points))]
    law = StackedDrag([b.validated() for b in bodies])
    assert law.quadratic_form == which
    for _ in range(20):
        nu = rng.normal(size=18)
        expected = np.concatenate([quadratic_wrench_by_loops(D, p, nu[6 * i:6 * i + 6]) for i, (D, p) in enumerate(zip(tensors, points))])
        np.testing.assert_allclose(law.wrench(nu), expected, rtol=1e-12, atol=1e-12)


def test_fossen_damping_force_with_the_tensor(rng):
    D = rng.normal(size=(6, 6, 6))  # not symmetric: D_j and D_j' differ
    for _ in range(10):
        nu = rng.normal(size=6)
        by_hand = np.array([sum(abs(nu[j]) * D[j, a, k] * nu[k] for j in range(6) for k in range(6)) for a in range(6)])
        np.testing.assert_allclose(damping_force(nu, quadratic=D), by_hand, rtol=1e-12)


def test_planar_hull_coupled_drag_on_the_planar_plant(rng):
    """The Drag system on the planar plant (prismatic x, y, revolute psi, th1, th2) with the
    hull's Appendix A law as HydroBody: equals X, Y, N written here, mapped to [x, y, psi]."""
    from pydrake.multibody.plant import MultibodyPlant

    from auvms_drake.scenario import load_scenario
    from auvms_drake.simulation.plant_model import add_model
    from auvms_drake.water import Drag

    cfg = PlanarDrag(**PAPER_LINEAR, **PAPER)
    D_l = np.zeros((6, 6))
    D_l[0, 0], D_l[1, 1], D_l[1, 5], D_l[5, 1], D_l[5, 5] = cfg.Xu, cfg.Yv, cfg.Yr, cfg.Nv, cfg.Nr
    hull = HydroBody("hull", linear_damping=D_l, quadratic_damping=planar_tensor(vars(cfg)))
    plant = MultibodyPlant(0.0)
    add_model(plant, load_scenario("paper").model)
    plant.Finalize()
    drag = Drag(plant, [hull])
    context = drag.CreateDefaultContext()
    for _ in range(30):
        x = rng.uniform(-1.5, 1.5, 10)
        vc = np.array([*rng.uniform(-0.3, 0.3, 2), 0.0])
        drag.GetInputPort("state").FixValue(context, x)
        drag.GetInputPort("current_W").FixValue(context, vc)
        psi, (xd, yd, r) = x[2], x[5:8]
        c, s = math.cos(psi), math.sin(psi)
        u, v = c * (xd - vc[0]) + s * (yd - vc[1]), -s * (xd - vc[0]) + c * (yd - vc[1])
        X = -(cfg.Xu * u + cfg.Xuu * abs(u) * u)
        Y = -(cfg.Yv * v + cfg.Yvv * abs(v) * v + cfg.Yr * r + cfg.Yrr * abs(r) * r)
        N = -(cfg.Nv * v + cfg.Nvv * abs(v) * v + cfg.Nr * r + cfg.Nrr * abs(r) * r)
        expected = [c * X - s * Y, s * X + c * Y, N, 0.0, 0.0]
        np.testing.assert_allclose(drag.get_output_port().Eval(context), expected, rtol=1e-12, atol=1e-10)


def test_a_tensor_that_feeds_energy_in_is_refused_and_the_planar_law_accepted():
    HydroBody("hull", quadratic_damping=planar_tensor(PAPER)).validated()
    bad = planar_tensor(dict(PAPER, Nvv=2000.0))  # |v| v into yaw, 10x the sway term
    with pytest.raises(ValueError, match=r"body 'hull'.quadratic_damping must dissipate"):
        HydroBody("hull", quadratic_damping=bad).validated()
    with pytest.raises(ValueError, match="quadratic_damping must have 6 entries"):
        HydroBody("hull", quadratic_damping=np.zeros((6, 6))).validated()


def test_combine_adds_a_diagonal_and_a_tensor(rng):
    T = dissipative_tensor(rng)
    d = rng.uniform(1, 5, 6)
    combined = shapes.combine("b", [HydroBody("b", quadratic_damping=T), HydroBody("b", quadratic_damping=d)])
    expected = T.copy()
    for j in range(6):
        expected[j, j, j] += d[j]
    np.testing.assert_allclose(combined.quadratic_damping, expected)
