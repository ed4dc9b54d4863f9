"""Joint motors: torque limits and a first-order torque response.

Block `JointMotors` (Diagram of C++ blocks):
    input  torque_command (2)     N m on th1, th2
    output torque (2)             T tau' = sat(tau_cmd[k]) - tau   (T = 0: no lag), the
                                  limited command latched every control period (the
                                  motor drivers' command interface; a command that is
                                  already discrete state is not latched again)
    output generalized_force (5)  [0, 0, 0, tau1, tau2]
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import FirstOrderLowPassFilter, MatrixGain, PassThrough, Saturation, ZeroOrderHold

from auvms_drake.scenario import JointMotorConfig

# Joint torques enter the generalized force on th1, th2 only.
JOINT_SELECTION = np.vstack([np.zeros((3, 2)), np.eye(2)])


def JointMotors(cfg: JointMotorConfig, period: float | None):
    """The joint-motor block; see the module docstring for its ports. period=None: no
    latch, for a command that is discrete state already (it changes only at samples)."""
    builder = DiagramBuilder()
    tmax = np.asarray(cfg.max_torque, dtype=float)
    limit = builder.AddSystem(Saturation(-tmax, tmax))
    limit.set_name("torque_limit")
    command = limit.get_output_port()
    if period is not None:
        # Latching after the limit keeps Saturation out of every integrator stage.
        hold = builder.AddSystem(ZeroOrderHold(period, 2))
        hold.set_name("torque_command_hold")
        builder.Connect(command, hold.get_input_port())
        command = hold.get_output_port()
    lag = builder.AddSystem(FirstOrderLowPassFilter(cfg.time_constant, 2) if cfg.time_constant > 0 else PassThrough(2))
    lag.set_name("motor_dynamics")
    to_force = builder.AddSystem(MatrixGain(JOINT_SELECTION))
    to_force.set_name("joint_to_generalized")
    builder.Connect(command, lag.get_input_port())
    builder.Connect(lag.get_output_port(), to_force.get_input_port())
    builder.ExportInput(limit.get_input_port(), "torque_command")
    builder.ExportOutput(lag.get_output_port(), "torque")
    builder.ExportOutput(to_force.get_output_port(), "generalized_force")
    diagram = builder.Build()
    diagram.set_name("joint_motors")
    return diagram
