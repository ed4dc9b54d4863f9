"""The paper's controllers on a 3-D vehicle: the controller sub-diagram of a vehicle3d scenario.

    q_measured, v_measured (StateSensors)
        --> controller_<law>  (control/controllers.assemble_controller, the planar wiring)
              desired_trajectory   Trajectory3D from the tool's initial point p_WT(0) (task
                                   "position"), or HeldOrientation of it (task "pose": the
                                   tool's initial orientation R_WT(0) held)
              plant_task_model     PlantTaskModel(GeneralTaskModel(NominalPlant, EndEffectorTask, Posture))
              fuzzy_pid | pid_feedback, control_law_<law>, disturbance_estimator
              force_split          GeneralizedForceSplit
        --> body_wrench_B (6)   --> ZeroOrderHold --> Thrusters.wrench_B (allocation, limits, lag)
        --> joint_torques (na)  --> ZeroOrderHold --> joint effort limits --> plant / water actuation

`controller.implementation: fused` builds the same sample as one LeafSystem instead
(control/fused_general_controller.py, bit-identical outputs), whose outputs are discrete
state: vehicle/simulation.py then adds no holds (VehicleControl.holds_its_outputs).

The nominal model is a second MultibodyPlant parsed from the scenario's own model file, with
the uncertainty applied per category (control/nominal_plant.py) and the scenario's water
bodies (the trim float included: it is part of the vehicle as built) scaled the same way; it
knows neither the current nor the disturbance. Nothing here knows the vehicle: sizes come
from the plant and the scenario.
"""

from __future__ import annotations

import dataclasses as dc

import numpy as np
from pydrake.systems.framework import DiagramBuilder

from auvms_drake.control.controllers import assemble_controller
from auvms_drake.control.force_split import ForceSplitMap, GeneralizedForceSplit
from auvms_drake.control.fused_general_controller import FusedGeneralController
from auvms_drake.control.general_task import GeneralTaskModel
from auvms_drake.control.nominal_plant import NominalPlant
from auvms_drake.control.plant_task_model import PlantTaskModel
from auvms_drake.control.pose_reference import HeldOrientation
from auvms_drake.control.posture import Posture
from auvms_drake.control.task_kinematics import EndEffectorTask
from auvms_drake.control.trajectory3d import Trajectory3D
from auvms_drake.control.trajectory_source import DesiredTrajectory
from auvms_drake.scenario_io import ScenarioError
from auvms_drake.vehicle.scenario import TASK_AXES

TASK_DIMENSIONS = {task: len(axes) for task, axes in TASK_AXES.items()}


@dc.dataclass
class VehicleControl:
    """The controller sub-diagram and what reads its logs (as planar ControllerHandles)."""

    diagram: object
    model: GeneralTaskModel
    trajectory: Trajectory3D
    python_systems: list
    law: str
    m: int
    # Outputs in discrete state (the fused controller): the plant side needs no holds.
    holds_its_outputs: bool = False


def _fill(values, n, key):
    """A gain list for n coordinates: one value fills all, else exactly n (ScenarioError)."""
    values = [float(x) for x in values]
    if len(values) == 1:
        return values * n
    if len(values) != n:
        raise ScenarioError(f"scenario key '{key}' = {values}: expected 1 or {n} values (one per arm joint)")
    return values


def initial_estimate(scenario, m: int) -> np.ndarray:
    """The estimator's random initial value, uniform in +/- initial_range per axis, drawn
    from the scenario's seed (the planar rule, control/controllers.initial_estimate); the
    pose task's orientation axes then draw theirs in +/- orientation_initial_range (N m)."""
    e = scenario.controller.estimator
    rng = np.random.default_rng([scenario.seed, 22])
    force = rng.uniform(-e.initial_range, e.initial_range, min(m, 3))
    if m <= 3:
        return force
    return np.concatenate((force, rng.uniform(-e.orientation_initial_range, e.orientation_initial_range, m - 3)))


def tool_pose_W(plant, q, frame: str) -> np.ndarray:
    """X_WT (3 x 4: [R_WT | p_WT]) of the tool frame at positions q."""
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    return plant.GetFrameByName(frame).CalcPoseInWorld(context).GetAsMatrix34()


def tool_point_W(plant, q, frame: str) -> np.ndarray:
    """p_WT of the tool frame's origin at positions q."""
    return tool_pose_W(plant, q, frame)[:, 3].copy()


def make_vehicle_controller(scenario, law: str, add_model, bodies, q0) -> VehicleControl:
    """The controller sub-diagram (module docstring) for law 'proposed', 'nl-pid' or 'l-pid'.

    add_model: callable(plant) adding the scenario's model to an unfinalized plant; bodies:
    the simulated plant's water.HydroBody list (true values); q0: the initial positions (the
    posture to hold and the trajectory's start)."""
    c = scenario.controller
    if c.task not in TASK_DIMENSIONS:
        raise ScenarioError(f"scenario key 'controller.task' = {c.task!r}: use one of {', '.join(TASK_DIMENSIONS)}")
    m = TASK_DIMENSIONS[c.task]
    for key in ("Kc", "Lambda", "Gamma"):
        if len(getattr(c, key)) != m:
            raise ScenarioError(f"scenario key 'controller.{key}' = {getattr(c, key)}: the {c.task} task has {m} axes")
    try:
        nominal = NominalPlant(add_model, bodies, factor=c.uncertainty, factors=c.uncertainty_factors,
                               rho=scenario.water.density)
    except ValueError as e:
        raise ScenarioError(f"scenario key 'controller.uncertainty_factors': {e}") from None
    frame = scenario.model.tool_frame
    if not frame:
        raise ScenarioError("scenario key 'model.tool_frame' = '': a controller needs the tool frame it moves")
    # The path starts at the tool's initial point p_WT(0); the pose task holds its initial
    # orientation R_WT(0) (phi_W is measured from it).
    X_WT0 = tool_pose_W(nominal.plant, q0, frame)
    R_WD = X_WT0[:, :3] if m == 6 else None
    task = EndEffectorTask(nominal.plant, frame, axes="xyz", pose=m == 6, R_WD=R_WD)
    p = c.posture
    n_joints = nominal.nv - 6
    try:
        posture = Posture(
            nominal.plant, q0,
            kp=[*p.attitude_kp, *_fill(p.joint_kp, n_joints, "controller.posture.joint_kp")],
            kd=[*p.attitude_kd, *_fill(p.joint_kd, n_joints, "controller.posture.joint_kd")],
            ki=[*p.attitude_ki, *_fill(p.joint_ki, n_joints, "controller.posture.joint_ki")],
            integral_limit=p.integral_limit,
        )
    except ValueError as e:
        raise ScenarioError(f"scenario key 'controller.posture': {e}") from None
    model = GeneralTaskModel(nominal, task, posture)
    start = X_WT0[:, 3].copy()
    try:
        trajectory = Trajectory3D(c.trajectory, initial_point_W=start, key="controller.trajectory")
    except ValueError as e:
        raise ScenarioError(str(e)) from None
    if m == 6:
        trajectory = HeldOrientation(trajectory)

    if c.implementation == "fused":
        fused = FusedGeneralController(law, c, c.period, model,
                                       ForceSplitMap(nominal.plant, m, vehicle_body=scenario.model.vehicle_body),
                                       trajectory, initial_estimate(scenario, m))
        fused.set_name(f"controller_{law.replace('-', '_')}_fused")
        return VehicleControl(fused, model, trajectory, [fused], law, m, holds_its_outputs=True)

    b = DiagramBuilder()
    task_block = b.AddSystem(PlantTaskModel(model, c.period))
    task_block.set_name("plant_task_model")
    split = b.AddSystem(GeneralizedForceSplit(nominal.plant, m, vehicle_body=scenario.model.vehicle_body))
    split.set_name("force_split")
    diagram, python = assemble_controller(b, law, c, c.period, task_block, split, DesiredTrajectory(trajectory),
                                          initial_estimate(scenario, m))
    return VehicleControl(diagram, model, trajectory, python, law, m)


__all__ = ["make_vehicle_controller", "VehicleControl", "TASK_DIMENSIONS", "tool_point_W"]
