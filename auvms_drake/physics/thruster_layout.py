"""Thrusters from their poses: the allocation matrix and direction-keeping saturation (no Drake).

A thruster i sits at p_BoTi_B in the frame B of the body that carries it and pushes along the
unit axis d_i (in B): a thrust f_i > 0 is forward (the water leaves through the back, the
body is pushed along +d_i), f_i < 0 is reverse. Its thrust on B, as a wrench about Bo in B,
is f_i [d_i; p_BoTi_B x d_i]. Stacking the columns:

    w_B = B f,   B (6 x n),  column i = [d_i; p_BoTi_B x d_i]

Rows are in Fossen's order [X, Y, Z, K, M, N] = [force; moment about Bo] (the order published
allocation matrices use). Drake's SpatialForce order is the other way round, [moment; force];
`fossen_to_drake` permutes a 6-vector.

Allocation (`allocate`): the minimum-norm solution f = pinv(B) w, then, if any thruster
exceeds its own limit (f_max_forward_i for f_i > 0, f_max_reverse_i for f_i < 0), the whole
vector is scaled by

    s = min(1, min_i limit_i / |f_i|),

so every thruster is within its limit and the delivered wrench B (s f) = s w keeps the
direction of the request (when w is in the range of B; otherwise of its projection B pinv(B) w).
The scale s is reported (1 = no saturation). The planar AUVMS's four thrusters use it too
(paper.yaml: poses in the hull's plane, wrench axes X, Y, N). It is not the largest
feasible wrench in that direction: pinv ignores the null space of B, which a QP
(min |B f - w|^2 + eps |f|^2 subject to -rev <= f <= fwd, or max s subject to B f = s w)
could use to shift load onto stronger (forward) directions. The QP would give more authority
at saturation but bends the wrench direction (least squares) or costs a solver call per sample;
the closed-form scaling is exact, cheap (one 6 x n product) and predictable. See docs/vehicles.md.
"""

from __future__ import annotations

import dataclasses as dc
import math
import operator

import numpy as np

# Fossen [f; m] <-> Drake [m; f]: the permutation is its own inverse.
_SWAP = (3, 4, 5, 0, 1, 2)

# The names of the six body-wrench components in Fossen's order (rows of B).
WRENCH_AXES = ("X", "Y", "Z", "K", "M", "N")


def wrench_axis_indices(axes) -> list[int]:
    """Row indices of B for the named wrench components, e.g. ("X", "Y", "N") -> [0, 1, 5]."""
    axes = list(axes)
    unknown = [a for a in axes if a not in WRENCH_AXES]
    if unknown or not axes or len(set(axes)) != len(axes):
        raise ValueError(f"wrench axes must be distinct names from {WRENCH_AXES}, got {axes}")
    return [WRENCH_AXES.index(a) for a in axes]


@dc.dataclass
class Thruster:
    """One thruster: where it is, which way it pushes, how hard, how fast.

    name:              a label (used in port/array names), e.g. "t1_front_right"
    body:              the name of the plant body B that carries it
    p_BoT_B:           position of the thrust point T in B (m)
    axis_B:            unit direction of forward thrust in B (normalised on validation)
    max_forward:       largest forward thrust (N, > 0; inf: none)
    max_reverse:       largest reverse thrust magnitude (N, > 0; inf: none); the command range is
                       [-max_reverse, +max_forward]
    time_constant:     first-order lag T of  T f' = f_cmd - f  (s, >= 0; 0 = no lag)
    moment_ratio:      reaction moment about +axis per newton of thrust (m; Drake
                       Propeller's moment_ratio; sign by the propeller's handedness)
    """

    name: str = ""
    body: str = ""
    p_BoT_B: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    axis_B: np.ndarray = dc.field(default_factory=lambda: np.array([1.0, 0.0, 0.0]))
    max_forward: float = 1.0
    max_reverse: float = 1.0
    time_constant: float = 0.0
    moment_ratio: float = 0.0

    def validated(self) -> "Thruster":
        """A copy with float arrays and a unit axis; ValueError naming the field otherwise."""
        where = f"thruster '{self.name}'"
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"thruster name must be a non-empty string, got {self.name!r}")
        if not isinstance(self.body, str) or not self.body:
            raise ValueError(f"{where}.body must be a body name, got {self.body!r}")
        p = _vector3(self.p_BoT_B, f"{where}.p_BoT_B")
        d = _vector3(self.axis_B, f"{where}.axis_B")
        n = math.sqrt(float(d @ d))
        if not n > 1e-12:
            raise ValueError(f"{where}.axis_B must be a nonzero vector, got {d.tolist()}")
        for key in ("max_forward", "max_reverse"):  # .inf: no limit
            value = _number(getattr(self, key), f"{where}.{key}", may_be_infinite=True)
            if not value > 0:
                raise ValueError(f"{where}.{key} must be > 0, got {value!r}")
        tc = _number(self.time_constant, f"{where}.time_constant")
        if tc < 0:
            raise ValueError(f"{where}.time_constant must be >= 0, got {tc!r}")
        mr = _number(self.moment_ratio, f"{where}.moment_ratio")
        return Thruster(self.name, self.body, p, d / n, float(self.max_forward), float(self.max_reverse), tc, mr)


def allocation_matrix(thrusters) -> np.ndarray:
    """B (6 x n), column i = [d_i; p_BoTi_B x d_i] in Fossen's order [X, Y, Z, K, M, N].

    All thrusters must be on one body (the wrench is about that body's origin Bo, in B).
    """
    units = [t.validated() for t in thrusters]
    if not units:
        raise ValueError("allocation_matrix needs at least one thruster")
    bodies = sorted({t.body for t in units})
    if len(bodies) != 1:
        raise ValueError(f"a body wrench is allocated over thrusters on one body; these are on {bodies}")
    return np.array([np.concatenate((t.axis_B, np.cross(t.p_BoT_B, t.axis_B))) for t in units]).T


def allocation_pseudo_inverse(B) -> np.ndarray:
    """pinv(B) (n x 6), the minimum-norm right inverse when B has rank 6.

    Rows of B that are exactly zero (wrench components no thruster produces, e.g. heave,
    roll and pitch of four thrusters in a hull's plane) are left out of the SVD and get
    exactly zero columns: pinv([B_r; 0]) = [pinv(B_r), 0] holds exactly in real arithmetic,
    and leaving them out keeps rounding noise of the SVD off those columns (the planar
    vehicle's allocation is then bit for bit the pinv of its 3 x n matrix).
    """
    B = np.asarray(B, dtype=float)
    acting = np.flatnonzero(np.any(B != 0.0, axis=1))
    if len(acting) == B.shape[0]:
        return np.linalg.pinv(B)
    B_pinv = np.zeros((B.shape[1], B.shape[0]))
    if len(acting):
        B_pinv[:, acting] = np.linalg.pinv(B[acting])
    return B_pinv


def saturation_scale(f, max_forward, max_reverse) -> float:
    """s = min(1, min_i limit_i / |f_i|): the largest s <= 1 with every s f_i in its range."""
    s = 1.0
    for fi, up, down in zip(f, max_forward, max_reverse):
        if fi > up:
            s = min(s, up / fi)
        elif fi < -down:
            s = min(s, -down / fi)
    return s


def allocate(B_pinv, wrench_B, max_forward, max_reverse):
    """(thrusts, scale) for a requested body wrench [X, Y, Z, K, M, N] (N, N m, about Bo in B).

    thrusts = s pinv(B) w with s = saturation_scale(...); plain float math since it runs at
    every control sample. B_pinv: n x m (array or nested lists) for a wrench of m components
    (6, or the columns of pinv(B) for the components a vehicle commands, `WRENCH_AXES`);
    limits: n values each.
    """
    rows = B_pinv.tolist() if hasattr(B_pinv, "tolist") else B_pinv
    f, s = allocate_floats(rows, [float(x) for x in wrench_B], max_forward, max_reverse)
    return np.array(f), s


def allocate_floats(rows, w, max_forward, max_reverse):
    """`allocate` on plain lists, returning a list: the per-sample path of the Drake block
    (no array is made). rows: pinv(B) as nested lists; w: floats."""
    f = [sum(map(operator.mul, r, w)) for r in rows]
    s = saturation_scale(f, max_forward, max_reverse)
    if s < 1.0:
        # clipping removes only rounding: after scaling the binding thruster sits at its limit
        f = [min(max(x * s, -down), up) for x, up, down in zip(f, max_forward, max_reverse)]
    return f, s


def frame_with_z_along(axis_B) -> np.ndarray:
    """A rotation R_BP whose z column is the unit vector along axis_B (Drake's Propeller
    pushes along +z of its frame P). The x, y columns complete a right-handed frame; they
    matter only for the direction in which moment_ratio twists, which is about z anyway."""
    z = np.asarray(axis_B, dtype=float)
    z = z / np.linalg.norm(z)
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = helper - (helper @ z) * z
    x /= np.linalg.norm(x)
    return np.column_stack((x, np.cross(z, x), z))


def fossen_to_drake(w):
    """[f; m] (Fossen) -> [m; f] (Drake SpatialForce order); also the inverse."""
    w = np.asarray(w, dtype=float)
    return w[list(_SWAP)]


drake_to_fossen = fossen_to_drake


def _number(value, where, may_be_infinite=False):
    if isinstance(value, bool):
        raise ValueError(f"{where} must be a number, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{where} must be a number, got {value!r}") from None
    if math.isnan(x) or (math.isinf(x) and not may_be_infinite):
        raise ValueError(f"{where} must be finite, got {value!r}")
    return x


def _vector3(value, where):
    try:
        a = np.array(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise ValueError(f"{where} must be 3 numbers, got {value!r}") from None
    if a.shape != (3,):
        raise ValueError(f"{where} must have 3 entries, got {a.size}")
    if not np.isfinite(a).all():
        raise ValueError(f"{where} must be finite, got {a.tolist()}")
    return a
