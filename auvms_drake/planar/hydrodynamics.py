"""The water's force on the AUVMS: drag (drag.py) and added mass (added_mass.py).

Both act on the velocity relative to the current and need the same kinematics, and added
mass must see the sum of every other force at the same instant, drag included. One block
therefore evaluates both in one pass:

    tau_H = tau_D + tau_A(q, v, V_c, tau_applied + tau_D),   tau_D = -J' D(nu_r) nu_r

This block runs at every integrator stage, so it has a hand-expanded scalar path
(`HullAddedMassFastPath`) for the paper's case (added mass on the hull only): the link
Jacobian columns are computed once and shared by drag, M(q), C(q, v) v and the Schur
complement solve of (M + K) v' = rhs. Tests hold it equal to the general laws
`drag_generalized_force` + `added_mass_force` (1e-10), which are used when the links carry
added mass. The fast path costs 4.9 us per call in `timeit`, the general laws 70 us (the
paper case, same state); `scripts/bench_plant.py` measures the whole run. The scenario's
`water.implementation` "separate" or "fused" replaces this block by the general water
systems of auvms_drake.water, tested equal (tests/test_planar_water.py).

Block `Hydrodynamics` (Python LeafSystem, direct feedthrough):
    input  state (10)             plant [q; v]: m, rad, m/s, rad/s
    input  current_W (3)          water velocity in W, m/s (constant between samples; its
                                  vertical component does not act in the plane)
    input  tau_applied (5)        every non-hydrodynamic generalized force: thrusters,
                                  joint motors, friction, disturbance (N, N m)
    output generalized_force (5)  drag + added-mass force on [x, y, psi, th1, th2]
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.framework import LeafSystem

from auvms_drake.planar.added_mass import added_mass_force
from auvms_drake.planar.drag import SCALAR_OPS, drag_generalized_force
from auvms_drake.planar.kinematics import RigidBodyParams
from auvms_drake.planar.parameters import PlanarAddedMass, PlanarDrag

_cos, _sin = math.cos, math.sin


def _link_drag(coeffs, c, s, px, py, rate):
    """World force and moment of a link's linear damping (drag.py) from its centre's
    velocity (px, py) relative to the water, its angle's cos/sin and its absolute rate."""
    da, dn, dw = coeffs
    ub, vb = c * px + s * py, -s * px + c * py
    return -(c * da * ub - s * dn * vb), -(s * da * ub + c * dn * vb), -dw * rate


def schur_factor(A00, A01, A11, B0, B1, D):
    """Factors of [[A, B], [B', D]] (the AUVMS's symmetric 5 x 5 mass matrix) for
    `schur_solve`: A^-1, the rows of A^-1 B, and the cofactors and determinant of the
    Schur complement S = D - B' A^-1 B. A is the 2 x 2 x-y block, B (rows B0, B1) its
    2 x 3 coupling to (psi, th1, th2), D = (D00, D01, D02, D11, D12, D22) the rest."""
    D00, D01, D02, D11, D12, D22 = D
    b00, b01, b02 = B0
    b10, b11, b12 = B1
    det = A00 * A11 - A01 * A01
    i00, i01, i11 = A11 / det, -A01 / det, A00 / det
    # rows of A^-1 B
    g00, g01, g02 = i00 * b00 + i01 * b10, i00 * b01 + i01 * b11, i00 * b02 + i01 * b12
    g10, g11, g12 = i01 * b00 + i11 * b10, i01 * b01 + i11 * b11, i01 * b02 + i11 * b12
    S00 = D00 - (b00 * g00 + b10 * g10)
    S01 = D01 - (b00 * g01 + b10 * g11)
    S02 = D02 - (b00 * g02 + b10 * g12)
    S11 = D11 - (b01 * g01 + b11 * g11)
    S12 = D12 - (b01 * g02 + b11 * g12)
    S22 = D22 - (b02 * g02 + b12 * g12)
    # cofactors of the symmetric 3 x 3 S
    k00 = S11 * S22 - S12 * S12
    k01 = S02 * S12 - S01 * S22
    k02 = S01 * S12 - S02 * S11
    dS = S00 * k00 + S01 * k01 + S02 * k02
    return (i00, i01, i11, b00, b01, b02, b10, b11, b12, g00, g01, g02, g10, g11, g12,
            k00, k01, k02, S00 * S22 - S02 * S02, S01 * S02 - S00 * S12, S00 * S11 - S01 * S01, dS)


def schur_solve(factors, r0, r1, r2, r3, r4):
    """y (tuple of 5) with M y = r, from schur_factor(M's blocks); ~40 float operations."""
    (i00, i01, i11, b00, b01, b02, b10, b11, b12, g00, g01, g02, g10, g11, g12,
     k00, k01, k02, k11, k12, k22, dS) = factors
    y0 = i00 * r0 + i01 * r1
    y1 = i01 * r0 + i11 * r1
    z0 = r2 - (b00 * y0 + b10 * y1)
    z1 = r3 - (b01 * y0 + b11 * y1)
    z2 = r4 - (b02 * y0 + b12 * y1)
    a2 = (k00 * z0 + k01 * z1 + k02 * z2) / dS
    a3 = (k01 * z0 + k11 * z1 + k12 * z2) / dS
    a4 = (k02 * z0 + k12 * z1 + k22 * z2) / dS
    return (
        y0 - (g00 * a2 + g01 * a3 + g02 * a4),
        y1 - (g10 * a2 + g11 * a3 + g12 * a4),
        a2, a3, a4,
    )


class HullAddedMassFastPath:
    """Drag (hull and links) plus exact hull added mass, in straight-line float math.

    Every constant is unpacked from one tuple into locals at each call, and every vector
    is a set of scalar locals: attribute lookups, tuple indexing and `**` cost more than
    the arithmetic itself in CPython (scripts/bench_plant.py measures the whole run).
    """

    def __init__(self, drag: PlanarDrag | None, hull_added, params: RigidBodyParams):
        p = params
        self.drag = drag is not None
        d = drag or PlanarDrag()
        self.hull = (d.Xu, d.Xuu, d.Yv, d.Yvv, d.Yr, d.Yrr, d.Nv, d.Nvv, d.Nr, d.Nrr)
        self.link1 = tuple(float(c) for c in d.link1)
        self.link2 = tuple(float(c) for c in d.link2)
        self.a = tuple(float(a) for a in hull_added)
        self.mass = p.m + p.m1 + p.m2
        # Rotational inertia seen by (psi, th1, th2): body k turns with the angle a_k.
        self.rot = (
            p.Iz + p.Iz1 + p.Iz2, p.Iz1 + p.Iz2, p.Iz2,
            p.Iz1 + p.Iz2, p.Iz2, p.Iz2,
        )
        self._geometry = (p.Lv, p.Lc1, p.L1, p.Lc2, p.m1, p.m2, self.mass)
        self._link_drag = (self.drag and any(self.link1), self.drag and any(self.link2))

    def terms(self, x, vc):
        """Blocks of M + K and the velocity terms, for state x in current vc.

        Returns (A00, A01, A11, B0, B1, D, f, Cv, b): M + K = [[A, B], [B', D]] with A the
        x-y block, B0/B1 its rows over (psi, th1, th2), D = (D00, D01, D02, D11, D12, D22);
        f the drag force (5), Cv the rigid-body Coriolis term (5) and b the hull's
        added-mass velocity term (3, on x, y, psi), so that (M + K) v' = tau + f - Cv - b.
        """
        Lv, Lc1, L1, Lc2, m1, m2, mass = self._geometry
        _, _, q2, q3, q4, v0, v1, w0, v3, v4 = x
        a1 = q2 + q3
        a2 = a1 + q4
        c0, s0, c1, s1, c2, s2 = _cos(q2), _sin(q2), _cos(a1), _sin(a1), _cos(a2), _sin(a2)
        w1 = w0 + v3
        w2 = w1 + v4
        rx, ry = v0 - vc[0], v1 - vc[1]

        # d p / d a_j = l_j e'(a_j) for the link centres (link 1: Lv, Lc1; link 2: Lv, L1, Lc2).
        e0x, e0y = -Lv * s0, Lv * c0
        g1x, g1y = -Lc1 * s1, Lc1 * c1
        h2x, h2y = -Lc2 * s2, Lc2 * c2
        # Jacobian columns (psi: a, th1: b, th2: c) of link centre 1 (P1) and 2 (P2); P1c = 0.
        P1ax, P1ay = e0x + g1x, e0y + g1y
        P2bx, P2by = h2x - L1 * s1, h2y + L1 * c1
        P2ax, P2ay = e0x + P2bx, e0y + P2by

        # ---- drag, eq. in drag.py
        f0 = f1 = f2 = f3 = f4 = 0.0
        u = c0 * rx + s0 * ry
        vv = -s0 * rx + c0 * ry
        if self.drag:
            Xu, Xuu, Yv, Yvv, Yr, Yrr, Nv, Nvv, Nr, Nrr = self.hull
            au, av, aw = abs(u), abs(vv), abs(w0)
            X = -(Xu + Xuu * au) * u
            Y = -((Yv + Yvv * av) * vv + (Yr + Yrr * aw) * w0)
            f2 = -((Nv + Nvv * av) * vv + (Nr + Nrr * aw) * w0)
            f0 = c0 * X - s0 * Y
            f1 = s0 * X + c0 * Y
            link1_drag, link2_drag = self._link_drag
            if link1_drag:
                Fx, Fy, t = _link_drag(self.link1, c1, s1, rx + P1ax * w0 + g1x * v3, ry + P1ay * w0 + g1y * v3, w1)
                f0 += Fx
                f1 += Fy
                f2 += Fx * P1ax + Fy * P1ay + t
                f3 += Fx * g1x + Fy * g1y + t
            if link2_drag:
                Fx, Fy, t = _link_drag(
                    self.link2, c2, s2,
                    rx + P2ax * w0 + P2bx * v3 + h2x * v4, ry + P2ay * w0 + P2by * v3 + h2y * v4, w2,
                )
                f0 += Fx
                f1 += Fy
                f2 += Fx * P2ax + Fy * P2ay + t
                f3 += Fx * P2bx + Fy * P2by + t
                f4 += Fx * h2x + Fy * h2y + t

        # ---- M(q) + K(q): 2x2 block A (x, y), 2x3 block B, 3x3 block D (psi, th1, th2)
        a11, a22, a66 = self.a
        cc, ss = c0 * c0, s0 * s0
        A00 = mass + a11 * cc + a22 * ss
        A11 = mass + a11 * ss + a22 * cc
        A01 = (a11 - a22) * c0 * s0
        B0 = (m1 * P1ax + m2 * P2ax, m1 * g1x + m2 * P2bx, m2 * h2x)
        B1 = (m1 * P1ay + m2 * P2ay, m1 * g1y + m2 * P2by, m2 * h2y)
        r0, r1, r2, r3, r4, r5 = self.rot
        D = (
            m1 * (P1ax * P1ax + P1ay * P1ay) + m2 * (P2ax * P2ax + P2ay * P2ay) + r0 + a66,
            m1 * (P1ax * g1x + P1ay * g1y) + m2 * (P2ax * P2bx + P2ay * P2by) + r1,
            m2 * (P2ax * h2x + P2ay * h2y) + r2,
            m1 * (g1x * g1x + g1y * g1y) + m2 * (P2bx * P2bx + P2by * P2by) + r3,
            m2 * (P2bx * h2x + P2by * h2y) + r4,
            m2 * (h2x * h2x + h2y * h2y) + r5,
        )

        # ---- C(q, v) v from the centripetal accelerations of the link centres
        k0, k1 = Lv * w0 * w0, w1 * w1
        k2 = Lc2 * w2 * w2
        A1x = -(k0 * c0 + Lc1 * c1 * k1)
        A1y = -(k0 * s0 + Lc1 * s1 * k1)
        A2x = -(k0 * c0 + L1 * c1 * k1 + k2 * c2)
        A2y = -(k0 * s0 + L1 * s1 * k1 + k2 * s2)
        Cv = (
            m1 * A1x + m2 * A2x,
            m1 * A1y + m2 * A2y,
            m1 * (P1ax * A1x + P1ay * A1y) + m2 * (P2ax * A2x + P2ay * A2y),
            m1 * (g1x * A1x + g1y * A1y) + m2 * (P2bx * A2x + P2by * A2y),
            m2 * (h2x * A2x + h2y * A2y),
        )

        # ---- hull added-mass velocity terms b = J'(M_A Jdot v_r + C_A nu_r)
        dw = (a11 - a22) * w0
        fb0, fb1 = dw * vv, dw * u
        b = (c0 * fb0 - s0 * fb1, s0 * fb0 + c0 * fb1, (a22 - a11) * u * vv)

        return A00, A01, A11, B0, B1, D, (f0, f1, f2, f3, f4), Cv, b

    def __call__(self, x, vc, tau):
        """Generalized hydrodynamic force (list of 5) for state x, current vc, applied tau."""
        A00, A01, A11, B0, B1, D, f, Cv, b = self.terms(x, vc)
        f0, f1, f2, f3, f4 = f
        b0, b1, b2 = b
        t0, t1, t2, t3, t4 = tau
        C0, C1, C2, C3, C4 = Cv
        # ---- solve (M + K) v' = tau + f - C v - b by the Schur complement of A
        acc0, acc1, acc2, _, _ = schur_solve(
            schur_factor(A00, A01, A11, B0, B1, D),
            t0 + f0 - C0 - b0, t1 + f1 - C1 - b1, t2 + f2 - C2 - b2, t3 + f3 - C3, t4 + f4 - C4,
        )

        # ---- tau_A = -K v' - b, K on (x, y, psi) only
        mass = self.mass
        return [
            f0 - ((A00 - mass) * acc0 + A01 * acc1) - b0,
            f1 - (A01 * acc0 + (A11 - mass) * acc1) - b1,
            f2 - self.a[2] * acc2 - b2,
            f3,
            f4,
        ]


def assemble_mass_matrix(A00, A01, A11, B0, B1, D):
    """The 5 x 5 matrix [[A, B], [B', D]] from the blocks schur_factor takes."""
    D00, D01, D02, D11, D12, D22 = D
    return np.array(
        [
            [A00, A01, B0[0], B0[1], B0[2]],
            [A01, A11, B1[0], B1[1], B1[2]],
            [B0[0], B1[0], D00, D01, D02],
            [B0[1], B1[1], D01, D11, D12],
            [B0[2], B1[2], D02, D12, D22],
        ]
    )


class Hydrodynamics(LeafSystem):
    """Drag and exact added mass; see the module docstring for the ports."""

    def __init__(self, drag: PlanarDrag, added_mass: PlanarAddedMass, params: RigidBodyParams):
        super().__init__()
        self._drag = drag if drag.enabled else None
        self._bodies = {}
        if added_mass.enabled:
            self._bodies = {
                name: tuple(float(a) for a in values)
                for name, values in (("hull", added_mass.hull), ("link1", added_mass.link1), ("link2", added_mass.link2))
                if any(values)
            }
        self._params = params
        # The fast path covers the paper's case: added mass on the hull alone (or none).
        self._fast = None
        if set(self._bodies) <= {"hull"}:
            self._fast = HullAddedMassFastPath(self._drag, self._bodies.get("hull", (0.0, 0.0, 0.0)), params)
        self._state = self.DeclareVectorInputPort("state", 10)
        self._current = self.DeclareVectorInputPort("current_W", 3)
        self._tau_applied = self.DeclareVectorInputPort("tau_applied", 5)
        # A pure function of the inputs: no other change in the context invalidates it.
        self.DeclareVectorOutputPort(
            "generalized_force", 5, self._calc, prerequisites_of_calc={self.all_input_ports_ticket()}
        )

    def _calc(self, context, output):
        x = self._state.Eval(context).tolist()
        current = self._current.Eval(context).tolist()[:2]
        if self._bodies and self._fast is not None:  # the paper's case, at every stage
            output.SetFromVector(self._fast(x, current, self._tau_applied.Eval(context).tolist()))
            return
        force = [0.0] * 5
        if not self._bodies:  # drag only: the applied forces do not matter
            if self._drag is not None:
                force = drag_generalized_force(x[:5], x[5:], current, self._drag, self._params, SCALAR_OPS)
            output.SetFromVector(force)
            return
        if self._drag is not None:
            force = drag_generalized_force(x[:5], x[5:], current, self._drag, self._params, SCALAR_OPS)
        tau_other = [t + f for t, f in zip(self._tau_applied.Eval(context).tolist(), force)]
        tau_a, _ = added_mass_force(x[:5], x[5:], current, tau_other, self._bodies, self._params)
        output.SetFromVector([f + a for f, a in zip(force, tau_a)])
