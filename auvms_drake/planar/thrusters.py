"""Thrusters: allocation, limits, first-order dynamics, and the force on the hull.

Block `ThrustAllocator` (Diagram: a Python LeafSystem `thrust_allocation`, a pure
function of its input, and a C++ Demultiplexer):
    input  body_wrench_B (3)     desired [X, Y, N] on the hull, N and N m, frame B; a held
                                 (sampled) or constant signal, so the allocation is
                                 computed once per sample and cached in between
    output thrust_command (4)    per-thruster thrust, N (allocation.py)
    output saturation_scale (1)  1 when feasible, < 1 when the wrench was scaled down

Block `Thrusters` (Diagram of C++ blocks):
    input  thrust_command (4)    N
    input  state (10)            plant [q; v] (the heading rotates B into W)
    output thrust (4)            actual thrusts: the command through the lag
                                 T f' = f_cmd - f   (T = 0: no lag); the allocator keeps
                                 |f_cmd| <= max_thrust
    output generalized_force (5) [R(psi) (B f)_xy; (B f)_N; 0; 0] on [x, y, psi, th1, th2]
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import Demultiplexer, FirstOrderLowPassFilter, PassThrough

from auvms_drake.planar.allocation import allocate, allocation_matrix
from auvms_drake.scenario import ThrusterConfig
from auvms_drake.control.symbolic_block import symbolic_block


class ThrustAllocation(LeafSystem):
    """The allocation as one output [f (n), saturation scale]: one Python call per sample.

    The output depends on the input port alone (not on time or state), so Drake keeps it
    cached while the held command does not change: the integrator's stages between
    samples cost no Python call.
    """

    def __init__(self, cfg: ThrusterConfig):
        super().__init__()
        self._B_pinv = np.linalg.pinv(allocation_matrix(cfg.units)).tolist()
        self._max = cfg.max_thrust
        self._wrench = self.DeclareVectorInputPort("body_wrench_B", 3)
        self.DeclareVectorOutputPort(
            "allocation", len(cfg.units) + 1, self._allocate, prerequisites_of_calc={self._wrench.ticket()}
        )

    def _allocate(self, context, output):
        thrusts, scale = allocate(self._B_pinv, self._wrench.Eval(context).tolist(), self._max)
        output.SetFromVector([*thrusts, scale])


def ThrustAllocator(cfg: ThrusterConfig):
    """The allocator block; see the module docstring for its ports."""
    n = len(cfg.units)
    builder = DiagramBuilder()
    allocation = builder.AddSystem(ThrustAllocation(cfg))
    allocation.set_name("thrust_allocation")
    # A C++ split into the two named outputs: cheaper than a second Python output port.
    split = builder.AddSystem(Demultiplexer([n, 1]))
    split.set_name("split_thrusts_and_scale")
    builder.Connect(allocation.get_output_port(), split.get_input_port())
    builder.ExportInput(allocation.get_input_port(), "body_wrench_B")
    builder.ExportOutput(split.get_output_port(0), "thrust_command")
    builder.ExportOutput(split.get_output_port(1), "saturation_scale")
    diagram = builder.Build()
    diagram.set_name("thrust_allocator")
    return diagram


def thrust_generalized_force(psi, thrusts, B):
    """Generalized force of the thrusts: the body wrench B f rotated by the heading."""
    X = sum(B[0, i] * thrusts[i] for i in range(B.shape[1]))
    Y = sum(B[1, i] * thrusts[i] for i in range(B.shape[1]))
    N = sum(B[2, i] * thrusts[i] for i in range(B.shape[1]))
    c, s = np.cos(psi), np.sin(psi)
    return [c * X - s * Y, s * X + c * Y, N, 0.0 * N, 0.0 * N]


def Thrusters(cfg: ThrusterConfig):
    """The thruster block; see the module docstring for its ports."""
    n = len(cfg.units)
    B = allocation_matrix(cfg.units)
    builder = DiagramBuilder()
    # No saturation block: the allocator never commands more than max_thrust, and a C++
    # Saturation here would be re-evaluated at every integrator stage.
    if cfg.time_constant > 0:
        lag = builder.AddSystem(FirstOrderLowPassFilter(cfg.time_constant, n))
    else:
        lag = builder.AddSystem(PassThrough(n))
    lag.set_name("thruster_dynamics")
    to_force = builder.AddSystem(
        symbolic_block(
            "thrust_to_generalized_force",
            [("state", 10, (2,)), ("thrust", n)],  # the heading psi is entry 2 of the state
            "generalized_force",
            lambda psi, f: thrust_generalized_force(psi[0], f, B),
        )
    )
    builder.Connect(lag.get_output_port(), to_force.GetInputPort("thrust"))
    builder.ExportInput(lag.get_input_port(), "thrust_command")
    builder.ExportInput(to_force.GetInputPort("state"), "state")
    builder.ExportOutput(lag.get_output_port(), "thrust")
    builder.ExportOutput(to_force.get_output_port(), "generalized_force")
    diagram = builder.Build()
    diagram.set_name("thrusters")
    return diagram
