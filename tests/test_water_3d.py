"""Water for any MultibodyPlant (auvms_drake.water): analytic results and an independent
NumPy implementation of Fossen's equations written here.

Models are built in the tests from URDF strings: a free body (Drake's default quaternion
floating joint), a body on a yaw joint, and a vehicle carrying a 2-link arm.
"""

import math

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import ExternallyAppliedSpatialForce, MultibodyPlant
from pydrake.multibody.tree import BodyIndex
from pydrake.systems.analysis import ApplySimulatorConfig, Simulator, SimulatorConfig
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource, ConstantVectorSource, Sine

from auvms_drake.water import HydroBody, add_water, shapes
from auvms_drake.water.body import DragElement
from auvms_drake.water.fossen import shift_matrix

RHO = 1000.0
G = 9.81


# ---------------------------------------------------------------- models and helpers
def _inertial(mass, com=(0, 0, 0), inertia=((0.1, 0, 0), (0, 0.1, 0), (0, 0, 0.1))):
    I = np.asarray(inertia, dtype=float)
    return (
        f'<inertial><origin xyz="{com[0]} {com[1]} {com[2]}"/><mass value="{mass}"/>'
        f'<inertia ixx="{I[0, 0]}" iyy="{I[1, 1]}" izz="{I[2, 2]}" ixy="{I[0, 1]}" ixz="{I[0, 2]}" iyz="{I[1, 2]}"/></inertial>'
    )


def free_body_urdf(mass, com=(0, 0, 0), inertia=((0.1, 0, 0), (0, 0.1, 0), (0, 0, 0.1))):
    return f'<robot name="r"><link name="hull">{_inertial(mass, com, inertia)}</link></robot>'


def yaw_joint_urdf(mass, izz):
    return (
        '<robot name="r"><link name="base"/>'
        f'<link name="hull">{_inertial(mass, inertia=((izz, 0, 0), (0, izz, 0), (0, 0, izz)))}</link>'
        '<joint name="weld" type="fixed"><parent link="world"/><child link="base"/></joint>'
        '<joint name="yaw" type="continuous"><parent link="base"/><child link="hull"/><axis xyz="0 0 1"/></joint></robot>'
    )


ARM = dict(mass=(0.6, 0.4), length=0.3, radius=0.03)


def vehicle_arm_urdf(damping=0.0, actuated=False):
    """A 12 kg hull carrying two 0.3 m links (pitch then yaw joints): nq 9, nv 8."""
    hull_I = ((0.25, 0.01, 0.0), (0.01, 0.35, 0.02), (0.0, 0.02, 0.4))
    links, parent = [], "hull"
    for k, (m, axis, xyz) in enumerate(zip(ARM["mass"], ("0 1 0", "0 0 1"), ("0.25 0 -0.1", "0.3 0 0"))):
        L, r = ARM["length"], ARM["radius"]
        ixx, iyy = 0.5 * m * r * r, m * (3 * r * r + L * L) / 12
        dyn = f'<dynamics damping="{damping}"/>' if damping else ""
        links.append(
            f'<link name="link{k + 1}">{_inertial(m, (L / 2, 0, 0), ((ixx, 0, 0), (0, iyy, 0), (0, 0, iyy)))}</link>'
            f'<joint name="j{k + 1}" type="continuous"><parent link="{parent}"/><child link="link{k + 1}"/>'
            f'<origin xyz="{xyz}"/><axis xyz="{axis}"/>{dyn}</joint>'
        )
        if actuated:
            links.append(f'<transmission type="SimpleTransmission" name="t{k + 1}"><joint name="j{k + 1}"/><actuator name="a{k + 1}"/></transmission>')
        parent = f"link{k + 1}"
    return f'<robot name="r"><link name="hull">{_inertial(12.0, (0.02, 0.0, -0.01), hull_I)}</link>{"".join(links)}</robot>'


def build(urdf, bodies, gravity=True, forces=None, spatial=None, actuation=None, **water_kwargs):
    """Diagram of plant + water; forces: constant generalized force (nv), spatial: a list
    of ExternallyAppliedSpatialForce, actuation: constant u."""
    builder = DiagramBuilder()
    plant = builder.AddSystem(MultibodyPlant(0.0))
    Parser(plant).AddModelsFromString(urdf, "urdf")
    if not gravity:
        plant.mutable_gravity_field().set_gravity_vector([0.0, 0.0, 0.0])
    plant.Finalize()
    kwargs = dict(water_kwargs)
    if forces is not None:
        kwargs["applied_generalized_force"] = builder.AddSystem(ConstantVectorSource(np.asarray(forces, float))).get_output_port()
    if spatial is not None:
        kwargs["applied_spatial_force"] = builder.AddSystem(ConstantValueSource(AbstractValue.Make(spatial))).get_output_port()
    if actuation is not None:
        kwargs["actuation"] = builder.AddSystem(ConstantVectorSource(np.asarray(actuation, float))).get_output_port()
    water = add_water(builder, plant, bodies, rho=RHO, **kwargs)
    diagram = builder.Build()
    return diagram, plant, water


class Run:
    """A simulator over a built diagram, with the plant's state at hand."""

    def __init__(self, built, x0=None, scheme="runge_kutta3", accuracy=1e-4, max_step=0.01, fixed=False):
        self.diagram, self.plant, self.water = built
        self.simulator = Simulator(self.diagram)
        ApplySimulatorConfig(
            SimulatorConfig(integration_scheme=scheme, accuracy=accuracy, max_step_size=max_step, use_error_control=not fixed),
            self.simulator,
        )
        self.context = self.simulator.get_mutable_context()
        self.plant_context = self.plant.GetMyMutableContextFromRoot(self.context)
        if x0 is not None:
            self.plant.SetPositionsAndVelocities(self.plant_context, x0)
        self.simulator.Initialize()

    @property
    def x(self):
        return self.plant.GetPositionsAndVelocities(self.plant_context).copy()

    def vdot(self):
        nq = self.plant.num_positions()
        return self.plant.EvalTimeDerivatives(self.plant_context).CopyToVector()[nq:]

    def advance(self, t):
        self.simulator.AdvanceTo(self.context.get_time() + t)
        return self.x


def quat_to_rot(q):
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def random_quaternion(rng):
    q = rng.normal(size=4)
    return q / np.linalg.norm(q)


def free_state(q_WB, p_W, v_B, w_B):
    """Drake's [q; v] of a quaternion floating body from body-frame velocities."""
    R = quat_to_rot(np.asarray(q_WB, float))
    return np.concatenate((q_WB, p_W, R @ np.asarray(w_B, float), R @ np.asarray(v_B, float)))


def spd(rng, n, scale, floor):
    A = rng.normal(size=(n, n)) * scale
    return A @ A.T + floor * np.eye(n)


def fossen_added_mass(rng, diag):
    """A full symmetric positive definite 6 x 6 with the given diagonal scale."""
    D = np.diag(np.sqrt(diag))
    C = np.eye(6) + 0.15 * rng.normal(size=(6, 6))
    M = D @ (C @ C.T) @ D
    return 0.5 * (M + M.T)


# ---------------------------------------------------------------- sphere: F / (m + rho V / 2)
def test_neutral_sphere_accelerates_at_force_over_mass_plus_half_displaced_mass(rng):
    """At any orientation and while spinning and moving: the world acceleration is
    F / (m + rho V / 2), constant, so v(t) = v0 + F t / (m + rho V / 2)."""
    r = 0.1
    V = 4.0 / 3.0 * math.pi * r**3
    m = RHO * V  # neutrally buoyant, CB = CG
    I = 0.4 * m * r * r
    F_W = np.array([1.0, -2.0, 0.5])
    sphere = shapes.sphere("hull", r, RHO, drag_coefficient=0.0)
    built = build(free_body_urdf(m, inertia=np.eye(3) * I), [sphere], forces=np.concatenate((np.zeros(3), F_W)))
    v0_B, w0_B = np.array([0.3, 0.1, -0.2]), np.array([0.4, -0.7, 1.1])
    run = Run(built, free_state(random_quaternion(rng), [0, 0, 0], v0_B, w0_B), scheme="runge_kutta5", accuracy=1e-10)
    a = F_W / (m + 0.5 * RHO * V)
    np.testing.assert_allclose(run.vdot()[3:], a, rtol=1e-12, atol=1e-12)
    v0_W = run.x[10:13]
    x = run.advance(2.0)
    np.testing.assert_allclose(x[10:13], v0_W + 2.0 * a, rtol=0, atol=1e-9)
    # The spin is untouched: a sphere's added mass has no rotational part, no torque acts.
    np.testing.assert_allclose(np.linalg.norm(x[7:10]), np.linalg.norm(w0_B), atol=1e-9)


# ---------------------------------------------------------------- heave: terminal speed
@pytest.mark.parametrize("volume", [0.022, 0.018])  # B - W = +-2 kg * g: rising and sinking
def test_buoyant_body_reaches_the_terminal_heave_speed_of_its_damping_law(volume):
    """B - W = d_l w + d_q |w| w at the terminal speed; added mass only sets how fast."""
    m = 20.0
    d_l, d_q = 8.0, 40.0
    body = HydroBody(
        "hull", volume=volume, added_mass=[10.0, 15.0, 5.0, 0.5, 0.6, 0.7],
        linear_damping=[5.0, 5.0, d_l, 1.0, 1.0, 1.0], quadratic_damping=[30.0, 30.0, d_q, 1.0, 1.0, 1.0],
    )
    run = Run(build(free_body_urdf(m), [body]), free_state([1, 0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0]),
              accuracy=1e-10)
    net = (RHO * volume - m) * G
    w_t = math.copysign((-d_l + math.sqrt(d_l**2 + 4 * d_q * abs(net))) / (2 * d_q), net)
    x = run.advance(12.0)
    assert x[12] == pytest.approx(w_t, rel=1e-7)
    np.testing.assert_allclose(x[7:12], 0.0, atol=1e-12)  # straight up or down, no rotation


def test_buoyancy_does_not_follow_drakes_gravity_switch():
    """With gravity disabled for the body's model instance (no weight), the water still
    lifts it: rho V g / (m + Z_wdot) upward, through the centre-of-mass-Jacobian path."""
    m, V, Z_wdot = 5.0, 0.004, 3.0
    builder = DiagramBuilder()
    plant = builder.AddSystem(MultibodyPlant(0.0))
    instance = Parser(plant).AddModelsFromString(free_body_urdf(m), "urdf")[0]
    plant.gravity_field().set_enabled(instance, False)
    plant.Finalize()
    water = add_water(builder, plant, [HydroBody("hull", volume=V, added_mass=[1.0, 2.0, Z_wdot, 0.1, 0.1, 0.1])], rho=RHO)
    run = Run((builder.Build(), plant, water), free_state([1, 0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0]))
    np.testing.assert_allclose(run.vdot(), [0, 0, 0, 0, 0, RHO * V * G / (m + Z_wdot)], atol=1e-12)


# ---------------------------------------------------------------- roll: metacentric period
def test_small_roll_period_with_the_centre_of_buoyancy_above_the_centre_of_gravity():
    """Neutral body, CB a distance BG above the CG (= Bo), damping off: the small roll
    oscillation has T = 2 pi sqrt((Ixx + K_pdot) / (B BG))."""
    m, Ixx, K_pdot, BG = 10.0, 0.5, 0.3, 0.02
    body = HydroBody("hull", volume=m / RHO, p_BoBc_B=[0, 0, BG], added_mass=[5.0, 8.0, 12.0, K_pdot, 0.4, 0.2])
    inertia = ((Ixx, 0, 0), (0, 0.7, 0), (0, 0, 0.9))
    phi0 = 0.01
    q0 = [math.cos(phi0 / 2), math.sin(phi0 / 2), 0, 0]
    run = Run(build(free_body_urdf(m, inertia=inertia), [body]), free_state(q0, [0, 0, 0], [0, 0, 0], [0, 0, 0]),
              accuracy=1e-10)
    expected = 2 * math.pi * math.sqrt((Ixx + K_pdot) / (m * G * BG))
    # Roll angle sampled every 5 ms; upward zero crossings by cubic-free linear interpolation
    # of a smooth sine (error ~ (h / T)^2 phi, far below the tolerance).
    times, rolls = [], []
    h = 0.005
    for k in range(int(2.3 * expected / h)):
        x = run.advance(h)
        times.append(run.context.get_time())
        rolls.append(2 * math.atan2(x[1], x[0]))
    rolls = np.array(rolls)
    crossings = [times[k] - rolls[k] * h / (rolls[k + 1] - rolls[k]) for k in range(len(rolls) - 1)
                 if rolls[k] < 0 <= rolls[k + 1]]
    assert len(crossings) == 2
    assert crossings[1] - crossings[0] == pytest.approx(expected, rel=2e-4)
    assert max(abs(rolls)) == pytest.approx(phi0, rel=1e-3)  # undamped


# ---------------------------------------------------------------- with the current: no force
def _neutral_anisotropic_body(rng, name="hull", m=15.0):
    """Neutral, CB = CG = Bo, full added mass, every kind of drag."""
    return HydroBody(
        name, volume=m / RHO, added_mass=fossen_added_mass(rng, [10, 20, 30, 0.3, 0.5, 0.4]),
        linear_damping=np.diag([10.0, 12.0, 14.0, 1.0, 1.0, 1.0]), quadratic_damping=[40.0, 50.0, 60.0, 2.0, 2.0, 2.0],
        drag_elements=[shapes.strip_drag([-0.2, 0, 0], [0.3, 0.1, 0], 0.05, 1.2, RHO)],
    )


def test_a_body_moving_with_a_uniform_current_feels_no_hydrodynamic_force(rng):
    v_c = np.array([0.4, -0.3, 0.2])
    m = 15.0
    body = _neutral_anisotropic_body(rng, m=m)
    built = build(free_body_urdf(m), [body], current_W=v_c)
    for _ in range(3):
        q = random_quaternion(rng)
        R = quat_to_rot(q)
        run = Run(built, free_state(q, [1, 2, 3], R.T @ v_c, [0, 0, 0]), accuracy=1e-10)
        np.testing.assert_allclose(run.vdot(), 0.0, atol=1e-12)
        x = run.advance(1.0)
        np.testing.assert_allclose(x[10:13], v_c, atol=1e-12)
        np.testing.assert_allclose(x[:4], q, atol=1e-12)


def test_a_neutral_body_follows_an_accelerating_current(rng):
    """With the current's rate given, added mass acts on nu_r' and buoyancy adds the
    Froude-Krylov force rho V a_c: a neutral body with CB = CG moves with the water."""
    m = 15.0
    body = _neutral_anisotropic_body(rng, m=m)
    amplitude, omega = np.array([0.3, 0.2, -0.1]), 1.3
    builder = DiagramBuilder()
    plant = builder.AddSystem(MultibodyPlant(0.0))
    Parser(plant).AddModelsFromString(free_body_urdf(m), "urdf")
    plant.Finalize()
    current = builder.AddSystem(Sine(amplitude, np.full(3, omega), np.full(3, math.pi / 2)))  # v_c(0) = amplitude
    water = add_water(builder, plant, [body], rho=RHO, current_W=current.get_output_port(0),
                      current_acceleration_W=current.get_output_port(1))
    q = random_quaternion(rng)
    run = Run((builder.Build(), plant, water), free_state(q, [0, 0, 0], quat_to_rot(q).T @ amplitude, [0, 0, 0]),
              scheme="runge_kutta5", accuracy=1e-11)
    x = run.advance(3.0)
    np.testing.assert_allclose(x[10:13], amplitude * math.cos(omega * 3.0), atol=1e-8)
    np.testing.assert_allclose(x[7:10], 0.0, atol=1e-10)


# ---------------------------------------------------------------- Munk moment
def test_oblique_translation_gives_the_munk_moment_on_a_free_body():
    """w = 0, relative velocity (u, v) in B, diagonal M_A: the water's yaw moment is
    N = (X_udot - Y_vdot) u v with X_udot, Y_vdot the added masses (Newman 1977, ch. 4:
    M = -U x P), so r' = (a11 - a22) u v / (Izz + a66) and no force."""
    a11, a22, a66, Izz = 5.0, 25.0, 2.0, 1.5
    m = 20.0
    body = HydroBody("hull", volume=m / RHO, added_mass=[a11, a22, 30.0, 1.0, 1.0, a66])
    built = build(free_body_urdf(m, inertia=((1.0, 0, 0), (0, 1.2, 0), (0, 0, Izz))), [body])
    u, v = 0.6, 0.25
    yaw = 0.7
    q = [math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)]
    run = Run(built, free_state(q, [0, 0, 0], [u, v, 0], [0, 0, 0]))
    vdot = run.vdot()
    N = (a11 - a22) * u * v
    np.testing.assert_allclose(vdot[:3], [0, 0, N / (Izz + a66)], atol=1e-12)
    assert N < 0  # a22 > a11: it turns the hull broadside to the flow
    np.testing.assert_allclose(vdot[3:], 0.0, atol=1e-12)


def test_munk_moment_on_a_hull_on_a_yaw_joint_in_a_current():
    """Any joints: a hull pinned on a yaw joint in a current feels N = (a11 - a22) u_r v_r."""
    a11, a22, a66, Izz = 4.0, 18.0, 1.0, 0.8
    body = HydroBody("hull", volume=0.0, added_mass=[a11, a22, 20.0, 0.5, 0.5, a66])
    v_c = np.array([-0.5, 0.2, 0.0])
    built = build(yaw_joint_urdf(10.0, Izz), [body], current_W=v_c)
    for yaw in (0.0, 0.9):
        run = Run(built, np.array([yaw, 0.0]))
        c, s = math.cos(yaw), math.sin(yaw)
        u_r, v_r = -(c * v_c[0] + s * v_c[1]), -(-s * v_c[0] + c * v_c[1])  # body relative to water
        assert run.vdot()[0] == pytest.approx((a11 - a22) * u_r * v_r / (Izz + a66), abs=1e-12)


def test_accelerating_current_on_a_hull_on_a_yaw_joint():
    """No floating base (the current is taken into each body by its rotation): with a
    surge-yaw coupling in M_A, the water accelerating past a pinned hull turns it:
    (Izz + N_rdot) r' = M_A[5, :3] R_BW a_c - [C_A(nu_r) nu_r]_5 at r = 0, nu_r = [-R_BW v_c; 0]."""
    M_A = np.diag([4.0, 18.0, 20.0, 0.5, 0.5, 1.0])
    M_A[0, 5] = M_A[5, 0] = 0.7
    M_A[1, 5] = M_A[5, 1] = -0.4
    Izz = 0.8
    body = HydroBody("hull", added_mass=M_A)
    v_c, a_c = np.array([-0.5, 0.2, 0.1]), np.array([0.3, -0.6, 0.2])
    built = build(yaw_joint_urdf(10.0, Izz), [body], current_W=v_c, current_acceleration_W=a_c)
    for yaw in (0.0, 0.9):
        run = Run(built, np.array([yaw, 0.0]))
        R = quat_to_rot(np.array([math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)]))
        nu_r = np.concatenate((-R.T @ v_c, np.zeros(3)))
        expected = (M_A[5, :3] @ (R.T @ a_c) - (_C_skew(M_A, nu_r) @ nu_r)[5]) / (Izz + M_A[5, 5])
        assert run.vdot()[0] == pytest.approx(expected, abs=1e-12)
        assert abs(expected) > 0.1


# ---------------------------------------------------------------- Fossen's equations in NumPy
def _S(a):
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def _C_skew(M, nu):
    """Fossen's Theorem 3.2, written again here: C(nu) from a symmetric 6 x 6 M."""
    n1 = M[:3, :3] @ nu[:3] + M[:3, 3:] @ nu[3:]
    n2 = M[3:, :3] @ nu[:3] + M[3:, 3:] @ nu[3:]
    C = np.zeros((6, 6))
    C[:3, 3:] = -_S(n1)
    C[3:, :3] = -_S(n1)
    C[3:, 3:] = -_S(n2)
    return C


def _cross(a, b):
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def _H(r):
    H = np.eye(6)
    H[:3, 3:] = -_S(r)
    return H


class FossenReference:
    """One free rigid body in water: Fossen's (2021, ch. 6-8) body-coordinate equations, z-up
    world, written independently of auvms_drake.water. State [p_W, q_WB (w, x, y, z), nu]
    with nu = [v_B; w_B] at Bo."""

    def __init__(self, m, r_g, I_g, M_A_P, p_P, D_l_P, D_q_P, V, r_b, v_c, F_W, p_F, strip):
        self.M_RB = np.zeros((6, 6))
        self.M_RB[:3, :3] = m * np.eye(3)
        self.M_RB[:3, 3:] = -m * _S(r_g)
        self.M_RB[3:, :3] = m * _S(r_g)
        self.M_RB[3:, 3:] = I_g - m * _S(r_g) @ _S(r_g)  # parallel axes: I_o = I_g - m S(r)^2
        H = _H(p_P)
        self.H = H
        self.M_A = H.T @ M_A_P @ H
        self.M_inv = np.linalg.inv(self.M_RB + self.M_A)
        self.D_l_P, self.D_q_P = D_l_P, D_q_P
        self.r_g, self.r_b = np.asarray(r_g, float), np.asarray(r_b, float)
        self.W = np.array([0, 0, -m * G])
        self.B = np.array([0, 0, RHO * V * G])
        self.v_c, self.F_W, self.p_F = np.asarray(v_c, float), np.asarray(F_W, float), np.asarray(p_F, float)
        self.strip = strip  # (points k x 3, coefficients k, projector 3 x 3)
        self.loads = np.column_stack((self.W, self.B, self.F_W))
        self.arms = (self.r_g, self.r_b, self.p_F)

    def f(self, x):
        q, nu = x[3:7], x[7:]
        R = quat_to_rot(q)
        w = nu[3:]
        vc_B = R.T @ self.v_c
        nu_c = np.concatenate((vc_B, np.zeros(3)))
        nu_c_dot = np.concatenate((-_cross(w, vc_B), np.zeros(3)))
        nu_r = nu - nu_c
        # damping stated about P
        nu_P = self.H @ nu_r
        tau = -self.H.T @ (self.D_l_P @ nu_P + self.D_q_P * np.abs(nu_P) * nu_P)
        # strip drag at its points: f_k = -c_k |P v_k| P v_k, v_k = v_r + w x p_k
        pts, coeffs, P = self.strip
        vp = (nu_r[:3] + np.cross(w, pts)) @ P
        f = -(coeffs * np.sqrt((vp * vp).sum(axis=1)))[:, None] * vp
        tau[:3] += f.sum(axis=0)
        tau[3:] += np.cross(pts, f).sum(axis=0)
        # weight at G, buoyancy at CB, the applied world force at p_F
        fB = R.T @ self.loads  # 3 x 3: columns W, B, F in body components
        tau[:3] += fB.sum(axis=1)
        for k, arm in enumerate(self.arms):
            tau[3:] += _cross(arm, fB[:, k])
        rhs = tau - _C_skew(self.M_RB, nu) @ nu - _C_skew(self.M_A, nu_r) @ nu_r + self.M_A @ nu_c_dot
        nu_dot = self.M_inv @ rhs
        qw, qv = q[0], q[1:]
        q_dot = 0.5 * np.concatenate(([-qv @ w], qw * w + _cross(qv, w)))
        return np.concatenate((R @ nu[:3], q_dot, nu_dot))

    def simulate(self, x, T, h):
        for _ in range(int(round(T / h))):
            k1 = self.f(x)
            k2 = self.f(x + 0.5 * h * k1)
            k3 = self.f(x + 0.5 * h * k2)
            k4 = self.f(x + h * k3)
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        return x


def test_free_body_matches_an_independent_implementation_of_fossens_equations(rng):
    """Everything at once on one free body: CG off Bo, full inertia, full M_A stated about a
    point P off Bo, full linear and diagonal quadratic damping about P, strip drag, CB != CG
    with B != W, a constant current and a world force at a body point (given as an
    ExternallyAppliedSpatialForce). 10 s against RK4 on Fossen's equations: 1e-8."""
    m, r_g = 12.0, np.array([0.02, -0.01, -0.03])
    I_g = np.array([[0.3, 0.01, -0.02], [0.01, 0.4, 0.015], [-0.02, 0.015, 0.5]])
    V, r_b = 0.0125, np.array([0.01, 0.005, 0.04])
    p_P = np.array([0.05, 0.02, -0.01])
    M_A_P = fossen_added_mass(rng, [6, 9, 14, 0.2, 0.3, 0.25])
    D_l_P = spd(rng, 6, 0.5, 1.0) + 0.3 * np.triu(rng.normal(size=(6, 6)), 1)
    D_q_P = np.array([20.0, 30.0, 40.0, 1.0, 1.5, 2.0])
    v_c = np.array([0.2, -0.1, 0.05])
    F_W, p_F = np.array([3.0, -1.0, 2.0]), np.array([-0.2, 0.1, 0.05])
    strip = shapes.strip_drag([0.1, -0.1, 0.0], [0.4, 0.0, 0.1], 0.04, 1.1, RHO, points=4)
    body = HydroBody(
        "hull", volume=V, p_BoBc_B=r_b, p_BoBr_B=p_P, added_mass=M_A_P, linear_damping=D_l_P,
        quadratic_damping=D_q_P, drag_elements=[strip],
    )
    force = ExternallyAppliedSpatialForce()
    force.body_index = BodyIndex(1)  # the only body after the world
    force.p_BoBq_B = p_F
    force.F_Bq_W = SpatialForce(np.zeros(3), F_W)
    built = build(free_body_urdf(m, r_g, I_g), [body], current_W=v_c, spatial=[force])

    q0 = random_quaternion(rng)
    v0, w0 = np.array([0.4, -0.2, 0.3]), np.array([0.3, 0.5, -0.4])
    ref = FossenReference(m, r_g, I_g, M_A_P, p_P, D_l_P, D_q_P, V, r_b, v_c, F_W, p_F,
                          (strip.points_B, strip.coefficients, strip.projector))
    T = 10.0
    x_ref = ref.simulate(np.concatenate(([0.5, -0.3, 1.0], q0, v0, w0)), T, 5e-3)  # RK4 error ~1e-9
    run = Run(built, free_state(q0, [0.5, -0.3, 1.0], v0, w0), scheme="runge_kutta5", accuracy=1e-11, max_step=0.01)
    x = run.advance(T)
    R = quat_to_rot(x[:4])
    np.testing.assert_allclose(x[4:7], x_ref[:3], atol=1e-8)
    np.testing.assert_allclose(x[:4] * np.sign(x[0] * x_ref[3]), x_ref[3:7], atol=1e-8)
    np.testing.assert_allclose(R.T @ x[10:13], x_ref[7:10], atol=1e-8)
    np.testing.assert_allclose(R.T @ x[7:10], x_ref[10:13], atol=1e-8)
    assert np.linalg.norm(x_ref[:3] - [0.5, -0.3, 1.0]) > 0.5  # it did move


# ---------------------------------------------------------------- vehicle + arm: energy
def _arm_bodies(rng, link_added_mass_scale=1.0, neutral=True):
    """The hull with a full M_A stated off Bo and the links as strip-theory cylinders, drag off."""
    hull = HydroBody(
        "hull", volume=12.0 / RHO if neutral else 0.0, p_BoBc_B=[0.02, 0.0, -0.01], p_BoBr_B=[0.05, 0.01, 0.0],
        added_mass=fossen_added_mass(rng, [8, 14, 20, 0.3, 0.4, 0.35]),
    )
    links = []
    for k, m in enumerate(ARM["mass"]):
        link = shapes.cylinder(f"link{k + 1}", ARM["radius"], ARM["length"], RHO, drag_coefficient=0.0,
                               axial_drag_coefficient=0.0, p_BoC_B=[ARM["length"] / 2, 0, 0])
        link.volume = m / RHO if neutral else 0.0  # neutral: CB = CG at the centre
        link.added_mass = link.added_mass * link_added_mass_scale
        links.append(link)
    return [hull] + links


def _water_kinetic_energy(plant, context, bodies, v_c=np.zeros(3)):
    """0.5 v_r' M v_r + sum 0.5 nu_r' M_A nu_r, with M_A restated about Bo by this test's H."""
    v = plant.GetVelocities(context).copy()
    v_r = v.copy()
    v_r[3:6] -= v_c  # the floating base's world translational velocity
    energy = 0.5 * v_r @ plant.CalcMassMatrix(context) @ v_r
    for b in (b.validated() for b in bodies):
        body = plant.GetBodyByName(b.body)
        R = plant.EvalBodyPoseInWorld(context, body).rotation().matrix()
        V = plant.EvalBodySpatialVelocityInWorld(context, body)
        nu_r = np.concatenate((R.T @ (V.translational() - v_c), R.T @ V.rotational()))
        H = _H(b.p_BoBr_B)
        energy += 0.5 * nu_r @ (H.T @ b.added_mass @ H) @ nu_r
    return energy


@pytest.mark.parametrize("v_c", [np.zeros(3), np.array([0.3, -0.2, 0.1])])
def test_kinetic_energy_with_added_mass_of_vehicle_and_arm_is_conserved(rng, v_c):
    """Damping off, every body neutral with CB = CG: the kinetic energy of the motion
    relative to the water, rigid plus added, is conserved (in a current too)."""
    bodies = _arm_bodies(rng)
    built = build(vehicle_arm_urdf(), bodies, current_W=v_c)
    q0 = random_quaternion(rng)
    x0 = np.concatenate((q0, [0, 0, 0], [0.6, -0.4], [0.5, 0.3, -0.4, 0.2, 0.1, -0.3], [1.5, -1.2]))
    run = Run(built, x0, scheme="runge_kutta5", accuracy=1e-11)
    E0 = _water_kinetic_energy(run.plant, run.plant_context, bodies, v_c)
    x = run.advance(4.0)
    E1 = _water_kinetic_energy(run.plant, run.plant_context, bodies, v_c)
    assert abs(E1 - E0) < 3e-9 * E0
    assert np.linalg.norm(x[4:7]) > 0.3 and abs(x[7] - x0[7]) > 0.3  # vehicle and arm did move


# ---------------------------------------------------------------- vehicle + arm: a rigid equivalent
def test_added_mass_shaped_like_a_rigid_inertia_equals_a_heavier_plant(rng):
    """If each M_A is itself a rigid spatial inertia (mass a at a point c, inertia J_c),
    Fossen's C_A equals C_RB of that inertia, so in still water the vehicle-arm system must
    move exactly like the same plant with those inertias added to its bodies, which Drake
    integrates by its own articulated-body algorithm. Joint damping (URDF) and joint
    actuation must be seen by the solve too."""
    added = {}
    bodies = []
    for name, a, c in (("hull", 9.0, [0.05, -0.02, 0.03]), ("link1", 0.8, [0.14, 0.01, 0.0]), ("link2", 0.5, [0.16, 0.0, 0.01])):
        J_c = spd(rng, 3, 0.05, 0.01) * (a / 9.0 + 0.1)
        M_A = np.zeros((6, 6))
        M_A[:3, :3] = a * np.eye(3)
        M_A[3:, 3:] = J_c
        added[name] = (a, np.array(c), J_c)
        bodies.append(HydroBody(name, p_BoBr_B=c, added_mass=M_A))  # stated about its own centre
    urdf = vehicle_arm_urdf(damping=0.3, actuated=True)
    u = [0.4, -0.25]
    q0 = random_quaternion(rng)
    x0 = np.concatenate((q0, [0, 0, 0], [0.6, -0.4], [0.5, 0.3, -0.4, 0.2, 0.1, -0.3], [1.5, -1.2]))
    wet = Run(build(urdf, bodies, gravity=False, actuation=u), x0, scheme="runge_kutta5", accuracy=1e-11)

    builder = DiagramBuilder()
    heavy = builder.AddSystem(MultibodyPlant(0.0))
    Parser(heavy).AddModelsFromString(urdf, "urdf")
    heavy.mutable_gravity_field().set_gravity_vector([0.0, 0.0, 0.0])
    heavy.Finalize()
    builder.Connect(builder.AddSystem(ConstantVectorSource(np.array(u))).get_output_port(), heavy.get_actuation_input_port())
    dry = Run((builder.Build(), heavy, None), None, scheme="runge_kutta5", accuracy=1e-11)
    from pydrake.multibody.tree import SpatialInertia, UnitInertia

    for name, (a, c, J_c) in added.items():
        body = heavy.GetBodyByName(name)
        M0 = body.default_spatial_inertia()
        m0, c0 = M0.get_mass(), M0.get_com()
        I_o = M0.CalcRotationalInertia().CopyToFullMatrix3() + J_c - a * _S(c) @ _S(c)
        m = m0 + a
        G_o = I_o / m
        body.SetSpatialInertiaInBodyFrame(
            dry.plant_context,
            SpatialInertia(m, (m0 * c0 + a * c) / m, UnitInertia(G_o[0, 0], G_o[1, 1], G_o[2, 2], G_o[0, 1], G_o[0, 2], G_o[1, 2])),
        )
    heavy.SetPositionsAndVelocities(dry.plant_context, x0)
    dry.simulator.Initialize()
    np.testing.assert_allclose(wet.vdot(), dry.vdot(), atol=1e-11)
    np.testing.assert_allclose(wet.advance(3.0), dry.advance(3.0), atol=1e-8)


# ---------------------------------------------------------------- 10x added mass
def test_stable_and_exact_at_ten_times_the_rigid_mass():
    """M_A = 10 m in surge (and 10x the link masses on the arm): the default RK3 step stays
    bounded and exact. The lagged schemes of Gazebo / UUV Simulator diverge here."""
    m, F = 10.0, 5.0
    body = HydroBody("hull", added_mass=[10 * m, 0.5 * m, 0.5 * m, 0.02, 0.02, 0.02])
    built = build(free_body_urdf(m, inertia=np.eye(3) * 0.1), [body], gravity=False)
    yaw = 0.8
    q = [math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)]
    R = quat_to_rot(np.array(q))
    # a body-x push, through the CG: straight line at F / (m + 10 m)
    builder_force = np.concatenate((np.zeros(3), R @ [F, 0, 0]))
    run = Run(build(free_body_urdf(m, inertia=np.eye(3) * 0.1), [body], gravity=False, forces=builder_force),
              free_state(q, [0, 0, 0], [0, 0, 0], [0, 0, 0]))
    x = run.advance(10.0)
    np.testing.assert_allclose(R.T @ x[10:13], [F * 10.0 / (11 * m), 0, 0], rtol=1e-9, atol=1e-12)
    # tumbling, no forces: bounded, energy kept to the integrator's accuracy
    run = Run(built, free_state(q, [0, 0, 0], [0.5, 0.3, -0.2], [0.4, -0.6, 0.9]))
    E = lambda r: _water_kinetic_energy(r.plant, r.plant_context, [body])
    E0 = E(run)
    run.advance(10.0)
    assert abs(E(run) - E0) < 1e-3 * E0


def test_stable_with_arm_links_at_ten_times_their_mass(rng):
    bodies = _arm_bodies(rng, neutral=False)
    for k, link in enumerate(bodies[1:]):
        link.added_mass = link.added_mass * (10 * ARM["mass"][k] / link.added_mass[1, 1])
    x0 = np.concatenate((random_quaternion(rng), [0, 0, 0], [0.6, -0.4], [0.5, 0.3, -0.4, 0.2, 0.1, -0.3], [1.5, -1.2]))
    run = Run(build(vehicle_arm_urdf(), bodies, gravity=False), x0)
    E0 = _water_kinetic_energy(run.plant, run.plant_context, bodies)
    x = run.advance(10.0)
    assert np.isfinite(x).all()
    assert abs(_water_kinetic_energy(run.plant, run.plant_context, bodies) - E0) < 1e-3 * E0


# ---------------------------------------------------------------- strip theory
def test_strip_drag_of_a_link_turning_about_its_end_is_the_closed_form_integral(rng):
    """A link of length L turning at w about one end feels the cross-flow drag
    int_0^L 0.5 rho Cd D (w s)^2 ds = 0.5 rho Cd D w^2 L^3 / 3 and the moment
    0.5 rho Cd D w^2 L^4 / 4 about that end, whatever it does along its axis; the axial
    end-face drag sees only the axial velocity relative to the current."""
    L, radius, Cd, Cd_ax = 0.4, 0.025, 1.1, 0.8
    D = 2 * radius
    link = shapes.cylinder("hull", radius, L, RHO, drag_coefficient=Cd, axial_drag_coefficient=Cd_ax,
                           p_BoC_B=[L / 2, 0, 0], points=3)
    link.added_mass = np.zeros((6, 6))
    link.volume = 0.0
    v_c = np.array([0.1, 0.0, 0.0])  # along the link's axis at the orientation below
    built = build(free_body_urdf(1.0), [link], gravity=False, current_W=v_c)
    omega, u_axial = 2.0, 0.5
    q = random_quaternion(rng)
    R = quat_to_rot(q)
    v_c_world = R @ [0.1, 0, 0]
    built = build(free_body_urdf(1.0), [link], gravity=False, current_W=v_c_world)
    run = Run(built, free_state(q, [0, 0, 0], [u_axial, 0, 0], [0, 0, omega]))
    tau = built[2].drag.get_output_port().Eval(built[2].drag.GetMyContextFromRoot(run.context))
    force_B, moment_B = R.T @ tau[3:], R.T @ tau[:3]
    F = 0.5 * RHO * Cd * D * omega**2 * L**3 / 3
    N = 0.5 * RHO * Cd * D * omega**2 * L**4 / 4
    u_r = u_axial - 0.1
    axial = -0.5 * RHO * Cd_ax * math.pi * radius**2 * abs(u_r) * u_r
    np.testing.assert_allclose(force_B, [axial, -F, 0.0], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(moment_B, [0.0, 0.0, -N], rtol=1e-12, atol=1e-12)


# ---------------------------------------------------------------- coefficients from shapes
LAMB_PROLATE = [  # a / b, k1, k2, k' (Lamb 1918, ARC R&M 623; his hand-computed 3 digits agree to 0.0025)
    (1.50, 0.305, 0.621, 0.094), (2.00, 0.209, 0.702, 0.240), (2.99, 0.122, 0.803, 0.465),
    (3.99, 0.082, 0.860, 0.608), (4.99, 0.059, 0.895, 0.701), (6.01, 0.045, 0.918, 0.764),
    (8.01, 0.029, 0.945, 0.840), (9.97, 0.021, 0.960, 0.883),
]


@pytest.mark.parametrize("ratio,k1,k2,kr", LAMB_PROLATE)
def test_prolate_spheroid_added_mass_matches_lambs_table_and_closed_form(ratio, k1, k2, kr):
    a, b = ratio, 1.0
    body = shapes.prolate_spheroid("hull", 2 * a, 2 * b, rho=1.0).validated()
    m_d = 4.0 / 3.0 * math.pi * a * b * b
    I_d = m_d * (a * a + b * b) / 5
    M = body.added_mass
    assert body.volume == pytest.approx(m_d)
    np.testing.assert_allclose([M[0, 0] / m_d, M[1, 1] / m_d, M[2, 2] / m_d], [k1, k2, k2], atol=2.5e-3)
    np.testing.assert_allclose([M[4, 4] / I_d, M[5, 5] / I_d], [kr, kr], atol=2.5e-3)
    assert M[3, 3] == 0.0
    # the closed form for the prolate spheroid (Lamb 1918; as in Fossen 2021, ch. 8), written here
    e = math.sqrt(1 - (b / a) ** 2)
    L = math.log((1 + e) / (1 - e))
    alpha0 = 2 * (1 - e * e) / e**3 * (0.5 * L - e)
    beta0 = 1 / e**2 - (1 - e * e) / (2 * e**3) * L
    closed = [alpha0 / (2 - alpha0), beta0 / (2 - beta0),
              e**4 * (beta0 - alpha0) / ((2 - e * e) * (2 * e * e - (2 - e * e) * (beta0 - alpha0)))]
    np.testing.assert_allclose([M[0, 0] / m_d, M[1, 1] / m_d, M[5, 5] / I_d], closed, rtol=1e-10)


def test_sphere_disc_and_cylinder_coefficients():
    r = 0.3
    s = shapes.sphere("b", r, RHO).validated()
    V = 4 / 3 * math.pi * r**3
    np.testing.assert_allclose(np.diag(s.added_mass), [RHO * V / 2] * 3 + [0] * 3, rtol=1e-14)
    # a thin disc (radius R, normal x): 8/3 rho R^3 along the normal, 16/45 rho R^5 about a diameter
    R = 0.5
    disc = shapes.ellipsoid("d", (1e-6 * R, R, R), RHO).validated().added_mass
    assert disc[0, 0] == pytest.approx(8 / 3 * RHO * R**3, rel=1e-5)
    assert disc[4, 4] == pytest.approx(16 / 45 * RHO * R**5, rel=1e-5)
    # a cylinder along y: strip-theory transverse added mass pi rho r^2 L on x and z
    c = shapes.cylinder("c", 0.02, 0.5, RHO, axis_B=[0, 1, 0], p_BoC_B=[0, 0.25, 0]).validated()
    M = shift_matrix(c.added_mass, c.p_BoBr_B)  # about Bo, the cylinder's end
    t = math.pi * RHO * 0.02**2
    assert M[0, 0] == pytest.approx(t * 0.5) and M[2, 2] == pytest.approx(t * 0.5)
    assert M[1, 1] < 0.05 * M[0, 0]  # axial: small
    assert M[3, 3] == pytest.approx(t * 0.5**3 / 3)  # pi rho r^2 int_0^L s^2 ds about the end (x axis)
    assert c.volume == pytest.approx(t / RHO * 0.5)


def test_combined_shapes_add_volumes_at_the_centroid():
    a = shapes.sphere("b", 0.1, RHO, p_BoC_B=[0.2, 0, 0])
    b = shapes.box("b", (0.2, 0.1, 0.1), RHO, p_BoC_B=[-0.1, 0, 0.05])
    c = shapes.combine("b", [a, b]).validated()
    Va, Vb = 4 / 3 * math.pi * 0.1**3, 0.002
    assert c.volume == pytest.approx(Va + Vb)
    np.testing.assert_allclose(c.p_BoBc_B, (Va * np.array([0.2, 0, 0]) + Vb * np.array([-0.1, 0, 0.05])) / (Va + Vb))
    np.testing.assert_allclose(c.added_mass, shift_matrix(a.added_mass, [0.2, 0, 0]) + shift_matrix(b.validated().added_mass, [-0.1, 0, 0.05]))
    assert len(c.drag_elements) == 4


def test_bad_parameters_are_named():
    with pytest.raises(ValueError, match="added_mass must be symmetric"):
        HydroBody("hull", added_mass=np.triu(np.ones((6, 6)))).validated()
    with pytest.raises(ValueError, match="quadratic_damping must have 6 entries"):
        HydroBody("hull", quadratic_damping=[1, 2]).validated()
    with pytest.raises(ValueError, match="volume must be a finite"):
        HydroBody("hull", volume=float("nan")).validated()
    with pytest.raises(ValueError, match="body 'hul' is not in the plant"):
        build(free_body_urdf(1.0), [HydroBody("hul", volume=0.001)])
    with pytest.raises(ValueError, match="projector"):
        DragElement(np.zeros((1, 3)), [1.0], np.ones((3, 3))).validated()


# ---------------------------------------------------------------- the fused fast path
def test_fused_water_equals_the_three_systems(rng):
    """Vehicle + arm with everything: buoyancy off the CG, full added mass, damping, strip
    drag, an accelerating current, URDF joint damping, actuation and a spatial force: the
    plant's accelerations with WaterFused equal those with Buoyancy + Drag + AddedMass."""
    bodies = _arm_bodies(rng)
    bodies[0].linear_damping = np.diag([10.0, 12.0, 14.0, 1.0, 1.0, 1.0])
    bodies[0].quadratic_damping = np.array([40.0, 50.0, 60.0, 2.0, 2.0, 2.0])
    bodies[0].p_BoBc_B = np.array([0.0, 0.01, 0.03])
    for k in (1, 2):
        bodies[k].drag_elements = shapes.cylinder("x", ARM["radius"], ARM["length"], RHO, p_BoC_B=[ARM["length"] / 2, 0, 0]).drag_elements
    force = ExternallyAppliedSpatialForce()
    force.body_index = BodyIndex(2)
    force.p_BoBq_B = np.array([0.1, 0.02, 0.0])
    force.F_Bq_W = SpatialForce([0.1, -0.2, 0.05], [1.0, 2.0, -0.5])
    kwargs = dict(forces=np.linspace(-1, 1, 8), spatial=[force], actuation=[0.3, -0.2],
                  current_W=[0.3, -0.2, 0.1], current_acceleration_W=[0.05, 0.1, -0.02])
    urdf = vehicle_arm_urdf(damping=0.2, actuated=True)
    separate = build(urdf, bodies, **kwargs)
    fused = build(urdf, bodies, fused=True, **kwargs)
    assert separate[2].drag is not None and fused[2].drag is None
    for _ in range(3):
        x0 = np.concatenate((random_quaternion(rng), rng.normal(size=5), rng.normal(size=8)))
        np.testing.assert_allclose(Run(fused, x0).vdot(), Run(separate, x0).vdot(), rtol=1e-12, atol=1e-12)


def test_spatial_forces_read_in_python_or_by_the_plant_agree(rng):
    """AddedMass takes the spatial forces either through the plant's own dynamics on its
    private context (no collision geometry) or by reading them in Python (body-frame
    wrenches on the bodies it covers, MultibodyForces for the others): same accelerations."""
    bodies = _arm_bodies(rng)
    bodies[2].added_mass = np.zeros((6, 6))  # link2 not covered by the added-mass Jacobians
    forces = []
    for body, p, F in ((1, [0.1, 0.02, 0.0], [0.1, -0.2, 0.05, 1.0, 2.0, -0.5]), (1, [-0.2, 0.0, 0.1], [0, 0, 0, 0.5, 0, 1.0]),
                       (3, [0.2, 0.0, 0.01], [0.02, 0.0, 0.0, 0.0, -0.3, 0.4])):
        force = ExternallyAppliedSpatialForce()
        force.body_index = BodyIndex(body)
        force.p_BoBq_B = np.array(p)
        force.F_Bq_W = SpatialForce(F[:3], F[3:])
        forces.append(force)
    built = build(vehicle_arm_urdf(), bodies, spatial=forces, current_W=[0.1, 0.0, 0.0])
    x0 = np.concatenate((random_quaternion(rng), rng.normal(size=5), rng.normal(size=8)))
    run = Run(built, x0)
    added = built[2].added_mass
    assert added._spatial_by_plant
    by_plant = run.vdot()
    added._spatial_by_plant = False
    run.plant.SetPositionsAndVelocities(run.plant_context, x0)  # same state, caches invalidated
    np.testing.assert_allclose(run.vdot(), by_plant, rtol=1e-12, atol=1e-12)
    assert np.abs(by_plant - Run(build(vehicle_arm_urdf(), bodies, current_W=[0.1, 0.0, 0.0]), x0).vdot()).max() > 0.1
