"""Added mass: exact body-frame accelerations, the Munk moment, and energy."""

import copy

import numpy as np
import pytest

from auvms_drake.planar import kinematics
from auvms_drake.scenario import load_scenario, validate
from auvms_drake.scenario.tree import Coefficients
from auvms_drake.simulation import build_simulation
from conftest import make_scenario, plant_acceleration, run

PAPER = (30.0, 80.0, 30.0)
# The paper scenario's link centres, where their water coefficients act (p_BoBr_B).
LINK_CENTRES = {"link1": [0.15, 0.0, 0.0], "link2": [0.1, 0.0, 0.0]}


def _fossen6(a):
    """[a11, a22, a66] (surge, sway, yaw) as a Fossen-order diagonal [u, v, w, p, q, r]."""
    return [float(a[0]), float(a[1]), 0.0, 0.0, 0.0, float(a[2])]


def with_water(scenario, hull=PAPER, links=None, drag=False):
    """The scenario with added mass `hull` on the hull and `links` ({name: [a11, a22, a66]})
    on the links as its water bodies; drag: the paper's damping too (its water.bodies)."""
    if drag:
        bodies = copy.deepcopy(load_scenario("paper").water.bodies)
    else:
        bodies = [Coefficients(body="hull")] + [Coefficients(body=name, p_BoBr_B=list(p)) for name, p in LINK_CENTRES.items()]
    links = links or {}
    for body in bodies:
        body.added_mass = _fossen6(hull if body.body == "hull" else links.get(body.body, (0.0, 0.0, 0.0)))
    scenario.water.bodies = bodies
    validate(scenario)
    return scenario


def _hull_jacobian(psi):
    c, s = np.cos(psi), np.sin(psi)
    return np.array([[c, s, 0, 0, 0], [-s, c, 0, 0, 0], [0, 0, 1, 0, 0]], dtype=float)


def _initial_acceleration(scenario):
    """The built simulation and the plant's v' at t = 0."""
    sim = build_simulation(scenario)
    sim.simulator.Initialize()  # no time is simulated: the accelerations at t = 0
    return sim, plant_acceleration(sim)


def _augmented_mass(sim, hull_added):
    plant = sim.plant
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
        scenario = with_water(make_scenario(
            f"initial.rpy_WB=[0.0, 0.0, {psi}]",
            f"open_loop.wrench_B=[{wrench_B[0]}, {wrench_B[1]}, 0, 0, 0, {wrench_B[2]}]",
        ), hull=added)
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
        scenario = with_water(make_scenario(
            f"initial.rpy_WB=[0.0, 0.0, {psi}]",
            f"initial.twist_B=[{u}, {v}, 0, 0, 0, 0]",  # the body velocity (u, v) at heading psi
        ))
        sim, vdot = _initial_acceleration(scenario)
        M_aug, _ = _augmented_mass(sim, PAPER)
        plant = sim.plant
        ctx = plant.GetMyContextFromRoot(sim.simulator.get_context())
        np.testing.assert_allclose(plant.GetVelocities(ctx)[:2], [c * u - s * v, s * u + c * v], atol=1e-15)  # in W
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


# v = [0.3, -0.2, 0.2, 0.5, -0.4] at heading 0: the body velocity and the joint rates.
INITIAL_V = ["initial.twist_B=[0.3, -0.2, 0, 0, 0, 0.2]", "initial.joint_velocities=[0.5, -0.4]"]
ACCURATE = [
    "simulator.integration_scheme=runge_kutta5",
    "simulator.accuracy=1e-12",
    "simulator.max_step_size=0.01",
    "log_period=0.05",
]


@pytest.mark.parametrize("scale", [1.0, 3.0])
def test_energy_conserved_without_dissipation(scale):
    added = [scale * a for a in PAPER]
    scenario = with_water(make_scenario(*INITIAL_V, "duration=10", *ACCURATE), hull=added)
    _, series = run(scenario)
    energy = _kinetic_energy(series, added)
    assert np.max(np.abs(energy - energy[0])) / energy[0] < 1e-8
    assert np.ptp(series["q"][:, 3]) > 0.5  # the arm really swung about


def test_energy_of_motion_relative_to_water_conserved_in_a_current():
    scenario = with_water(make_scenario(
        "current=!ConstantCurrent {velocity_W: [0.2, 0.1, 0.0]}", *INITIAL_V, "duration=10", *ACCURATE,
    ))
    _, series = run(scenario)
    energy = _kinetic_energy(series, PAPER, relative=True)
    assert np.max(np.abs(energy - energy[0])) / energy[0] < 1e-8


def test_energy_never_increases_with_damping():
    scenario = with_water(make_scenario(
        "joints.friction.enabled=true",
        # v = [0.5, -0.3, 0.4, 1.0, -1.0] at heading 0
        "initial.twist_B=[0.5, -0.3, 0, 0, 0, 0.4]", "initial.joint_velocities=[1.0, -1.0]", "duration=10", *ACCURATE,
    ), drag=True)
    _, series = run(scenario)
    energy = _kinetic_energy(series, PAPER)
    assert np.all(np.diff(energy) <= 1e-12 * energy[0])
    assert energy[-1] < 0.05 * energy[0]


def test_energy_conserved_with_added_mass_on_the_links_too():
    """The general path (link added mass, strip-theory size) is exact as well."""
    links = {"link1": [0.3, 0.9, 0.005], "link2": [0.1, 0.4, 0.002]}
    scenario = with_water(make_scenario(*INITIAL_V, "duration=5", *ACCURATE), links=links)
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
