"""How often Drake calls into each Python system, counted from outside the systems.

Benchmarks report calls per Python LeafSystem (the cost model of docs/performance.md is
"microseconds per call"), and a few tests check that a path really runs the systems it
claims to. A counter inside each system would be benchmark code in production code, so
the count is taken here with `sys.setprofile`: every Python frame entered is checked for
a `self` that is one of the watched systems, and counted when its caller is not already
a method of that same system (a callback's own helper methods are one call, not several).

The profile hook costs far more than the callbacks it counts: count in an untimed run,
never in the timed one.

    with CallCounter(systems) as counter:
        simulator.AdvanceTo(t)
    counter.counts  # {system name: number of callbacks}
"""

import sys


class CallCounter:
    """Counts callbacks into `systems` (Drake LeafSystems written in Python) while active."""

    def __init__(self, systems):
        self._names = {id(system): system.get_name() for system in systems}
        self.counts = {name: 0 for name in self._names.values()}

    def _owner(self, frame):
        code = frame.f_code
        if not code.co_argcount or code.co_varnames[0] != "self":
            return None
        owner = frame.f_locals.get("self")
        return id(owner) if id(owner) in self._names else None

    def _hook(self, frame, event, arg):
        if event != "call":
            return
        owner = self._owner(frame)
        if owner is None:
            return
        caller = frame.f_back
        if caller is not None and self._owner(caller) == owner:
            return
        self.counts[self._names[owner]] += 1

    def __enter__(self):
        self._previous = sys.getprofile()
        sys.setprofile(self._hook)
        return self

    def __exit__(self, *exc):
        sys.setprofile(self._previous)
        return False
