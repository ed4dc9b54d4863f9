"""Buoyancy at each body's centre of buoyancy, opposing gravity, for any MultibodyPlant.

Body i displaces the volume V_i; the water pushes it with F_i = -rho V_i g_W (g_W the
plant's gravity vector, so +rho V_i g up in Drake's z-up world) at the centre of buoyancy
Bc_i (p_BoBc_B). The generalized force is tau_B = sum_i J_Bc,i' F_i, which is minus the
gravity generalized force of point masses rho V_i at the Bc_i. The system computes exactly
that with Drake's own C++ (`CalcGravityGeneralizedForces`) on a private plant context whose
body inertias are replaced by those point masses (all other bodies massless): one call for
any number of bodies instead of one Jacobian per body.

If the current accelerates (a_c = d v_c / dt, input `current_acceleration_W`), the pressure
gradient of the accelerating water adds the Froude-Krylov force rho V_i a_c at Bc_i (the
displaced water's own inertia); with it a neutrally buoyant body moves with the water.
Whole bodies only: the buoyancy of a body crossing the free surface is not modelled.

Block `Buoyancy` (Python LeafSystem, direct feedthrough):
    input  state (nq + nv)                       the plant's [q; v] (only q is used)
    input  current_acceleration_W (3, optional)  water acceleration in W, m/s^2; zero if unconnected
    output generalized_force (nv)                tau_B, to the plant's applied_generalized_force
                                                 (and into the added-mass system's sum of other forces)
"""

from __future__ import annotations

import numpy as np
from pydrake.multibody.tree import BodyIndex, JacobianWrtVariable, SpatialInertia, UnitInertia
from pydrake.systems.framework import LeafSystem

from auvms_drake.water.body import HydroBody
from auvms_drake.water.kinematics import resolve_bodies
from auvms_drake.water.shapes import WATER_DENSITY


class DisplacedWater:
    """The water the bodies displace, as point masses rho V_i at the centres of buoyancy on
    a private context of the plant; `generalized_force` is tau_B (+ Froude-Krylov)."""

    def __init__(self, plant, bodies: list[HydroBody], rho: float = WATER_DENSITY):
        rho = float(rho)
        if not (rho > 0 and np.isfinite(rho)):
            raise ValueError(f"water density rho must be > 0, got {rho!r}")
        resolved = resolve_bodies(plant, bodies)
        self.plant = plant
        self.displaced_mass = {body.name(): rho * b.volume for b, body in resolved}
        self.total = sum(self.displaced_mass.values())
        self.context = plant.CreateDefaultContext()
        zero = SpatialInertia(0.0, np.zeros(3), UnitInertia(0.0, 0.0, 0.0))
        for i in range(1, plant.num_bodies()):
            plant.get_body(BodyIndex(i)).SetSpatialInertiaInBodyFrame(self.context, zero)
        for b, body in resolved:
            if b.volume > 0:
                body.SetSpatialInertiaInBodyFrame(
                    self.context, SpatialInertia(rho * b.volume, b.p_BoBc_B, UnitInertia.PointMass(b.p_BoBc_B))
                )
        self.gravity = np.array(plant.gravity_field().gravity_vector())
        # Drake's gravity switch per model instance would also switch buoyancy off; use the
        # centre-of-mass Jacobian (independent of it) when any instance has gravity disabled.
        instances = {body.model_instance() for _, body in resolved}
        self.use_gravity = all(plant.gravity_field().is_enabled(m) for m in instances)
        self._zero = np.zeros(plant.num_velocities())

    def generalized_force(self, q, a_c=None):
        """tau_B at positions q; a_c (3, or None) the current's acceleration in W."""
        if self.total == 0.0:
            return self._zero
        plant, ctx = self.plant, self.context
        plant.SetPositions(ctx, q)
        if self.use_gravity and (a_c is None or not a_c.any()):
            return -plant.CalcGravityGeneralizedForces(ctx)
        field = -self.gravity if a_c is None else a_c - self.gravity
        J_cm = plant.CalcJacobianCenterOfMassTranslationalVelocity(
            ctx, JacobianWrtVariable.kV, plant.world_frame(), plant.world_frame()
        )
        return self.total * (J_cm.T @ field)


class Buoyancy(LeafSystem):
    """Buoyant (and Froude-Krylov) force of every HydroBody; ports in the module docstring."""

    def __init__(self, plant, bodies: list[HydroBody], rho: float = WATER_DENSITY):
        super().__init__()
        self._water = DisplacedWater(plant, bodies, rho)
        self.displaced_mass = self._water.displaced_mass
        self._nq = plant.num_positions()
        nv = plant.num_velocities()
        self._state = self.DeclareVectorInputPort("state", self._nq + nv)
        self._acceleration = self.DeclareVectorInputPort("current_acceleration_W", 3)
        self.DeclareVectorOutputPort(
            "generalized_force", nv, self._calc, prerequisites_of_calc={self.all_input_ports_ticket()}
        )

    def _calc(self, context, output):
        a_c = self._acceleration.Eval(context) if self._acceleration.HasValue(context) else None
        output.SetFromVector(self._water.generalized_force(self._state.Eval(context)[: self._nq], a_c))
