"""Added mass: exact body-frame accelerations, the Munk moment, and energy."""

import numpy as np
import pytest

from auvms_drake.planar import kinematics
from auvms_drake.simulate import build_simulation
from conftest import make_scenario, plant_acceleration, run

PAPER = (30.0, 80.0, 30.0)


def _hull_jacobian(psi):
    c, s = np.cos(psi), np.sin(psi)
    return np.array([[c, s, 0, 0, 0], [-s, c, 0, 0, 0], [0, 0, 1, 0, 0]], dtype=float)


def _initial_acceleration(scenario):
    """The built simulation and the plant's v' at t = 0."""
    sim = build_simulation(scenario)
    sim.simulator.Initialize()
    return sim, plant_acceleration(sim)


def _augmented_mass(sim, hull_added):
    plant = sim.handles.plant
    context = plant.GetMyContextFromRoot(sim.simulator.get_context())
    q = plant.GetPositions(context)
    J = _hull_jacobian(q[2])
    return plant.CalcMassMatrix(context) + J.T @ np.diag(hull_added) @ J, J


@pytest.mark.parametrize("scale", [1.0, 3.0])
def test_body_frame_acceleration_from_rest_is_yaw_independent_and_exact(scale):
    added = tuple(scale * a for a in PAPER)
    wrench_B = np.array([40.0, 30.0, 5.0])
    body_acc = []
    for psi in (0.0, 0.6, 2.0):
        scenario = make_scenario(
            "added_mass.enabled=true",
            f"added_mass.hull={list(added)}",
            f"initial.psi={psi}",
            f"open_loop.body_wrench_B={wrench_B.tolist()}",
        )
        sim, vdot = _initial_acceleration(scenario)
        M_aug, J = _augmented_mass(sim, added)
        expected = np.linalg.solve(M_aug, J.T @ wrench_B)
        np.testing.assert_allclose(vdot, expected, atol=1e-10)
        body_acc.append(J @ vdot)
    # The same push in the body frame gives the same body-frame response at any heading;
    # a world-frame added-mass matrix would fail here because Xudot != Yvdot.
    np.testing.assert_allclose(body_acc[1], body_acc[0], atol=1e-10)
    np.testing.assert_allclose(body_acc[2], body_acc[0], atol=1e-10)
    # And the added mass must matter: without it the surge acceleration is larger.
    assert body_acc[0][0] < 40.0 / (125 + 7) + 1e-9


def test_munk_moment_sign_and_size():
    """Steady relative flow at an angle: the water's yaw moment is -(a22 - a11) u v."""
    u, v = 0.5, 0.2
    for psi in (0.0, 0.6):
        c, s = np.cos(psi), np.sin(psi)
        scenario = make_scenario(
            "added_mass.enabled=true",
            f"initial.psi={psi}",
            f"initial.v=[{c * u - s * v}, {s * u + c * v}, 0, 0, 0]",
        )
        sim, vdot = _initial_acceleration(scenario)
        M_aug, _ = _augmented_mass(sim, PAPER)
        plant = sim.handles.plant
        ctx = plant.GetMyContextFromRoot(sim.simulator.get_context())
        # Everything except the inertial reaction: (M + K) v' + C v = water's velocity force.
        water = M_aug @ vdot + plant.CalcBiasTerm(ctx)
        munk = water[2]
        assert munk == pytest.approx(-(80.0 - 30.0) * u * v, abs=1e-9)
        # Destabilizing: positive u, v (flow from the bow's port side) turns the bow to
        # starboard (negative yaw), broadside to the flow.
        assert munk < 0


def _kinetic_energy(series, added, relative=False):
    """0.5 v_r' (M + J' M_A J) v_r at every sample."""
    energy = []
    for q, v, cur in zip(series["q"], series["v"], series["current"]):
        vr = kinematics.relative_generalized_velocity(v, cur) if relative else v
        J = _hull_jacobian(q[2])
        M = kinematics.mass_matrix(q) + J.T @ np.diag(added) @ J
        energy.append(0.5 * vr @ M @ vr)
    return np.array(energy)


ACCURATE = [
    "simulator.integration_scheme=runge_kutta5",
    "simulator.accuracy=1e-12",
    "simulator.max_step_size=0.01",
    "log_period=0.05",
]


@pytest.mark.parametrize("scale", [1.0, 3.0])
def test_energy_conserved_without_dissipation(scale):
    added = [scale * a for a in PAPER]
    scenario = make_scenario(
        "added_mass.enabled=true", f"added_mass.hull={added}",
        "initial.v=[0.3, -0.2, 0.2, 0.5, -0.4]", "duration=10", *ACCURATE,
    )
    _, series = run(scenario)
    energy = _kinetic_energy(series, added)
    assert np.max(np.abs(energy - energy[0])) / energy[0] < 1e-8
    assert np.ptp(series["q"][:, 3]) > 0.5  # the arm really swung about


def test_energy_of_motion_relative_to_water_conserved_in_a_current():
    scenario = make_scenario(
        "added_mass.enabled=true", "current=!ConstantCurrent {velocity_W: [0.2, 0.1]}",
        "initial.v=[0.3, -0.2, 0.2, 0.5, -0.4]", "duration=10", *ACCURATE,
    )
    _, series = run(scenario)
    energy = _kinetic_energy(series, PAPER, relative=True)
    assert np.max(np.abs(energy - energy[0])) / energy[0] < 1e-8


def test_energy_never_increases_with_damping():
    scenario = make_scenario(
        "added_mass.enabled=true", "drag.enabled=true", "joint_friction.enabled=true",
        "initial.v=[0.5, -0.3, 0.4, 1.0, -1.0]", "duration=10", *ACCURATE,
    )
    _, series = run(scenario)
    energy = _kinetic_energy(series, PAPER)
    assert np.all(np.diff(energy) <= 1e-12 * energy[0])
    assert energy[-1] < 0.05 * energy[0]


def test_energy_conserved_with_added_mass_on_the_links_too():
    """The general path (link added mass, strip-theory size) is exact as well."""
    links = {"link1": [0.3, 0.9, 0.005], "link2": [0.1, 0.4, 0.002]}
    scenario = make_scenario(
        "added_mass.enabled=true", f"added_mass.link1={links['link1']}", f"added_mass.link2={links['link2']}",
        "initial.v=[0.3, -0.2, 0.2, 0.5, -0.4]", "duration=5", *ACCURATE,
    )
    _, series = run(scenario)
    params = kinematics.RigidBodyParams()
    energy = []
    for q, v in zip(series["q"], series["v"]):
        M = kinematics.mass_matrix(q, params)
        J = _hull_jacobian(q[2])
        M = M + J.T @ np.diag(PAPER) @ J
        for body, a in links.items():
            Jb = kinematics.body_velocity_jacobian(q, body, params)
            M = M + Jb.T @ np.diag(a) @ Jb
        energy.append(0.5 * v @ M @ v)
    energy = np.array(energy)
    assert np.max(np.abs(energy - energy[0])) / energy[0] < 1e-8
