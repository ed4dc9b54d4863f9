"""Joint motors for any plant: torque limits, the drivers' command latch, a first-order response.

    T tau' = sat(tau_cmd[k]) - tau        (T = 0: no lag, tau = sat(tau_cmd[k]))

with sat the per-joint limit [-tau_max_i, +tau_max_i] and tau_cmd[k] the limited command
latched every control period (the motor drivers' command interface). A command that is
discrete state already (it changes only at samples) is not latched again (period=None).
Latching after the limit keeps the C++ Saturation out of every integrator stage.

Where the torques go depends on the plant: a plant with joint actuators takes `torque` on its
actuation input (actuator order); a plant without (the planar AUVMS, whose URDF has no
transmissions, so every force is a Drake system the added-mass block can see) takes them as
a generalized force, `selection @ torque`, with `joint_selection(plant, names)` putting each
joint's torque on its velocity index.

Block `JointMotors` (Diagram of C++ blocks):
    input  torque_command (k)          N m (N for a prismatic joint), one per motor
    output torque (k)                  the delivered torques tau
    output generalized_force (nv)      selection @ tau (only when a selection is given)
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import FirstOrderLowPassFilter, MatrixGain, PassThrough, Saturation, ZeroOrderHold


def joint_selection(plant, joint_names) -> np.ndarray:
    """S (nv x k): column j has a 1 at the velocity index of joint `joint_names[j]` (one-DOF
    joints), so S tau is the generalized force of the joint torques."""
    S = np.zeros((plant.num_velocities(), len(joint_names)))
    for j, name in enumerate(joint_names):
        if not plant.HasJointNamed(name):
            raise ValueError(f"joint motor {j}: the plant has no joint named '{name}'")
        joint = plant.GetJointByName(name)
        if joint.num_velocities() != 1:
            raise ValueError(f"joint motor {j}: joint '{name}' has {joint.num_velocities()} velocities, expected 1")
        S[joint.velocity_start(), j] = 1.0
    return S


def JointMotors(max_torque, time_constant: float = 0.0, period: float | None = None, selection=None):
    """The joint-motor block; ports in the module docstring.

    max_torque: k limits (> 0; inf: none); time_constant T >= 0 (0: no lag); period: the command latch
    (None: none); selection: nv x k (None: no generalized_force output).
    """
    tmax = np.asarray(max_torque, dtype=float).reshape(-1)
    k = len(tmax)
    if k == 0 or not np.all(tmax > 0):  # NaN fails the comparison too
        raise ValueError(f"joint motor limits must be > 0 (inf: none), got {tmax.tolist()}")
    if not (time_constant >= 0 and math.isfinite(time_constant)):
        raise ValueError(f"joint motor time_constant must be >= 0, got {time_constant!r}")
    builder = DiagramBuilder()
    limit = builder.AddSystem(Saturation(-tmax, tmax))
    limit.set_name("torque_limit")
    command = limit.get_output_port()
    if period is not None:
        hold = builder.AddSystem(ZeroOrderHold(period, k))
        hold.set_name("torque_command_hold")
        builder.Connect(command, hold.get_input_port())
        command = hold.get_output_port()
    lag = builder.AddSystem(FirstOrderLowPassFilter(time_constant, k) if time_constant > 0 else PassThrough(k))
    lag.set_name("motor_dynamics")
    builder.Connect(command, lag.get_input_port())
    builder.ExportInput(limit.get_input_port(), "torque_command")
    builder.ExportOutput(lag.get_output_port(), "torque")
    if selection is not None:
        S = np.asarray(selection, dtype=float)
        if S.ndim != 2 or S.shape[1] != k:
            raise ValueError(f"joint motor selection must be nv x {k}, got shape {S.shape}")
        to_force = builder.AddSystem(MatrixGain(S))
        to_force.set_name("joint_to_generalized")
        builder.Connect(lag.get_output_port(), to_force.get_input_port())
        builder.ExportOutput(to_force.get_output_port(), "generalized_force")
    diagram = builder.Build()
    diagram.set_name("joint_motors")
    return diagram
