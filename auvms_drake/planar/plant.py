"""The AUVMS as a MultibodyPlant loaded from models/auvms_planar.urdf."""

from __future__ import annotations

import pathlib

import numpy as np
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph

from auvms_drake.planar.kinematics import RigidBodyParams, forward_kinematics

MODELS_DIR = pathlib.Path(__file__).resolve().parents[2] / "models"
MODEL_URL = "package://auvms_drake/auvms_planar.urdf"
JOINT_NAMES = ("x", "y", "psi", "th1", "th2")


def add_auvms_plant(builder):
    """Adds the continuous-time plant (and its SceneGraph); returns (plant, scene_graph).

    Continuous time because the added-mass block needs the exact, same-instant sum of
    forces, and an error-controlled integrator then resolves every lag in the diagram.
    """
    package_xml = MODELS_DIR / "package.xml"
    if not package_xml.is_file():
        raise FileNotFoundError(
            f"model package not found at {package_xml}; install auvms-drake from its source tree (pip install -e .)"
        )
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=0.0)
    parser = Parser(plant)
    parser.package_map().AddPackageXml(str(package_xml))
    parser.AddModels(url=MODEL_URL)
    plant.Finalize()
    plant.set_name("auvms_plant")
    return plant, scene_graph


def rigid_body_params(plant) -> RigidBodyParams:
    """Reads the closed-form model's parameters back from the plant, so the URDF is the
    single source of the true inertial values."""

    def body(name):
        return plant.GetBodyByName(name)

    def izz(name):
        # URDF inertia is about the centre of mass; Drake stores it about the body origin.
        b = body(name)
        about_origin = b.default_rotational_inertia().get_moments()[2]
        return about_origin - b.default_mass() * float(np.sum(b.default_com()[:2] ** 2))

    def com_x(name):
        return body(name).default_com()[0]

    joint2 = plant.GetJointByName("th2").frame_on_parent().GetFixedPoseInBodyFrame().translation()[0]
    joint1 = plant.GetJointByName("th1").frame_on_parent().GetFixedPoseInBodyFrame().translation()[0]
    ee = plant.GetFrameByName("end_effector").GetFixedPoseInBodyFrame().translation()[0]
    # Plain floats: numpy scalars here would make every downstream scalar operation a
    # numpy ufunc call (~10x slower; measured with callgrind in the hydrodynamics block).
    values = dict(
        m=body("hull").default_mass(),
        Iz=izz("hull"),
        m1=body("link1").default_mass(),
        m2=body("link2").default_mass(),
        L1=joint2,
        L2=ee,
        Lv=joint1,
        Lc1=com_x("link1"),
        Lc2=com_x("link2"),
        Iz1=izz("link1"),
        Iz2=izz("link2"),
    )
    return RigidBodyParams(**{k: float(v) for k, v in values.items()})


def initial_configuration(cfg, params: RigidBodyParams) -> np.ndarray:
    """q0 with the end effector at cfg.end_effector_W and the given heading and joints."""
    q = np.array([0.0, 0.0, cfg.psi, cfg.th1, cfg.th2])
    offset = forward_kinematics(q, params)
    q[0] = cfg.end_effector_W[0] - offset[0]
    q[1] = cfg.end_effector_W[1] - offset[1]
    return q
