"""The water's force on the AUVMS: drag (drag.py) and added mass (added_mass.py).

Both act on the velocity relative to the current and need the same kinematics, and added
mass must see the sum of every other force at the same instant, drag included. One block
therefore evaluates both laws in one pass: measured on the 180 s paper run, two separate
Python blocks cost ~74 us per integrator stage, this one ~64 us (see docs/modeling.md).
Either effect can be switched off in the scenario.

    tau_H = tau_D + tau_A(q, v, V_c, tau_applied + tau_D),   tau_D = -J' D(nu_r) nu_r

Block `Hydrodynamics` (Python LeafSystem, direct feedthrough):
    input  state (10)             plant [q; v]: m, rad, m/s, rad/s
    input  current_W (2)          water velocity in W, m/s (constant between samples)
    input  tau_applied (5)        every non-hydrodynamic generalized force: thrusters,
                                  joint motors, friction, disturbance (N, N m)
    output generalized_force (5)  drag + added-mass force on [x, y, psi, th1, th2]
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem

from auvms_drake.added_mass import added_mass_force
from auvms_drake.drag import SCALAR_OPS, drag_generalized_force
from auvms_drake.kinematics import RigidBodyParams
from auvms_drake.scenario import AddedMassConfig, HydrodynamicDragConfig


class Hydrodynamics(LeafSystem):
    """Drag and exact added mass; see the module docstring for the ports."""

    def __init__(self, drag: HydrodynamicDragConfig, added_mass: AddedMassConfig, params: RigidBodyParams):
        super().__init__()
        self._drag = drag if drag.enabled else None
        self._hull = tuple(float(a) for a in added_mass.hull) if added_mass.enabled else None
        self._links = {}
        if added_mass.enabled:
            self._links = {
                name: tuple(float(a) for a in values)
                for name, values in (("link1", added_mass.link1), ("link2", added_mass.link2))
                if any(values)
            }
        self._params = params
        self.calls = 0
        self._state = self.DeclareVectorInputPort("state", 10)
        self._current = self.DeclareVectorInputPort("current_W", 2)
        self._tau_applied = self.DeclareVectorInputPort("tau_applied", 5)
        self.DeclareVectorOutputPort("generalized_force", 5, self._calc)

    def _calc(self, context, output):
        self.calls += 1
        x = self._state.Eval(context)
        current = self._current.Eval(context)
        q, v = x[:5], x[5:]
        force = None
        if self._drag is not None:
            xl = x.tolist()
            force = drag_generalized_force(xl[:5], xl[5:], current.tolist(), self._drag, self._params, SCALAR_OPS)
        if self._hull is None:
            output.SetFromVector(force if force is not None else [0.0] * 5)
            return
        tau_other = self._tau_applied.Eval(context)
        if force is not None:
            tau_other = tau_other + force
        tau_a, _ = added_mass_force(q, v, current, tau_other, self._hull, self._links, self._params)
        output.SetFromVector(tau_a if force is None else tau_a + force)
