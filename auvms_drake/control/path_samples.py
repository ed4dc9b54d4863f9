"""`SampledPath`: the array views every desired path offers, from its plain-float `floats(t)`.

Pure Python/NumPy. A path class sets `dimension` (m, its task axes) and defines
`floats(t)`, the 3m floats [mu_d, mu_d', mu_d''] that DesiredTrajectory outputs; this base
adds `path(t)` and `path.sample(times)` for plots, logs and tests (trajectory.Trajectory,
pose_reference.HeldOrientation).
"""

from __future__ import annotations

import numpy as np


class SampledPath:
    dimension: int

    def floats(self, t: float):  # pragma: no cover - every path defines it
        raise NotImplementedError

    def __call__(self, t: float):
        """(position, velocity, acceleration), each an m-vector, at time t (s)."""
        d = self.floats(t)
        m = self.dimension
        return np.array(d[0:m]), np.array(d[m:2 * m]), np.array(d[2 * m:3 * m])

    def sample(self, times):
        """Arrays (N x m) of position, velocity and acceleration at the given times."""
        out = [self(float(t)) for t in times]
        return tuple(np.array([o[k] for o in out]) for k in range(3))


__all__ = ["SampledPath"]
