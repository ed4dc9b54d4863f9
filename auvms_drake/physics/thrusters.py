"""Thrusters on any MultibodyPlant: allocation, limits, first-order lag, Drake's Propeller.

Each thruster (thruster_layout.Thruster) is a pose on a named body: the thrust point T at
p_BoT_B and the forward axis d. Drake's C++ `Propeller` applies the thrust (propellers=True): a frame P on B
with X_BP = (R_BP, p_BoT_B), R_BP's z column = d, PropellerInfo(body_index, X_BP,
thrust_ratio = 1, moment_ratio), so a command of f newtons gives the spatial force
[moment_ratio f d; f d] at T, rotated into W with the body pose (Propeller reads the plant's
`body_poses` port). The chain, all C++ except the allocation:

    wrench_B (6, or the named axes) -> ThrustAllocation ----------------+
    thrust_command (n) -> Saturation [-f_rev_i, +f_fwd_i] --------------+-> thrust_command_saturated
         (one of the two, chosen at construction)
         -> FirstOrderLowPassFilter T_i -> Propeller

The allocation already respects every limit, so the wrench path has no Saturation (a C++
Saturation is re-evaluated at every integrator stage, ~1 us each, for nothing); it guards
the direct per-thruster input. A first-order lag of a command inside the limits stays
inside them, so the delivered thrust never exceeds a limit either.

A vehicle that commands only some wrench components names them (wrench_axes, e.g.
("X", "Y", "N") for a hull in the horizontal plane: the input is [X, Y, N] and the other
components are requested as zero). propellers=False leaves Propeller out, for a plant that
takes the thrust as a generalized force computed elsewhere (the planar fast path:
planar/forces.py); the block then needs no plant.

Block `Thrusters` (Diagram):
    input  wrench_B (6)           command="wrench": requested wrench on the carrying body
                                  [X, Y, Z, K, M, N] (N, N m), about Bo, in B (Fossen order);
                                  the wrench_axes components only, when given
    input  thrust_command (n)     command="thrust": per-thruster thrust command, N (open loop)
    input  body_poses (abstract)  the plant's body_poses output (propellers=True)
    output thrust_command_saturated (n)  the command after allocation/saturation, N
    output saturation_scale (1)   command="wrench" only: 1 when feasible, < 1 when scaled down
    output thrust (n)             delivered thrusts f (the lag's state), N
    output spatial_forces (abstract)  propellers=True: list of ExternallyAppliedSpatialForce,
                                  to the plant's applied_spatial_force (through a
                                  multiplexer if shared)
"""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import Propeller, PropellerInfo
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import Demultiplexer, FirstOrderLowPassFilter, PassThrough, Saturation

from auvms_drake.physics.thruster_layout import (
    allocate_floats,
    allocation_matrix,
    allocation_pseudo_inverse,
    frame_with_z_along,
    wrench_axis_indices,
)

COMMAND_MODES = ("wrench", "thrust")


class ThrustAllocation(LeafSystem):
    """Body wrench -> per-thruster thrusts by pinv(B) and direction-keeping scaling.

    input  wrench_B (6)        [X, Y, Z, K, M, N] about Bo, in B (N, N m); with wrench_axes
                               only those components (m = len(wrench_axes))
    output allocation (n + 1)  [f_1 .. f_n (N), scale]

    The output depends on the input alone. Drake caches it while a held (ZeroOrderHold)
    command stays the same; a ConstantVectorSource's output, though, is declared
    time-dependent in Drake, which re-evaluates this port at every integrator stage, so the
    last wrench and its thrusts are also kept here and reused when the value is unchanged
    (a list comparison instead of the 6 x n product and the scaling).
    """

    def __init__(self, thrusters, wrench_axes=None):
        super().__init__()
        units = [t.validated() for t in thrusters]
        self.B = allocation_matrix(units)
        axes = list(range(6)) if wrench_axes is None else wrench_axis_indices(wrench_axes)
        # pinv(B) w for a w that is zero off `axes`: the columns of pinv(B) for those axes.
        self._B_pinv = allocation_pseudo_inverse(self.B)[:, axes].tolist()
        self._fwd = [t.max_forward for t in units]
        self._rev = [t.max_reverse for t in units]
        self._last_wrench = None
        self._last_output = None
        self._wrench = self.DeclareVectorInputPort("wrench_B", len(axes))
        self.DeclareVectorOutputPort(
            "allocation", len(units) + 1, self._calc, prerequisites_of_calc={self._wrench.ticket()}
        )

    def _calc(self, context, output):
        w = self._wrench.Eval(context).tolist()
        if w != self._last_wrench:
            f, s = allocate_floats(self._B_pinv, w, self._fwd, self._rev)
            f.append(s)
            self._last_wrench, self._last_output = w, f
        output.SetFromVector(self._last_output)


def propeller_infos(plant, thrusters):
    """One PropellerInfo per thruster: body from its name, X_BP with z along the axis."""
    infos = []
    for t in (u.validated() for u in thrusters):
        if not plant.HasBodyNamed(t.body):
            raise ValueError(f"thruster '{t.name}': the plant has no body named '{t.body}'")
        body = plant.GetBodyByName(t.body)
        X_BP = RigidTransform(RotationMatrix(frame_with_z_along(t.axis_B)), t.p_BoT_B)
        infos.append(PropellerInfo(body.index(), X_BP, 1.0, t.moment_ratio))
    return infos


def Thrusters(plant, thrusters, command: str = "wrench", wrench_axes=None, propellers: bool = True):
    """The thruster block for `plant` (finalized; None with propellers=False); ports in the
    module docstring."""
    if command not in COMMAND_MODES:
        raise ValueError(f"thruster command must be one of {COMMAND_MODES}, got {command!r}")
    units = [t.validated() for t in thrusters]
    if not units:
        raise ValueError("Thrusters needs at least one thruster")
    names = [t.name for t in units]
    if len(set(names)) != len(names):
        raise ValueError(f"thruster names must be unique, got {names}")
    n = len(units)
    builder = DiagramBuilder()
    lower = np.array([-t.max_reverse for t in units])
    upper = np.array([t.max_forward for t in units])
    if command == "wrench":
        allocation = builder.AddSystem(ThrustAllocation(units, wrench_axes))
        allocation.set_name("thrust_allocation")
        split = builder.AddSystem(Demultiplexer([n, 1]))
        split.set_name("split_thrusts_and_scale")
        builder.Connect(allocation.get_output_port(), split.get_input_port())
        builder.ExportInput(allocation.get_input_port(), "wrench_B")
        builder.ExportOutput(split.get_output_port(1), "saturation_scale")
        commanded = split.get_output_port(0)
    else:
        limit = builder.AddSystem(Saturation(lower, upper))
        limit.set_name("thrust_limits")
        builder.ExportInput(limit.get_input_port(), "thrust_command")
        commanded = limit.get_output_port()
    builder.ExportOutput(commanded, "thrust_command_saturated")
    lags = [t.time_constant for t in units]
    if all(T > 0 for T in lags):
        lag = builder.AddSystem(FirstOrderLowPassFilter(np.array(lags)))
    elif not any(lags):
        lag = builder.AddSystem(PassThrough(n))
    else:
        raise ValueError(f"thruster time constants must be all > 0 or all 0, got {lags}")
    lag.set_name("thruster_dynamics")
    builder.Connect(commanded, lag.get_input_port())
    builder.ExportOutput(lag.get_output_port(), "thrust")
    if propellers:
        propeller = builder.AddSystem(Propeller(propeller_infos(plant, units)))
        propeller.set_name("propellers")
        builder.Connect(lag.get_output_port(), propeller.get_command_input_port())
        builder.ExportInput(propeller.get_body_poses_input_port(), "body_poses")
        builder.ExportOutput(propeller.get_spatial_forces_output_port(), "spatial_forces")
    diagram = builder.Build()
    diagram.set_name("thrusters")
    return diagram
