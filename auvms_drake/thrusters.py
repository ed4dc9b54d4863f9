"""Thrusters: allocation, limits, first-order dynamics, and the force on the hull.

Block `ThrustAllocator` (Python LeafSystem, a pure function of its input):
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
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import DiagramBuilder, LeafSystem, ValueProducer
from pydrake.systems.primitives import FirstOrderLowPassFilter, PassThrough

from auvms_drake.allocation import allocate, allocation_matrix
from auvms_drake.scenario import ThrusterConfig
from auvms_drake.symbolic_block import symbolic_block


class ThrustAllocator(LeafSystem):
    """Allocation of a body wrench to the thrusters (see module docstring).

    Both outputs depend on the input port alone (not on time or state), so Drake keeps
    them cached while the held command does not change: the integrator's stages between
    samples cost no Python call.
    """

    def __init__(self, cfg: ThrusterConfig):
        super().__init__()
        self._B_pinv = np.linalg.pinv(allocation_matrix(cfg.units)).tolist()
        self._max = cfg.max_thrust
        n = len(cfg.units)
        self.calls = 0
        self._wrench = self.DeclareVectorInputPort("body_wrench_B", 3)
        self._cache = self.DeclareCacheEntry(
            "allocation",
            ValueProducer(allocate=lambda: AbstractValue.Make(object()), calc=self._allocate),
            prerequisites_of_calc={self._wrench.ticket()},
        )
        deps = {self._cache.ticket()}
        self.DeclareVectorOutputPort(
            "thrust_command", n, lambda c, o: o.SetFromVector(self._cache.Eval(c)[0]), prerequisites_of_calc=deps
        )
        self.DeclareVectorOutputPort(
            "saturation_scale", 1, lambda c, o: o.SetAtIndex(0, self._cache.Eval(c)[1]), prerequisites_of_calc=deps
        )

    def _allocate(self, context, value):
        self.calls += 1
        value.set_value(allocate(self._B_pinv, self._wrench.Eval(context).tolist(), self._max))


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
