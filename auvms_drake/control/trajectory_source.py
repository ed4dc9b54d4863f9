"""Block `DesiredTrajectory`: mu_d(t) and its derivatives (trajectory.py).

Python LeafSystem, a function of time only:
    output mu_desired (6)   [x_d, y_d, x_d', y_d', x_d'', y_d''] in W: m, m/s, m/s^2
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem

from auvms_drake.control.trajectory import Trajectory


class DesiredTrajectory(LeafSystem):
    def __init__(self, trajectory: Trajectory):
        super().__init__()
        self.trajectory = trajectory
        self.DeclareVectorOutputPort("mu_desired", 6, self._calc, prerequisites_of_calc={self.time_ticket()})

    def _calc(self, context, output):
        output.SetFromVector(self.trajectory.floats(context.get_time()))
