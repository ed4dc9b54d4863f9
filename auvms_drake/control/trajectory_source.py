"""Block `DesiredTrajectory`: mu_d(t) and its derivatives (trajectory.py, pose_reference.py).

Python LeafSystem, a function of time only. For a trajectory of m axes (its `dimension`:
2 for the planar AUVMS's tool point, 3 in 3-D, 6 for the pose task):
    output mu_desired (3m)   [mu_d, mu_d', mu_d''] in W: m, m/s, m/s^2
                             (planar: [x_d, y_d, x_d', y_d', x_d'', y_d''])

`trajectory` is anything with `dimension` (m) and `floats(t)` (the 3m floats at time t).
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem


class DesiredTrajectory(LeafSystem):
    def __init__(self, trajectory):
        super().__init__()
        self.trajectory = trajectory
        m = int(trajectory.dimension)
        self.task_dimension = m
        self.DeclareVectorOutputPort("mu_desired", 3 * m, self._calc, prerequisites_of_calc={self.time_ticket()})

    def _calc(self, context, output):
        output.SetFromVector(self.trajectory.floats(context.get_time()))
