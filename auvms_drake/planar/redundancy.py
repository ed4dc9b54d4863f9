"""Block `RedundancyResolution`: task force -> generalized force -> thrusters and joints.

    tau = J' tau_ct + N' tau_0                 (task_space.py, docs/control.md)
    [X, Y, N]_B = [R(psi)' tau_xy; tau_psi],  joint torques = [tau_th1, tau_th2]

    input  tau_ct (2)             N, W
    input  jacobian (10)          J row-major
    input  null_space_force (5)   N' tau_0
    input  q_measured (5)         (the heading rotates W into B)
    output body_wrench_B (3)      N, N, N m: to the thrust allocator
    output joint_torques (2)      N m: to the joint motors
"""

from __future__ import annotations

from auvms_drake.control.force_split import TaskForceSplitBlock
from auvms_drake.planar.task_space import body_wrench_and_joint_torques


def split_task_force(J, tau_ct, null, psi):
    """(body wrench [X, Y, N]_B, joint torques) of tau = J' tau_ct + N' tau_0; J row-major."""
    F0, F1 = tau_ct
    tau = [J[k] * F0 + J[5 + k] * F1 + null[k] for k in range(5)]
    return body_wrench_and_joint_torques(tau, psi)


class RedundancyResolution(TaskForceSplitBlock):
    def __init__(self):
        super().__init__(m=2, nv=5, nq=5, wrench_size=3, na=2)

    def _split(self, context, value):
        value.set_value(
            split_task_force(
                self._J.Eval(context).tolist(), self._tau_ct.Eval(context).tolist(),
                self._null.Eval(context).tolist(), self._q.Eval(context)[2],
            )
        )


