"""The controller names, defined once: the CLI's choices, figure colours, table rows and
batch orders all come from here (no imports, so that any module can use it cheaply).

CONTROLLERS are the three control laws in the CLI's order (proposed first); OPEN_LOOP is
`--controller none` (constant commands, no control law); TABLE_ORDER is the row order of
the paper's Table 2 (the baselines first, the proposed law last).
"""

CONTROLLERS = ("proposed", "nl-pid", "l-pid")
OPEN_LOOP = "none"
WITH_OPEN_LOOP = (*CONTROLLERS, OPEN_LOOP)
TABLE_ORDER = tuple(reversed(CONTROLLERS))

__all__ = ["CONTROLLERS", "OPEN_LOOP", "WITH_OPEN_LOOP", "TABLE_ORDER"]
