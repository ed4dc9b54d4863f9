"""The planar AUVMS's water through the general systems of auvms_drake.water.

The paper's hydrodynamics (Appendix A; docs/modeling.md, sections 4-5) restated as one
`HydroBody` per body of models/auvms_planar.urdf, in Fossen's order nu = [u, v, w, p, q, r]
(body components) about a stated point Br:

    hull (Br = Bo, the vehicle origin and centre of mass)
        linear damping    D_l[u, u] = Xu, D_l[v, v] = Yv, D_l[v, r] = Yr,
                          D_l[r, v] = Nv, D_l[r, r] = Nr
        quadratic damping D_n(nu) = sum_j |nu_j| D_j with D_u[u, u] = Xuu,
                          D_v[v, v] = Yvv, D_v[r, v] = Nvv, D_r[v, r] = Yrr, D_r[r, r] = Nrr
                          (the cross terms Yrr |r| r and Nvv |v| v need the 6 x 6 x 6 form)
        added mass        diag(Xudot, Yvdot, 0, 0, 0, Nrdot)
    link k (Br = its centre of mass, Lc_k along its x axis)
        linear damping    diag(axial, normal, 0, 0, 0, rotational)
        added mass        diag(a11, a22, 0, 0, 0, a66) as added_mass.link_k gives it

Entries on w, p, q never act (the plant moves in the x-y plane); they are left zero. The
plant has prismatic x, prismatic y and revolute yaw, psi, th1 and th2 joints, not a floating
base; the general systems take its Jacobians from Drake. The current is the planar one with
zero vertical component; a Gauss-Markov current is piecewise constant between samples, so,
as in the planar model, no current acceleration is given (docs/modeling.md, section 2).

`add_planar_water` wires `add_water` into the planar diagram (diagram.py) for the scenario's
`water.implementation` "general" (Drag and AddedMass systems) or "fused" (WaterFused).
"""

from __future__ import annotations

import numpy as np
from pydrake.systems.primitives import MatrixGain

from auvms_drake.planar.kinematics import RigidBodyParams
from auvms_drake.scenario import AddedMassConfig, HydrodynamicDragConfig
from auvms_drake.scenario_io import ScenarioError
from auvms_drake.water import HydroBody, add_water

# Fossen-order indices of surge u, sway v and yaw rate r.
_U, _V, _R = 0, 1, 5


def hull_hydro_body(drag: HydrodynamicDragConfig | None, added: list[float] | None) -> HydroBody:
    """The hull's coefficients (drag None: no damping; added None: no added mass)."""
    D_l, D_n = np.zeros((6, 6)), np.zeros((6, 6, 6))
    if drag is not None:
        D_l[_U, _U], D_l[_V, _V], D_l[_V, _R], D_l[_R, _V], D_l[_R, _R] = drag.Xu, drag.Yv, drag.Yr, drag.Nv, drag.Nr
        D_n[_U, _U, _U] = drag.Xuu
        D_n[_V, _V, _V], D_n[_V, _R, _V] = drag.Yvv, drag.Nvv  # D_v: |v| v into Y and N
        D_n[_R, _V, _R], D_n[_R, _R, _R] = drag.Yrr, drag.Nrr  # D_r: |r| r into Y and N
    M_A = np.zeros(6)
    if added is not None:
        M_A[[_U, _V, _R]] = added
    return HydroBody("hull", linear_damping=D_l, quadratic_damping=D_n, added_mass=M_A)


def link_hydro_body(k: int, centre: float, damping: list[float] | None, added: list[float] | None) -> HydroBody:
    """Link k's linear damping [axial, normal, rotational] and added mass [a11, a22, a66],
    both about its centre `centre` m along its x axis."""
    D_l, M_A = np.zeros(6), np.zeros(6)
    if damping is not None:
        D_l[[_U, _V, _R]] = damping
    if added is not None:
        M_A[[_U, _V, _R]] = added
    return HydroBody(f"link{k}", p_BoBr_B=[centre, 0.0, 0.0], linear_damping=D_l, added_mass=M_A)


def planar_hydro_bodies(drag: HydrodynamicDragConfig, added_mass: AddedMassConfig, params: RigidBodyParams) -> list[HydroBody]:
    """The three HydroBody of the scenario's drag and added mass (a disabled effect is zero)."""
    d = drag if drag.enabled else None
    a = added_mass if added_mass.enabled else None
    bodies = [hull_hydro_body(d, a.hull if a else None)]
    for k, centre in ((1, params.Lc1), (2, params.Lc2)):
        bodies.append(link_hydro_body(k, centre, getattr(d, f"link{k}") if d else None, getattr(a, f"link{k}") if a else None))
    for b in bodies:
        try:
            b.validated()
        except ValueError as error:  # e.g. coupling terms too large to dissipate
            raise ScenarioError(f"scenario keys 'drag'/'added_mass' ({b.body}): {error}") from None
    return bodies


def add_planar_water(builder, plant, scenario, params: RigidBodyParams, current_port, applied_port):
    """add_water for the planar plant: connects `applied_port` (every non-water generalized
    force, 5) and the water to the plant's applied_generalized_force. current_port: the
    planar current (2, W). Returns auvms_drake.water.Water."""
    to_3d = builder.AddNamedSystem("current_W_3d", MatrixGain(np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]])))
    builder.Connect(current_port, to_3d.get_input_port())
    bodies = planar_hydro_bodies(scenario.drag, scenario.added_mass, params)
    return add_water(
        builder, plant, bodies, current_W=to_3d.get_output_port(), applied_generalized_force=applied_port,
        fused=scenario.water.implementation == "fused",
    )
