"""Hydrodynamic drag on the velocity relative to the current, for any MultibodyPlant.

For each body i (its HydroBody), with nu_r,i = J_i v - [0; R_BiW v_c] its twist relative to
the water (Drake order [w; v], body components, at Bo_i):

    linear     W = -H' D_l H nu_r                      (D_l stated about Br, H = H(p_BoBr))
    quadratic  W = -H' (D_q |H nu_r| H nu_r)           (diagonal, at Br)
    points     f_k = -c_k |P_k v_k| P_k v_k at p_k,   v_k = v + w x p_k   (strip theory: the
               Gauss points of a slender link, so a turning link feels the velocity along it)

and the generalized force tau_D = sum_i J_i' W_i. Laws: stacked.StackedDrag (fossen.py in
Fossen's order).

Block `Drag` (Python LeafSystem, direct feedthrough):
    input  state (nq + nv)                   the plant's [q; v] (plant.get_state_output_port())
    input  current_W (3, optional)           uniform water velocity in W, m/s; still water if unconnected
    output generalized_force (nv)            tau_D, to the plant's applied_generalized_force
                                             (and into the added-mass system's sum of other forces)
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem

from auvms_drake.water.body import HydroBody
from auvms_drake.water.kinematics import BodyKinematics, resolve_bodies
from auvms_drake.water.stacked import StackedDrag


class Drag(LeafSystem):
    """Drag of every HydroBody on its velocity relative to the water; ports in the module docstring.

    kinematics: a BodyKinematics covering every body with a drag term, shared with other
    water systems (add_water shares one with AddedMass, so the Jacobians are taken once per
    state); by default the system keeps its own over the bodies with drag.
    """

    def __init__(self, plant, bodies: list[HydroBody], kinematics: BodyKinematics | None = None):
        super().__init__()
        resolved = resolve_bodies(plant, bodies)
        # Bodies without any drag term are left out of the Jacobians altogether.
        resolved = [(b, body) for b, body in resolved if not StackedDrag([b]).empty]
        if kinematics is not None and resolved:
            # The law over the shared kinematics' bodies, in its order (no drag: zero terms).
            by_index = {int(body.index()): b for b, body in resolved}
            missing = set(by_index) - set(kinematics.slot)
            if missing:
                raise ValueError("Drag: the shared kinematics does not cover every body with drag")
            self._kin = kinematics
            self._law = StackedDrag([by_index.get(int(body.index()), HydroBody(body.name())) for body in kinematics.bodies])
        else:
            self._kin = BodyKinematics(plant, [body for _, body in resolved]) if resolved else None
            self._law = StackedDrag([b for b, _ in resolved]) if resolved else None
        self._nq = plant.num_positions()
        self._nv = plant.num_velocities()
        self._state = self.DeclareVectorInputPort("state", self._nq + self._nv)
        self._current = self.DeclareVectorInputPort("current_W", 3)
        self.DeclareVectorOutputPort(
            "generalized_force", self._nv, self._calc, prerequisites_of_calc={self.all_input_ports_ticket()}
        )

    def _calc(self, context, output):
        if self._kin is None:
            output.SetZero()
            return
        vc = self._current.Eval(context) if self._current.HasValue(context) else None
        J, nu_r = self._kin.update(self._state.Eval(context), vc)
        output.SetFromVector(J.T @ self._law.wrench(nu_r))
