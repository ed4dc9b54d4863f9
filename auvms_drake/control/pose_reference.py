"""The pose task's desired path: a tool-point path with the tool's orientation held.

Pure Python/NumPy, no Drake. The 6-axis pose task (task_kinematics.EndEffectorTask with
pose=True) measures the orientation as phi_W = R_WD phi(R_WD' R_WF), the rotation vector of
the tool frame F from a reference orientation D, in W. With D the orientation to hold (the
tool's initial one, for the vehicle3d study), the desired orientation is phi_d = 0 with zero
angular velocity and acceleration, and the desired task is

    mu_d = [p_d; 0],  mu_d' = [p_d'; 0],  mu_d'' = [p_d''; 0]   (6 each; m, rad and their rates)

where p_d is any 3-axis path (trajectory.Trajectory). The task error mu_d - mu is then
[p_d - p_WT; -phi_W]: the position error and the rotation (axis-angle, in W) that takes the
tool back to D. `floats(t)` gives the 18 floats DesiredTrajectory outputs.
"""

from __future__ import annotations

from auvms_drake.control.path_samples import SampledPath

_ZERO3 = [0.0, 0.0, 0.0]


class HeldOrientation(SampledPath):
    """[p_d, 0, p_d', 0, p_d'', 0] of a 3-axis path `path` (module docstring); dimension 6."""

    dimension = 6

    def __init__(self, path):
        if path.dimension != 3:
            raise ValueError(f"the pose task's path needs 3 axes (x, y, z), this one has {path.dimension}")
        self.path = path

    @property
    def joints(self):
        return self.path.joints

    def floats(self, t: float):
        d = self.path.floats(t)
        return d[0:3] + _ZERO3 + d[3:6] + _ZERO3 + d[6:9] + _ZERO3



__all__ = ["HeldOrientation"]
