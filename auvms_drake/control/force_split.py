"""Block `GeneralizedForceSplit`: the last step of redundancy resolution for any AUVMS.

    tau = J' tau_ct + N' tau_0                               (general_task.py)

then tau is split into what the actuators apply: the vehicle's body wrench (to the thrust
allocation) and one torque per joint actuator (to the motors).

Floating vehicle (3-D). Drake's floating-joint velocities are [w_WB; v_WBo] in W, so the
generalized force conjugate to them is the wrench on the vehicle about Bo in W,
[tau_W; f_W] (power tau_W . w + f_W . v_WBo). Fossen's body wrench about Bo in B is

    body_wrench_B = [X, Y, Z, K, M, N] = [R_BW f_W; R_BW tau_W]

with R_WB from the measured quaternion (normalized). Joint torques u: B u = tau on the
actuated coordinates (B the plant's actuation matrix, u = B^+ tau).

Planar vehicle (prismatic x, y and revolute heading psi; the paper's model): the wrench is
[X, Y, N]_B = [R(psi)' [tau_x, tau_y]; tau_psi] as control/redundancy.py, the joint torques
the other coordinates' entries (the planar plant has no actuators: its motors are forces
applied by systems of the diagram), or B^+ tau where the plant has actuators.

    input  tau_ct (m)              task force
    input  jacobian (m*nv)         J, row-major
    input  null_space_force (nv)   N' tau_0
    input  q_measured (nq)         (the attitude rotates W into B)
    output body_wrench_B (6 | 3)   N, N m: floating [X, Y, Z, K, M, N]; planar [X, Y, N]
    output joint_torques (na)      N m (N on a prismatic joint), in the plant's actuator order
                                   (planar without actuators: the non-vehicle coordinates, in v order)
"""

from __future__ import annotations

import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem, ValueProducer



class ForceSplitMap:
    """The split's arithmetic, shared by GeneralizedForceSplit and the fused controller
    (control/fused_general_controller.py): the plant's structure read once, then plain
    NumPy and float arithmetic per sample (no Drake calls).

    plant: the (nominal or simulated) plant, for its structure only; m: task axes.
    vehicle_body: the floating vehicle body (default: the plant's one floating body); for a
    plant without one, planar_joints names its (x, y, heading) joints.
    """

    def __init__(self, plant, m: int, vehicle_body: str | None = None, planar_joints=("x", "y", "psi")):
        self.nq, self.nv, self.m = plant.num_positions(), plant.num_velocities(), m
        nv = self.nv
        floating = [plant.get_body(i) for i in plant.GetFloatingBaseBodies()]
        if vehicle_body is not None:
            floating = [b for b in floating if b.name() == vehicle_body]
            if not floating and not plant.HasBodyNamed(vehicle_body):
                raise ValueError(f"vehicle body '{vehicle_body}' is not in the plant")
        self.planar = not floating
        if not self.planar:
            if len(floating) != 1:
                raise ValueError(f"one floating vehicle body needed, the plant has {[b.name() for b in floating]}")
            body = floating[0]
            self._qs, vs = body.floating_positions_start(), body.floating_velocities_start_in_v()
            self._vehicle_v = list(range(vs, vs + 6))
        else:
            try:
                joints = [plant.GetJointByName(n) for n in planar_joints]
            except RuntimeError:
                raise ValueError(f"planar vehicle joints {list(planar_joints)} are not all in the plant") from None
            self._psi_q = joints[2].position_start()
            self._vehicle_v = [j.velocity_start() for j in joints]
        if plant.num_actuators():
            B = plant.MakeActuationMatrix()
            self._joint_map = np.linalg.pinv(B)  # u = B^+ tau (B a selection: u = B' tau)
        else:
            rest = [i for i in range(nv) if i not in self._vehicle_v]
            self._joint_map = np.eye(nv)[rest]
        self.na = self._joint_map.shape[0]
        self.wrench_size = 3 if self.planar else 6
        # A selection (each row a single 1, as an actuation matrix's pseudo-inverse is up to
        # rounding): u = tau[rows], no product.
        picks = np.argmax(np.abs(self._joint_map), axis=1)
        selection = np.allclose(self._joint_map, np.eye(nv)[picks], rtol=0.0, atol=1e-12)
        self._joint_rows = picks if selection else None

    def generalized_force(self, J_flat, tau_ct, null):
        """tau = J' tau_ct + null (nv); J_flat row-major (m*nv)."""
        return np.reshape(J_flat, (self.m, self.nv)).T @ tau_ct + null

    def split(self, tau, q):
        """(body wrench, joint torques) of a generalized force tau at measured q."""
        vv = self._vehicle_v
        if self.planar:
            psi = q[self._psi_q]
            c, s = math.cos(psi), math.sin(psi)
            tx, ty, tn = tau[vv[0]], tau[vv[1]], tau[vv[2]]
            wrench = np.array([c * tx + s * ty, -s * tx + c * ty, tn])
        else:
            # R_BW [f_W; tau_W] in plain floats (3 x 3 NumPy products cost more than the math).
            w, x, y, z = q[self._qs:self._qs + 4].tolist()
            n = math.sqrt(w * w + x * x + y * y + z * z)
            w, x, y, z = w / n, x / n, y / n, z / n
            R = ((1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)),
                 (2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)),
                 (2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)))  # R_WB
            t0, t1, t2, f0, f1, f2 = tau[vv[0]:vv[0] + 6].tolist()
            (a, b, c), (d, e, f), (g, h, i) = R
            wrench = np.array([a * f0 + d * f1 + g * f2, b * f0 + e * f1 + h * f2, c * f0 + f * f1 + i * f2,
                               a * t0 + d * t1 + g * t2, b * t0 + e * t1 + h * t2, c * t0 + f * t1 + i * t2])
        joints = tau[self._joint_rows] if self._joint_rows is not None else self._joint_map @ tau
        return wrench, joints


class TaskForceSplitBlock(LeafSystem):
    """The ports and the once-per-sample cache shared by the force-split blocks (this one and
    the planar fast path, control/redundancy.RedundancyResolution): inputs tau_ct (m),
    jacobian (m*nv), null_space_force (nv), q_measured (nq); outputs body_wrench_B
    (wrench_size) and joint_torques (na), both from one `_split(context, value)` that sets
    (wrench, joint torques)."""

    def __init__(self, m: int, nv: int, nq: int, wrench_size: int, na: int):
        super().__init__()
        self._tau_ct = self.DeclareVectorInputPort("tau_ct", m)
        self._J = self.DeclareVectorInputPort("jacobian", m * nv)
        self._null = self.DeclareVectorInputPort("null_space_force", nv)
        self._q = self.DeclareVectorInputPort("q_measured", nq)
        # Both outputs come from one split per sample.
        self._cache = self.DeclareCacheEntry(
            "split",
            ValueProducer(allocate=lambda: AbstractValue.Make(object()), calc=self._split),
            prerequisites_of_calc={p.ticket() for p in (self._tau_ct, self._J, self._null, self._q)},
        )
        deps = {self._cache.ticket()}
        self.DeclareVectorOutputPort(
            "body_wrench_B", wrench_size, lambda c, o: o.SetFromVector(self._cache.Eval(c)[0]), prerequisites_of_calc=deps
        )
        self.DeclareVectorOutputPort(
            "joint_torques", na, lambda c, o: o.SetFromVector(self._cache.Eval(c)[1]), prerequisites_of_calc=deps
        )

    def _split(self, context, value):
        raise NotImplementedError


class GeneralizedForceSplit(TaskForceSplitBlock):
    """Ports in the module docstring; arguments as ForceSplitMap's."""

    def __init__(self, plant, m: int, vehicle_body: str | None = None, planar_joints=("x", "y", "psi")):
        split_map = ForceSplitMap(plant, m, vehicle_body, planar_joints)
        super().__init__(m, split_map.nv, split_map.nq, split_map.wrench_size, split_map.na)
        self.map = split_map
        self.planar = split_map.planar

    def generalized_force(self, J_flat, tau_ct, null):
        return self.map.generalized_force(J_flat, tau_ct, null)

    def split(self, tau, q):
        return self.map.split(tau, q)

    def _split(self, context, value):
        m = self.map
        tau = m.generalized_force(self._J.Eval(context), self._tau_ct.Eval(context), self._null.Eval(context))
        value.set_value(m.split(tau, self._q.Eval(context)))
