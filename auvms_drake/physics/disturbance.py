"""External disturbance as a wrench on a named body: fixed in the body or fixed in the world.

Both produce spatial forces for the plant's applied_spatial_force input (a list of
ExternallyAppliedSpatialForce: body, point p_BoQ_B, spatial force F_Q_W expressed in W).
Wrenches are 6-vectors in Fossen's order [f; m] (N, N m): force, then moment about Q.

- `BodyWrench(plant, body, p_BoQ_B)`: w_B = [f_B; m_B] fixed in the body's frame B (it turns
  with the body), applied at Q. Built from Drake's C++ `Propeller`: six "propellers" at Q
  along B's x, y, z, three pushing (thrust_ratio 1) and three twisting (moment_ratio 1), so
  the command is the wrench itself and the rotation into W is done in C++ from body_poses.
      input  wrench_B (6)          [f_B; m_B]
      input  body_poses (abstract) the plant's body_poses
      output spatial_forces (abstract)
- `WorldWrench(plant, body, p_BoQ_B)`: w_W = [f_W; m_W] fixed in W (a steady push that does
  not turn with the body), applied at Q. A Python LeafSystem whose output is cached on its
  input: for a constant (or held) wrench it is computed once.
      input  wrench_W (6)          [f_W; m_W]
      output spatial_forces (abstract)
- `constant_world_wrench(plant, body, wrench_W, p_BoQ_B)`: the same as a C++
  ConstantValueSource (no Python call at all).
"""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce, Propeller, PropellerInfo
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import ConstantValueSource

from auvms_drake.physics.thruster_layout import frame_with_z_along


def _body(plant, name):
    if not plant.HasBodyNamed(name):
        raise ValueError(f"disturbance: the plant has no body named '{name}'")
    return plant.GetBodyByName(name)


def _wrench6(value, where):
    a = np.asarray(value, dtype=float).reshape(-1)
    if a.shape != (6,) or not np.isfinite(a).all():
        raise ValueError(f"{where} must be 6 finite numbers [f; m], got {np.asarray(value).tolist()}")
    return a


def world_spatial_force(body_index, wrench_W, p_BoQ_B):
    """One ExternallyAppliedSpatialForce of [f_W; m_W] at Q (Drake's [m; f] order inside)."""
    F = ExternallyAppliedSpatialForce()
    F.body_index = body_index
    F.p_BoBq_B = np.asarray(p_BoQ_B, dtype=float)
    F.F_Bq_W = SpatialForce(np.asarray(wrench_W[3:], dtype=float), np.asarray(wrench_W[:3], dtype=float))
    return F


def BodyWrench(plant, body: str, p_BoQ_B=(0.0, 0.0, 0.0)):
    """A body-fixed wrench applier (C++ Propeller); ports in the module docstring."""
    index = _body(plant, body).index()
    p = np.asarray(p_BoQ_B, dtype=float)
    infos = []
    for thrust_ratio, moment_ratio in ((1.0, 0.0), (0.0, 1.0)):
        for axis in np.eye(3):
            X_BP = RigidTransform(RotationMatrix(frame_with_z_along(axis)), p)
            infos.append(PropellerInfo(index, X_BP, thrust_ratio, moment_ratio))
    builder = DiagramBuilder()
    prop = builder.AddSystem(Propeller(infos))
    prop.set_name("body_wrench")
    builder.ExportInput(prop.get_command_input_port(), "wrench_B")
    builder.ExportInput(prop.get_body_poses_input_port(), "body_poses")
    builder.ExportOutput(prop.get_spatial_forces_output_port(), "spatial_forces")
    diagram = builder.Build()
    diagram.set_name(f"body_wrench_{body}")
    return diagram


class WorldWrench(LeafSystem):
    """A world-fixed wrench on a body at Q; ports in the module docstring."""

    def __init__(self, plant, body: str, p_BoQ_B=(0.0, 0.0, 0.0)):
        super().__init__()
        self._index = _body(plant, body).index()
        self._p = np.asarray(p_BoQ_B, dtype=float)
        self._wrench = self.DeclareVectorInputPort("wrench_W", 6)
        self.DeclareAbstractOutputPort(
            "spatial_forces", lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]), self._calc,
            prerequisites_of_calc={self._wrench.ticket()},
        )

    def _calc(self, context, output):
        output.set_value([world_spatial_force(self._index, self._wrench.Eval(context), self._p)])


def constant_world_wrench(plant, body: str, wrench_W, p_BoQ_B=(0.0, 0.0, 0.0)):
    """A C++ ConstantValueSource of one world-fixed wrench; output port 0: spatial_forces."""
    F = world_spatial_force(_body(plant, body).index(), _wrench6(wrench_W, "disturbance.wrench_W"), p_BoQ_B)
    source = ConstantValueSource(AbstractValue.Make([F]))
    source.set_name(f"world_wrench_{body}")
    return source
