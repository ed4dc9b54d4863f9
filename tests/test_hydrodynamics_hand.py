"""Drag and added-mass forces against values worked out here from docs/modeling.md
(sections 3-5, Fossen 2011), at a heading of 0.7 rad in a current across the hull.

The hand model below is written from the documented formulas only: the hull's body-frame
velocity relative to the water, Fossen's D(nu_r) nu_r with the scenario's coefficients,
the links' linear damping at their centres, and the hull's M_A nu_r' + C_A(nu_r) nu_r.
M(q) and C(q, v) v come from Drake's MultibodyPlant (the URDF), not from the package's
closed-form kinematics. The blocks are driven as in tests/test_hydrodynamics.py.
"""

import math

import numpy as np
from pydrake.multibody.plant import MultibodyPlant

from auvms_drake.planar.added_mass import added_mass_force
from auvms_drake.planar.drag import drag_generalized_force
from auvms_drake.planar.hydrodynamics import Hydrodynamics
from auvms_drake.planar.parameters import PlanarAddedMass, fast_path_parameters, rigid_body_params
from auvms_drake.scenario import load_scenario
from auvms_drake.simulation.plant_model import add_model, scenario_plant

PAPER = load_scenario("paper")  # the paper scenario's coefficients (its water.bodies)
# Appendix A geometry: hull-to-shoulder Lv, link lengths L1, centres Lc1, Lc2 (m).
LV, L1, LC1, LC2 = 0.4, 0.3, 0.15, 0.1

# The hand model reads the scenario's general coefficients as documented (scenario/tree.py
# Coefficients, Fossen order [u, v, w, p, q, r]): linear_damping row i is force i, column j
# the velocity nu_j; quadratic_damping row i, column j the coefficient of |nu_j| nu_j in
# force i. Only the u, v, r rows and columns act in the plane.
U, V_, R_ = 0, 1, 5
_WATER = {b.body: b for b in PAPER.water.bodies}


def _square(values):
    a = np.asarray(values, dtype=float)
    return np.diag(a) if a.size == 6 else a.reshape(6, 6)


HULL_DL = _square(_WATER["hull"].linear_damping)
HULL_DQ = _square(_WATER["hull"].quadratic_damping)
HULL_MA = np.diag(_square(_WATER["hull"].added_mass))[[U, V_, R_]]  # [a11, a22, a66]
LINKS = {k: np.diag(_square(_WATER[f"link{k}"].linear_damping))[[U, V_, R_]] for k in (1, 2)}  # [axial, normal, rot]

# What the pipeline's planar fast path makes of them (as the station builds it).
_BUILT = scenario_plant(PAPER)
FAST = fast_path_parameters(_BUILT.plant, _BUILT.layout.base, _BUILT.bodies, PAPER.joints.friction,
                            _BUILT.layout.motor_joints, "water.implementation")
PARAMS = FAST.params

PSI = 0.7
Q = np.array([1.2, -0.4, PSI, 0.6, -1.1])
V = np.array([0.25, -0.1, 0.15, 0.3, -0.2])
# Nearly across the hull at psi = 0.7: body components (0.008, 0.320) m/s.
CURRENT = np.array([-0.2, 0.25])
# The block's current_W input is 3 wide; its vertical component does not act in the plane.
CURRENT_W = np.r_[CURRENT, 0.05]


def e(a):
    return np.array([math.cos(a), math.sin(a)])


def e_prime(a):
    return np.array([-math.sin(a), math.cos(a)])


def R(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s], [s, c]])


def hull_jacobian(psi):
    """nu = J v for the hull: [u, v, r] = [R(psi)' [x', y'], psi']."""
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[c, s, 0, 0, 0], [-s, c, 0, 0, 0], [0, 0, 1, 0, 0]])


def hull_relative_velocity(q, v, current):
    """nu_r = [u_r, v_r, r]: the hull's velocity relative to the water in its body frame."""
    c, s = math.cos(q[2]), math.sin(q[2])
    rx, ry = v[0] - current[0], v[1] - current[1]
    return np.array([c * rx + s * ry, -s * rx + c * ry, v[2]])


def hand_drag(q, v, current):
    """Generalized drag force: hull J' D(nu_r) nu_r (with the minus) plus both links."""
    u, vr, r = hull_relative_velocity(q, v, current)
    Dl, Dq = HULL_DL, HULL_DQ
    X = -(Dl[U, U] * u + Dq[U, U] * abs(u) * u)
    Y = -(Dl[V_, V_] * vr + Dq[V_, V_] * abs(vr) * vr + Dl[V_, R_] * r + Dq[V_, R_] * abs(r) * r)
    N = -(Dl[R_, V_] * vr + Dq[R_, V_] * abs(vr) * vr + Dl[R_, R_] * r + Dq[R_, R_] * abs(r) * r)
    force = hull_jacobian(q[2]).T @ np.array([X, Y, N])

    a0, a1, a2 = q[2], q[2] + q[3], q[2] + q[3] + q[4]
    # Centre Jacobians J_p (2 x 5) and angle rows J_a, from p1 = [x, y] + Lv e(a0) + Lc1 e(a1),
    # p2 = [x, y] + Lv e(a0) + L1 e(a1) + Lc2 e(a2).
    I2 = np.eye(2)
    Jp1 = np.column_stack([I2[:, 0], I2[:, 1], LV * e_prime(a0) + LC1 * e_prime(a1), LC1 * e_prime(a1), [0, 0]])
    Jp2 = np.column_stack([
        I2[:, 0], I2[:, 1], LV * e_prime(a0) + L1 * e_prime(a1) + LC2 * e_prime(a2),
        L1 * e_prime(a1) + LC2 * e_prime(a2), LC2 * e_prime(a2),
    ])
    Ja1, Ja2 = np.array([0, 0, 1, 1, 0.0]), np.array([0, 0, 1, 1, 1.0])
    for Jp, Ja, angle, (d_axial, d_normal, d_rot) in ((Jp1, Ja1, a1, LINKS[1]), (Jp2, Ja2, a2, LINKS[2])):
        rel = Jp @ v - current  # the centre's velocity relative to the water, in W
        F = -R(angle) @ np.diag([d_axial, d_normal]) @ R(angle).T @ rel
        tau = -d_rot * (Ja @ v)
        force = force + Jp.T @ F + Ja * tau
    return force


def hand_added_mass_terms(q, v, current):
    """K = J' M_A J and b = J' (M_A Jdot v_r + C_A(nu_r) nu_r) for the hull, so that the
    water's added-mass force is -K v' - b.

    nu_r' = J v' + Jdot v_r with Jdot v_r = r [v_r, -u_r, 0] (the derivative of R(psi)'
    turning at r, the current constant); C_A(nu) nu = [-a22 v r, a11 u r, (a22 - a11) u v].
    """
    a11, a22, a66 = HULL_MA
    u, vr, r = hull_relative_velocity(q, v, current)
    J = hull_jacobian(q[2])
    MA = np.diag([a11, a22, a66])
    jdot_vr = r * np.array([vr, -u, 0.0])
    coriolis = np.array([-a22 * vr * r, a11 * u * r, (a22 - a11) * u * vr])
    return J.T @ MA @ J, J.T @ (MA @ jdot_vr + coriolis), coriolis


def drake_mass_and_bias(q, v):
    plant = MultibodyPlant(0.0)
    add_model(plant, PAPER.model)
    plant.Finalize()
    context = plant.CreateDefaultContext()
    plant.SetPositionsAndVelocities(context, np.r_[q, v])
    return plant.CalcMassMatrix(context), plant.CalcBiasTerm(context)


def block_output(tau_applied, added_mass=FAST.added_mass, drag=FAST.drag):
    """The planar fast path's block, with the parameters the station gives it."""
    block = Hydrodynamics(drag, added_mass, PARAMS)
    context = block.CreateDefaultContext()
    block.GetInputPort("state").FixValue(context, np.r_[Q, V])
    block.GetInputPort("current_W").FixValue(context, CURRENT_W)
    block.GetInputPort("tau_applied").FixValue(context, np.asarray(tau_applied, dtype=float))
    return block.GetOutputPort("generalized_force").Eval(context)


def test_the_hand_model_uses_the_papers_geometry_coefficients_and_a_cross_current():
    p = PARAMS
    assert (p.Lv, p.L1, p.Lc1, p.Lc2) == (LV, L1, LC1, LC2)
    assert rigid_body_params(_BUILT.plant) == p
    # Appendix A's coefficients, every in-plane entry of the hull's matrices in the hand model.
    plane = np.ix_([U, V_, R_], [U, V_, R_])
    np.testing.assert_array_equal(HULL_DL[plane], [[70, 0, 0], [0, 100, 40], [0, 30, 50]])
    np.testing.assert_array_equal(HULL_DQ[plane], [[100, 0, 0], [0, 200, 80], [0, 60, 100]])
    np.testing.assert_array_equal(HULL_MA, [30, 80, 30])
    np.testing.assert_array_equal(LINKS[1], [0.5, 1.5, 0.5])
    np.testing.assert_array_equal(LINKS[2], [0.3, 0.9, 0.3])
    assert _WATER["hull"].p_BoBr_B == [0.0, 0.0, 0.0]
    assert (_WATER["link1"].p_BoBr_B, _WATER["link2"].p_BoBr_B) == ([LC1, 0.0, 0.0], [LC2, 0.0, 0.0])  # at the centres
    for k in (1, 2):
        assert not np.any(_square(_WATER[f"link{k}"].added_mass)) and not np.any(_square(_WATER[f"link{k}"].quadratic_damping))
    u_c, v_c = R(PSI).T @ CURRENT
    assert abs(v_c) > 30 * abs(u_c)  # the current runs across the hull
    nu_r = hull_relative_velocity(Q, V, CURRENT)
    assert min(abs(nu_r)) > 0.1  # every term of D and C_A is active
    # The added-mass Coriolis terms are not small next to the drag here (N, N, N m).
    _, _, coriolis = hand_added_mass_terms(Q, V, CURRENT)
    assert np.all(np.abs(coriolis) > 0.5)


def test_drag_alone_equals_the_hand_values():
    expected = hand_drag(Q, V, CURRENT)
    np.testing.assert_allclose(block_output(np.zeros(5), PlanarAddedMass(enabled=False)), expected, atol=1e-12)
    np.testing.assert_allclose(drag_generalized_force(Q, V, CURRENT, FAST.drag, PARAMS), expected, atol=1e-12)
    # The current matters: in still water the force is another.
    assert np.max(np.abs(hand_drag(Q, V, [0.0, 0.0]) - expected)) > 5.0


def test_water_velocity_forces_when_the_true_acceleration_is_zero():
    """With tau_applied = C v + b - f_D the true v' is 0 (hand (*) of docs/modeling.md
    section 5), and the water's force is its velocity part f_D - b alone."""
    M, Cv = drake_mass_and_bias(Q, V)
    f = hand_drag(Q, V, CURRENT)
    K, b, _ = hand_added_mass_terms(Q, V, CURRENT)
    tau = Cv + b - f
    np.testing.assert_allclose(np.linalg.solve(M + K, tau + f - Cv - b), 0.0, atol=1e-12)
    np.testing.assert_allclose(block_output(tau), f - b, atol=1e-9)


def test_added_mass_force_with_an_applied_force_equals_the_hand_solution():
    M, Cv = drake_mass_and_bias(Q, V)
    f = hand_drag(Q, V, CURRENT)
    K, b, _ = hand_added_mass_terms(Q, V, CURRENT)
    tau = np.array([30.0, -20.0, 5.0, 1.0, -0.5])
    vdot = np.linalg.solve(M + K, tau + f - Cv - b)  # (M + K) v' = tau + f_D - C v - b
    expected = f - K @ vdot - b
    np.testing.assert_allclose(block_output(tau), expected, atol=1e-9)  # the fast path
    tau_a, vdot_general = added_mass_force(Q, V, CURRENT, tau + f, {"hull": tuple(FAST.added_mass.hull)}, PARAMS)
    np.testing.assert_allclose(f + tau_a, expected, atol=1e-9)  # the general laws
    np.testing.assert_allclose(vdot_general, vdot, atol=1e-10)
    # Drake's plant given tau + the water's force accelerates at that same v'.
    np.testing.assert_allclose(M @ vdot + Cv, tau + expected, atol=1e-9)
    # The Munk moment is in it: without it the yaw entry changes by (a22 - a11) u_r v_r.
    u, vr, _ = hull_relative_velocity(Q, V, CURRENT)
    assert abs((HULL_MA[1] - HULL_MA[0]) * u * vr) > 1.0
