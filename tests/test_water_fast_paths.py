"""The water systems' speed-ups keep their results: one set of kinematics shared by Drag and
AddedMass (memoized on the exact inputs), the floating base's bias acceleration skipped as
zero, the bodies with added mass ordered first, the direct LAPACK solve, buoyancy from the
shared Jacobian (buoyancy.JacobianBuoyancy) instead of point masses on a private context.

Each is compared with what it replaces, computed here: Drake's own per-body calls, systems
with private kinematics, np.linalg.solve.
"""

import numpy as np
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import JacobianWrtVariable
from test_water_3d import _arm_bodies, random_quaternion, shapes, vehicle_arm_urdf, yaw_joint_urdf

from auvms_drake.water import AddedMass, Buoyancy, Drag
from auvms_drake.water.buoyancy import DisplacedWater, JacobianBuoyancy
from auvms_drake.water.body import HydroBody
from auvms_drake.water.kinematics import BodyKinematics, resolve_bodies, water_body_order
from auvms_drake.water.stacked import solve


def plant_of(urdf):
    plant = MultibodyPlant(0.0)
    Parser(plant).AddModelsFromString(urdf, "urdf")
    plant.Finalize()
    return plant


def arm_bodies_with_drag(rng):
    bodies = _arm_bodies(rng)
    bodies[0].linear_damping = np.diag([10.0, 12.0, 14.0, 1.0, 1.0, 1.0])
    bodies[0].quadratic_damping = np.array([40.0, 50.0, 60.0, 2.0, 2.0, 2.0])
    bodies[2].added_mass = np.zeros((6, 6))  # link2: drag only, so the orders differ
    bodies[2].drag_elements = shapes.cylinder("x", 0.03, 0.3, 1000.0, p_BoC_B=[0.15, 0, 0]).drag_elements
    return [bodies[2], bodies[0], bodies[1]]  # a body without added mass first


def random_state(rng, plant):
    return np.concatenate((random_quaternion(rng), rng.normal(size=plant.num_positions() - 4), rng.normal(size=plant.num_velocities())))


def test_shared_kinematics_equal_private_ones_whatever_the_order_of_evaluation(rng):
    """Drag and AddedMass on one BodyKinematics, evaluated interleaved at changing states and
    currents (each change alone), against a new system with kinematics of its own for every
    evaluation (nothing remembered)."""
    plant = plant_of(vehicle_arm_urdf())
    bodies = arm_bodies_with_drag(rng)
    order = water_body_order(resolve_bodies(plant, bodies))
    assert [b.body for b, _ in order] == ["hull", "link1", "link2"]
    shared = BodyKinematics(plant, [body for _, body in order])
    kinds = {"drag": Drag, "added_mass": AddedMass}
    systems = {name: kind(plant, bodies, shared) for name, kind in kinds.items()}
    contexts = {name: s.CreateDefaultContext() for name, s in systems.items()}
    tau = rng.normal(size=plant.num_velocities())

    def evaluate(system, context, x, vc):
        if system.HasInputPort("applied_generalized_force"):
            system.GetInputPort("applied_generalized_force").FixValue(context, tau)
        system.GetInputPort("state").FixValue(context, x)
        system.GetInputPort("current_W").FixValue(context, vc)
        return system.get_output_port().Eval(context).copy()

    x1, x2 = random_state(rng, plant), random_state(rng, plant)
    c1, c2 = np.array([0.3, -0.2, 0.1]), np.array([0.0, 0.1, -0.3])
    for name, x, vc in [("drag", x1, c1), ("added_mass", x1, c1), ("added_mass", x1, c2), ("drag", x1, c2),
                        ("drag", x2, c2), ("added_mass", x1, c2), ("added_mass", x2, c1), ("drag", x2, c1)]:
        value = evaluate(systems[name], contexts[name], x, vc)
        fresh = kinds[name](plant, bodies)
        np.testing.assert_allclose(value, evaluate(fresh, fresh.CreateDefaultContext(), x, vc), rtol=1e-13, atol=1e-12, err_msg=name)
        assert np.abs(value).max() > 1e-3


def test_the_floating_base_bias_is_skipped_and_every_other_bias_is_drakes(rng):
    """Only the floating base is marked zero; the stacked bias equals Drake's per-body
    CalcBiasSpatialAcceleration at random states (a body on a joint is not skipped)."""
    for urdf, expected in ((vehicle_arm_urdf(), [True, False, False]), (yaw_joint_urdf(10.0, 1.0), [False])):
        plant = plant_of(urdf)
        bodies = [plant.GetBodyByName(n) for n in ("hull", "link1", "link2") if plant.HasBodyNamed(n)]
        kin = BodyKinematics(plant, bodies)
        assert kin._bias_zero == expected
        context = plant.CreateDefaultContext()
        W = plant.world_frame()
        for _ in range(3):
            x = rng.normal(size=plant.num_positions() + plant.num_velocities())
            if plant.num_positions() > plant.num_velocities():
                x[:4] /= np.linalg.norm(x[:4])
            kin.set_state(x)
            plant.SetPositionsAndVelocities(context, x)
            drake = np.concatenate([
                plant.CalcBiasSpatialAcceleration(context, JacobianWrtVariable.kV, b.body_frame(), np.zeros(3), W, b.body_frame()).get_coeffs()
                for b in bodies
            ])
            np.testing.assert_array_equal(kin.bias_accelerations(), drake)
            np.testing.assert_array_equal(kin.bias_accelerations(count=1), drake[:6])


def test_added_mass_refuses_kinematics_that_do_not_list_its_bodies_first(rng):
    plant = plant_of(vehicle_arm_urdf())
    bodies = arm_bodies_with_drag(rng)
    wrong = BodyKinematics(plant, [plant.GetBodyByName(n) for n in ("link2", "hull", "link1")])
    try:
        AddedMass(plant, bodies, wrong)
    except ValueError as error:
        assert "added mass first" in str(error)
    else:
        raise AssertionError("AddedMass accepted kinematics in the wrong order")
    Drag(plant, bodies, wrong)  # any order covering the drag bodies is fine
    try:
        Drag(plant, bodies, BodyKinematics(plant, [plant.GetBodyByName("hull")]))
    except ValueError as error:
        assert "does not cover" in str(error)
    else:
        raise AssertionError("Drag accepted kinematics without its bodies")


def test_the_direct_solve_equals_numpy_linalg_solve(rng):
    for n in (1, 5, 10, 16):
        A = rng.normal(size=(n, n)) + n * np.eye(n)
        b = rng.normal(size=n)
        np.testing.assert_array_equal(solve(A, b), np.linalg.solve(A, b))


def test_buoyancy_from_the_shared_jacobian_equals_the_point_masses_on_a_private_context(rng):
    """tau_B = J' P J (G f) on the kinematics Drag and AddedMass share, against Drake's gravity
    pass over point masses rho V at the centres of buoyancy (DisplacedWater, a context of its
    own), at random states, in still water and with an accelerating current (Froude-Krylov);
    every centre of buoyancy off its body origin, so the moments count. The memo is keyed on
    the state: evaluations interleaved with another state give the same values."""
    plant = plant_of(vehicle_arm_urdf())
    bodies = _arm_bodies(rng)
    for b, p in zip(bodies, ([0.02, -0.01, 0.03], [0.12, 0.01, -0.02], [0.2, -0.02, 0.01])):
        b.p_BoBc_B = np.array(p)
    shared = BodyKinematics(plant, [body for _, body in water_body_order(resolve_bodies(plant, bodies))])
    fast = JacobianBuoyancy(plant, shared, bodies)
    reference = DisplacedWater(plant, bodies)
    nq = plant.num_positions()
    states = [random_state(rng, plant) for _ in range(4)]
    for x in states + states[::-1]:
        for a_c in (None, np.zeros(3), np.array([0.3, -0.5, 0.2])):
            expected = reference.generalized_force(x[:nq], a_c)
            np.testing.assert_allclose(fast.generalized_force(x, a_c), expected, rtol=1e-12, atol=1e-12)
            assert np.abs(expected[:3]).max() > 1e-3  # a moment on the hull, not only a force
    # the system uses it on a floating base covering every body with volume ...
    assert Buoyancy(plant, bodies, kinematics=shared)._by_jacobian is not None
    # ... and falls back to the point masses without a floating base or without the bodies
    assert Buoyancy(plant, bodies)._by_jacobian is None
    partial = BodyKinematics(plant, [plant.GetBodyByName("hull")])
    assert Buoyancy(plant, bodies, kinematics=partial)._by_jacobian is None
    yaw = plant_of(yaw_joint_urdf(10.0, 1.0))
    hull = HydroBody("hull", volume=0.01, p_BoBc_B=[0.1, 0.0, 0.0])
    assert not JacobianBuoyancy.applies(yaw, BodyKinematics(yaw, [yaw.GetBodyByName("hull")]), [hull])
