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
added mass. The fast path costs 7.6 us per call in `timeit`, the general laws 70 us (the
paper case, same state); `scripts/bench_plant.py` measures the whole run.

Block `Hydrodynamics` (Python LeafSystem, direct feedthrough):
    input  state (10)             plant [q; v]: m, rad, m/s, rad/s
    input  current_W (2)          water velocity in W, m/s (constant between samples)
    input  tau_applied (5)        every non-hydrodynamic generalized force: thrusters,
                                  joint motors, friction, disturbance (N, N m)
    output generalized_force (5)  drag + added-mass force on [x, y, psi, th1, th2]
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.systems.framework import LeafSystem

from auvms_drake.added_mass import added_mass_force
from auvms_drake.drag import SCALAR_OPS, drag_generalized_force
from auvms_drake.kinematics import RigidBodyParams
from auvms_drake.scenario import AddedMassConfig, HydrodynamicDragConfig

_cos, _sin = math.cos, math.sin


def _link_drag(coeffs, c, s, px, py, rate):
    """World force and moment of a link's linear damping (drag.py) from its centre's
    velocity (px, py) relative to the water, its angle's cos/sin and its absolute rate."""
    da, dn, dw = coeffs
    ub, vb = c * px + s * py, -s * px + c * py
    return -(c * da * ub - s * dn * vb), -(s * da * ub + c * dn * vb), -dw * rate


class SchurSolver:
    """Solves [[A, B], [B', D]] y = r for the 5 x 5 symmetric mass matrix of the AUVMS.

    A is the 2 x 2 x-y block, B its 2 x 3 coupling to (psi, th1, th2), D the 3 x 3 rest
    (D00, D01, D02, D11, D12, D22). Factors once (A^-1 and the cofactors of the Schur
    complement S = D - B' A^-1 B), then each solve costs ~40 float operations.
    """

    __slots__ = ("i00", "i01", "i11", "B0", "B1", "G0", "G1", "k", "dS")

    def __init__(self, A00, A01, A11, B0, B1, D):
        D00, D01, D02, D11, D12, D22 = D
        det = A00 * A11 - A01 * A01
        i00, i01, i11 = A11 / det, -A01 / det, A00 / det
        G0 = [i00 * B0[j] + i01 * B1[j] for j in range(3)]  # rows of A^-1 B
        G1 = [i01 * B0[j] + i11 * B1[j] for j in range(3)]
        S00 = D00 - (B0[0] * G0[0] + B1[0] * G1[0])
        S01 = D01 - (B0[0] * G0[1] + B1[0] * G1[1])
        S02 = D02 - (B0[0] * G0[2] + B1[0] * G1[2])
        S11 = D11 - (B0[1] * G0[1] + B1[1] * G1[1])
        S12 = D12 - (B0[1] * G0[2] + B1[1] * G1[2])
        S22 = D22 - (B0[2] * G0[2] + B1[2] * G1[2])
        # cofactors of the symmetric 3 x 3 S
        k00 = S11 * S22 - S12 * S12
        k01 = S02 * S12 - S01 * S22
        k02 = S01 * S12 - S02 * S11
        self.k = (k00, k01, k02, S00 * S22 - S02 * S02, S01 * S02 - S00 * S12, S00 * S11 - S01 * S01)
        self.dS = S00 * k00 + S01 * k01 + S02 * k02
        self.i00, self.i01, self.i11, self.B0, self.B1, self.G0, self.G1 = i00, i01, i11, B0, B1, G0, G1

    def __call__(self, r):
        """y (tuple of 5) with M y = r."""
        B0, B1, G0, G1 = self.B0, self.B1, self.G0, self.G1
        y0 = self.i00 * r[0] + self.i01 * r[1]
        y1 = self.i01 * r[0] + self.i11 * r[1]
        z0 = r[2] - (B0[0] * y0 + B1[0] * y1)
        z1 = r[3] - (B0[1] * y0 + B1[1] * y1)
        z2 = r[4] - (B0[2] * y0 + B1[2] * y1)
        k00, k01, k02, k11, k12, k22 = self.k
        dS = self.dS
        a2 = (k00 * z0 + k01 * z1 + k02 * z2) / dS
        a3 = (k01 * z0 + k11 * z1 + k12 * z2) / dS
        a4 = (k02 * z0 + k12 * z1 + k22 * z2) / dS
        return (
            y0 - (G0[0] * a2 + G0[1] * a3 + G0[2] * a4),
            y1 - (G1[0] * a2 + G1[1] * a3 + G1[2] * a4),
            a2, a3, a4,
        )


class HullAddedMassFastPath:
    """Drag (hull and links) plus exact hull added mass, in straight-line float math."""

    def __init__(self, drag: HydrodynamicDragConfig | None, hull_added, params: RigidBodyParams):
        p = params
        self.p = p
        self.drag = drag is not None
        d = drag or HydrodynamicDragConfig(link1=[0, 0, 0], link2=[0, 0, 0])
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

    def terms(self, x, vc):
        """Blocks of M + K and the velocity terms, for state x in current vc.

        Returns (A00, A01, A11, B0, B1, D, f, Cv, b): M + K = [[A, B], [B', D]] with A the
        x-y block, B0/B1 its rows over (psi, th1, th2), D = (D00, D01, D02, D11, D12, D22);
        f the drag force (5), Cv the rigid-body Coriolis term (5) and b the hull's
        added-mass velocity term (3, on x, y, psi), so that (M + K) v' = tau + f - Cv - b.
        """
        p = self.p
        _, _, q2, q3, q4, v0, v1, w0, v3, v4 = x
        a1 = q2 + q3
        a2 = a1 + q4
        c0, s0, c1, s1, c2, s2 = _cos(q2), _sin(q2), _cos(a1), _sin(a1), _cos(a2), _sin(a2)
        w1 = w0 + v3
        w2 = w1 + v4
        rx, ry = v0 - vc[0], v1 - vc[1]

        # d p / d a_j = l_j e'(a_j) for the link centres (link 1: Lv, Lc1; link 2: Lv, L1, Lc2).
        e0x, e0y = -p.Lv * s0, p.Lv * c0
        g1x, g1y = -p.Lc1 * s1, p.Lc1 * c1
        h1x, h1y = -p.L1 * s1, p.L1 * c1
        h2x, h2y = -p.Lc2 * s2, p.Lc2 * c2
        # Jacobian columns (psi, th1, th2) of link centre 1 (P1) and 2 (P2); P1 th2 = 0.
        P1a = (e0x + g1x, e0y + g1y)
        P1b = (g1x, g1y)
        P2a = (e0x + h1x + h2x, e0y + h1y + h2y)
        P2b = (h1x + h2x, h1y + h2y)
        P2c = (h2x, h2y)

        # ---- drag, eq. in drag.py
        f0 = f1 = f2 = f3 = f4 = 0.0
        u = c0 * rx + s0 * ry
        vv = -s0 * rx + c0 * ry
        if self.drag:
            Xu, Xuu, Yv, Yvv, Yr, Yrr, Nv, Nvv, Nr, Nrr = self.hull
            X = -(Xu * u + Xuu * abs(u) * u)
            Y = -(Yv * vv + Yvv * abs(vv) * vv + Yr * w0 + Yrr * abs(w0) * w0)
            f2 = -(Nv * vv + Nvv * abs(vv) * vv + Nr * w0 + Nrr * abs(w0) * w0)
            f0 = c0 * X - s0 * Y
            f1 = s0 * X + c0 * Y
            if any(self.link1):
                Fx, Fy, t = _link_drag(
                    self.link1, c1, s1, rx + P1a[0] * w0 + g1x * v3, ry + P1a[1] * w0 + g1y * v3, w1
                )
                f0 += Fx
                f1 += Fy
                f2 += Fx * P1a[0] + Fy * P1a[1] + t
                f3 += Fx * P1b[0] + Fy * P1b[1] + t
            if any(self.link2):
                Fx, Fy, t = _link_drag(
                    self.link2, c2, s2,
                    rx + P2a[0] * w0 + P2b[0] * v3 + h2x * v4, ry + P2a[1] * w0 + P2b[1] * v3 + h2y * v4, w2,
                )
                f0 += Fx
                f1 += Fy
                f2 += Fx * P2a[0] + Fy * P2a[1] + t
                f3 += Fx * P2b[0] + Fy * P2b[1] + t
                f4 += Fx * P2c[0] + Fy * P2c[1] + t

        # ---- M(q) + K(q): 2x2 block A (x, y), 2x3 block B, 3x3 block D (psi, th1, th2)
        m1, m2 = p.m1, p.m2
        a11, a22, a66 = self.a
        A00 = self.mass + a11 * c0 * c0 + a22 * s0 * s0
        A11 = self.mass + a11 * s0 * s0 + a22 * c0 * c0
        A01 = (a11 - a22) * c0 * s0
        B0 = (m1 * P1a[0] + m2 * P2a[0], m1 * P1b[0] + m2 * P2b[0], m2 * P2c[0])
        B1 = (m1 * P1a[1] + m2 * P2a[1], m1 * P1b[1] + m2 * P2b[1], m2 * P2c[1])
        r = self.rot
        D00 = m1 * (P1a[0] ** 2 + P1a[1] ** 2) + m2 * (P2a[0] ** 2 + P2a[1] ** 2) + r[0] + a66
        D01 = m1 * (P1a[0] * P1b[0] + P1a[1] * P1b[1]) + m2 * (P2a[0] * P2b[0] + P2a[1] * P2b[1]) + r[1]
        D02 = m2 * (P2a[0] * P2c[0] + P2a[1] * P2c[1]) + r[2]
        D11 = m1 * (P1b[0] ** 2 + P1b[1] ** 2) + m2 * (P2b[0] ** 2 + P2b[1] ** 2) + r[3]
        D12 = m2 * (P2b[0] * P2c[0] + P2b[1] * P2c[1]) + r[4]
        D22 = m2 * (P2c[0] ** 2 + P2c[1] ** 2) + r[5]

        # ---- C(q, v) v from the centripetal accelerations of the link centres
        A1x = -(p.Lv * c0 * w0 * w0 + p.Lc1 * c1 * w1 * w1)
        A1y = -(p.Lv * s0 * w0 * w0 + p.Lc1 * s1 * w1 * w1)
        A2x = -(p.Lv * c0 * w0 * w0 + p.L1 * c1 * w1 * w1 + p.Lc2 * c2 * w2 * w2)
        A2y = -(p.Lv * s0 * w0 * w0 + p.L1 * s1 * w1 * w1 + p.Lc2 * s2 * w2 * w2)
        C0 = m1 * A1x + m2 * A2x
        C1 = m1 * A1y + m2 * A2y
        C2 = m1 * (P1a[0] * A1x + P1a[1] * A1y) + m2 * (P2a[0] * A2x + P2a[1] * A2y)
        C3 = m1 * (P1b[0] * A1x + P1b[1] * A1y) + m2 * (P2b[0] * A2x + P2b[1] * A2y)
        C4 = m2 * (P2c[0] * A2x + P2c[1] * A2y)

        # ---- hull added-mass velocity terms b = J'(M_A Jdot v_r + C_A nu_r)
        fb0 = (a11 - a22) * w0 * vv
        fb1 = (a11 - a22) * w0 * u
        b0 = c0 * fb0 - s0 * fb1
        b1 = s0 * fb0 + c0 * fb1
        b2 = (a22 - a11) * u * vv

        return (A00, A01, A11, B0, B1, (D00, D01, D02, D11, D12, D22),
                (f0, f1, f2, f3, f4), (C0, C1, C2, C3, C4), (b0, b1, b2))

    def __call__(self, x, vc, tau):
        """Generalized hydrodynamic force (list of 5) for state x, current vc, applied tau."""
        A00, A01, A11, B0, B1, D, f, Cv, b = self.terms(x, vc)
        f0, f1, f2, f3, f4 = f
        b0, b1, b2 = b
        a66 = self.a[2]
        # ---- solve (M + K) v' = tau + f - C v - b by the Schur complement of A
        solve = SchurSolver(A00, A01, A11, B0, B1, D)
        acc0, acc1, acc2, _, _ = solve(
            (tau[0] + f0 - Cv[0] - b0, tau[1] + f1 - Cv[1] - b1, tau[2] + f2 - Cv[2] - b2,
             tau[3] + f3 - Cv[3], tau[4] + f4 - Cv[4])
        )

        # ---- tau_A = -K v' - b, K on (x, y, psi) only
        K00 = A00 - self.mass
        K11 = A11 - self.mass
        return [
            f0 - (K00 * acc0 + A01 * acc1) - b0,
            f1 - (A01 * acc0 + K11 * acc1) - b1,
            f2 - a66 * acc2 - b2,
            f3,
            f4,
        ]


def assemble_mass_matrix(A00, A01, A11, B0, B1, D):
    """The 5 x 5 matrix [[A, B], [B', D]] from the blocks SchurSolver takes."""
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

    def __init__(self, drag: HydrodynamicDragConfig, added_mass: AddedMassConfig, params: RigidBodyParams):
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
        self.calls = 0
        self._state = self.DeclareVectorInputPort("state", 10)
        self._current = self.DeclareVectorInputPort("current_W", 2)
        self._tau_applied = self.DeclareVectorInputPort("tau_applied", 5)
        self.DeclareVectorOutputPort("generalized_force", 5, self._calc)

    def _calc(self, context, output):
        self.calls += 1
        x = self._state.Eval(context).tolist()
        current = self._current.Eval(context).tolist()
        force = [0.0] * 5
        if not self._bodies:  # drag only: the applied forces do not matter
            if self._drag is not None:
                force = drag_generalized_force(x[:5], x[5:], current, self._drag, self._params, SCALAR_OPS)
            output.SetFromVector(force)
            return
        if self._fast is not None:
            output.SetFromVector(self._fast(x, current, self._tau_applied.Eval(context).tolist()))
            return
        if self._drag is not None:
            force = drag_generalized_force(x[:5], x[5:], current, self._drag, self._params, SCALAR_OPS)
        tau_other = [t + f for t, f in zip(self._tau_applied.Eval(context).tolist(), force)]
        tau_a, _ = added_mass_force(x[:5], x[5:], current, tau_other, self._bodies, self._params)
        output.SetFromVector([f + a for f, a in zip(force, tau_a)])
