"""The controller half of the paper's block diagram (Fig. 6), as one sub-diagram.

    sensors --> nominal task model --> mu, mu', Lambda, eta, J, N' tau_0
    desired trajectory --> fuzzy PID (proposed) | PID feedback (nl-pid, l-pid) --> S
    S, tau^_dis, model --> task-space control law --> tau_ct --> disturbance estimator
    tau_ct --> redundancy resolution --> body wrench (thrust allocator), joint torques

Every block is sampled: the Python blocks compute on demand from held states, and the
plant side holds the controller's outputs in C++ ZeroOrderHolds (body wrench, joint
torques), so the continuous integrator never calls Python controller code between
samples. The fused controller (fused_controller.py) keeps its outputs in discrete state
instead, and the plant is then built without those holds (`holds_its_outputs`).

Diagram `controller` (named after the law):
    input  q_measured (5), v_measured (5)
    output body_wrench_B (3), joint_torques (2)
    output diagnostics (6)   [tau_ct (2), S (2), tau^_dis (2)], for logging
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, Multiplexer

from auvms_drake.control.control_law import TaskSpaceControlLaw
from auvms_drake.control.controller_names import CONTROLLERS, OPEN_LOOP  # noqa: F401  (CONTROLLERS: the laws built here)
from auvms_drake.control.disturbance_estimator import DisturbanceEstimator
from auvms_drake.control.fuzzy_pid import FuzzyPID
from auvms_drake.control.pid import PIDFeedback
from auvms_drake.planar.redundancy import RedundancyResolution
from auvms_drake.scenario import Scenario
from auvms_drake.planar.task_model import NominalTaskModel
from auvms_drake.planar.task_space import NominalModel
from auvms_drake.control.trajectory import Trajectory
from auvms_drake.control.trajectory_source import DesiredTrajectory


@dataclasses.dataclass
class ControllerHandles:
    diagram: object
    model: NominalModel
    trajectory: Trajectory
    python_systems: list


def holds_its_outputs(scenario: Scenario, law: str) -> bool:
    """Whether make_controller(scenario, law, ...) gives a controller whose outputs are
    discrete state (fused): the plant side then needs no holds on them."""
    return law in CONTROLLERS and scenario.controller.implementation == "fused"


def initial_estimate(scenario: Scenario) -> np.ndarray:
    """The estimator's random initial value (PAPER.md section 5), drawn from the seed."""
    r = scenario.controller.estimator.initial_range
    return np.random.default_rng([scenario.seed, 22]).uniform(-r, r, 2)


def assemble_controller(b: DiagramBuilder, law: str, c, h: float, task, split, reference, tau_dis_0):
    """Wires one law's controller sub-diagram around a task model and a force split, for a
    task of any dimension m (the size of task's `mu` port) and any plant.

    b: a fresh DiagramBuilder holding `task` (ports q_measured, v_measured -> mu, mu_dot,
    task_inertia, task_bias, jacobian, null_space_force: planar NominalTaskModel or the
    general control.plant_task_model.PlantTaskModel) and `split` (tau_ct, jacobian,
    null_space_force, q_measured -> body_wrench_B, joint_torques: RedundancyResolution or
    GeneralizedForceSplit). reference: the DesiredTrajectory system (mu_desired, 3 m).
    c: the controller branch (Kc, Lambda, Gamma, fuzzy, nlpid, lpid, estimator: per-axis
    lists of m). h: the control period. tau_dis_0: the estimator's initial value (m).
    Returns (diagram, the Python systems in it)."""
    m = task.GetOutputPort("mu").size()
    b.AddSystem(reference)
    reference.set_name("desired_trajectory")
    if law == "proposed":
        feedback = b.AddSystem(FuzzyPID(c.fuzzy, h))
        feedback.set_name("fuzzy_pid")
    else:
        feedback = b.AddSystem(PIDFeedback(c.nlpid if law == "nl-pid" else c.lpid, h))
        feedback.set_name("pid_feedback")
    control_law = b.AddSystem(TaskSpaceControlLaw(law, c.Kc, c.Lambda))
    control_law.set_name(f"control_law_{law.replace('-', '_')}")

    def connect(src, src_port, dst, dst_port):
        b.Connect(src.GetOutputPort(src_port), dst.GetInputPort(dst_port))

    for dst in (feedback, control_law):
        connect(reference, "mu_desired", dst, "mu_desired")
        connect(task, "mu", dst, "mu")
        connect(task, "mu_dot", dst, "mu_dot")
    feedback_port = feedback.get_output_port(0)
    b.Connect(feedback_port, control_law.GetInputPort("feedback"))
    connect(task, "task_inertia", control_law, "task_inertia")
    connect(task, "task_bias", control_law, "task_bias")

    estimator = None
    if c.estimator.enabled:
        estimator = b.AddSystem(DisturbanceEstimator(c.estimator, c.Gamma, h, tau_dis_0))
        estimator.set_name("disturbance_estimator")
        connect(control_law, "tau_ct", estimator, "tau_ct")
        connect(task, "mu_dot", estimator, "mu_dot")
        b.Connect(feedback_port, estimator.GetInputPort("feedback"))
        connect(task, "task_inertia", estimator, "task_inertia")
        connect(task, "task_bias", estimator, "task_bias")
        tau_dis = estimator.GetOutputPort("tau_dis_hat")
    else:
        zero = b.AddSystem(ConstantVectorSource(np.zeros(m)))
        zero.set_name("no_disturbance_estimate")
        tau_dis = zero.get_output_port()
    b.Connect(tau_dis, control_law.GetInputPort("tau_dis_hat"))

    connect(control_law, "tau_ct", split, "tau_ct")
    connect(task, "jacobian", split, "jacobian")
    connect(task, "null_space_force", split, "null_space_force")

    diagnostics = b.AddSystem(Multiplexer([m, m, m]))
    diagnostics.set_name("diagnostics")
    b.Connect(control_law.GetOutputPort("tau_ct"), diagnostics.get_input_port(0))
    b.Connect(feedback_port, diagnostics.get_input_port(1))
    b.Connect(tau_dis, diagnostics.get_input_port(2))

    q_in = b.ExportInput(task.GetInputPort("q_measured"), "q_measured")
    b.ConnectInput(q_in, split.GetInputPort("q_measured"))
    b.ExportInput(task.GetInputPort("v_measured"), "v_measured")
    b.ExportOutput(split.GetOutputPort("body_wrench_B"), "body_wrench_B")
    b.ExportOutput(split.GetOutputPort("joint_torques"), "joint_torques")
    b.ExportOutput(diagnostics.get_output_port(), "diagnostics")
    diagram = b.Build()
    diagram.set_name(f"controller_{law.replace('-', '_')}")
    python = [s for s in (reference, task, feedback, control_law, estimator, split) if s is not None]
    return diagram, python


def _general_planar_blocks(scenario: Scenario, params):
    """(task model, force split) of the general path (any AUVMS: control/plant_task_model.py,
    control/force_split.py) for the planar model: the nominal model is a second plant parsed
    from the planar URDF, with the planar water as water.HydroBody (planar/general_water.py)
    and the joint friction, scaled by the scenario's uncertainty. Tested equal to the hand
    path (NominalTaskModel, RedundancyResolution) to 1e-9 per sample
    (tests/test_general_task_model.py) and over the paper run (tests/test_planar_general_controller.py)."""
    from auvms_drake.control.force_split import GeneralizedForceSplit
    from auvms_drake.control.general_task import GeneralTaskModel
    from auvms_drake.control.nominal_plant import JointFrictionModel, NominalPlant, add_planar_auvms
    from auvms_drake.control.plant_task_model import PlantTaskModel
    from auvms_drake.control.posture import Posture
    from auvms_drake.control.task_kinematics import EndEffectorTask
    from auvms_drake.planar.general_water import planar_hydro_bodies

    c, ns, init = scenario.controller, scenario.controller.null_space, scenario.initial
    if c.uncertainty_factors:
        raise ValueError(
            "controller.task_model = general takes the uncertainty as one factor (controller.uncertainty); "
            f"controller.uncertainty_factors = {dict(c.uncertainty_factors)} names the planar model's parameters"
        )
    bodies = planar_hydro_bodies(scenario.drag, scenario.added_mass, params)
    friction = JointFrictionModel.from_config(["th1", "th2"], scenario.joint_friction)
    nominal = NominalPlant(add_planar_auvms, bodies, factor=c.uncertainty, joint_friction=friction)
    posture = Posture(nominal.plant, [0.0, 0.0, init.psi, init.th1, init.th2], ns.kp, ns.kd, ns.ki, ns.integral_limit)
    model = GeneralTaskModel(nominal, EndEffectorTask(nominal.plant, "end_effector", axes="xy"), posture)
    return PlantTaskModel(model, scenario.control_period), GeneralizedForceSplit(nominal.plant, 2)


def make_controller(scenario: Scenario, law: str, params) -> ControllerHandles:
    """The controller sub-diagram for law 'proposed', 'nl-pid' or 'l-pid'."""
    if law not in CONTROLLERS:
        raise ValueError(f"unknown controller '{law}'; use one of {', '.join(CONTROLLERS)} or none")
    c = scenario.controller
    h = scenario.control_period
    model = NominalModel.from_plant(
        params, scenario.drag, scenario.added_mass, scenario.joint_friction, c.uncertainty, c.uncertainty_factors
    )
    trajectory = Trajectory(c.trajectory)
    if c.implementation == "fused":
        from auvms_drake.planar.fused_controller import FusedController

        fused = FusedController(law, model, trajectory, scenario, initial_estimate(scenario))
        fused.set_name(f"controller_{law.replace('-', '_')}_fused")
        return ControllerHandles(fused, model, trajectory, [fused])
    init = scenario.initial
    b = DiagramBuilder()
    ns = c.null_space
    if c.task_model == "general":
        task, redundancy = _general_planar_blocks(scenario, params)
        b.AddSystem(task)
        b.AddSystem(redundancy)
    else:
        task = b.AddSystem(
            NominalTaskModel(model, [init.psi, init.th1, init.th2], ns.kp, ns.kd, ns.ki, ns.integral_limit, h)
        )
        redundancy = b.AddSystem(RedundancyResolution())
    task.set_name("nominal_task_model")
    redundancy.set_name("redundancy_resolution")
    diagram, python = assemble_controller(b, law, c, h, task, redundancy, DesiredTrajectory(trajectory), initial_estimate(scenario))
    return ControllerHandles(diagram, model, trajectory, python)
