"""The top-level builder: the AUVMS plant with its environment, actuators and sensors.

Read top to bottom it is the plant half of the paper's block diagram (Fig. 6), eq. (1):

    M(q) q'' + C(q, q') q' + D(q, q') q' + G(q) + F(q, q') = tau + d

    body wrench -> thrusters (allocation, lag) ----+
    joint torques -> joint motors -----------------+
    external disturbance d ------------------------+--> sum of applied forces --+
    joint friction F ------------------------------+                            |
    ocean current --> hydrodynamics: drag D(nu_r) + added mass (M_A, C_A) <-----+
                                                          |  (+ applied forces)
                                                          v
                                                  MultibodyPlant (M, C, G from the URDF)
                                                          |  true state [q; v]
                                                          v
                                                       sensors --> q_measured, v_measured

Every block is its own module named for its effect; each can be switched off in the
scenario. The commands come from a controller (issue 3) or, for `--controller none`, from
constant sources holding `scenario.open_loop`.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import Adder, ConstantVectorSource, LogVectorOutput, ZeroOrderHold

from auvms_drake.planar.current import OceanCurrent
from auvms_drake.planar.disturbance import ExternalDisturbance, is_constant_world
from auvms_drake.planar.hydrodynamics import Hydrodynamics
from auvms_drake.planar.joint_friction import JointFriction
from auvms_drake.planar.kinematics import RigidBodyParams
from auvms_drake.planar.general_water import add_planar_water
from auvms_drake.planar.plant import add_auvms_plant, rigid_body_params
from auvms_drake.scenario import Scenario
from auvms_drake.planar.sensors import Sensors
from auvms_drake.planar.thrusters import ThrustGeneralizedForce, Thrusters
from auvms_drake.physics.joint_motors import JointMotors, joint_selection

# The arm's motor joints of models/auvms_planar.urdf (no actuators there: the torques enter
# as a generalized force, which the added-mass block sees).
ARM_JOINTS = ("th1", "th2")


@dataclasses.dataclass
class AuvmsPlantHandles:
    """What a caller needs from the built plant half: systems and the ports to wire."""

    plant: object
    scene_graph: object
    params: RigidBodyParams
    current: object
    thrusters: object  # the general thruster block: allocation, lag (vehicle/thrusters.py)
    allocator: object  # the same block (its saturation_scale output)
    joint_motors: object
    sensors: object
    hydrodynamics: object | None  # the Hydrodynamics block, or the general path's water.Water
    body_wrench_input: object  # (held, then) to the thrusters' allocation: body wrench [X, Y, N]_B (3)
    joint_torque_input: object  # JointMotors torque_command (2), limited (then held) inside
    python_systems: list


def add_auvms(builder: DiagramBuilder, scenario: Scenario, command_holds: bool = True) -> AuvmsPlantHandles:
    """Adds the plant and every physical effect; leaves the two command inputs open.

    command_holds=False leaves out the ZeroOrderHolds on the commands, for a controller
    whose outputs are discrete state already (they hold between samples by themselves).
    """
    plant, scene_graph = add_auvms_plant(builder)
    params = rigid_body_params(plant)
    state = plant.get_state_output_port()

    # Environment.
    current = builder.AddSystem(OceanCurrent(scenario.current))
    disturbance = None
    if scenario.disturbance.enabled:
        disturbance = builder.AddSystem(ExternalDisturbance(scenario.disturbance, params))
        if not is_constant_world(scenario.disturbance):
            builder.Connect(state, disturbance.GetInputPort("state"))

    # Actuators: the general thruster and joint-motor blocks (vehicle/), parameterised by
    # the planar hull's four thrusters and the arm's two joints. Commands are sampled and
    # held every control period (C++ ZeroOrderHolds: the body wrench here, which keeps the
    # Python allocation cached between samples, and the joint torques inside the motor
    # block), unless the controller holds them itself.
    thrusters = builder.AddSystem(Thrusters(scenario.thrusters))
    body_wrench_input = thrusters.GetInputPort("wrench_B")
    if command_holds:
        wrench_hold = builder.AddSystem(ZeroOrderHold(scenario.control_period, 3))
        wrench_hold.set_name("body_wrench_hold")
        builder.Connect(wrench_hold.get_output_port(), body_wrench_input)
        body_wrench_input = wrench_hold.get_input_port()
    thrust_force = builder.AddSystem(ThrustGeneralizedForce(scenario.thrusters))
    builder.Connect(thrusters.GetOutputPort("thrust"), thrust_force.GetInputPort("thrust"))
    builder.Connect(state, thrust_force.GetInputPort("state"))
    motor_cfg = scenario.joint_motors
    motors = builder.AddSystem(JointMotors(
        motor_cfg.max_torque, motor_cfg.time_constant, scenario.control_period if command_holds else None,
        selection=joint_selection(plant, ARM_JOINTS),
    ))

    # Every generalized force the water does not make: tau + d - F.
    forces = [thrust_force.GetOutputPort("generalized_force"), motors.GetOutputPort("generalized_force")]
    if disturbance is not None:
        forces.append(disturbance.GetOutputPort("generalized_force"))
    if scenario.joint_friction.enabled:
        friction = builder.AddSystem(JointFriction(scenario.joint_friction))
        builder.Connect(state, friction.GetInputPort("state"))
        forces.append(friction.GetOutputPort("generalized_force"))
    total = builder.AddSystem(Adder(len(forces), 5))
    total.set_name("sum_of_applied_forces")
    for i, port in enumerate(forces):
        builder.Connect(port, total.get_input_port(i))
    applied = total.get_output_port()

    # The water: drag and added mass, on velocity relative to the current. Added mass
    # closes the loop exactly on the same-instant sum of every other force.
    hydrodynamics = None
    water_systems = []
    water_on = scenario.drag.enabled or scenario.added_mass.enabled
    if water_on and scenario.water.implementation != "planar_fast":
        # The general water systems (planar/general_water.py); add_water connects the plant's input.
        hydrodynamics = add_planar_water(builder, plant, scenario, params, current.GetOutputPort("velocity_W"), applied)
        water_systems = hydrodynamics.python_systems
        applied = None
    elif water_on:
        hydrodynamics = builder.AddSystem(Hydrodynamics(scenario.drag, scenario.added_mass, params))
        hydrodynamics.set_name("hydrodynamics")
        builder.Connect(state, hydrodynamics.GetInputPort("state"))
        builder.Connect(current.GetOutputPort("velocity_W"), hydrodynamics.GetInputPort("current_W"))
        builder.Connect(applied, hydrodynamics.GetInputPort("tau_applied"))
        with_water = builder.AddSystem(Adder(2, 5))
        with_water.set_name("plus_hydrodynamics")
        builder.Connect(applied, with_water.get_input_port(0))
        builder.Connect(hydrodynamics.GetOutputPort("generalized_force"), with_water.get_input_port(1))
        applied = with_water.get_output_port()
        water_systems = [hydrodynamics]
    if applied is not None:
        builder.Connect(applied, plant.get_applied_generalized_force_input_port())

    sensors = builder.AddSystem(Sensors(plant, scenario.sensors))
    builder.Connect(state, sensors.GetInputPort("state"))

    python_systems = [thrusters.GetSubsystemByName("thrust_allocation"), *water_systems]
    return AuvmsPlantHandles(
        plant=plant,
        scene_graph=scene_graph,
        params=params,
        current=current,
        thrusters=thrusters,
        allocator=thrusters,
        joint_motors=motors,
        sensors=sensors,
        hydrodynamics=hydrodynamics,
        body_wrench_input=body_wrench_input,
        joint_torque_input=motors.GetInputPort("torque_command"),
        python_systems=python_systems,
    )


def add_open_loop_commands(builder: DiagramBuilder, handles: AuvmsPlantHandles, scenario: Scenario):
    """`--controller none`: constant hull wrench and joint torques from the scenario."""
    wrench = builder.AddSystem(ConstantVectorSource(np.asarray(scenario.open_loop.body_wrench_B, dtype=float)))
    wrench.set_name("open_loop_body_wrench")
    torques = builder.AddSystem(ConstantVectorSource(np.asarray(scenario.open_loop.joint_torques, dtype=float)))
    torques.set_name("open_loop_joint_torques")
    builder.Connect(wrench.get_output_port(), handles.body_wrench_input)
    builder.Connect(torques.get_output_port(), handles.joint_torque_input)


@dataclasses.dataclass
class Loggers:
    """One VectorLogSink per logged signal (simulate.timeseries names their columns)."""

    state: object  # plant [q; v], the true state
    q_measured: object
    v_measured: object
    thrust: object  # each thruster's force after its lag, N
    current: object
    saturation_scale: object
    joint_torque: object  # the motors' torque on th1, th2 after the limit and the motor lag, N m
    diagnostics: object = None


def add_loggers(builder: DiagramBuilder, handles: AuvmsPlantHandles, period: float) -> Loggers:
    """C++ VectorLogSinks sampling every `period` seconds."""

    def log(port, name):
        sink = LogVectorOutput(port, builder, period)
        sink.set_name(f"log_{name}")
        return sink

    return Loggers(
        state=log(handles.plant.get_state_output_port(), "state"),
        q_measured=log(handles.sensors.GetOutputPort("q_measured"), "q_measured"),
        v_measured=log(handles.sensors.GetOutputPort("v_measured"), "v_measured"),
        thrust=log(handles.thrusters.GetOutputPort("thrust"), "thrust"),
        current=log(handles.current.GetOutputPort("velocity_W"), "current"),
        saturation_scale=log(handles.allocator.GetOutputPort("saturation_scale"), "saturation_scale"),
        joint_torque=log(handles.joint_motors.GetOutputPort("torque"), "joint_torque"),
    )
