"""The errors a user sees as one line (the CLI prints them and exits 2, or 1 for a diverging run).

A leaf module: it imports nothing of the package, so every layer can raise these.
"""


class ScenarioError(ValueError):
    """A scenario that cannot be run; the message is one line naming the key (or the file,
    or the option) and the value."""


class SimulationDiverged(RuntimeError):
    """The state became non-finite or absurdly fast; the message names the time."""


__all__ = ["ScenarioError", "SimulationDiverged"]
