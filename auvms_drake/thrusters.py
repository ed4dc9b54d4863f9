"""Thrusters: allocation, limits, first-order dynamics, and the force on the hull.

Block `ThrustAllocator` (Python LeafSystem, discrete at the control period):
    input  body_wrench_B (3)     desired [X, Y, N] on the hull, N and N m, frame B
    output thrust_command (4)    per-thruster thrust, N (allocation.py)
    output saturation_scale (1)  1 when feasible, < 1 when the wrench was scaled down

Block `Thrusters` (Diagram of C++ blocks):
    input  thrust_command (4)    N
    input  state (10)            plant [q; v] (the heading rotates B into W)
    output thrust (4)            actual thrusts: saturated command through the lag
                                 T f' = sat(f_cmd) - f   (T = 0: no lag)
    output generalized_force (5) [R(psi) (B f)_xy; (B f)_N; 0; 0] on [x, y, psi, th1, th2]
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import FirstOrderLowPassFilter, PassThrough, Saturation

from auvms_drake.allocation import allocate, allocation_matrix
from auvms_drake.scenario import ThrusterConfig
from auvms_drake.symbolic_block import symbolic_block


class ThrustAllocator(LeafSystem):
    """Sampled allocation of a body wrench to the four thrusters (see module docstring)."""

    def __init__(self, cfg: ThrusterConfig, period: float):
        super().__init__()
        self._B_pinv = np.linalg.pinv(allocation_matrix(cfg.units)).tolist()
        self._max = cfg.max_thrust
        n = len(cfg.units)
        self.calls = 0
        self._wrench = self.DeclareVectorInputPort("body_wrench_B", 3)
        self._cmd = self.DeclareDiscreteState(n)
        self._scale = self.DeclareDiscreteState(np.ones(1))
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareInitializationDiscreteUpdateEvent(self._update)
        self.DeclareStateOutputPort("thrust_command", self._cmd)
        self.DeclareStateOutputPort("saturation_scale", self._scale)

    def _update(self, context, discrete_state):
        self.calls += 1
        f, scale = allocate(self._B_pinv, self._wrench.Eval(context).tolist(), self._max)
        discrete_state.get_mutable_vector(self._cmd).SetFromVector(f)
        discrete_state.get_mutable_vector(self._scale).SetAtIndex(0, scale)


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
    limit = builder.AddSystem(Saturation(-cfg.max_thrust * np.ones(n), cfg.max_thrust * np.ones(n)))
    limit.set_name("thrust_limit")
    if cfg.time_constant > 0:
        lag = builder.AddSystem(FirstOrderLowPassFilter(cfg.time_constant, n))
    else:
        lag = builder.AddSystem(PassThrough(n))
    lag.set_name("thruster_dynamics")
    builder.Connect(limit.get_output_port(), lag.get_input_port())
    to_force = builder.AddSystem(
        symbolic_block(
            "thrust_to_generalized_force",
            [("state", 10), ("thrust", n)],
            "generalized_force",
            lambda state, f: thrust_generalized_force(state[2], f, B),
        )
    )
    builder.Connect(lag.get_output_port(), to_force.GetInputPort("thrust"))
    builder.ExportInput(limit.get_input_port(), "thrust_command")
    builder.ExportInput(to_force.GetInputPort("state"), "state")
    builder.ExportOutput(lag.get_output_port(), "thrust")
    builder.ExportOutput(to_force.get_output_port(), "generalized_force")
    diagram = builder.Build()
    diagram.set_name("thrusters")
    return diagram
