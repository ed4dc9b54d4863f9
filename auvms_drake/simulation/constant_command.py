"""A constant command that Drake computes once.

Drake's `ConstantVectorSource` declares its output dependent on every source (time
included), so whatever reads it (the thrust allocation, the motors' limit) is evaluated
again at every integrator stage, although the value never changes. This source's output
depends on nothing: Drake computes it once and keeps it in the cache for the whole run.

Block `ConstantCommand`:
    output value (n)   the constant vector given at construction
"""

import numpy as np
from pydrake.systems.framework import LeafSystem


class ConstantCommand(LeafSystem):
    """A constant vector output with no prerequisites (computed once, then cached)."""

    def __init__(self, value):
        super().__init__()
        self._value = np.array(value, dtype=float).reshape(-1)
        self.DeclareVectorOutputPort("value", len(self._value), self._calc,
                                     prerequisites_of_calc={self.nothing_ticket()})

    def _calc(self, context, output):
        output.SetFromVector(self._value)


__all__ = ["ConstantCommand"]
