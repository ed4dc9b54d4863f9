"""Loading the shipped BlueROV2 Heavy + arm model, its default configuration, its trim.

    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=0.0)
    add_bluerov2_heavy_alpha(plant); plant.Finalize()

The model (models/bluerov2_heavy_alpha.urdf) is found through models/package.xml
(`package://auvms_drake/...`). Frames and numbers: auvms_drake/vehicle/bluerov2_heavy.py.
"""

from __future__ import annotations

import pathlib

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import Parser
from pydrake.multibody.tree import BodyIndex

from auvms_drake.vehicles import bluerov2_heavy as rov

MODELS_DIR = pathlib.Path(__file__).resolve().parents[2] / "models"


def add_bluerov2_heavy_alpha(plant):
    """Parses the model into `plant` (not yet finalized); returns its model instance."""
    package_xml = MODELS_DIR / "package.xml"
    if not package_xml.is_file():
        raise FileNotFoundError(
            f"model package not found at {package_xml}; install auvms-drake from its source tree (pip install -e .)"
        )
    parser = Parser(plant)
    parser.package_map().AddPackageXml(str(package_xml))
    (instance,) = parser.AddModels(url=rov.MODEL_URL)
    return instance


def default_positions(plant, arm_positions=rov.DEFAULT_ARM_POSITIONS, p_WBo=(0.0, 0.0, 0.0)):
    """q (nq) with the vehicle level at p_WBo and the arm at `arm_positions` (E, D, C, B)."""
    context = plant.CreateDefaultContext()
    vehicle = plant.GetBodyByName(rov.VEHICLE_BODY)
    plant.SetFreeBodyPose(context, vehicle, RigidTransform(np.asarray(p_WBo, dtype=float)))
    for name, angle in zip(rov.ARM_JOINTS, arm_positions):
        plant.GetJointByName(name).set_angle(context, float(angle))
    return plant.GetPositions(context)


def level_trim(plant, q, bodies, rho=rov.WATER_DENSITY, g=None, vehicle_body=rov.VEHICLE_BODY):
    """(volume m^3, p_BoT_B) of a massless float on the vehicle that makes the system
    neutral (buoyancy = weight) and free of roll/pitch moment about Bo at configuration q
    with the vehicle level ([8.5]). `bodies`: the water.HydroBody list without the float;
    `vehicle_body`: the body that carries the float (its frame B).

    Gravity and buoyancy are vertical in W; with B level they are along -z_B/+z_B, so the
    moment of a vertical force F at p_BoX_B about Bo is (y F, -x F, 0) and the float at
    (x_t, y_t, 0) cancels sum (x_i F_i, y_i F_i) when x_t = -sum x_i F_i / F_t.
    """
    g = -plant.gravity_field().gravity_vector()[2] if g is None else float(g)
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    frame_B = plant.GetBodyByName(vehicle_body).body_frame()
    forces = []  # (p_BoX_B, vertical force)
    for i in range(plant.num_bodies()):
        body = plant.get_body(BodyIndex(i))
        m = body.default_mass()
        if m > 0:
            p = plant.CalcPointsPositions(context, body.body_frame(), body.default_com().reshape(3, 1), frame_B)
            forces.append((p[:, 0], -m * g))
    for hb in bodies:
        body = plant.GetBodyByName(hb.body)
        p = plant.CalcPointsPositions(context, body.body_frame(), np.asarray(hb.p_BoBc_B, dtype=float).reshape(3, 1), frame_B)
        forces.append((p[:, 0], rho * g * hb.volume))
    net = sum(F for _, F in forces)
    if net >= 0:
        raise ValueError(f"the system is already buoyant by {net:.3f} N; a float cannot trim it")
    F_t = -net
    x_t = -sum(p[0] * F for p, F in forces) / F_t
    y_t = -sum(p[1] * F for p, F in forces) / F_t
    return F_t / (rho * g), np.array([x_t, y_t, 0.0])


def hold_torques(plant, q, bodies, rho):
    """Joint torques cancelling gravity + buoyancy on the arm joints at q (vehicle fixed).

    Gravity from the plant; buoyancy as rho V g upward at each body's centre of buoyancy,
    mapped through the translational Jacobian of that point (J' F)."""
    from pydrake.multibody.tree import JacobianWrtVariable

    ctx = plant.CreateDefaultContext()
    plant.SetPositions(ctx, q)
    tau = plant.CalcGravityGeneralizedForces(ctx)
    g = -plant.gravity_field().gravity_vector()
    world = plant.world_frame()
    for b in bodies:
        frame = plant.GetBodyByName(b.body).body_frame()
        J = plant.CalcJacobianTranslationalVelocity(ctx, JacobianWrtVariable.kV, frame, np.asarray(b.p_BoBc_B, dtype=float), world, world)
        tau = tau + J.T @ (rho * b.volume * g)
    # The actuation matrix B (nv x 4) selects the arm joints: B u = -tau on them.
    return -(plant.MakeActuationMatrix().T @ tau)
