"""Joint friction: smoothed Coulomb plus viscous, on each arm joint.

    tau_f,i = -(Fc_i tanh(w_i / w_s) + b_i w_i)

w_s (`smoothing_velocity`) replaces the sign function's jump by a slope Fc / w_s; see
scenario.JointFrictionConfig for the choice and docs/modeling.md for its consequences.

Block `JointFriction` (C++ SymbolicVectorSystem):
    input  state (10)             plant [q; v]
    output generalized_force (5)  [0, 0, 0, tau_f1, tau_f2], N m
"""

from __future__ import annotations

import numpy as np

from auvms_drake.scenario import JointFrictionConfig
from auvms_drake.physics.symbolic_block import symbolic_block


def friction_torque(w, coulomb, viscous, smoothing_velocity, tanh=np.tanh):
    """Friction torque (N m) at joint rate w (rad/s); floats, arrays or Expressions.

    Pass tanh=math.tanh on plain floats: np.tanh returns a numpy scalar, and every
    operation that touches it afterwards runs several times slower.
    """
    return -(coulomb * tanh(w / smoothing_velocity) + viscous * w)


def JointFriction(cfg: JointFrictionConfig):
    """The friction block; see the module docstring for its ports."""

    def law(rates):  # [th1', th2'], entries 8 and 9 of the state
        taus = [friction_torque(rates[i], cfg.coulomb[i], cfg.viscous[i], cfg.smoothing_velocity) for i in range(2)]
        zero = 0.0 * rates[0]
        return [zero, zero, zero, taus[0], taus[1]]

    return symbolic_block("joint_friction", [("state", 10, (8, 9))], "generalized_force", law)
