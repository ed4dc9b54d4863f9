"""Joint friction on named joints of any plant: smoothed Coulomb plus viscous.

    tau_f,i = -(Fc_i tanh(w_i / w_s) + b_i w_i)

w_s (`smoothing_velocity`) replaces the sign function's jump by a slope Fc / w_s, which keeps
the vector field smooth for an explicit integrator (docs/modeling.md says what it changes).
The friction is a generalized force computed by a system of the diagram, not a URDF
`<dynamics friction>`: the added-mass solve must see every force.

Block `JointFriction` (C++ SymbolicVectorSystem):
    input  state (nq + nv)        plant [q; v]
    output generalized_force (nv) tau_f on each joint's velocity, 0 elsewhere (N m, N)
"""

from __future__ import annotations

import numpy as np

from auvms_drake.physics.symbolic_block import symbolic_block


def friction_torque(w, coulomb, viscous, smoothing_velocity, tanh=np.tanh):
    """Friction torque (N m) at joint rate w (rad/s); floats, arrays or Expressions.

    Pass tanh=math.tanh on plain floats: np.tanh returns a numpy scalar, and every
    operation that touches it afterwards runs several times slower.
    """
    return -(coulomb * tanh(w / smoothing_velocity) + viscous * w)


def JointFriction(plant, joints, coulomb, viscous, smoothing_velocity: float):
    """The friction block on the named one-DOF joints of `plant` (finalized); coulomb and
    viscous one value per joint. Ports in the module docstring."""
    nq, nv = plant.num_positions(), plant.num_velocities()
    rows = []
    for name in joints:
        joint = plant.GetJointByName(name)
        if joint.num_velocities() != 1:
            raise ValueError(f"joint friction: joint '{name}' has {joint.num_velocities()} velocities, expected 1")
        rows.append(joint.velocity_start())
    if not (len(coulomb) == len(viscous) == len(rows)):
        raise ValueError(f"joint friction: {len(rows)} joints need as many coulomb and viscous values")
    if not smoothing_velocity > 0:
        raise ValueError(f"joint friction: smoothing_velocity must be > 0, got {smoothing_velocity!r}")

    def law(rates):  # the rates of the joints, in order
        force = [0.0 * rates[0]] * nv
        for k, row in enumerate(rows):
            force[row] = friction_torque(rates[k], coulomb[k], viscous[k], smoothing_velocity)
        return force

    return symbolic_block("joint_friction", [("state", nq + nv, tuple(nq + r for r in rows))], "generalized_force", law)


__all__ = ["friction_torque", "JointFriction"]
