"""The planar AUVMS's thrusters: the general thruster block (vehicle/thrusters.py) on four
poses in the hull's plane, and the planar map of their thrust to the generalized force.

A scenario thruster (`scenario.Thruster`: position [x, y]_B, axis angle alpha from the hull's
x axis) is the general `vehicle.Thruster` on body "hull" at p_BoT_B = [x, y, 0] with axis
[cos alpha, sin alpha, 0], the symmetric limit max_thrust both ways and the common lag. Its
column of the general allocation matrix is [cos a, sin a, 0, 0, 0, x sin a - y cos a]: only
X, Y and N act, so the hull is commanded with wrench_axes ("X", "Y", "N") and the planar
matrix (docs/modeling.md, section 6) is rows X, Y, N of the general one.

The thrust reaches the plant as a generalized force, not through Drake's Propeller: the
hand-expanded hydrodynamics fast path (water.implementation planar_fast) takes the sum of
every other generalized force on one input, and the closed form below is one C++
SymbolicVectorSystem (tested equal to Propeller's spatial forces mapped by the plant's
Jacobian, tests/test_actuators_and_sensors.py).

Block `Thrusters` (vehicle.thrusters.Thrusters, wrench_axes X, Y, N, no propellers):
    input  wrench_B (3)                 desired [X, Y, N] on the hull, N and N m, frame B
    output thrust_command_saturated (4) the allocation, within +/- max_thrust, N
    output saturation_scale (1)         1 when feasible, < 1 when the wrench was scaled down
    output thrust (4)                   delivered thrusts through the lag T f' = f_cmd - f

Block `ThrustGeneralizedForce` (a C++ symbolic block):
    input  state (10)                   plant [q; v] (the heading rotates B into W)
    input  thrust (4)                   N
    output generalized_force (5)        [R(psi) (B f)_xy; (B f)_N; 0; 0] on [x, y, psi, th1, th2]
"""

from __future__ import annotations

import math

import numpy as np

from auvms_drake.physics.symbolic_block import symbolic_block
from auvms_drake.scenario import ThrusterConfig
from auvms_drake.physics.thruster_layout import Thruster, allocation_matrix, wrench_axis_indices
from auvms_drake.physics.thrusters import Thrusters as GeneralThrusters

HULL = "hull"
PLANAR_WRENCH_AXES = ("X", "Y", "N")


def planar_thrusters(cfg: ThrusterConfig) -> list[Thruster]:
    """The scenario's thrusters as general thrusters on the hull."""
    units = []
    for i, unit in enumerate(cfg.units):
        x, y = unit.position_B
        a = math.radians(unit.direction_deg)
        units.append(Thruster(
            name=f"t{i + 1}", body=HULL, p_BoT_B=[x, y, 0.0], axis_B=[math.cos(a), math.sin(a), 0.0],
            max_forward=cfg.max_thrust, max_reverse=cfg.max_thrust, time_constant=cfg.time_constant,
        ))
    return units


def planar_allocation_matrix(cfg: ThrusterConfig) -> np.ndarray:
    """B (3 x n) on [X, Y, N]: rows X, Y, N of the general allocation matrix."""
    return allocation_matrix(planar_thrusters(cfg))[wrench_axis_indices(PLANAR_WRENCH_AXES)]


def Thrusters(cfg: ThrusterConfig):
    """The thruster block of the planar hull; ports in the module docstring."""
    return GeneralThrusters(None, planar_thrusters(cfg), command="wrench", wrench_axes=PLANAR_WRENCH_AXES, propellers=False)


def thrust_generalized_force(psi, thrusts, B):
    """Generalized force of the thrusts: the body wrench B f rotated by the heading."""
    X = sum(B[0, i] * thrusts[i] for i in range(B.shape[1]))
    Y = sum(B[1, i] * thrusts[i] for i in range(B.shape[1]))
    N = sum(B[2, i] * thrusts[i] for i in range(B.shape[1]))
    c, s = np.cos(psi), np.sin(psi)
    return [c * X - s * Y, s * X + c * Y, N, 0.0 * N, 0.0 * N]


def ThrustGeneralizedForce(cfg: ThrusterConfig):
    """The planar map thrust -> generalized force; ports in the module docstring."""
    B = planar_allocation_matrix(cfg)
    return symbolic_block(
        "thrust_to_generalized_force",
        [("state", 10, (2,)), ("thrust", len(cfg.units))],  # the heading psi is entry 2 of the state
        "generalized_force",
        lambda psi, f: thrust_generalized_force(psi[0], f, B),
    )
