"""`FusedSample`: what the two fused controllers share, a whole controller sample in one
LeafSystem whose outputs are discrete state.

A subclass declares its inputs and computes one sample in `_sample(context)`, returning
(body wrench, joint torques, diagnostics, next controller state). This base declares the
controller state and the three held outputs, updates them every period, and writes u_0 at
initialization (the blocks' plant-side holds are latched at t = 0 the same way), so the
outputs hold u_k from t_k to t_k+1 by themselves: the station needs no ZeroOrderHolds.

    output body_wrench_B (w), joint_torques (na), diagnostics (3m)   held, discrete state
"""

from __future__ import annotations

from pydrake.systems.framework import LeafSystem


class FusedSample(LeafSystem):
    def __init__(self, period: float, state0, output_sizes):
        super().__init__()
        self._h = float(period)
        self._state = self.DeclareDiscreteState(state0)
        self._held = [self.DeclareDiscreteState(n) for n in output_sizes]
        for name, group in zip(("body_wrench_B", "joint_torques", "diagnostics"), self._held):
            self.DeclareStateOutputPort(name, group)
        self.DeclarePeriodicDiscreteUpdateEvent(self._h, 0.0, self._update)
        self.DeclareInitializationDiscreteUpdateEvent(self._latch_outputs)

    def _sample(self, context):  # pragma: no cover - every subclass defines it
        raise NotImplementedError

    def _write_outputs(self, discrete_state, outputs):
        for group, value in zip(self._held, outputs):
            discrete_state.set_value(group, value)

    def _update(self, context, discrete_state):
        *outputs, next_state = self._sample(context)
        self._write_outputs(discrete_state, outputs)
        discrete_state.set_value(self._state, next_state)

    def _latch_outputs(self, context, discrete_state):
        # u_0 on the outputs from the start; the controller's own state moves only at samples.
        self._write_outputs(discrete_state, self._sample(context)[:3])


__all__ = ["FusedSample"]
