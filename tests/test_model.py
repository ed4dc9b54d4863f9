"""The URDF plant against the closed-form planar model of Appendix A."""

import numpy as np
import pytest
from pydrake.multibody.plant import MultibodyPlant

from auvms_drake.planar import kinematics
from auvms_drake.planar.parameters import rigid_body_params
from auvms_drake.scenario import apply_overrides, load_scenario
from auvms_drake.simulation.plant_model import add_model, scenario_plant


def _plant():
    """The paper scenario's model, parsed into a finalized continuous plant."""
    plant = MultibodyPlant(0.0)
    add_model(plant, load_scenario("paper").model)
    plant.Finalize()
    return plant, plant.CreateDefaultContext()


def _mass_matrix_by_hand(q):
    """M(q) written out from Appendix A, independent of the package's kinematics code."""
    m, Iz, m1, m2, L1, Lv, Lc1, Lc2, Iz1, Iz2 = 125, 50, 5, 2, 0.3, 0.4, 0.15, 0.1, 0.05, 0.03
    x, y, psi, t1, t2 = q
    a0, a1, a2 = psi, psi + t1, psi + t1 + t2
    d = lambda a: np.array([-np.sin(a), np.cos(a)])  # noqa: E731
    # Jacobians (2 x 5) of the link centres and (1 x 5) of the body angles.
    J1 = np.column_stack([[1, 0], [0, 1], Lv * d(a0) + Lc1 * d(a1), Lc1 * d(a1), [0, 0]])
    J2 = np.column_stack([[1, 0], [0, 1], Lv * d(a0) + L1 * d(a1) + Lc2 * d(a2), L1 * d(a1) + Lc2 * d(a2), Lc2 * d(a2)])
    Jh = np.column_stack([[1, 0], [0, 1], [0, 0], [0, 0], [0, 0]])
    w0, w1, w2 = np.array([0, 0, 1, 0, 0]), np.array([0, 0, 1, 1, 0]), np.array([0, 0, 1, 1, 1])
    return (m * Jh.T @ Jh + m1 * J1.T @ J1 + m2 * J2.T @ J2
            + Iz * np.outer(w0, w0) + Iz1 * np.outer(w1, w1) + Iz2 * np.outer(w2, w2))


def test_parameters_read_from_urdf_are_appendix_a():
    plant, _ = _plant()
    p = rigid_body_params(plant)
    expected = kinematics.RigidBodyParams()
    for name in ("m", "Iz", "m1", "m2", "L1", "L2", "Lv", "Lc1", "Lc2", "Iz1", "Iz2"):
        assert abs(getattr(p, name) - getattr(expected, name)) < 1e-12, name
    assert plant.num_positions() == 5 and plant.num_velocities() == 5
    assert [plant.get_joint(j).name() for j in plant.GetJointIndices()] == ["x", "y", "psi", "th1", "th2"]


def test_mass_matrix_equals_closed_form(rng):
    plant, context = _plant()
    for _ in range(20):
        q = rng.uniform(-np.pi, np.pi, 5)
        plant.SetPositions(context, q)
        M = plant.CalcMassMatrix(context)
        np.testing.assert_allclose(M, _mass_matrix_by_hand(q), atol=1e-9, rtol=0)
        np.testing.assert_allclose(kinematics.mass_matrix(q), M, atol=1e-9, rtol=0)
        M_fast, _ = kinematics.mass_matrix_and_bias(q, np.zeros(5))
        np.testing.assert_allclose(M_fast, M, atol=1e-9, rtol=0)


def test_bias_term_and_forward_kinematics_match_plant(rng):
    plant, context = _plant()
    ee = plant.GetFrameByName("end_effector")
    for _ in range(20):
        q, v = rng.uniform(-np.pi, np.pi, 5), rng.uniform(-1, 1, 5)
        plant.SetPositions(context, q)
        plant.SetVelocities(context, v)
        Cv = plant.CalcBiasTerm(context)
        np.testing.assert_allclose(kinematics.bias_term(q, v), Cv, atol=1e-9)
        np.testing.assert_allclose(kinematics.mass_matrix_and_bias(q, v)[1], Cv, atol=1e-9)
        X = plant.CalcRelativeTransform(context, plant.world_frame(), ee)
        np.testing.assert_allclose(kinematics.forward_kinematics(q), X.translation()[:2], atol=1e-12)


def test_jacobian_and_jdot_by_finite_differences(rng):
    q, v = rng.uniform(-np.pi, np.pi, 5), rng.uniform(-1, 1, 5)
    h = 1e-6
    mu_dot = (kinematics.forward_kinematics(q + h * v) - kinematics.forward_kinematics(q - h * v)) / (2 * h)
    np.testing.assert_allclose(kinematics.jacobian(q) @ v, mu_dot, atol=1e-8)
    jdot_v = (kinematics.jacobian(q + h * v) @ v - kinematics.jacobian(q - h * v) @ v) / (2 * h)
    np.testing.assert_allclose(kinematics.jacobian_dot_times_v(q, v), jdot_v, atol=1e-7)


@pytest.mark.parametrize("overrides", [[], ["initial.rpy_WB=[0.0, 0.0, 0.6]", "initial.joint_positions=[0.3, -0.7]"]])
def test_initial_configuration_puts_end_effector_on_start(overrides):
    """The paper scenario's start (and another heading and arm pose): the tool at
    initial.p_WT, the heading and the joints as given, the vehicle's position solved
    (simulation.plant_model.initial_state)."""
    scenario = apply_overrides(load_scenario("paper"), overrides)
    q0 = scenario_plant(scenario).q0
    np.testing.assert_allclose(scenario.initial.p_WT, [2.5, 0.5, 0.0])
    np.testing.assert_allclose(kinematics.forward_kinematics(q0), [2.5, 0.5], atol=1e-12)
    assert q0[2] == scenario.initial.rpy_WB[2]
    assert list(q0[3:]) == list(scenario.initial.joint_positions)
